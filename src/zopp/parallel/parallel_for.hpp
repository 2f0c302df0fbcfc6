// SPDX-License-Identifier: MIT
// Parallel loops that always run to completion. Each runs in its own isolated TBB context: when
// an enclosing loop is cancelled (an exception or an interrupt in another frame), TBB would
// otherwise skip the inner loop's remaining iterations and leave its output half filled.
#pragma once

#include <cstddef>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_group.h>

namespace zopp::parallel {

/// Calls body(i) for every i in [0, n), in parallel.
template <typename Body>
void parallel_for_all(std::size_t n, const Body& body) {
    tbb::task_group_context context(tbb::task_group_context::isolated);
    tbb::parallel_for(std::size_t{0}, n, body, context);
}

/// Calls body(begin, end) on chunks of [0, n) of about grain items, in parallel.
template <typename Body>
void parallel_ranges(std::size_t n, std::size_t grain, const Body& body) {
    tbb::task_group_context context(tbb::task_group_context::isolated);
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, n, grain),
        [&](const tbb::blocked_range<std::size_t>& r) { body(r.begin(), r.end()); }, context);
}

}  // namespace zopp::parallel
