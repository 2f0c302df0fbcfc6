# Sanitizers (ZOPP_SANITIZE) and libFuzzer coverage (ZOPP_FUZZ) apply to every target made after
# this file is included, zopp's and the generated protobuf code alike, so that a report points at
# the real fault. Any report is fatal (-fno-sanitize-recover): CI fails on the first one.
if(ZOPP_FUZZ AND ZOPP_SANITIZE STREQUAL "")
  set(ZOPP_SANITIZE "address,undefined")
endif()
if(ZOPP_SANITIZE)
  add_compile_options(-fsanitize=${ZOPP_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${ZOPP_SANITIZE})
endif()
if(ZOPP_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "ZOPP_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# One helper sets the properties of every zopp target: C++20, include root at src/, and strict
# warnings (as errors) on our own code only. Third-party headers come in as SYSTEM through their
# imported targets, so their warnings never break our build.
function(zopp_target_options target)
  target_compile_features(${target} PUBLIC cxx_std_20)
  set_target_properties(${target} PROPERTIES CXX_EXTENSIONS OFF)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                           -Wsign-conversion -Wnon-virtual-dtor)
  if(ZOPP_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# zopp_add_library(NAME SOURCES... DEPS...): a static library zopp_NAME with alias zopp::NAME.
function(zopp_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(zopp_${name} STATIC ${ARG_SOURCES})
  add_library(zopp::${name} ALIAS zopp_${name})
  target_include_directories(zopp_${name} PUBLIC "${PROJECT_SOURCE_DIR}/src")
  target_link_libraries(zopp_${name} PUBLIC ${ARG_DEPS})
  zopp_target_options(zopp_${name})
endfunction()
