// SPDX-License-Identifier: MIT
// zopp::nn with the stand-in models of make_models.py (made by the nn_make_models fixture):
// the plugin loads, the known-answer stand-ins give their answers, and every contract violation
// is one error naming the tensor and how it is wrong.
#include <gtest/gtest.h>

#include "zopp/nn/loader.hpp"
#include "zopp/nn/models.hpp"

namespace {

namespace fs = std::filesystem;
using zopp::nn::HostTensor;
using zopp::nn::ModelError;

fs::path model(const std::string& name) {
    return fs::path(ZOPP_TEST_MODELS) / name;
}

zopp::nn::Runtime& runtime() {
    return zopp::nn::torch_runtime();
}

// A grey image with a red rectangle at rows [y0, y1), columns [x0, x1).
HostTensor red_square(std::int64_t s, int x0, int y0, int x1, int y1) {
    HostTensor t{{1, 3, s, s}, std::vector<float>(static_cast<std::size_t>(3 * s * s), 0.5F)};
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) {
            const auto p = static_cast<std::size_t>(y * s + x);
            t.values[p] = 0.9F;
            t.values[static_cast<std::size_t>(s * s) + p] = 0.1F;
            t.values[static_cast<std::size_t>(2 * s * s) + p] = 0.1F;
        }
    return t;
}

std::string error_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const ModelError& e) {
        return e.what();
    }
    return "(no error)";
}

TEST(NnRuntime, PluginLoadsAndDescribesItself) {
    EXPECT_NE(runtime().description().find("libtorch"), std::string::npos);
}

TEST(NnDetector, BoxesTheSaturatedRegion) {
    const zopp::nn::DetectorModel detector(runtime(), model("detector.pt"), "cpu");
    const std::int64_t s = detector.spec().input_size;
    ASSERT_EQ(detector.spec().prompts, std::vector<std::string>{"car"});
    const auto raw = detector.detect(red_square(s, 40, 20, 70, 36));
    ASSERT_EQ(raw.size(), 1u);
    int found = 0;
    for (std::size_t i = 0; i < raw[0].scores.size(); ++i) {
        if (raw[0].labels[i] < 0) continue;
        ++found;
        EXPECT_FLOAT_EQ(raw[0].boxes_xyxy[4 * i], 40.0F);
        EXPECT_FLOAT_EQ(raw[0].boxes_xyxy[4 * i + 1], 20.0F);
        EXPECT_FLOAT_EQ(raw[0].boxes_xyxy[4 * i + 2], 70.0F);
        EXPECT_FLOAT_EQ(raw[0].boxes_xyxy[4 * i + 3], 36.0F);
        EXPECT_GE(raw[0].scores[i], 0.5F);
    }
    EXPECT_EQ(found, 1);
}

TEST(NnSegmenter, KeepsThePixelsThatDifferFromTheBorder) {
    const zopp::nn::SegmenterModel segmenter(runtime(), model("segmenter.pt"), "cpu");
    const std::int64_t s = segmenter.spec().input_size;
    const auto m = static_cast<std::size_t>(segmenter.spec().mask_size);
    const auto embeddings = segmenter.encode(red_square(s, 40, 20, 72, 40));
    ASSERT_EQ(embeddings.size(), 1u);
    EXPECT_EQ(embeddings[0].shape[1], static_cast<std::int64_t>(m));
    const auto masks =
        segmenter.decode(embeddings[0], {30, 10, 90, 50}, std::vector<float>(m * m, 0.0F), {0.0F});
    const double cell = static_cast<double>(s) / static_cast<double>(m);
    for (std::size_t y = 0; y < m; ++y) {
        for (std::size_t x = 0; x < m; ++x) {
            const double cx = (static_cast<double>(x) + 0.5) * cell;
            const double cy = (static_cast<double>(y) + 0.5) * cell;
            const bool square = cx > 40 && cx < 72 && cy > 20 && cy < 40;
            EXPECT_EQ(masks.logits[y * m + x] > 0, square) << x << ", " << y;
        }
    }
}

TEST(NnContracts, EachViolationIsOneClearError) {
    const auto detect = [](const std::string& name) {
        return error_of([&] {
            const zopp::nn::DetectorModel d(runtime(), model(name), "cpu");
            (void)d.detect(red_square(d.spec().input_size, 4, 4, 20, 20));
        });
    };
    EXPECT_NE(detect("bad_rank.pt")
                  .find("bad_rank.pt: detector forward: output 'boxes' must be "
                        "float32 [B=1, N, 4], got float32 [32, 4] (rank 2, "
                        "expected 3)"),
              std::string::npos)
        << detect("bad_rank.pt");
    EXPECT_NE(detect("bad_missing.pt")
                  .find("missing output 'labels' (int64 [B=1, N=32]); it "
                        "returned boxes, scores"),
              std::string::npos)
        << detect("bad_missing.pt");
    EXPECT_NE(detect("bad_dtype.pt")
                  .find("output 'labels' must be int64 [B=1, N=32], got "
                        "float32 [1, 32] (dtype float32, expected int64)"),
              std::string::npos)
        << detect("bad_dtype.pt");
    EXPECT_NE(detect("bad_cuda.pt").find("the module needs CUDA but runs on the CPU"),
              std::string::npos)
        << detect("bad_cuda.pt");
    EXPECT_NE(detect("bad_tuple.pt").find("forward returned a Tuple, expected Dict[str, Tensor]"),
              std::string::npos)
        << detect("bad_tuple.pt");
    EXPECT_NE(detect("not_a_model.pt").find("not a TorchScript module zopp can load"),
              std::string::npos)
        << detect("not_a_model.pt");
    EXPECT_NE(detect("segmenter.pt")
                  .find("the module's contract is \"zopp-segmenter/1\", "
                        "expected \"zopp-detector/1\""),
              std::string::npos)
        << detect("segmenter.pt");
    EXPECT_NE(detect("absent.pt").find("absent.pt: missing model file"), std::string::npos);
    const std::string mask_size = error_of([] {
        const zopp::nn::SegmenterModel s(runtime(), model("bad_mask_size.pt"), "cpu");
        const auto m = static_cast<std::size_t>(s.spec().mask_size);
        const auto e = s.encode(red_square(s.spec().input_size, 4, 4, 20, 20));
        (void)s.decode(e[0], {0, 0, 30, 30}, std::vector<float>(m * m, 0.0F), {0.0F});
    });
    EXPECT_NE(mask_size.find("segmenter decode: output 'masks' must be float32 [K=1, M=128, "
                             "M=128], got float32 [1, 64, 64]"),
              std::string::npos)
        << mask_size;
}

TEST(NnContracts, CudaOnACpuOnlyLibtorchIsOneClearError) {
    if (runtime().cuda_available()) GTEST_SKIP() << "this libtorch has CUDA";
    const std::string error =
        error_of([] { const zopp::nn::DetectorModel d(runtime(), model("detector.pt"), "cuda"); });
    EXPECT_NE(error.find("vision.device=cuda, but libtorch"), std::string::npos) << error;
    EXPECT_NE(error.find("has no usable CUDA device"), std::string::npos) << error;
}

}  // namespace
