// SPDX-License-Identifier: MIT
#include "zopp/batch/dataset_eval.hpp"

#include "zopp/batch/job_status.hpp"
#include "zopp/batch/manifest.hpp"
#include "zopp/io/error.hpp"

namespace zopp::batch {

DatasetInputs dataset_inputs(const std::filesystem::path& manifest_file,
                             const std::filesystem::path& pred) {
    namespace fs = std::filesystem;
    const Manifest manifest = read_manifest(manifest_file);
    if (!fs::is_directory(pred))
        throw io::InputError(pred, "not a folder (expected a batch folder)");
    const bool batch_folder = fs::is_directory(pred / "runs");
    DatasetInputs inputs;
    for (const BatchJob& job : manifest.jobs) {
        const fs::path run = batch_folder ? job_run(job, pred) : pred / job.name;
        const JobStatus status = read_job_status(pred, job.name);
        if (status.state == JobState::failed) {
            inputs.excluded.push_back(job.name + ": its job failed: " + status.error);
        } else if (batch_folder && status.state != JobState::done) {
            inputs.excluded.push_back(job.name + ": its job is " + state_name(status.state));
        } else if (!fs::is_directory(run)) {
            inputs.excluded.push_back(job.name + ": no run folder " + run.string());
        } else {
            inputs.sequences.push_back({job.name, job_sequence(job, pred), run});
        }
    }
    if (inputs.sequences.empty())
        throw io::InputError(pred,
                             "no sequence of " + manifest.file.string() + " has a finished run");
    return inputs;
}

}  // namespace zopp::batch
