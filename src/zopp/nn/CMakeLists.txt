# zopp::nn: the inference backend's host side (runtime interface, plugin loader, the model
# contracts of docs/vision.md). It never includes or links libtorch: the libtorch side is the
# shared module zopp_nn_torch (torch_plugin.cpp), opened with dlopen on first use, so the zopp
# binary's other commands and the tests that need no model never load libtorch's 288 libraries.
zopp_add_library(nn
  SOURCES loader.cpp contracts.cpp models.cpp
  DEPS ${CMAKE_DL_LIBS})

# Debian's libtorch-dev config (/usr/lib/x86_64-linux-gnu/cmake/Torch), or any other libtorch
# (upstream CUDA builds) through -DTorch_DIR=... or CMAKE_PREFIX_PATH.
option(ZOPP_WITH_TORCH "Build the libtorch plugin (vision.backend=torch, zopp models check)" ON)
if(ZOPP_WITH_TORCH)
  find_package(Torch REQUIRED)
  add_library(zopp_nn_torch MODULE torch_plugin.cpp)
  target_include_directories(zopp_nn_torch PRIVATE "${PROJECT_SOURCE_DIR}/src")
  target_link_libraries(zopp_nn_torch PRIVATE torch)
  # <build>/lib/zopp/zopp_nn_torch.so: loader.cpp finds it beside bin/ (build tree and install).
  set_target_properties(zopp_nn_torch PROPERTIES
    PREFIX ""
    LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/lib/zopp"
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  zopp_target_options(zopp_nn_torch)
  install(TARGETS zopp_nn_torch LIBRARY DESTINATION lib/zopp)
endif()
