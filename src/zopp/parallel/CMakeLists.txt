# zopp::parallel: the parallel loops every stage shares (header only): TBB, run to completion.
add_library(zopp_parallel INTERFACE)
add_library(zopp::parallel ALIAS zopp_parallel)
target_include_directories(zopp_parallel INTERFACE "${PROJECT_SOURCE_DIR}/src")
target_link_libraries(zopp_parallel INTERFACE TBB::tbb)
target_compile_features(zopp_parallel INTERFACE cxx_std_20)
