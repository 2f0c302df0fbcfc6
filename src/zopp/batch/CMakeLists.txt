# zopp::batch: many sequences through convert + run, on this machine or a Slurm cluster
# (docs/batch.md). Orchestration above the pipeline: it starts processes and follows them.
zopp_add_library(batch
  SOURCES manifest.cpp batch_record.cpp job_status.cpp job.cpp status.cpp tracker.cpp
          memory_model.cpp shell_quote.cpp process.cpp local_executor.cpp slurm_executor.cpp
          batch.cpp dataset_eval.cpp
  DEPS zopp::commands zopp::pipeline zopp::io zopp::io_convert fmt::fmt)
