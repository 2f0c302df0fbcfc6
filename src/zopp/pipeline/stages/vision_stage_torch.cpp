// SPDX-License-Identifier: MIT
#include "zopp/pipeline/stages/vision_stage_torch.hpp"

#include <algorithm>
#include <chrono>
#include <span>

#include <tbb/global_control.h>

#include "zopp/io/error.hpp"
#include "zopp/io/image_io.hpp"
#include "zopp/io/mask_tracks_io.hpp"
#include "zopp/nn/loader.hpp"
#include "zopp/nn/models.hpp"
#include "zopp/pipeline/for_frames.hpp"
#include "zopp/pipeline/progress.hpp"
#include "zopp/vision/letterbox.hpp"
#include "zopp/vision/mask_render.hpp"
#include "zopp/vision/prompt_synonyms.hpp"

namespace zopp::pipeline {
namespace {

using Json = nlohmann::json;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
}

// The segmenter seen by one camera's tracker in one frame: grid boxes to input pixels, the
// decoder's masks back, and mask-pooled embeddings as the appearance.
class CameraPrompter final : public vision::MaskPrompter {
  public:
    CameraPrompter(const nn::SegmenterModel& model,
                   const nn::ImageEmbedding& embedding,
                   double& decoder_seconds)
        : model_(model), embedding_(embedding), seconds_(decoder_seconds) {}

    std::vector<std::vector<float>> decode(
        const std::vector<vision::BoxF>& boxes,
        const std::vector<const std::vector<float>*>& previous) override {
        if (boxes.empty()) return {};
        const auto m = static_cast<std::size_t>(model_.spec().mask_size);
        const double to_input =
            static_cast<double>(model_.spec().input_size) / static_cast<double>(m);
        std::vector<float> xyxy;
        std::vector<float> mask_input(boxes.size() * m * m, 0.0F);
        std::vector<float> has_mask(boxes.size(), 0.0F);
        for (std::size_t k = 0; k < boxes.size(); ++k) {
            const vision::BoxF b = vision::scaled(boxes[k], to_input);
            xyxy.insert(xyxy.end(), {b.x0, b.y0, b.x1, b.y1});
            if (previous[k]) {
                std::copy(previous[k]->begin(), previous[k]->end(),
                          mask_input.begin() + static_cast<std::ptrdiff_t>(k * m * m));
                has_mask[k] = 1.0F;
            }
        }
        const auto start = Clock::now();
        const nn::DecodedMasks decoded = model_.decode(embedding_, xyxy, mask_input, has_mask);
        seconds_ += seconds_since(start);
        std::vector<std::vector<float>> masks(boxes.size());
        for (std::size_t k = 0; k < boxes.size(); ++k) {
            const auto begin = decoded.logits.begin() + static_cast<std::ptrdiff_t>(k * m * m);
            masks[k].assign(begin, begin + static_cast<std::ptrdiff_t>(m * m));
        }
        return masks;
    }

    std::vector<float> appearance(const std::vector<std::uint8_t>& mask) override {
        const std::vector<std::int64_t>& s = embedding_.shape;
        return vision::pooled_feature(embedding_.host, static_cast<int>(s[0]),
                                      static_cast<int>(s[1]), static_cast<int>(s[2]), mask,
                                      static_cast<int>(model_.spec().mask_size));
    }

  private:
    const nn::SegmenterModel& model_;
    const nn::ImageEmbedding& embedding_;
    double& seconds_;
};

// A detector prompt's class: the config's prompts first (by normalised text), then synonyms.
core::ClassId class_of_detector_prompt(const std::vector<vision::Prompt>& prompts,
                                       const std::string& text,
                                       const std::filesystem::path& model) {
    const std::string wanted = vision::normalise_prompt(text);
    for (const vision::Prompt& p : prompts)
        if (vision::normalise_prompt(p.text) == wanted) return p.class_id;
    if (const auto id = vision::class_of_phrase(text); id && core::is_thing(*id)) return *id;
    throw io::InputError(model, "the detector's prompt \"" + text +
                                    "\" maps to no thing class: add it to the config's prompts: "
                                    "(prompt: class)");
}

struct Models {
    std::unique_ptr<nn::DetectorModel> detector;
    std::unique_ptr<nn::SegmenterModel> segmenter;
};

Models load_models(const TorchVisionConfig& config) {
    if (config.detector.empty() || config.segmenter.empty()) {
        throw io::InputError("config",
                             "vision.backend=torch needs vision.detector and vision.segmenter: "
                             "model files made by tools/export/ (docs/vision.md)");
    }
    nn::Runtime* runtime = nullptr;
    try {
        runtime = &nn::torch_runtime();
    } catch (const std::runtime_error& error) {
        throw io::InputError(nn::plugin_path(), error.what());
    }
    // The torch intra-op pool follows --threads (libtorch's own default is 1 thread).
    runtime->set_threads(static_cast<int>(
        tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism)));
    try {
        Models models;
        models.detector =
            std::make_unique<nn::DetectorModel>(*runtime, config.detector, config.device);
        models.segmenter =
            std::make_unique<nn::SegmenterModel>(*runtime, config.segmenter, config.device);
        return models;
    } catch (const nn::ModelError& error) {
        throw io::InputError(error.path(), error.problem());
    }
}

}  // namespace

namespace {

struct CameraState {
    vision::ImageTransform detector_input;
    vision::ImageTransform segmenter_input;
    double grid_per_px = 1.0;  ///< segmenter mask cells per camera pixel
    std::unique_ptr<vision::MaskTracker> tracker;
    // Per-image buffers kept from frame to frame (a fresh 7 MB image per camera per frame cost
    // more in page faults than its decoding: issue 18).
    core::Image8 image;
    core::Image16 instance;
    core::Image8 semantic;
    std::vector<float> scratch;
    std::vector<float> best;
};

struct Timings {
    double read_s = 0;      // image decode and letterbox
    double detector_s = 0;  // forward passes
    double encoder_s = 0;
    double decoder_s = 0;
    double track_s = 0;  // tracker bookkeeping (decoder calls excluded)
    double write_s = 0;  // mask upsampling and PNG writing
    double detections = 0;
};

std::vector<CameraState> camera_states(const core::SequenceInfo& info,
                                       const Models& models,
                                       const vision::TrackerConfig& tracker) {
    const auto m = static_cast<int>(models.segmenter->spec().mask_size);
    std::vector<CameraState> cameras(info.cameras.size());
    for (std::size_t c = 0; c < cameras.size(); ++c) {
        const int w = info.cameras[c].model.width_px();
        const int h = info.cameras[c].model.height_px();
        CameraState& state = cameras[c];
        state.detector_input = vision::make_image_transform(
            w, h, static_cast<int>(models.detector->spec().input_size));
        state.segmenter_input = vision::make_image_transform(
            w, h, static_cast<int>(models.segmenter->spec().input_size));
        state.grid_per_px = state.segmenter_input.box.scale * m /
                            static_cast<double>(models.segmenter->spec().input_size);
        state.tracker =
            vision::make_mask_tracker(tracker, m, w * h * state.grid_per_px * state.grid_per_px);
    }
    return cameras;
}

// The detections of every camera of a frame (grid units), one batched forward pass.
std::vector<std::vector<vision::Detection2D>> detect_frame(const nn::DetectorModel& detector,
                                                           const nn::HostTensor& batch,
                                                           const core::SequenceInfo& info,
                                                           const std::vector<CameraState>& cameras,
                                                           const vision::DetectionConfig& config,
                                                           Timings& timings) {
    const auto start = Clock::now();
    const std::vector<nn::RawDetections> raw = detector.detect(batch);
    timings.detector_s += seconds_since(start);
    std::vector<std::vector<vision::Detection2D>> out(cameras.size());
    for (std::size_t c = 0; c < cameras.size(); ++c) {
        const nn::RawDetections& r = raw[c];
        out[c] = vision::select_detections(
            r.boxes_xyxy, r.scores, r.label_scores, r.labels, cameras[c].detector_input.box.scale,
            info.cameras[c].model.width_px(), info.cameras[c].model.height_px(), config);
        for (vision::Detection2D& d : out[c])
            d.box = vision::scaled(d.box, cameras[c].grid_per_px);
        timings.detections += static_cast<double>(out[c].size());
    }
    return out;
}

void write_camera_frame(const std::filesystem::path& masks_out,
                        const core::CameraSensor& camera,
                        std::size_t frame,
                        const std::vector<vision::TrackMask>& tracks,
                        const std::vector<core::ClassId>& prompt_class,
                        int mask_size,
                        CameraState& state) {
    core::Image16& instance = state.instance;
    instance.width_px = camera.model.width_px();
    instance.height_px = camera.model.height_px();
    vision::render_instances(tracks, mask_size, state.grid_per_px, instance, state.best);
    core::Image8& semantic = state.semantic;
    semantic.width_px = instance.width_px;
    semantic.height_px = instance.height_px;
    semantic.channels = 1;
    semantic.pixels.resize(instance.pixels.size());
    std::vector<std::uint8_t> class_of_id(65536, 0);
    for (const vision::TrackMask& t : tracks)
        class_of_id[t.id] =
            static_cast<std::uint8_t>(prompt_class[static_cast<std::size_t>(t.prompt)]);
    for (std::size_t p = 0; p < instance.pixels.size(); ++p)
        semantic.pixels[p] = class_of_id[instance.pixels[p]];
    try {
        io::write_png16(io::instance_mask_path(masks_out, camera.name, frame), instance);
        io::write_image8(io::semantic_mask_path(masks_out, camera.name, frame), semantic);
    } catch (const std::filesystem::filesystem_error& error) {
        throw io::InputError(error.path1(), "cannot write: " + error.code().message());
    }
}

core::MaskTrackTable track_table(const std::vector<CameraState>& cameras,
                                 const std::vector<std::string>& prompts,
                                 const std::vector<core::ClassId>& prompt_class) {
    core::MaskTrackTable table;
    table.cameras.resize(cameras.size());
    for (std::size_t c = 0; c < cameras.size(); ++c) {
        for (const vision::TrackRecord& r : cameras[c].tracker->records()) {
            core::MaskTrack track;
            track.id = r.id;
            track.class_id = prompt_class[static_cast<std::size_t>(r.prompt)];
            track.prompt = prompts[static_cast<std::size_t>(r.prompt)];
            track.score = std::clamp(static_cast<double>(r.score), 0.0, 1.0);
            track.embedding = r.embedding;
            table.cameras[c].push_back(std::move(track));
        }
    }
    return table;
}

}  // namespace

void run_torch_vision(StageContext& context,
                      const TorchVisionConfig& config,
                      const std::vector<vision::Prompt>& prompts,
                      const std::filesystem::path& masks_out) {
    const core::SequenceInfo& info = context.sequence.info();
    const Models models = load_models(config);
    const nn::DetectorSpec& det = models.detector->spec();
    const nn::SegmenterSpec& seg = models.segmenter->spec();
    std::vector<core::ClassId> prompt_class;
    for (const std::string& text : det.prompts)
        prompt_class.push_back(class_of_detector_prompt(prompts, text, config.detector));
    std::vector<CameraState> cameras = camera_states(info, models, config.tracker);
    const auto nc = static_cast<std::int64_t>(cameras.size());
    nn::HostTensor det_batch{{nc, 3, det.input_size, det.input_size}, {}};
    nn::HostTensor seg_batch{{nc, 3, seg.input_size, seg.input_size}, {}};
    det_batch.values.resize(static_cast<std::size_t>(nc * 3 * det.input_size * det.input_size));
    seg_batch.values.resize(static_cast<std::size_t>(nc * 3 * seg.input_size * seg.input_size));
    const std::size_t det_plane = det_batch.values.size() / cameras.size();
    const std::size_t seg_plane = seg_batch.values.size() / cameras.size();
    Timings timings;
    ProgressBar progress("vision", info.frame_count * cameras.size(), context.show_progress);
    for (std::size_t f = 0; f < info.frame_count; ++f) {
        const bool detect = cameras.front().tracker->detects(f);
        auto start = Clock::now();
        // Each image decoded once, written into both models' batches (all cameras together).
        for_frames(cameras.size(), nullptr, [&](std::size_t c) {
            const core::Image8& image = cameras[c].image;
            context.sequence.read_image(f, c, cameras[c].image);
            const std::span<float> seg_out(seg_batch.values.data() + c * seg_plane, seg_plane);
            vision::fill_input(image, cameras[c].segmenter_input, seg_out, cameras[c].scratch);
            if (!detect) return;
            const std::span<float> det_out(det_batch.values.data() + c * det_plane, det_plane);
            vision::fill_input(image, cameras[c].detector_input, det_out, cameras[c].scratch);
        });
        timings.read_s += seconds_since(start);
        std::vector<std::vector<vision::Detection2D>> detections;
        if (detect)
            detections =
                detect_frame(*models.detector, det_batch, info, cameras, config.detection, timings);
        start = Clock::now();
        const std::vector<nn::ImageEmbedding> embeddings = [&] {
            try {
                return models.segmenter->encode(seg_batch);
            } catch (const nn::ModelError& error) {
                throw io::InputError(error.path(), error.problem());
            }
        }();
        timings.encoder_s += seconds_since(start);
        std::vector<std::vector<vision::TrackMask>> tracks(cameras.size());
        start = Clock::now();
        const double decoder_before = timings.decoder_s;
        for (std::size_t c = 0; c < cameras.size(); ++c) {
            CameraPrompter prompter(*models.segmenter, embeddings[c], timings.decoder_s);
            try {
                tracks[c] = cameras[c].tracker->step(prompter, detect ? &detections[c] : nullptr);
            } catch (const nn::ModelError& error) {
                throw io::InputError(error.path(), error.problem());
            }
        }
        timings.track_s += seconds_since(start) - (timings.decoder_s - decoder_before);
        start = Clock::now();
        for_frames(cameras.size(), &progress, [&](std::size_t c) {
            write_camera_frame(masks_out, info.cameras[c], f, tracks[c], prompt_class,
                               static_cast<int>(seg.mask_size), cameras[c]);
        });
        timings.write_s += seconds_since(start);
    }
    progress.finish();
    io::write_mask_tracks(masks_out / "vision_tracks.json", info,
                          track_table(cameras, det.prompts, prompt_class));
    context.counts["backend_torch"] = 1;
    context.counts["detections"] = timings.detections;
    context.counts["seconds_read"] = timings.read_s;
    context.counts["seconds_detector"] = timings.detector_s;
    context.counts["seconds_encoder"] = timings.encoder_s;
    context.counts["seconds_decoder"] = timings.decoder_s;
    context.counts["seconds_track"] = timings.track_s;
    context.counts["seconds_write"] = timings.write_s;
}

std::string file_stamp(const std::filesystem::path& path) {
    std::error_code error;
    const auto size = std::filesystem::file_size(path, error);
    if (error) return "";
    const auto time = std::filesystem::last_write_time(path, error);
    if (error) return "";
    return path.string() + ":" + std::to_string(size) + ":" +
           std::to_string(time.time_since_epoch().count());
}

}  // namespace zopp::pipeline
