# zopp::associate: multi-view, multi-frame association of per-camera mask tracks (paper 3.1.2),
# and its 3D-aware extension. Pure: core (+ Eigen, TBB) only, no I/O.
zopp_add_library(associate
  SOURCES cues.cpp groups.cpp view_links.cpp time_links.cpp association.cpp
  DEPS zopp::core TBB::tbb)
