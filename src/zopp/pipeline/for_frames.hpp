// SPDX-License-Identifier: MIT
// A per-frame job run in parallel (TBB) with the error reporting every command needs: an
// io::InputError thrown by a job is kept, and once every job has run the one of the lowest
// index is thrown, so the error a user sees does not depend on the thread count.
#pragma once

#include <chrono>
#include <cstddef>
#include <optional>
#include <vector>

#include <tbb/parallel_for.h>

#include "zopp/io/error.hpp"
#include "zopp/pipeline/frame_timings.hpp"
#include "zopp/pipeline/progress.hpp"

namespace zopp::pipeline {

/// Runs job(i) for i in [first, first + n) (a block of frames: first > 0); progress (may be
/// null) advances once per job. Inside a stage, each job's wall time is added to frame i of the
/// stage's FrameTimings (frame_timings.hpp).
template <typename Job>
void for_frames(std::size_t n, ProgressBar* progress, const Job& job, std::size_t first = 0) {
    std::vector<std::optional<io::InputError>> errors(n);
    FrameTimings* const timings = active_frame_timings();
    tbb::parallel_for(first, first + n, [&](std::size_t i) {
        const auto start = std::chrono::steady_clock::now();
        try {
            job(i);
        } catch (const io::InputError& error) {
            errors[i - first] = error;
        }
        if (timings) {
            timings->add(
                i, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
        }
        if (progress) progress->advance();
    });
    for (const auto& error : errors)
        if (error) throw *error;
}

}  // namespace zopp::pipeline
