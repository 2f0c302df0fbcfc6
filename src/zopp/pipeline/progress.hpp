// SPDX-License-Identifier: MIT
// A progress bar on stderr for long work. It draws only when stderr is a terminal (and
// ZOPP_NO_PROGRESS is unset), so logs and CI output stay clean. advance() is thread-safe and
// cheap: one atomic add, and a redraw at most every 100 ms by whichever thread gets there.
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <string>

namespace zopp::pipeline {

class ProgressBar {
  public:
    /// label: what is being done ("lift"); total: number of steps (frames).
    ProgressBar(std::string label, std::size_t total, bool enabled = stderr_is_terminal());
    ProgressBar(const ProgressBar&) = delete;
    ProgressBar& operator=(const ProgressBar&) = delete;
    ~ProgressBar();

    void advance(std::size_t steps = 1);
    /// Draws the final state and ends the line (also done by the destructor).
    void finish();

    [[nodiscard]] std::size_t done() const { return done_.load(std::memory_order_relaxed); }
    [[nodiscard]] bool enabled() const { return enabled_; }

    /// True if stderr is a terminal and ZOPP_NO_PROGRESS is not set.
    [[nodiscard]] static bool stderr_is_terminal();

  private:
    void draw(bool final_draw);

    std::string label_;
    std::size_t total_;
    bool enabled_;
    bool finished_ = false;
    std::atomic<std::size_t> done_{0};
    std::mutex draw_mutex_;
    std::chrono::steady_clock::time_point start_;
    std::atomic<std::int64_t> last_draw_ns_{0};  ///< since start_
};

}  // namespace zopp::pipeline
