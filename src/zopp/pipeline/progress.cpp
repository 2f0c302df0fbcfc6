// SPDX-License-Identifier: MIT
#include "zopp/pipeline/progress.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <unistd.h>

namespace zopp::pipeline {

bool ProgressBar::stderr_is_terminal() {
    return ::isatty(STDERR_FILENO) == 1 && std::getenv("ZOPP_NO_PROGRESS") == nullptr;
}

ProgressBar::ProgressBar(std::string label, std::size_t total, bool enabled)
    : label_(std::move(label)),
      total_(total),
      enabled_(enabled),
      start_(std::chrono::steady_clock::now()) {
    if (enabled_) draw(false);
}

ProgressBar::~ProgressBar() {
    finish();
}

void ProgressBar::advance(std::size_t steps) {
    done_.fetch_add(steps, std::memory_order_relaxed);
    if (!enabled_) return;
    const std::int64_t now_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                    std::chrono::steady_clock::now() - start_)
                                    .count();
    if (now_ns - last_draw_ns_.load(std::memory_order_relaxed) < 100'000'000) return;
    std::unique_lock lock(draw_mutex_, std::try_to_lock);
    if (lock.owns_lock() && !finished_) {
        last_draw_ns_.store(now_ns, std::memory_order_relaxed);
        draw(false);
    }
}

void ProgressBar::finish() {
    std::lock_guard lock(draw_mutex_);
    if (finished_) return;
    finished_ = true;
    if (enabled_) draw(true);
}

void ProgressBar::draw(bool final_draw) {
    constexpr int kWidth = 30;
    const std::size_t done = std::min(done_.load(std::memory_order_relaxed), total_);
    const double fraction =
        total_ == 0 ? 1.0 : static_cast<double>(done) / static_cast<double>(total_);
    const int filled = static_cast<int>(fraction * kWidth);
    const double elapsed_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    char bar[kWidth + 1];
    for (int i = 0; i < kWidth; ++i)
        bar[i] = i < filled ? '#' : '.';
    bar[kWidth] = '\0';
    std::string eta;
    if (!final_draw && done > 0 && done < total_) {
        const double remaining_s =
            elapsed_s / static_cast<double>(done) * static_cast<double>(total_ - done);
        eta = "  eta " + std::to_string(static_cast<int>(remaining_s + 0.5)) + " s";
    }
    std::fprintf(stderr, "\r%-10s [%s] %zu/%zu  %.1f s%s\033[K%s", label_.c_str(), bar, done,
                 total_, elapsed_s, eta.c_str(), final_draw ? "\n" : "");
    std::fflush(stderr);
}

}  // namespace zopp::pipeline
