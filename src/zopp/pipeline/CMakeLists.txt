# zopp::pipeline: stage orchestration, configuration, resume, progress, timings (run.json).
configure_file(version.hpp.in "${CMAKE_CURRENT_BINARY_DIR}/generated/zopp/version.hpp" @ONLY)
zopp_add_library(pipeline
  SOURCES config.cpp progress.cpp run_record.cpp runner.cpp fingerprint.cpp evaluate.cpp
          render_run.cpp
  DEPS zopp::io zopp::eval zopp::render zopp::core yaml-cpp TBB::tbb)
target_include_directories(zopp_pipeline PUBLIC "${CMAKE_CURRENT_BINARY_DIR}/generated")
