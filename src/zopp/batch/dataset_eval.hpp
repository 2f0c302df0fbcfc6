// SPDX-License-Identifier: MIT
// zopp eval --gt-manifest M --pred DIR: the sequences of a batch manifest against the run
// folders of a batch folder, scored together (commands::evaluate_dataset).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "zopp/commands/evaluate.hpp"

namespace zopp::batch {

struct DatasetInputs {
    std::vector<commands::SequenceEvalInput> sequences;
    /// Sequences left out, each with why (its job failed, no run folder): "NAME: reason".
    std::vector<std::string> excluded;
};

/// Pairs every job of the manifest with its run: pred/runs/NAME (a batch folder) or pred/NAME.
/// A converted job's ground truth is the batch's pred/sequences/NAME. Throws io::InputError when
/// no sequence is left.
[[nodiscard]] DatasetInputs dataset_inputs(const std::filesystem::path& manifest,
                                           const std::filesystem::path& pred);

}  // namespace zopp::batch
