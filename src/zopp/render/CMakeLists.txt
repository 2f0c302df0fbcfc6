# zopp::render: pictures of every stage (camera overlays, bird's-eye views, occupancy slices).
# Pure: images in, images out; OpenCV only for drawing.
zopp_add_library(render
  SOURCES palette.cpp image_convert.cpp camera_view.cpp bev_view.cpp occupancy_view.cpp
          svg_chart.cpp
  DEPS zopp::core zopp_opencv::imgproc zopp_opencv::core)
