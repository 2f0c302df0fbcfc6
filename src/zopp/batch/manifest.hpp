// SPDX-License-Identifier: MIT
// The batch manifest (docs/batch.md): which sequences a `zopp batch` runs, and how. YAML or
// JSON:
//   format: zopp-batch/1
//   config: run.yaml                 # optional: zopp run --config for every sequence
//   set: [lift.parallax_filter=false] # optional: zopp run --set for every sequence
//   sequences:
//     - data/drive1                   # a sequence folder (name: its folder name)
//     - {path: data/drive2, name: d2}
//     - {name: seg-1024, convert: {from: waymo, input: raw/segment-1024.tfrecord}}
//     - {convert: {from: waymo, folder: raw/, suffix: .tfrecord}}  # one job per file
// Relative paths are relative to the manifest's folder.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace zopp::batch {

inline constexpr const char* kManifestFormat = "zopp-batch/1";

/// A raw dataset input that `zopp convert --from DATASET INPUT` turns into a sequence folder.
struct ConvertSource {
    std::string dataset;          ///< waymo, nuscenes, av2, generic
    std::filesystem::path input;  ///< absolute
};

/// One sequence of the batch: one job.
struct BatchJob {
    std::string name;  ///< unique; names the job's files under the batch folder
    /// The sequence folder; empty when it is converted into OUT/sequences/NAME.
    std::filesystem::path sequence;
    std::optional<ConvertSource> convert;
};

struct Manifest {
    std::filesystem::path file;    ///< absolute
    std::filesystem::path config;  ///< zopp run --config for every job (absolute; may be empty)
    std::vector<std::string> overrides;  ///< zopp run --set for every job
    std::vector<BatchJob> jobs;          ///< in manifest order; job i is array task i
};

/// Reads and validates a manifest: names unique and safe as file names, inputs exist, datasets
/// known. Throws io::InputError naming the manifest and the entry.
[[nodiscard]] Manifest read_manifest(const std::filesystem::path& file);

/// Where a job's sequence folder is: its own, or out/sequences/NAME when converted.
[[nodiscard]] std::filesystem::path job_sequence(const BatchJob& job,
                                                 const std::filesystem::path& out);
/// The job's run folder: out/runs/NAME.
[[nodiscard]] std::filesystem::path job_run(const BatchJob& job, const std::filesystem::path& out);

/// Empty if name can name a job's files (any characters but '/', control characters, and the
/// names "." and ".."), else the reason it cannot.
[[nodiscard]] std::string job_name_problem(const std::string& name);

}  // namespace zopp::batch
