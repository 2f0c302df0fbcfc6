# Google Benchmarks, one binary per layer or stage. Each also runs once, briefly, under ctest
# (label "bench") so that it keeps building and working; real measurements: see docs/benchmarks.md.
function(zopp_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} benchmark::benchmark_main)
  zopp_target_options(${name})
  if(ZOPP_BUILD_TESTS)
    add_test(NAME ${name}_smoke COMMAND ${name} --benchmark_min_time=0.001)
    set_tests_properties(${name}_smoke PROPERTIES LABELS bench)
  endif()
endfunction()

zopp_add_benchmark(core_bench SOURCES core_bench.cpp DEPS zopp::core)
zopp_add_benchmark(io_bench SOURCES io_bench.cpp DEPS zopp::io)
zopp_add_benchmark(synth_bench SOURCES synth_bench.cpp DEPS zopp::synth)
