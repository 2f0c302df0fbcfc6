# zopp::vision: the 2D stage's algorithms (paper 3.1.1): the oracle backend that emulates a
# SAM-Track run from ground-truth masks. Pure: core (+ TBB) only, no I/O.
zopp_add_library(vision
  SOURCES oracle.cpp
  DEPS zopp::core TBB::tbb)
