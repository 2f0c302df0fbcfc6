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

/// Runs job(i) for i in [0, n); progress (may be null) advances once per job. Inside a stage,
/// each job's wall time is added to frame i of the stage's FrameTimings (frame_timings.hpp).
template <typename Job>
void for_frames(std::size_t n, ProgressBar* progress, const Job& job) {
    std::vector<std::optional<io::InputError>> errors(n);
    FrameTimings* const timings = active_frame_timings();
    tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) {
        const auto start = std::chrono::steady_clock::now();
        try {
            job(i);
        } catch (const io::InputError& error) {
            errors[i] = error;
        }
        if (timings) {
            timings->add(i, std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
                                .count());
        }
        if (progress) progress->advance();
    });
    for (const auto& error : errors)
        if (error) throw *error;
}

}  // namespace zopp::pipeline
