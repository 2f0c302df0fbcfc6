// SPDX-License-Identifier: MIT
// Parallel loops inside one frame. Each runs in its own isolated TBB context: when an enclosing
// loop is cancelled (an exception or an interrupt in another frame), TBB would otherwise skip
// the inner loop's remaining iterations and leave its output half filled.
#pragma once

#include <cstddef>

#include <tbb/parallel_for.h>
#include <tbb/task_group.h>

namespace zopp::synth {

/// Calls body(i) for every i in [0, n), in parallel, always to completion.
template <typename Body>
void parallel_for_all(std::size_t n, const Body& body) {
    tbb::task_group_context context(tbb::task_group_context::isolated);
    tbb::parallel_for(std::size_t{0}, n, body, context);
}

}  // namespace zopp::synth
