# zopp::eval: the metrics, as pure functions of ground truth and predictions (no I/O).
zopp_add_library(eval
  SOURCES iou.cpp average_precision.cpp overlap_graph.cpp detection.cpp
          distance_detection.cpp
          tracking.cpp hota.cpp segmentation.cpp occupancy_metrics.cpp
          association_metrics.cpp
          motion_accuracy.cpp
          camera_fov.cpp
          box_accuracy.cpp box_errors.cpp
  DEPS zopp::core TBB::tbb)
