# zopp::io: every file format. Reads validate strictly and throw zopp::io::InputError with one
# line naming the file and the field; writes are atomic (temporary file + rename).

# The Waymo Frame schema (our own minimal .proto, public field numbers), compiled by protoc at
# build time. Generated code gets its own target without zopp's warning flags, and its headers
# come in as SYSTEM so that they never trip -Werror in the code that includes them.
set(ZOPP_PROTO_OUT "${CMAKE_CURRENT_BINARY_DIR}/generated")
add_custom_command(
  OUTPUT "${ZOPP_PROTO_OUT}/zopp/io/waymo/waymo_frame.pb.cc" "${ZOPP_PROTO_OUT}/zopp/io/waymo/waymo_frame.pb.h"
  COMMAND "${CMAKE_COMMAND}" -E make_directory "${ZOPP_PROTO_OUT}"
  COMMAND "${Protobuf_PROTOC_EXECUTABLE}" --cpp_out "${ZOPP_PROTO_OUT}" -I "${PROJECT_SOURCE_DIR}/src"
          "${PROJECT_SOURCE_DIR}/src/zopp/io/waymo/waymo_frame.proto"
  DEPENDS waymo/waymo_frame.proto
  COMMENT "protoc: waymo_frame.proto"
  VERBATIM)
add_library(zopp_waymo_proto STATIC "${ZOPP_PROTO_OUT}/zopp/io/waymo/waymo_frame.pb.cc")
target_include_directories(zopp_waymo_proto SYSTEM PUBLIC "${CMAKE_CURRENT_BINARY_DIR}/generated")
target_link_libraries(zopp_waymo_proto PUBLIC protobuf::libprotobuf)
target_compile_features(zopp_waymo_proto PUBLIC cxx_std_20)

find_package(PNG REQUIRED)  # SAM-Track's palette masks: indices, which OpenCV expands to colours
zopp_add_library(io
  SOURCES error.cpp atomic_file.cpp json_fields.cpp image_io.cpp sequence_io.cpp lidar_io.cpp
          boxes_io.cpp points_io.cpp sequence_check.cpp mask_tracks_io.cpp samtrack_io.cpp npy.cpp npz.cpp occupancy_io.cpp
          waymo/crc32c.cpp waymo/tfrecord.cpp waymo/range_image.cpp waymo/waymo_convert.cpp
          nuscenes/nuscenes_convert.cpp av2/av2_convert.cpp kitti/kitti_format.cpp
          kitti/kitti_convert.cpp kitti/kitti_tracking.cpp
          pointcloud/point_file.cpp pointcloud/ply.cpp pointcloud/pcd.cpp
          generic/generic_convert.cpp convert/convert.cpp
  DEPS zopp::core nlohmann_json::nlohmann_json zopp_opencv::imgcodecs zopp_opencv::imgproc
       zopp_opencv::core ZLIB::ZLIB zopp_waymo_proto PNG::PNG)
