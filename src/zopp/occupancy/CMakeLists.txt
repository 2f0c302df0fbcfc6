# zopp::occupancy: 4D occupancy and flow from the fused scene (paper section 3.4). Pure: core
# types in, core types out, no file I/O (the pipeline's occupancy stage reads and writes).
zopp_add_library(occupancy
  SOURCES occupancy.cpp
  DEPS zopp::core TBB::tbb)
