# The io libraries: every file format, in layers (docs/architecture.md). Reads validate strictly and
# throw zopp::io::InputError with one line naming the file and the field; writes are atomic
# (temporary file + rename).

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

# zopp::io: zopp's own formats (the sequence folder, run outputs, npz, JSON fields, images) and
# the atomic writes and the error type every reader shares. No dataset's or tool's format here:
# each converter is a library of its own above it, so a library that reads a sequence links
# neither protobuf nor a converter.
zopp_add_library(io
  SOURCES error.cpp atomic_file.cpp json_fields.cpp image_io.cpp jpeg_decode.cpp sequence_io.cpp
          lidar_io.cpp gt_point_labels.cpp
          boxes_io.cpp points_io.cpp sequence_check.cpp mask_tracks_io.cpp npy.cpp npz.cpp
          occupancy_io.cpp
  DEPS zopp::core nlohmann_json::nlohmann_json zopp_opencv::imgcodecs zopp_opencv::imgproc
       zopp_opencv::core ZLIB::ZLIB JPEG::JPEG)

# zopp::io_samtrack: SAM-Track's output (palette PNG masks: indices, which OpenCV would expand to
# colours, hence libpng), read by the vision stage.
find_package(PNG REQUIRED)
zopp_add_library(io_samtrack SOURCES samtrack_io.cpp DEPS zopp::io PNG::PNG)

# zopp::io_points: point-file formats (PCD, PLY, raw float32 .bin), for converters and users.
zopp_add_library(io_points
  SOURCES pointcloud/point_file.cpp pointcloud/ply.cpp pointcloud/lzf.cpp pointcloud/pcd_header.cpp pointcloud/pcd.cpp
  DEPS zopp::io)

# The dataset converters, one library each; waymo is the only one that links protobuf.
zopp_add_library(io_waymo
  SOURCES waymo/crc32c.cpp waymo/tfrecord.cpp waymo/range_image.cpp waymo/waymo_record.cpp
          waymo/waymo_calibration.cpp waymo/waymo_lidar.cpp waymo/waymo_labels.cpp
          waymo/waymo_panoptic.cpp waymo/waymo_convert.cpp
  DEPS zopp::io zopp_waymo_proto)
zopp_add_library(io_nuscenes
  SOURCES nuscenes/nuscenes_common.cpp nuscenes/nuscenes_mmdet3d.cpp nuscenes/nuscenes_keyframes.cpp
          nuscenes/nuscenes_convert.cpp
  DEPS zopp::io)
zopp_add_library(io_av2 SOURCES av2/av2_convert.cpp DEPS zopp::io)
zopp_add_library(io_kitti
  SOURCES kitti/kitti_format.cpp kitti/kitti_convert.cpp kitti/kitti_tracking.cpp
  DEPS zopp::io)
zopp_add_library(io_generic SOURCES generic/generic_convert.cpp DEPS zopp::io zopp::io_points)

# zopp::io_convert: `zopp convert`'s dispatch over every converter (the only library that links
# them all).
zopp_add_library(io_convert
  SOURCES convert/convert.cpp
  DEPS zopp::io_waymo zopp::io_nuscenes zopp::io_av2 zopp::io_kitti zopp::io_generic)
