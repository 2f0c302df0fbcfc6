# zopp::exporters: `zopp export`'s writers (io layer: files only, no pipeline). The Waymo
# Objects schema (our own .proto with waymo_open_dataset's package, names and field numbers) is
# compiled by protoc at build time into its own target, without zopp's warning flags.
set(ZOPP_EXPORT_PROTO_OUT "${CMAKE_CURRENT_BINARY_DIR}/generated")
add_custom_command(
  OUTPUT "${ZOPP_EXPORT_PROTO_OUT}/zopp/io/export/waymo_objects.pb.cc"
         "${ZOPP_EXPORT_PROTO_OUT}/zopp/io/export/waymo_objects.pb.h"
  COMMAND "${CMAKE_COMMAND}" -E make_directory "${ZOPP_EXPORT_PROTO_OUT}"
  COMMAND "${Protobuf_PROTOC_EXECUTABLE}" --cpp_out "${ZOPP_EXPORT_PROTO_OUT}" -I "${PROJECT_SOURCE_DIR}/src"
          "${PROJECT_SOURCE_DIR}/src/zopp/io/export/waymo_objects.proto"
  DEPENDS waymo_objects.proto
  COMMENT "protoc: waymo_objects.proto"
  VERBATIM)
add_library(zopp_waymo_objects_proto STATIC "${ZOPP_EXPORT_PROTO_OUT}/zopp/io/export/waymo_objects.pb.cc")
target_include_directories(zopp_waymo_objects_proto SYSTEM PUBLIC "${ZOPP_EXPORT_PROTO_OUT}")
target_link_libraries(zopp_waymo_objects_proto PUBLIC protobuf::libprotobuf)
target_compile_features(zopp_waymo_objects_proto PUBLIC cxx_std_20)

zopp_add_library(exporters
  SOURCES export.cpp export_run.cpp kitti_camera.cpp kitti_export.cpp nuscenes_export.cpp
          waymo_export.cpp openpcdet_export.cpp openlabel_export.cpp prelabel_export.cpp
          cvat_export.cpp point_labels_export.cpp mcap_writer.cpp mcap_export.cpp export_file.cpp
  DEPS zopp::io zopp_waymo_objects_proto TBB::tbb ZLIB::ZLIB)
