# libFuzzer harnesses, one per parser of outside data (-DZOPP_FUZZ=ON, clang). Not part of ctest:
# scripts/fuzz.sh builds the seed corpora and runs each harness for a given time; every crash it
# finds becomes a regression test in tests/.
get_filename_component(ZOPP_FUZZ_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" ABSOLUTE)
set(ZOPP_FUZZ_DATA "${CMAKE_BINARY_DIR}/fuzz-data")

# zopp::io compiled in two parts, so that the harnesses of the file formats (part A) can start
# fuzzing while the dataset converters (part B) still compile: a clang + ASan build of all of io
# takes long on a small machine. The same sources as zopp::io, nothing of its own.
find_package(PNG REQUIRED)  # as src/zopp/io finds it (SAM-Track palette masks)
set(ZOPP_IO_DIR "${PROJECT_SOURCE_DIR}/src/zopp/io")
set(ZOPP_FUZZ_IO_A error.cpp atomic_file.cpp json_fields.cpp image_io.cpp npy.cpp npz.cpp
    samtrack_io.cpp lidar_io.cpp waymo/crc32c.cpp waymo/tfrecord.cpp pointcloud/point_file.cpp
    pointcloud/ply.cpp pointcloud/pcd.cpp)
# Part B: the rest of zopp::io and every dataset converter (io's layers: src/zopp/io/CMakeLists.txt).
set(ZOPP_FUZZ_IO_B "")
foreach(library zopp_io zopp_io_samtrack zopp_io_points zopp_io_waymo zopp_io_nuscenes zopp_io_av2
                zopp_io_kitti zopp_io_generic)
  get_target_property(sources ${library} SOURCES)
  list(APPEND ZOPP_FUZZ_IO_B ${sources})
endforeach()
list(REMOVE_DUPLICATES ZOPP_FUZZ_IO_B)
list(REMOVE_ITEM ZOPP_FUZZ_IO_B ${ZOPP_FUZZ_IO_A})
list(TRANSFORM ZOPP_FUZZ_IO_A PREPEND "${ZOPP_IO_DIR}/")
list(TRANSFORM ZOPP_FUZZ_IO_B PREPEND "${ZOPP_IO_DIR}/")
add_library(zopp_fuzz_io_a STATIC ${ZOPP_FUZZ_IO_A} fuzz_support.cpp)
target_link_libraries(zopp_fuzz_io_a PUBLIC zopp::core nlohmann_json::nlohmann_json
  zopp_opencv::imgcodecs zopp_opencv::imgproc zopp_opencv::core ZLIB::ZLIB PNG::PNG)
target_include_directories(zopp_fuzz_io_a PUBLIC "${PROJECT_SOURCE_DIR}/src" "${CMAKE_CURRENT_SOURCE_DIR}"
                                                 "${PROJECT_SOURCE_DIR}/tests")
target_compile_definitions(zopp_fuzz_io_a PUBLIC ZOPP_SHARED_DATA="${ZOPP_FUZZ_SHARED_DATA}"
                                                 ZOPP_FUZZ_DATA="${ZOPP_FUZZ_DATA}")
add_library(zopp_fuzz_io_b STATIC ${ZOPP_FUZZ_IO_B}
                                  "${PROJECT_SOURCE_DIR}/tests/support/test_sequence.cpp")
target_link_libraries(zopp_fuzz_io_b PUBLIC zopp_fuzz_io_a zopp_waymo_proto)

# The config harness needs config.cpp alone, not the whole pipeline (libtorch, every stage).
add_library(zopp_fuzz_config STATIC "${PROJECT_SOURCE_DIR}/src/zopp/pipeline/config.cpp")
target_link_libraries(zopp_fuzz_config PUBLIC zopp_fuzz_io_a yaml-cpp)

set(ZOPP_FUZZERS "")
# zopp_add_fuzzer(NAME SOURCE [DEFINES...] LIBS zopp_fuzz_io_a|zopp_fuzz_io_b ...)
function(zopp_add_fuzzer name source)
  cmake_parse_arguments(ARG "" "" "DEFINES;LIBS" ${ARGN})
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS})
  target_compile_definitions(${name} PRIVATE ${ARG_DEFINES})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  zopp_target_options(${name})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/fuzz")
  set(ZOPP_FUZZERS ${ZOPP_FUZZERS} ${name} PARENT_SCOPE)
endfunction()

zopp_add_fuzzer(fuzz_tfrecord fuzz_tfrecord.cpp LIBS zopp_fuzz_io_a)
zopp_add_fuzzer(fuzz_waymo_frame fuzz_waymo_frame.cpp LIBS zopp_fuzz_io_b)
zopp_add_fuzzer(fuzz_pcd fuzz_point_file.cpp DEFINES ZOPP_FUZZ_EXTENSION=".pcd" LIBS zopp_fuzz_io_a)
zopp_add_fuzzer(fuzz_ply fuzz_point_file.cpp DEFINES ZOPP_FUZZ_EXTENSION=".ply" LIBS zopp_fuzz_io_a)
zopp_add_fuzzer(fuzz_kitti_bin fuzz_point_file.cpp DEFINES ZOPP_FUZZ_EXTENSION=".bin" ZOPP_FUZZ_BIN=1
                LIBS zopp_fuzz_io_b)
zopp_add_fuzzer(fuzz_kitti_calib fuzz_kitti_text.cpp DEFINES ZOPP_FUZZ_KITTI_CALIB=1 LIBS zopp_fuzz_io_b)
zopp_add_fuzzer(fuzz_kitti_label fuzz_kitti_text.cpp DEFINES ZOPP_FUZZ_KITTI_CALIB=0 LIBS zopp_fuzz_io_b)
zopp_add_fuzzer(fuzz_nuscenes_info fuzz_nuscenes.cpp DEFINES ZOPP_FUZZ_KEYFRAMES=0 LIBS zopp_fuzz_io_b)
zopp_add_fuzzer(fuzz_nuscenes_frames fuzz_nuscenes.cpp DEFINES ZOPP_FUZZ_KEYFRAMES=1 LIBS zopp_fuzz_io_b)
zopp_add_fuzzer(fuzz_av2_tables fuzz_av2_tables.cpp LIBS zopp_fuzz_io_b)
zopp_add_fuzzer(fuzz_npy fuzz_npy.cpp DEFINES ZOPP_FUZZ_NPZ=0 LIBS zopp_fuzz_io_a)
zopp_add_fuzzer(fuzz_npz fuzz_npy.cpp DEFINES ZOPP_FUZZ_NPZ=1 LIBS zopp_fuzz_io_a)
zopp_add_fuzzer(fuzz_sequence_json fuzz_sequence_file.cpp DEFINES ZOPP_FUZZ_FILE=0 LIBS zopp_fuzz_io_b)
zopp_add_fuzzer(fuzz_poses_json fuzz_sequence_file.cpp DEFINES ZOPP_FUZZ_FILE=1 LIBS zopp_fuzz_io_b)
zopp_add_fuzzer(fuzz_boxes_json fuzz_sequence_file.cpp DEFINES ZOPP_FUZZ_FILE=2 LIBS zopp_fuzz_io_b)
zopp_add_fuzzer(fuzz_tracks_json fuzz_sequence_file.cpp DEFINES ZOPP_FUZZ_FILE=3 LIBS zopp_fuzz_io_b)
zopp_add_fuzzer(fuzz_image fuzz_image.cpp DEFINES ZOPP_FUZZ_SAMTRACK=0 LIBS zopp_fuzz_io_a)
zopp_add_fuzzer(fuzz_samtrack_png fuzz_image.cpp DEFINES ZOPP_FUZZ_SAMTRACK=1 LIBS zopp_fuzz_io_a)
zopp_add_fuzzer(fuzz_samtrack_objects fuzz_samtrack_objects.cpp LIBS zopp_fuzz_io_a)
zopp_add_fuzzer(fuzz_rig_json fuzz_generic.cpp DEFINES ZOPP_FUZZ_POSES=0 LIBS zopp_fuzz_io_b)
zopp_add_fuzzer(fuzz_poses_csv fuzz_generic.cpp DEFINES ZOPP_FUZZ_POSES=1 LIBS zopp_fuzz_io_b)
zopp_add_fuzzer(fuzz_config_file fuzz_config.cpp DEFINES ZOPP_FUZZ_SET=0 LIBS zopp_fuzz_config)
zopp_add_fuzzer(fuzz_config_set fuzz_config.cpp DEFINES ZOPP_FUZZ_SET=1 LIBS zopp_fuzz_config)

# The seed corpora from zopp's own writers (scripts/fuzz.sh runs them): fuzz_seeds_a for the
# harnesses of part A, fuzz_seeds (all of io) for every harness.
foreach(seeds fuzz_seeds_a fuzz_seeds)
  add_executable(${seeds} fuzz_seeds.cpp)
  target_include_directories(${seeds} PRIVATE "${PROJECT_SOURCE_DIR}/tests/io/convert")
  target_link_options(${seeds} PRIVATE -fsanitize=fuzzer-no-link)
  zopp_target_options(${seeds})
  set_target_properties(${seeds} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/fuzz")
endforeach()
target_link_libraries(fuzz_seeds_a PRIVATE zopp_fuzz_io_a)
target_link_libraries(fuzz_seeds PRIVATE zopp_fuzz_io_b ZLIB::ZLIB)
target_compile_definitions(fuzz_seeds PRIVATE ZOPP_FUZZ_SEEDS_B=1)

add_custom_target(fuzzers DEPENDS ${ZOPP_FUZZERS} fuzz_seeds)
# The harnesses of part A alone (scripts/fuzz.sh starts these first).
add_custom_target(fuzzers_a DEPENDS fuzz_tfrecord fuzz_pcd fuzz_ply fuzz_npy fuzz_npz fuzz_image
  fuzz_samtrack_png fuzz_samtrack_objects
  fuzz_config_file fuzz_config_set fuzz_seeds_a)
