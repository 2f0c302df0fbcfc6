# zopp::boxes: box interpretation and tracks (paper 3.3.2), pure: core + completion + ground + Eigen + TBB.
zopp_add_library(boxes
  SOURCES lshape.cpp fps.cpp motion.cpp smoothing.cpp obstacles.cpp beams.cpp height.cpp axis_choice.cpp learned_priors.cpp trim.cpp
          fit.cpp beam_floor.cpp vertical.cpp track_out.cpp clusters.cpp support_filter.cpp extension.cpp
          static_track.cpp dynamic_track.cpp track_assembly.cpp interpret.cpp reexpress.cpp
  DEPS zopp::completion zopp::ground zopp::core TBB::tbb)
