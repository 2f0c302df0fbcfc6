# zopp::core: geometry and data types. No I/O, no logging, no globals: Eigen only.
zopp_add_library(core
  SOURCES se3.cpp camera.cpp box.cpp taxonomy.cpp occupancy_grid.cpp assignment.cpp
  DEPS Eigen3::Eigen)
