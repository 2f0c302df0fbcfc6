# zopp::view: the self-contained HTML viewer of `zopp view` (docs/viewer.md). Pure: data in, an
# HTML string out. The page, its script and style are files embedded at build time.
zopp_embed_text_files(
  OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/generated/zopp/view/view_assets.hpp"
  NAME kViewAssets
  FILES "${CMAKE_CURRENT_SOURCE_DIR}/assets/viewer_page.html"
        "${CMAKE_CURRENT_SOURCE_DIR}/assets/viewer.js"
        "${CMAKE_CURRENT_SOURCE_DIR}/assets/viewer_style.css")
zopp_add_library(view
  SOURCES base64.cpp view_frame.cpp view_html.cpp
  DEPS zopp::core zopp::render nlohmann_json::nlohmann_json zopp_opencv::imgproc
       zopp_opencv::core)
target_include_directories(zopp_view PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/generated")
