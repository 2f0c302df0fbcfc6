# zopp::commands: the back ends of the commands built on the pipeline: zopp eval (evaluate.cpp,
# one file per task), render (the report), view, synth and demo. apps/zopp parses the command
# lines and calls these; batch calls evaluate_dataset.
zopp_add_library(commands
  SOURCES evaluate.cpp eval_boxes.cpp eval_points.cpp eval_occupancy.cpp eval_association.cpp
          metrics_tables.cpp dataset_tables.cpp metrics_curves.cpp
          render_run.cpp report_charts.cpp view_run.cpp synth_writer.cpp demo.cpp
  DEPS zopp::pipeline zopp::io zopp::eval zopp::render zopp::view zopp::synth zopp::core fmt::fmt
       TBB::tbb)
