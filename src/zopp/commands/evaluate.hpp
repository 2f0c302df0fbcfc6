// SPDX-License-Identifier: MIT
// zopp eval: loads a sequence's ground truth and a run's predictions, runs the metrics of
// zopp::eval, and returns the zopp-metrics/1 document of docs/formats.md.
#pragma once

#include <filesystem>
#include <set>
#include <span>
#include <string>

#include <nlohmann/json.hpp>

namespace zopp::commands {

inline constexpr std::string_view kMetricsFormat = "zopp-metrics/1";

/// The tasks zopp eval knows, in report order.
inline const std::set<std::string> kEvalTasks{"det", "track", "seg", "occ", "assoc"};

struct EvalOptions {
    std::filesystem::path gt_sequence;  ///< a zopp-sequence/1 folder with gt/
    std::filesystem::path pred_run;     ///< a run folder (or SEQUENCE/gt itself)
    /// Empty: every task whose ground truth exists. Otherwise exactly these (each needs its
    /// ground truth and predictions, or it is an error).
    std::set<std::string> tasks;
    bool show_progress = false;
    /// Waymo's exact rule for ground truth without LiDAR points (dropped, so predictions on it
    /// are false positives) instead of zopp's don't-care default.
    bool waymo_strict = false;
};

/// Throws io::InputError naming the file for bad or missing input, std::invalid_argument for an
/// unknown task name.
[[nodiscard]] nlohmann::json evaluate_run(const EvalOptions& options);

/// One sequence of a dataset evaluation.
struct SequenceEvalInput {
    std::string name;
    std::filesystem::path gt_sequence;
    std::filesystem::path pred_run;
};

/// A dataset's metrics as the official tools compute them: the detections of every sequence
/// pooled (frames and track ids made disjoint) before AP/APH, distance AP, MOTA/HOTA, and one
/// confusion matrix for seg and occupancy IoU; never a mean of per-sequence numbers. The
/// document is zopp-metrics/1 over all frames, plus "sequences": each sequence's own metrics.
/// Tasks: options.tasks, or those whose ground truth every sequence has (assoc is per-sequence
/// only). Throws as evaluate_run does.
[[nodiscard]] nlohmann::json evaluate_dataset(std::span<const SequenceEvalInput> sequences,
                                              const EvalOptions& options);

/// The per-sequence table of an evaluate_dataset document and its `worst` lowest sequences.
[[nodiscard]] std::string format_sequence_tables(const nlohmann::json& metrics, std::size_t worst);

/// Readable tables of a metrics document, for the terminal.
[[nodiscard]] std::string format_metrics_tables(const nlohmann::json& metrics);

}  // namespace zopp::commands
