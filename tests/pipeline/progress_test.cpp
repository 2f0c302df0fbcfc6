// SPDX-License-Identifier: MIT
#include "zopp/pipeline/progress.hpp"

#include <gtest/gtest.h>
#include <tbb/parallel_for.h>

namespace zopp::pipeline {
namespace {

TEST(ProgressBar, CountsFromManyThreads) {
    ProgressBar bar("test", 10'000, /*enabled=*/false);
    tbb::parallel_for(0, 10'000, [&](int) { bar.advance(); });
    EXPECT_EQ(bar.done(), 10'000U);
    bar.finish();
    bar.finish();  // idempotent
}

TEST(ProgressBar, QuietWhenStderrIsNotATerminal) {
    // ctest captures stderr into a pipe, so a default bar must stay disabled under test.
    ProgressBar bar("test", 3);
    EXPECT_FALSE(bar.enabled());
}

}  // namespace
}  // namespace zopp::pipeline
