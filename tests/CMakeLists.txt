include(GoogleTest)

# Tests read the real samples from ../shared/data beside the checkout, when it is there.
get_filename_component(ZOPP_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" ABSOLUTE)

add_library(zopp_test_support STATIC support/test_sequence.cpp support/temp_dir.cpp support/run_zopp.cpp)
target_link_libraries(zopp_test_support PUBLIC zopp::io GTest::gtest)
target_compile_definitions(zopp_test_support PRIVATE ZOPP_EXE="$<TARGET_FILE:zopp>")
target_include_directories(zopp_test_support PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
zopp_target_options(zopp_test_support)

# zopp_add_test(NAME SOURCES... DEPS...): one gtest binary, its tests discovered when ctest runs.
function(zopp_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} zopp_test_support GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE ZOPP_SHARED_DATA="${ZOPP_SHARED_DATA}"
                                             ZOPP_EXE="$<TARGET_FILE:zopp>")
  zopp_target_options(${name})
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST PROPERTIES LABELS unit)
endfunction()

zopp_add_test(core_tests
  SOURCES core/se3_test.cpp core/camera_test.cpp core/box_test.cpp core/taxonomy_test.cpp
          core/occupancy_grid_test.cpp core/point_cloud_test.cpp
  DEPS zopp::core)
zopp_add_test(io_tests
  SOURCES io/sequence_io_test.cpp io/npz_test.cpp io/labels_io_test.cpp io/image_io_test.cpp
          io/json_fields_test.cpp io/pointcloud/point_file_test.cpp
          io/declared_sizes_test.cpp io/sequence_check_test.cpp io/jpeg_decode_test.cpp
  DEPS zopp::io zopp::io_points zopp::io_samtrack zopp::io_waymo zopp_opencv::imgcodecs
       zopp_opencv::imgproc zopp_opencv::core)
target_compile_definitions(io_tests PRIVATE ZOPP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
zopp_add_test(pipeline_tests
  SOURCES pipeline/config_test.cpp pipeline/runner_test.cpp pipeline/progress_test.cpp
          pipeline/config_docs_test.cpp pipeline/report_escape_test.cpp
          pipeline/config_hostile_test.cpp
  DEPS zopp::commands zopp::pipeline zopp::io_convert)
target_compile_definitions(pipeline_tests PRIVATE ZOPP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
zopp_add_test(synth_tests
  SOURCES synth/synth_geometry_test.cpp
  DEPS zopp::synth)
zopp_add_test(synth_scenario_tests
  SOURCES synth/scenario_test.cpp
  DEPS zopp::pipeline)
zopp_add_test(cli_tests
  SOURCES apps/cli_test.cpp apps/eval_cli_test.cpp apps/synth_cli_test.cpp apps/run_cli_test.cpp
  DEPS zopp::io)
add_dependencies(cli_tests zopp)

add_test(NAME layers_are_one_way COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/layers/check_layers.sh"
                                          "${PROJECT_SOURCE_DIR}")
set_tests_properties(layers_are_one_way PROPERTIES LABELS unit)
add_test(NAME check_deps_catches_unlisted_packages
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/scripts/check_deps_test.sh")
set_tests_properties(check_deps_catches_unlisted_packages PROPERTIES LABELS unit)

# An LD_PRELOAD library that makes a folder full or read-only (the bad-environment cases).
add_library(zopp_fault_inject SHARED support/fault_inject.cpp)
target_link_libraries(zopp_fault_inject PRIVATE ${CMAKE_DL_LIBS})
zopp_target_options(zopp_fault_inject)
# The catalogue of docs/errors.md: one test per bad input, on the real binary.
zopp_add_test(bad_input_tests SOURCES apps/bad_input_catalogue_test.cpp DEPS zopp::io zopp::io_waymo)
target_compile_definitions(bad_input_tests PRIVATE
  ZOPP_FAULT_INJECT="$<TARGET_FILE:zopp_fault_inject>" ZOPP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(bad_input_tests zopp zopp_fault_inject)

zopp_add_test(eval_tests
  SOURCES eval/iou_test.cpp eval/average_precision_test.cpp eval/detection_test.cpp
          eval/tracking_test.cpp eval/waymo_mot_test.cpp eval/segmentation_test.cpp
          eval/camera_fov_test.cpp eval/box_errors_test.cpp
  DEPS zopp::eval)

zopp_add_test(render_tests SOURCES render/render_test.cpp render/svg_chart_test.cpp
  DEPS zopp::render)
zopp_add_test(view_tests SOURCES view/view_test.cpp DEPS zopp::view)
zopp_add_test(view_browser_tests SOURCES view/view_browser_test.cpp DEPS zopp::io)
add_dependencies(view_browser_tests zopp)
zopp_add_test(render_synth_tests SOURCES render/render_synth_test.cpp DEPS zopp::render zopp::synth)
zopp_add_test(convert_tests
  SOURCES io/convert/waymo_convert_test.cpp io/convert/nuscenes_convert_test.cpp
          io/convert/av2_convert_test.cpp io/convert/kitti_convert_test.cpp
          io/convert/kitti_tracking_test.cpp io/convert/generic_convert_test.cpp
          io/convert/sample_boxes_test.cpp io/convert/fuzz_findings_test.cpp
  DEPS zopp::io_convert ZLIB::ZLIB)
add_dependencies(convert_tests zopp)

zopp_add_test(vision_tests
  SOURCES vision/oracle_test.cpp vision/association_test.cpp vision/mask_io_test.cpp
          vision/mask_tracker_test.cpp vision/vision_prep_test.cpp
  DEPS zopp::vision zopp::associate zopp::io_samtrack)
zopp_add_test(vision_cli_tests SOURCES apps/vision_cli_test.cpp DEPS zopp::io_samtrack)
add_dependencies(vision_cli_tests zopp)
zopp_add_test(ground_tests SOURCES ground/ground_model_test.cpp ground/pose_level_test.cpp
  ground/ghosts_test.cpp
  DEPS zopp::ground)
zopp_add_test(lift_tests SOURCES lift/lift_test.cpp lift/lift_ground_test.cpp
  lift/neighbourhood_test.cpp lift/size_filter_test.cpp DEPS zopp::lift)
zopp_add_test(lift_stage_tests SOURCES lift/lift_stage_test.cpp DEPS zopp::pipeline)
add_dependencies(lift_stage_tests zopp)
add_test(NAME lift_box_hull_nuscenes_keyframe
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/lift/box_hull_e2e.sh" "$<TARGET_FILE:zopp>"
                 "${ZOPP_SHARED_DATA}" "${PROJECT_SOURCE_DIR}/scripts")
set_tests_properties(lift_box_hull_nuscenes_keyframe PROPERTIES LABELS unit SKIP_RETURN_CODE 77)
add_test(NAME lift_box_hull_painter
         COMMAND /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/lift/box_hull_painter_test.py"
                 "${PROJECT_SOURCE_DIR}/scripts")
set_tests_properties(lift_box_hull_painter PROPERTIES LABELS unit)
zopp_add_test(boxes_tests
  SOURCES boxes/boxes_test.cpp boxes/boxes_stage_test.cpp boxes/motion_accuracy_test.cpp
          boxes/sparse_beam_test.cpp boxes/boxes_accuracy_test.cpp boxes/trim_test.cpp
          boxes/track_assembly_test.cpp boxes/far_ground_test.cpp boxes/extension_pass_test.cpp
          boxes/cluster_test.cpp
          boxes/beam_table_test.cpp
  DEPS zopp::boxes zopp::pipeline zopp::eval)
add_dependencies(boxes_tests zopp)
zopp_add_test(occupancy_tests SOURCES occupancy/occupancy_test.cpp occupancy/stream_test.cpp DEPS zopp::pipeline zopp::occupancy)
add_dependencies(occupancy_tests zopp)

# Byte-identity: the demo on a small drive writes exactly the files of the saved list (a refactor
# or speed-up changes no output). A change meant to change outputs records a new list:
#   bash scripts/check_outputs.sh record tests/golden/demo_small.sha256 --scenario tests/golden/small.yaml
add_test(NAME demo_outputs_byte_identical
         COMMAND bash "${PROJECT_SOURCE_DIR}/scripts/check_outputs.sh" check
                 "${PROJECT_SOURCE_DIR}/tests/golden/demo_small.sha256"
                 --zopp "$<TARGET_FILE:zopp>"
                 --scenario "${PROJECT_SOURCE_DIR}/tests/golden/small.yaml")
set_tests_properties(demo_outputs_byte_identical PROPERTIES LABELS unit)

# zopp export: every format's corner round trip (the Waymo one through Python protobuf, with the
# test's own protoc compile of the .proto) and the MCAP container; then the CLI round trips
# through zopp convert + zopp eval.
zopp_add_test(export_tests
  SOURCES io/export/export_corners_test.cpp io/export/mcap_test.cpp
  DEPS zopp::exporters zopp::io zopp::io_convert)
target_compile_definitions(export_tests PRIVATE ZOPP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
zopp_add_test(export_cli_tests SOURCES apps/export_cli_test.cpp DEPS zopp::io)
add_dependencies(export_cli_tests zopp)
zopp_add_test(batch_tests
  SOURCES batch/batch_cli_test.cpp batch/concatenate.cpp batch/batch_unit_test.cpp
  DEPS zopp::batch zopp::io)
target_compile_definitions(batch_tests PRIVATE ZOPP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ZOPP_FAULT_INJECT="$<TARGET_FILE:zopp_fault_inject>")
add_dependencies(batch_tests zopp zopp_fault_inject)
# The torch backend: stand-in models generated at test time by Debian's python3-torch (nothing
# binary is committed), then the tests that load them through the plugin. Only these tests link
# zopp::nn (no libtorch: the plugin is opened with dlopen).
if(TARGET zopp_nn_torch)
  set(ZOPP_TEST_MODELS "${CMAKE_BINARY_DIR}/test_models")
  add_test(NAME nn_make_models
           COMMAND /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/nn/make_models.py"
                   "${ZOPP_TEST_MODELS}" --size 256 --mask-size 128)
  set_tests_properties(nn_make_models PROPERTIES FIXTURES_SETUP nn_models LABELS unit)
  add_executable(nn_tests nn/nn_test.cpp)
  target_link_libraries(nn_tests PRIVATE zopp::nn GTest::gtest_main)
  target_compile_definitions(nn_tests PRIVATE ZOPP_TEST_MODELS="${ZOPP_TEST_MODELS}")
  zopp_target_options(nn_tests)
  add_dependencies(nn_tests zopp_nn_torch)
  gtest_discover_tests(nn_tests DISCOVERY_MODE PRE_TEST
                       PROPERTIES LABELS unit FIXTURES_REQUIRED nn_models)
  add_executable(vision_torch_cli_tests apps/vision_torch_cli_test.cpp)
  target_link_libraries(vision_torch_cli_tests PRIVATE zopp::io zopp_test_support GTest::gtest_main)
  target_compile_definitions(vision_torch_cli_tests PRIVATE ZOPP_TEST_MODELS="${ZOPP_TEST_MODELS}"
                             ZOPP_SHARED_DATA="${ZOPP_SHARED_DATA}" ZOPP_EXE="$<TARGET_FILE:zopp>")
  zopp_target_options(vision_torch_cli_tests)
  add_dependencies(vision_torch_cli_tests zopp)
  gtest_discover_tests(vision_torch_cli_tests DISCOVERY_MODE PRE_TEST
                       PROPERTIES LABELS unit FIXTURES_REQUIRED nn_models)
endif()
# libtorch stays out of the zopp binary (its start-up and its 288 libraries): only the plugin
# links it, and no test executable but through dlopen.
add_test(NAME zopp_does_not_link_libtorch
         COMMAND bash -c "! ldd '$<TARGET_FILE:zopp>' '$<TARGET_FILE:vision_tests>' | grep -q libtorch")
set_tests_properties(zopp_does_not_link_libtorch PROPERTIES LABELS unit)
