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
  DEPS zopp::io)
zopp_add_test(pipeline_tests
  SOURCES pipeline/config_test.cpp pipeline/runner_test.cpp pipeline/progress_test.cpp
  DEPS zopp::pipeline)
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
  DEPS zopp::io ZLIB::ZLIB)
add_dependencies(convert_tests zopp)

zopp_add_test(vision_tests
  SOURCES vision/oracle_test.cpp vision/association_test.cpp vision/mask_io_test.cpp
  DEPS zopp::vision zopp::associate zopp::io)
zopp_add_test(vision_cli_tests SOURCES apps/vision_cli_test.cpp DEPS zopp::io)
add_dependencies(vision_cli_tests zopp)
zopp_add_test(lift_tests SOURCES lift/lift_test.cpp DEPS zopp::lift)
zopp_add_test(lift_stage_tests SOURCES lift/lift_stage_test.cpp DEPS zopp::pipeline)
add_dependencies(lift_stage_tests zopp)
zopp_add_test(boxes_tests
  SOURCES boxes/boxes_test.cpp boxes/boxes_stage_test.cpp boxes/motion_accuracy_test.cpp
  DEPS zopp::boxes zopp::pipeline)
zopp_add_test(occupancy_tests SOURCES occupancy/occupancy_test.cpp DEPS zopp::pipeline zopp::occupancy)
add_dependencies(occupancy_tests zopp)
