# zopp::lift: 2D mask tracks to per-point labels (paper section 3.2): projection of every LiDAR
# point into every camera, the parallax occlusion filter (Algorithm 1), the ground filter (the
# ground model of zopp::ground), DBSCAN noise filtering, depth-size consistency. Pure: core, ground, Eigen and TBB only.
zopp_add_library(lift
  SOURCES projection.cpp parallax_filter.cpp dbscan.cpp neighbourhood.cpp class_extent.cpp
    size_filter.cpp
    lift_workspace.cpp lift_cameras.cpp lift_instances.cpp lift.cpp
  DEPS zopp::ground zopp::core TBB::tbb)
