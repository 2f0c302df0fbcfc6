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
zopp_add_benchmark(eval_run_bench SOURCES eval_run_bench.cpp DEPS zopp::pipeline
                   SMOKE_FILTER "BM_EvaluateRun/5/")
zopp_add_benchmark(synth_bench SOURCES synth_bench.cpp DEPS zopp::synth)
zopp_add_benchmark(convert_bench SOURCES convert_bench.cpp DEPS zopp::io)
target_include_directories(convert_bench PRIVATE "${PROJECT_SOURCE_DIR}/tests")
zopp_add_benchmark(occupancy_bench SOURCES occupancy_bench.cpp DEPS zopp::occupancy
                   SMOKE_FILTER "BM_ReconstructSequence/3/")
