# zopp::lift: 2D mask tracks to per-point labels (paper section 3.2): projection of every LiDAR
# point into every camera, the parallax occlusion filter (Algorithm 1), DBSCAN noise filtering.
# Pure: core, Eigen and TBB only.
zopp_add_library(lift
  SOURCES projection.cpp parallax_filter.cpp dbscan.cpp lift.cpp
  DEPS zopp::core TBB::tbb)
