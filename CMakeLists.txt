# zopp: offboard zero-shot panoptic perception for driving logs (ZOPP, NeurIPS 2024).
cmake_minimum_required(VERSION 3.22)
project(zopp VERSION 0.1.0 LANGUAGES CXX)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")

option(ZOPP_BUILD_TESTS "Build the unit and integration tests" ON)
option(ZOPP_BUILD_BENCHMARKS "Build the Google Benchmark targets in bench/" OFF)
option(ZOPP_WERROR "Treat warnings as errors on zopp's own targets (CI turns it on; a user's build does not inherit it)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  # A default only: never forced, a user's -DCMAKE_BUILD_TYPE wins.
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_program(ZOPP_CCACHE ccache)
if(ZOPP_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${ZOPP_CCACHE}")
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(ZoppDependencies)
include(ZoppTargets)
include(ZoppEmbed)

add_subdirectory(src/zopp/core)
add_subdirectory(src/zopp/parallel)
add_subdirectory(src/zopp/io)
add_subdirectory(src/zopp/synth)
add_subdirectory(src/zopp/eval)
add_subdirectory(src/zopp/render)
add_subdirectory(src/zopp/vision)
add_subdirectory(src/zopp/associate)
add_subdirectory(src/zopp/lift)
add_subdirectory(src/zopp/completion)
add_subdirectory(src/zopp/boxes)
add_subdirectory(src/zopp/occupancy)
add_subdirectory(src/zopp/pipeline)
add_subdirectory(apps/zopp)
# `zopp convert` is the one command that needs every dataset converter; the pipeline links none.
target_link_libraries(zopp PRIVATE zopp::io_convert)

if(ZOPP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ZOPP_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
