# zopp::completion: point completion before box fitting (paper 3.3.1), pure: core + Eigen.
zopp_add_library(completion
  SOURCES completion.cpp
  DEPS zopp::core)
