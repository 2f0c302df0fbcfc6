// SPDX-License-Identifier: MIT
// The two ways to run a batch's jobs. Both start `zopp batch --out OUT --job NAME` per job and
// return when every job they were given has ended (done, failed, or died: then its record is
// marked failed with the reason, and the job is left resumable).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "zopp/batch/batch.hpp"
#include "zopp/batch/manifest.hpp"
#include "zopp/batch/tracker.hpp"

namespace zopp::batch {

/// N jobs at once on this machine, each started only if the memory estimates fit.
void run_local(const Manifest& manifest,
               const std::filesystem::path& out,
               const std::vector<std::string>& names,
               const LocalOptions& options,
               BatchTracker& tracker);

/// One `sbatch --array` over the jobs, followed with squeue and sacct or scontrol.
void run_slurm(const Manifest& manifest,
               const std::filesystem::path& out,
               const std::vector<std::string>& names,
               const SlurmOptions& options,
               BatchTracker& tracker);

/// The job-array script: task i runs job names[i] of the manifest; every path and name in it
/// is single-quoted (shell_quote). Pure.
[[nodiscard]] std::string sbatch_script(const std::vector<std::string>& job_names,
                                        const std::filesystem::path& out,
                                        const std::filesystem::path& zopp,
                                        const SlurmOptions& options);

/// Marks a job that ended without finishing its record (killed, node lost) as failed, unless
/// another process holds its lock (it runs elsewhere). reason: one line.
void mark_died(const std::filesystem::path& out,
               const std::string& name,
               const std::string& reason);

}  // namespace zopp::batch
