# zopp::pipeline: stage orchestration, configuration, resume, progress, timings (run.json). The
# commands built on it (eval, render, view, synth, demo) are zopp::commands.
configure_file(version.hpp.in "${CMAKE_CURRENT_BINARY_DIR}/generated/zopp/version.hpp" @ONLY)
# The built-in synth scenarios (scenarios/*.yaml), compiled in so zopp synth works anywhere.
zopp_embed_text_files(
  OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/generated/zopp/pipeline/builtin_scenarios.hpp"
  NAME kBuiltinScenarios
  FILES "${PROJECT_SOURCE_DIR}/scenarios/default.yaml" "${PROJECT_SOURCE_DIR}/scenarios/dense.yaml"
        "${PROJECT_SOURCE_DIR}/scenarios/sparse-far.yaml")
zopp_add_library(pipeline
  SOURCES config.cpp progress.cpp run_record.cpp runner.cpp fingerprint.cpp stages.cpp
          synth_scenario.cpp
          # The stage adapters, one per line, in pipeline order.
          stages/vision_stage.cpp
          stages/vision_stage_config.cpp
          stages/vision_stage_oracle.cpp
          stages/vision_stage_import.cpp
          stages/vision_stage_torch.cpp
          stages/associate_stage.cpp
          stages/lift_stage.cpp
          stages/lift_stage_config.cpp
          stages/boxes_stage.cpp
          stages/boxes_stage_config.cpp
          stages/occupancy_stage.cpp
  DEPS zopp::io zopp::io_samtrack zopp::synth zopp::core yaml-cpp
       fmt::fmt TBB::tbb
       # The stage libraries, one per line, in pipeline order.
       zopp::vision
       zopp::nn
       zopp::associate
       zopp::lift
       zopp::boxes
       zopp::completion
       zopp::occupancy)
target_include_directories(zopp_pipeline PUBLIC "${CMAKE_CURRENT_BINARY_DIR}/generated")
