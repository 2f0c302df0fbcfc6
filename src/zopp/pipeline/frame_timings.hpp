// SPDX-License-Identifier: MIT
// Per-frame wall times of the stage that is running, for run.json's frame_seconds and the
// report's timing chart. The runner installs one collector around each stage's run; for_frames
// adds the time of each frame's job to it, so the stage adapters need no timing code. Only the
// frame-parallel parts of a stage are timed (sequence-level work such as tracking is in the
// stage's total only); jobs run in parallel, so the per-frame times do not sum to the total.
#pragma once

#include <atomic>
#include <cstddef>
#include <vector>

namespace zopp::pipeline {

class FrameTimings {
  public:
    explicit FrameTimings(std::size_t frame_count) : seconds_(frame_count, 0.0) {}
    /// Adds to frame's time; each frame's slot is touched by one job at a time (for_frames runs
    /// every index once per call), so no lock is needed. Frames beyond the count are ignored.
    void add(std::size_t frame, double seconds) {
        if (frame < seconds_.size()) seconds_[frame] += seconds;
    }
    [[nodiscard]] const std::vector<double>& seconds() const { return seconds_; }

  private:
    std::vector<double> seconds_;
};

namespace detail {
inline std::atomic<FrameTimings*> active_frame_timings{nullptr};
}

/// The collector of the stage running now; null outside a stage (evaluation, rendering).
[[nodiscard]] inline FrameTimings* active_frame_timings() {
    return detail::active_frame_timings.load(std::memory_order_acquire);
}

/// Installs a collector for its lifetime (the runner, around one stage's run).
class ScopedFrameTimings {
  public:
    explicit ScopedFrameTimings(FrameTimings& timings)
        : previous_(detail::active_frame_timings.exchange(&timings)) {}
    ScopedFrameTimings(const ScopedFrameTimings&) = delete;
    ScopedFrameTimings& operator=(const ScopedFrameTimings&) = delete;
    ~ScopedFrameTimings() { detail::active_frame_timings.store(previous_); }

  private:
    FrameTimings* previous_;
};

}  // namespace zopp::pipeline
