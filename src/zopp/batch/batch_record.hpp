// SPDX-License-Identifier: MIT
// OUT/batch.json (zopp-batch-record/1): the manifest as the batch driver resolved it (every job,
// its sequence or convert input, the run settings). Jobs read their own entry from it, so a job
// runs exactly what the driver scheduled even if the manifest's folder gained files since.
#pragma once

#include <filesystem>

#include "zopp/batch/manifest.hpp"

namespace zopp::batch {

void write_batch_record(const std::filesystem::path& out, const Manifest& manifest);

/// Throws io::InputError naming OUT/batch.json if it is missing or invalid.
[[nodiscard]] Manifest read_batch_record(const std::filesystem::path& out);

/// The job called name. Throws io::InputError naming OUT/batch.json if there is none.
[[nodiscard]] const BatchJob& find_job(const Manifest& manifest,
                                       const std::filesystem::path& out,
                                       const std::string& name);

}  // namespace zopp::batch
