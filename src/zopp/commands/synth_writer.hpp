// SPDX-License-Identifier: MIT
// Writes a synthetic sequence folder (zopp-sequence/1 with a full gt/): generates the world,
// renders the frames in parallel and writes them. The folder appears as a whole or not at all:
// everything goes into a temporary sibling (OUT.tmp-<pid>) that is renamed into place at the end
// and removed on any failure.
#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <string>

#include "zopp/synth/scenario.hpp"

namespace zopp::commands {

inline constexpr std::string_view kSynthStatsFormat = "zopp-synth-stats/1";

struct SynthRequest {
    std::filesystem::path out;
    synth::Scenario scenario;  ///< valid (load_scenario checks it); frames = scenario.frames
    std::uint64_t seed = 1;
    bool show_progress = false;
    const std::atomic<bool>* cancel = nullptr;  ///< set (by a signal handler) to stop early
};

struct SynthSummary {
    std::size_t frames = 0;
    std::size_t tracks = 0;
    double mean_points = 0.0;
    std::size_t min_points = 0;
    double mean_parallax_points = 0.0;
    std::size_t min_parallax_points = 0;
    std::size_t frames_with_parallax = 0;
    double seconds = 0.0;
};

/// Thrown when request.cancel was set; the partial output has been removed.
class SynthCancelled : public std::runtime_error {
  public:
    SynthCancelled() : std::runtime_error("interrupted; no output was left behind") {}
};

/// Throws io::InputError if out exists and is not an empty folder, or cannot be created; any
/// other failure (disk full) propagates after the temporary folder is removed.
SynthSummary write_synth_sequence(const SynthRequest& request);

}  // namespace zopp::commands
