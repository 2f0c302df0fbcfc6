# The zopp command: a thin CLI over the pipeline; no algorithm code here.
add_executable(zopp main.cpp cli_errors.cpp cmd_info.cpp cmd_synth.cpp cmd_convert.cpp
                    cmd_run.cpp cmd_eval.cpp cmd_render.cpp cmd_demo.cpp
                    cmd_view.cpp)
target_link_libraries(zopp PRIVATE zopp::pipeline CLI11::CLI11 fmt::fmt TBB::tbb)
zopp_target_options(zopp)
