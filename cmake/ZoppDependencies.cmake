# Every dependency comes from a Debian package (scripts/setup.sh installs them); nothing is
# downloaded at configure or build time.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 2.1 REQUIRED)
find_package(fmt REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(ZLIB REQUIRED)
find_package(JPEG REQUIRED)  # libjpeg-turbo: camera JPEGs decoded straight into RGB (io/jpeg_decode)
find_package(Protobuf 3.12 REQUIRED)  # the Waymo reader (protoc at build time, libprotobuf)

# OpenCV: Debian's OpenCVConfig.cmake ships only with the libopencv-dev meta package, which pulls
# every module (video, dnn, highgui, ...). zopp uses three, so it finds them one by one.
find_path(ZOPP_OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
foreach(module core imgproc imgcodecs)
  find_library(ZOPP_OPENCV_${module}_LIBRARY opencv_${module} REQUIRED)
  if(NOT TARGET zopp_opencv::${module})
    add_library(zopp_opencv::${module} UNKNOWN IMPORTED)
    set_target_properties(zopp_opencv::${module} PROPERTIES
      IMPORTED_LOCATION "${ZOPP_OPENCV_${module}_LIBRARY}"
      INTERFACE_INCLUDE_DIRECTORIES "${ZOPP_OPENCV_INCLUDE_DIR}")
  endif()
endforeach()

if(ZOPP_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(ZOPP_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
