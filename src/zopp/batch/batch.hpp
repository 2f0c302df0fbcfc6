// SPDX-License-Identifier: MIT
// zopp batch: every sequence of a manifest through `convert` (when needed) and `run`, one job
// per sequence, on this machine (local executor) or a Slurm cluster (one job array). Each job
// resumes through zopp run's stage fingerprints; OUT holds (docs/batch.md):
//   batch.json            the resolved manifest        status.json  every sequence's state
//   jobs/NAME.json|.lock  a job's record and lock      logs/NAME.log  its output
//   runs/NAME/            its run folder               sequences/NAME/  its converted input
//   slurm/batch.sbatch    the job-array script (slurm executor)
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "zopp/batch/status.hpp"

namespace zopp::batch {

struct LocalOptions {
    int jobs = 0;                        ///< at once; 0 = cores / threads
    int threads = 1;                     ///< per job
    std::uint64_t max_memory_bytes = 0;  ///< 0 = 80% of this machine's memory
    /// A job's estimated peak until one has been measured (then: memory_model.hpp).
    std::uint64_t job_memory_bytes = 2ull << 30;
};

struct SlurmOptions {
    int cpus_per_task = 4;
    std::string mem = "4G";        ///< sbatch --mem
    std::string time = "1:00:00";  ///< sbatch --time
    std::string partition;         ///< sbatch --partition (empty: the cluster's default)
    std::string gres;              ///< sbatch --gres, e.g. gpu:1 (empty: none)
    std::string account;           ///< sbatch --account (empty: none)
    double poll_s = 10.0;          ///< between squeue calls
};

struct BatchOptions {
    std::filesystem::path manifest;
    std::filesystem::path out;
    std::string executor = "local";  ///< local or slurm
    /// Run only the sequences not done (pending, failed, killed). Without it every sequence's
    /// job runs, and its finished stages are kept by their fingerprints.
    bool resume = false;
    LocalOptions local;
    SlurmOptions slurm;
    bool terminal = false;  ///< draw the progress line in place
};

/// Runs the batch to the end and returns the final states. Throws io::InputError for a bad
/// manifest, std::invalid_argument for bad options, std::runtime_error when Slurm refuses.
[[nodiscard]] std::vector<NamedStatus> run_batch(const BatchOptions& options);

/// The sequences of OUT and their states (zopp batch --status).
[[nodiscard]] std::vector<NamedStatus> batch_status(const std::filesystem::path& out);

}  // namespace zopp::batch
