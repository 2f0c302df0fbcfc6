// SPDX-License-Identifier: MIT
// Progress of a conversion, reported by the readers as the fraction done (0..1); the CLI draws it
// (io has no terminal code).
#pragma once

#include <functional>

namespace zopp::io {

using ConvertProgress = std::function<void(double fraction_done)>;

/// Calls progress if it is set.
inline void report(const ConvertProgress& progress, double fraction_done) {
    if (progress) progress(fraction_done);
}

}  // namespace zopp::io
