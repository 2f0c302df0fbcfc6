# The zopp command: a thin CLI over the pipeline; no algorithm code here.
add_executable(zopp main.cpp cli_errors.cpp cmd_info.cpp cmd_synth.cpp cmd_convert.cpp
                    cmd_run.cpp cmd_eval.cpp cmd_render.cpp cmd_demo.cpp
                    cmd_export.cpp cmd_batch.cpp cmd_models.cpp cmd_view.cpp)
target_link_libraries(zopp PRIVATE zopp::commands zopp::pipeline zopp::exporters zopp::batch zopp::nn CLI11::CLI11
                                   fmt::fmt TBB::tbb)
zopp_target_options(zopp)
# vision.backend=torch and zopp models check open the libtorch plugin at run time: build it too.
if(TARGET zopp_nn_torch)
  add_dependencies(zopp zopp_nn_torch)
endif()
