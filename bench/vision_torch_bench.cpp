// SPDX-License-Identifier: MIT
// zopp's own per-image work in vision.backend=torch, apart from the networks' forward passes
// (the target: under 30 ms per 1920 x 1280 image per core): JPEG decode, letterbox
// (resize + normalise) into a 1024 input, detection selection over 900 raw boxes, the tracker's
// bookkeeping for 20 tracks on SAM's 256 x 256 mask grid, and mask upsampling to the camera.
// BM_PerImage is their sum as the stage runs them per image (buffers reused across frames, one
// detection frame in ten); BM_EncodeMasks is the masks' PNG writing, reported beside it.
// This VM's speed drifts (the same binary read 22.3 and 47.8 ms per image within half an hour),
// so the figure to compare is the instructions per image (BM_PerImage20 under callgrind,
// bench/vision_instructions.sh). BM_PerImageRatio, the per-image time over a fixed reference
// kernel's timed alternately, was meant as a second one, but it moved too (5.1-5.4 and
// 6.4-7.6 half an hour apart, docs/vision.md): a diagnostic only.
//
// The JPEG is a real 1920 x 1280 camera image, Waymo's FRONT of ../shared/data, where the
// samples are present; otherwise a smooth synthetic one of the same size. BM_DecodeJpegNoise
// decodes per-pixel noise, the worst case for the entropy decoder (no camera image looks so).
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <time.h>
#include <unistd.h>

#include <benchmark/benchmark.h>

#include "zopp/io/atomic_file.hpp"
#include "zopp/io/image_io.hpp"
#include "zopp/vision/detections.hpp"
#include "zopp/vision/letterbox.hpp"
#include "zopp/vision/mask_render.hpp"
#include "zopp/vision/mask_tracker.hpp"

namespace {

constexpr int kW = 1920;
constexpr int kH = 1280;
constexpr int kS = 1024;
constexpr int kM = 256;
constexpr int kTracks = 20;

zopp::core::Image8 test_image() {
    zopp::core::Image8 image{kW, kH, 3,
                             std::vector<std::uint8_t>(static_cast<std::size_t>(kW * kH * 3))};
    for (std::size_t i = 0; i < image.pixels.size(); ++i)
        image.pixels[i] = static_cast<std::uint8_t>((i * 2654435761U) >> 24);
    return image;
}

// A smooth street-like picture: sky and road gradients, a few boxes, mild texture.
zopp::core::Image8 smooth_image() {
    zopp::core::Image8 image{kW, kH, 3,
                             std::vector<std::uint8_t>(static_cast<std::size_t>(kW * kH * 3))};
    for (int y = 0; y < kH; ++y) {
        for (int x = 0; x < kW; ++x) {
            const bool sky = y < kH / 2;
            const int shade = sky ? 150 + y / 16 : 60 + (y - kH / 2) / 8;
            const bool box = ((x / 240) % 3 == 1) && y > kH / 3 && y < kH * 2 / 3;
            const int texture = static_cast<int>((x * 7 + y * 13) % 9) - 4;
            for (int c = 0; c < 3; ++c) {
                const int v = box ? 40 + 60 * c : shade + (sky ? 20 * c : 0) + texture;
                image.pixels[static_cast<std::size_t>((y * kW + x) * 3 + c)] =
                    static_cast<std::uint8_t>(std::clamp(v, 0, 255));
            }
        }
    }
    return image;
}

// The JPEG the decode benchmarks read, written once per process. The path is never destroyed:
// the atexit handler that removes the file runs after function-local statics are destroyed.
std::filesystem::path camera_jpeg() {
    static const std::filesystem::path* const path = [] {
        const std::filesystem::path real = std::filesystem::path(ZOPP_SHARED_DATA) /
                                           "waymo/pvps_one_frame/derived/images/FRONT.jpg";
        auto* copy = new std::filesystem::path(
            std::filesystem::temp_directory_path() /
            ("zopp_vision_bench_camera_" + std::to_string(::getpid()) + ".jpg"));
        if (std::filesystem::exists(real)) {
            zopp::io::write_file_atomic(*copy, zopp::io::read_file_bytes(real));
        } else {
            zopp::io::write_image8(*copy, smooth_image());
        }
        std::atexit([] { std::filesystem::remove(camera_jpeg()); });
        return copy;
    }();
    return *path;
}

// Which image camera_jpeg() holds.
std::string camera_source() {
    return std::filesystem::exists(std::filesystem::path(ZOPP_SHARED_DATA) /
                                   "waymo/pvps_one_frame/derived/images/FRONT.jpg")
               ? "Waymo FRONT"
               : "synthetic";
}

// kTracks square objects on the grid, each a logit mask (what the decoder would return).
std::vector<zopp::vision::TrackMask> test_tracks() {
    std::vector<zopp::vision::TrackMask> tracks;
    for (int k = 0; k < kTracks; ++k) {
        const float x0 = static_cast<float>(10 + (k % 5) * 48);
        const float y0 = static_cast<float>(20 + (k / 5) * 40);
        std::vector<float> logits(kM * kM, -5.0F);
        for (int y = static_cast<int>(y0); y < static_cast<int>(y0) + 30; ++y)
            for (int x = static_cast<int>(x0); x < static_cast<int>(x0) + 36; ++x)
                logits[static_cast<std::size_t>(y * kM + x)] = 5.0F;
        tracks.push_back(
            {static_cast<std::uint16_t>(k + 1), 0, logits, {x0, y0, x0 + 36, y0 + 30}});
    }
    return tracks;
}

void BM_DecodeJpeg(benchmark::State& state) {
    const std::filesystem::path path = camera_jpeg();
    zopp::core::Image8 image;
    for (auto _ : state) {
        zopp::io::read_image8(path, image);  // storage reused, as the stage does per camera
        benchmark::DoNotOptimize(image.pixels.data());
    }
    state.SetLabel(std::to_string(image.width_px) + "x" + std::to_string(image.height_px) + " " +
                   camera_source());
}
BENCHMARK(BM_DecodeJpeg)->Unit(benchmark::kMillisecond);

void BM_DecodeJpegNoise(benchmark::State& state) {
    const std::filesystem::path path =
        std::filesystem::temp_directory_path() /
        ("zopp_vision_bench_noise_" + std::to_string(::getpid()) + ".jpg");
    zopp::io::write_image8(path, test_image());
    zopp::core::Image8 image;
    for (auto _ : state) {
        zopp::io::read_image8(path, image);
        benchmark::DoNotOptimize(image.pixels.data());
    }
    std::filesystem::remove(path);
}
BENCHMARK(BM_DecodeJpegNoise)->Unit(benchmark::kMillisecond);

void BM_Letterbox(benchmark::State& state) {
    const zopp::core::Image8 image = test_image();
    const auto transform = zopp::vision::make_image_transform(kW, kH, kS);
    std::vector<float> out(3 * kS * kS);
    std::vector<float> scratch;
    for (auto _ : state) {
        zopp::vision::fill_input(image, transform, out, scratch);
        benchmark::DoNotOptimize(out.data());
    }
}
BENCHMARK(BM_Letterbox)->Unit(benchmark::kMillisecond);

// The same with the baseline SSE2 kernels only (what a CPU without AVX2 runs; the same bits).
void BM_LetterboxSSE2(benchmark::State& state) {
    zopp::vision::set_letterbox_avx2(false);
    BM_Letterbox(state);
    zopp::vision::set_letterbox_avx2(true);
}
BENCHMARK(BM_LetterboxSSE2)->Unit(benchmark::kMillisecond);

// A detector's raw output: 900 boxes (pixels), scores and labels, spread over the image.
struct RawDetections {
    std::vector<float> boxes;
    std::vector<float> scores;
    std::vector<std::int64_t> labels;
};

RawDetections raw_detections() {
    RawDetections raw;
    for (int i = 0; i < 900; ++i) {
        const auto x = static_cast<float>((i * 37) % 900);
        const auto y = static_cast<float>((i * 53) % 500);
        raw.boxes.insert(raw.boxes.end(), {x, y, x + 60, y + 40});
        raw.scores.push_back(static_cast<float>((i * 7919) % 1000) / 1000.0F);
        raw.labels.push_back(i % 5);
    }
    return raw;
}

void BM_SelectDetections(benchmark::State& state) {
    const auto [boxes, scores, labels] = raw_detections();
    for (auto _ : state)
        benchmark::DoNotOptimize(zopp::vision::select_detections(boxes, scores, scores, labels,
                                                                 kS / 1920.0, kW, kH, {}));
}
BENCHMARK(BM_SelectDetections)->Unit(benchmark::kMillisecond);

// A prompter answering with the prepared masks (the decoder's cost is the network's).
class Replay final : public zopp::vision::MaskPrompter {
  public:
    explicit Replay(const std::vector<zopp::vision::TrackMask>& tracks) : tracks_(tracks) {
        embedding_.assign(static_cast<std::size_t>(256 * 64 * 64), 0.5F);
    }
    std::vector<std::vector<float>> decode(const std::vector<zopp::vision::BoxF>& boxes,
                                           const std::vector<const std::vector<float>*>&) override {
        std::vector<std::vector<float>> out;
        for (std::size_t k = 0; k < boxes.size(); ++k)
            out.push_back(tracks_[k % tracks_.size()].logits);
        return out;
    }
    std::vector<float> appearance(const std::vector<std::uint8_t>& mask) override {
        return zopp::vision::pooled_feature(embedding_, 256, 64, 64, mask, kM);
    }

  private:
    const std::vector<zopp::vision::TrackMask>& tracks_;
    std::vector<float> embedding_;
};

void BM_TrackerStep(benchmark::State& state) {
    const auto tracks = test_tracks();
    std::vector<zopp::vision::Detection2D> detections;
    for (const auto& t : tracks)
        detections.push_back({t.box, 0.9F, 0});
    Replay prompter(tracks);
    const auto tracker = zopp::vision::make_mask_tracker({}, kM, kM * kM * 0.66);
    (void)tracker->step(prompter, &detections);
    std::size_t frame = 1;
    for (auto _ : state) {
        // One detection frame in ten, as SAM-Track's sam_gap.
        benchmark::DoNotOptimize(
            tracker->step(prompter, frame++ % 10 == 0 ? &detections : nullptr));
    }
}
BENCHMARK(BM_TrackerStep)->Unit(benchmark::kMillisecond);

void BM_RenderMasks(benchmark::State& state) {
    const auto tracks = test_tracks();
    zopp::core::Image16 out{kW, kH, {}};
    std::vector<float> best;
    const double grid_per_px = static_cast<double>(kM) / kW;
    for (auto _ : state) {
        zopp::vision::render_instances(tracks, kM, grid_per_px, out, best);
        benchmark::DoNotOptimize(out.pixels.data());
    }
}
BENCHMARK(BM_RenderMasks)->Unit(benchmark::kMillisecond);

// The state of zopp's per-image work, kept across frames as the stage keeps it (buffers reused).
struct PerImageWork {
    std::filesystem::path path = camera_jpeg();
    zopp::vision::ImageTransform transform = zopp::vision::make_image_transform(kW, kH, kS);
    std::vector<float> seg_input = std::vector<float>(3 * kS * kS);
    std::vector<float> det_input = std::vector<float>(3 * kS * kS);
    std::vector<float> scratch;
    zopp::core::Image8 image;
    std::vector<zopp::vision::TrackMask> tracks = test_tracks();
    std::vector<zopp::vision::Detection2D> detections;
    RawDetections raw = raw_detections();
    Replay prompter{tracks};
    std::unique_ptr<zopp::vision::MaskTracker> tracker =
        zopp::vision::make_mask_tracker({}, kM, kM* kM * 0.66);
    zopp::core::Image16 masks{kW, kH, {}};
    std::vector<float> best;
    std::size_t frame = 0;
    PerImageWork() {
        for (const auto& t : tracks)
            detections.push_back({t.box, 0.9F, 0});
    }
};

// Everything above in the order the stage runs it for one camera image: decode, the
// segmenter's letterbox every frame, the detector's letterbox and detection selection one
// frame in ten, the tracker's step, the masks upsampled to the camera. Not inlined: the
// instruction count (bench/vision_instructions.sh) collects exactly this function.
[[gnu::noinline]] void per_image_step(PerImageWork& w) {
    const bool detect = w.frame++ % 10 == 0;
    zopp::io::read_image8(w.path, w.image);
    zopp::vision::fill_input(w.image, w.transform, w.seg_input, w.scratch);
    if (detect) {
        zopp::vision::fill_input(w.image, w.transform, w.det_input, w.scratch);
        benchmark::DoNotOptimize(zopp::vision::select_detections(
            w.raw.boxes, w.raw.scores, w.raw.scores, w.raw.labels, kS / 1920.0, kW, kH, {}));
    }
    const auto shown = w.tracker->step(w.prompter, detect ? &w.detections : nullptr);
    zopp::vision::render_instances(shown, kM, static_cast<double>(kM) / kW, w.masks, w.best);
    benchmark::DoNotOptimize(w.masks.pixels.data());
}

void BM_PerImage(benchmark::State& state) {
    PerImageWork work;
    for (auto _ : state)
        per_image_step(work);
}
BENCHMARK(BM_PerImage)->Unit(benchmark::kMillisecond);

// Exactly 20 images (two detection frames): what bench/vision_instructions.sh runs under
// callgrind to count the instructions per image, a figure that does not depend on the host.
void BM_PerImage20(benchmark::State& state) {
    PerImageWork work;
    for (auto _ : state)
        per_image_step(work);
    state.SetLabel(camera_source());
}
BENCHMARK(BM_PerImage20)->Iterations(20)->Unit(benchmark::kMillisecond);

// A fixed reference kernel (SAXPY over 8 Mi floats, 64 MiB streamed: SIMD float work and memory
// traffic, as the letterbox and the upsampling are) that no change to zopp touches. Not inlined,
// like per_image_step.
[[gnu::noinline]] void reference_kernel(std::vector<float>& x, std::vector<float>& y) {
    for (std::size_t i = 0; i < x.size(); ++i)
        y[i] = 0.999F * y[i] + x[i];
    benchmark::DoNotOptimize(y.data());
}

// This thread's CPU time (seconds): time the scheduler gave the thread to others is not counted.
double thread_cpu_s() {
    timespec t{};
    ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// The per-image work and the reference kernel, alternated in one process so that both see the
// host at the same moment: the counter "ratio" = per-image CPU time / reference CPU time. On
// this VM the host's slow phases slow the per-image work more than the streaming reference, so
// the ratio drifts too (docs/vision.md).
void BM_PerImageRatio(benchmark::State& state) {
    PerImageWork work;
    std::vector<float> x(std::size_t{8} << 20, 1.0F);
    std::vector<float> y(x.size(), 0.0F);
    double image_s = 0.0;
    double reference_s = 0.0;
    for (auto _ : state) {
        const double t0 = thread_cpu_s();
        per_image_step(work);
        const double t1 = thread_cpu_s();
        reference_kernel(x, y);
        const double t2 = thread_cpu_s();
        image_s += t1 - t0;
        reference_s += t2 - t1;
    }
    const auto n = static_cast<double>(state.iterations());
    state.counters["image_ms"] = 1e3 * image_s / n;
    state.counters["reference_ms"] = 1e3 * reference_s / n;
    state.counters["ratio"] = image_s / reference_s;
}
BENCHMARK(BM_PerImageRatio)->Unit(benchmark::kMillisecond);

// The two mask PNGs the stage writes per image (16-bit instance ids, 8-bit classes), encoded
// and written atomically (fsync included) as the stage writes them: not in the list,
// measured so that it is known.
void BM_EncodeMasks(benchmark::State& state) {
    const auto tracks = test_tracks();
    zopp::core::Image16 masks{kW, kH, {}};
    std::vector<float> best;
    zopp::vision::render_instances(tracks, kM, static_cast<double>(kM) / kW, masks, best);
    zopp::core::Image8 semantic{kW, kH, 1, std::vector<std::uint8_t>(masks.pixels.size())};
    for (std::size_t p = 0; p < masks.pixels.size(); ++p)
        semantic.pixels[p] = masks.pixels[p] ? 1 : 0;
    const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                      ("zopp_vision_bench_masks_" + std::to_string(::getpid()));
    for (auto _ : state) {
        zopp::io::write_png16(dir / "instance.png", masks);
        zopp::io::write_image8(dir / "semantic.png", semantic);
    }
    std::filesystem::remove_all(dir);
}
BENCHMARK(BM_EncodeMasks)->Unit(benchmark::kMillisecond);

}  // namespace
