// SPDX-License-Identifier: MIT
// The gap-aware trim of a static aggregate's extent (zopp/boxes/trim.hpp): known answers.
#include "zopp/boxes/trim.hpp"

#include <vector>

#include <gtest/gtest.h>

namespace zopp::boxes {
namespace {

// A car seen from near its rear: 2000 returns on the first 0.5 m, then a face thinning out to
// one return every 0.05 m up to its far end at 4.6 m.
std::vector<double> dense_near_sparse_far() {
    std::vector<double> v;
    for (int i = 0; i < 2000; ++i)
        v.push_back(0.5 * i / 2000.0);
    for (double x = 0.5; x <= 4.6 + 1e-9; x += 0.05)
        v.push_back(x);
    return v;
}

TEST(Trim, KeepsASparseFarFace) {
    std::vector<double> v = dense_near_sparse_far();
    const TrimmedInterval plain = [&] {
        std::vector<double> w = v;
        return trimmed_interval(w, 0.01, 0.0, 0.0);
    }();
    EXPECT_LT(plain.hi, 3.7);  // the plain 1% quantile cuts the far face's last 0.9 m
    const TrimmedInterval t = trimmed_interval(v, 0.01, 0.3, 0.1);
    EXPECT_NEAR(t.lo, -0.1, 1e-9);
    EXPECT_NEAR(t.hi, 4.7, 1e-6);
}

TEST(Trim, DropsStraysBeyondAGap) {
    std::vector<double> v = dense_near_sparse_far();
    for (int i = 0; i < 20; ++i)
        v.push_back(5.5 + 0.01 * i);  // 20 stray returns 0.9 m beyond the far face
    v.push_back(-1.0);                // one 1 m before the near face
    const TrimmedInterval t = trimmed_interval(v, 0.01, 0.3, 0.1);
    EXPECT_NEAR(t.lo, -0.1, 1e-9);
    EXPECT_NEAR(t.hi, 4.7, 1e-6);
}

// A neighbour the mask bled onto: a car parked 1 m behind the far face, 150 returns (more than
// the 1% trimmed, so the quantile lies inside it and the gap walk keeps it all): the interval,
// longer than a car can be, is cut at the 1 m gap; a long continuous face is never cut.
TEST(Trim, AnOversizedExtentIsCutAtItsWidestGap) {
    std::vector<double> v = dense_near_sparse_far();
    for (int i = 0; i < 150; ++i)
        v.push_back(5.6 + 0.01 * i);
    const TrimmedInterval t = trimmed_interval(v, 0.01, 0.3, 0.1);
    EXPECT_GT(t.hi, 7.0);
    const TrimmedInterval cut = split_oversized(v, t, 6.0, 0.3, 0.1);
    EXPECT_NEAR(cut.lo, -0.1, 1e-9);
    EXPECT_NEAR(cut.hi, 4.7, 1e-6);
    // Within the bound, or no gap wider than gap_m: unchanged.
    const TrimmedInterval fits = split_oversized(v, t, 8.0, 0.3, 0.1);
    EXPECT_EQ(fits.hi, t.hi);
    std::vector<double> face = dense_near_sparse_far();
    const TrimmedInterval f = trimmed_interval(face, 0.01, 0.3, 0.1);
    EXPECT_EQ(split_oversized(face, f, 2.0, 0.3, 0.1).hi, f.hi);
}

TEST(Trim, EmptyAndNoTrim) {
    std::vector<double> none;
    const TrimmedInterval e = trimmed_interval(none, 0.01, 0.3, 0.1);
    EXPECT_EQ(e.lo, 0.0);
    EXPECT_EQ(e.hi, 0.0);
    std::vector<double> v{3.0, 1.0, 2.0};
    const TrimmedInterval t = trimmed_interval(v, 0.0, 0.0, 0.0);
    EXPECT_EQ(t.lo, 1.0);
    EXPECT_EQ(t.hi, 3.0);
}

}  // namespace
}  // namespace zopp::boxes
