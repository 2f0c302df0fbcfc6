# Google Benchmarks, one binary per layer or stage. Each also runs once, briefly, under ctest
# (label "bench") so that it keeps building and working; real measurements: see docs/benchmarks.md.
# SMOKE_FILTER: a --benchmark_filter for the smoke run, where the full set is too heavy.
function(zopp_add_benchmark name)
  cmake_parse_arguments(ARG "" "SMOKE_FILTER" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} benchmark::benchmark_main)
  zopp_target_options(${name})
  if(NOT ARG_SMOKE_FILTER)
    set(ARG_SMOKE_FILTER ".")
  endif()
  if(ZOPP_BUILD_TESTS)
    add_test(NAME ${name}_smoke COMMAND ${name} --benchmark_min_time=0.001
                                               "--benchmark_filter=${ARG_SMOKE_FILTER}")
    set_tests_properties(${name}_smoke PROPERTIES LABELS bench)
  endif()
endfunction()

zopp_add_benchmark(core_bench SOURCES core_bench.cpp DEPS zopp::core)
zopp_add_benchmark(io_bench SOURCES io_bench.cpp DEPS zopp::io)
zopp_add_benchmark(eval_bench SOURCES eval_bench.cpp DEPS zopp::eval)
zopp_add_benchmark(eval_run_bench SOURCES eval_run_bench.cpp DEPS zopp::commands
                   SMOKE_FILTER "BM_EvaluateRun/5/")
zopp_add_benchmark(synth_bench SOURCES synth_bench.cpp DEPS zopp::synth)
zopp_add_benchmark(vision_bench SOURCES vision_bench.cpp DEPS zopp::vision zopp::associate
                   SMOKE_FILTER "BM_Associate/20/|BM_OracleCamera/5")
zopp_add_benchmark(vision_torch_bench SOURCES vision_torch_bench.cpp DEPS zopp::vision zopp::io
                   SMOKE_FILTER "BM_SelectDetections|BM_RenderMasks")
target_compile_definitions(vision_torch_bench
                           PRIVATE ZOPP_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
zopp_add_benchmark(convert_bench SOURCES convert_bench.cpp DEPS zopp::io_convert)
target_include_directories(convert_bench PRIVATE "${PROJECT_SOURCE_DIR}/tests")
zopp_add_benchmark(lift_bench SOURCES lift_bench.cpp DEPS zopp::lift
                   SMOKE_FILTER "BM_Dbscan/2000")
# zopp's DBSCAN against Open3D's, only where Debian's libopen3d-dev is installed (not a
# dependency of the project; not part of the smoke run).
find_package(Open3D QUIET)
if(Open3D_FOUND)
  add_executable(lift_open3d_bench lift_open3d_bench.cpp)
  target_link_libraries(lift_open3d_bench PRIVATE zopp::lift Open3D::Open3D benchmark::benchmark_main)
  zopp_target_options(lift_open3d_bench)
endif()
zopp_add_benchmark(boxes_bench SOURCES boxes_bench.cpp DEPS zopp::boxes
                   SMOKE_FILTER "BM_InterpretBoxes/10/")
zopp_add_benchmark(occupancy_bench SOURCES occupancy_bench.cpp DEPS zopp::occupancy
                   SMOKE_FILTER "BM_(Reconstruct|Stream)Sequence/3/")
zopp_add_benchmark(export_bench SOURCES export_bench.cpp DEPS zopp::exporters
                   SMOKE_FILTER "BM_ExportAll/2$")
zopp_add_benchmark(ground_bench SOURCES ground_bench.cpp DEPS zopp::ground
                   SMOKE_FILTER "BM_GroundModel/40")
# The box accuracy table of docs/boxes.md (scripts/boxes_real_bench.sh); not a Google Benchmark.
add_executable(boxes_accuracy boxes_accuracy.cpp)
target_link_libraries(boxes_accuracy PRIVATE zopp::eval zopp::io)
zopp_target_options(boxes_accuracy)
