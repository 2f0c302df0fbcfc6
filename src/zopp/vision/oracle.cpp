// SPDX-License-Identifier: MIT
// CameraOracle and emulate_camera: the oracle's steps (oracle_track, oracle_render,
// oracle_table) run in order, per frame in parallel where a step allows it.
#include "zopp/vision/oracle.hpp"

#include <stdexcept>

#include <tbb/parallel_for.h>

#include "zopp/vision/oracle_impl.hpp"

namespace zopp::vision {

CameraOracle::CameraOracle(const OracleConfig& config,
                           std::size_t camera_index,
                           std::size_t frames,
                           std::vector<std::pair<std::uint32_t, core::ClassId>> classes)
    : impl_(std::make_unique<Impl>()) {
    Impl& m = *impl_;
    m.config = config;
    m.seed = config.seed;
    m.cam = camera_index;
    m.classes = std::move(classes);
    m.prompt_of.fill(-1);
    for (std::size_t i = 0; i < config.prompts.size(); ++i) {
        const auto c = static_cast<std::size_t>(config.prompts[i].class_id);
        if (m.prompt_of[c] < 0) m.prompt_of[c] = static_cast<int>(i);
    }
    m.stats.resize(frames);
    m.sizes.assign(frames, {-1, -1});
}

CameraOracle::~CameraOracle() = default;

void CameraOracle::observe(std::size_t frame, const core::Image16& instance) {
    if (frame >= impl_->stats.size())
        throw std::invalid_argument("emulate_camera: frame beyond the sequence");
    impl_->stats[frame] = oracle_detail::frame_stats(instance);
    impl_->sizes[frame] = {instance.width_px, instance.height_px};
}

void CameraOracle::track() {
    Impl& m = *impl_;
    if (!m.sizes.empty()) {
        m.width = m.sizes[0][0];
        m.height = m.sizes[0][1];
    }
    for (const std::array<int, 2>& size : m.sizes)
        if (size[0] != m.width || size[1] != m.height)
            throw std::invalid_argument("emulate_camera: frames differ in size");
    m.track();
    m.tracked = true;
}

void CameraOracle::render(std::size_t frame,
                          const core::Image16& instance,
                          const core::Image8* semantic,
                          core::Image16& out_instance,
                          core::Image8& out_semantic) const {
    const Impl& m = *impl_;
    if (!m.tracked) throw std::logic_error("CameraOracle::render before track");
    const bool bad_semantic = semantic != nullptr && !semantic->empty() &&
                              (semantic->width_px != m.width || semantic->height_px != m.height);
    if (instance.width_px != m.width || instance.height_px != m.height || bad_semantic)
        throw std::invalid_argument("emulate_camera: frames differ in size");
    const core::Image8* gt_sem = semantic != nullptr && !semantic->empty() ? semantic : nullptr;
    m.render(frame, instance, gt_sem, out_instance, gt_sem ? &out_semantic : nullptr);
}

CameraOracle::Table CameraOracle::table() const {
    Table t;
    t.id_switches = impl_->id_switches;
    t.tracks = impl_->table(t.confused_tracks);
    return t;
}

CameraOracleResult emulate_camera(const OracleConfig& config,
                                  std::size_t camera_index,
                                  const CameraTruth& truth) {
    const std::size_t n = truth.instance.size();
    CameraOracleResult result;
    result.instance.resize(n);
    result.semantic.resize(n);
    if (n == 0) return result;
    CameraOracle oracle(config, camera_index, n, truth.classes);
    // 1. What each frame shows (parallel, one result per frame).
    tbb::parallel_for(std::size_t{0}, n,
                      [&](std::size_t f) { oracle.observe(f, truth.instance[f]); });
    for (std::size_t f = 0; f < n && f < truth.semantic.size(); ++f) {
        const core::Image8& sem = truth.semantic[f];
        if (!sem.empty() && (sem.width_px != truth.instance[0].width_px ||
                             sem.height_px != truth.instance[0].height_px))
            throw std::invalid_argument("emulate_camera: frames differ in size");
    }
    oracle.track();
    tbb::parallel_for(std::size_t{0}, n, [&](std::size_t f) {
        const core::Image8* sem = f < truth.semantic.size() ? &truth.semantic[f] : nullptr;
        oracle.render(f, truth.instance[f], sem, result.instance[f], result.semantic[f]);
    });
    CameraOracle::Table table = oracle.table();
    result.tracks = std::move(table.tracks);
    result.id_switches = table.id_switches;
    result.confused_tracks = table.confused_tracks;
    return result;
}

}  // namespace zopp::vision
