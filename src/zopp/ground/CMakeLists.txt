# zopp::ground: a local ground surface from LiDAR (docs/lift.md "Ground model"), and the pose
# levelling that registers each frame's ground to the fused one. Pure: core + Eigen + TBB only.
zopp_add_library(ground
  SOURCES ground_model.cpp ghosts.cpp surface_fit.cpp pose_level.cpp
  DEPS zopp::core TBB::tbb)
