// SPDX-License-Identifier: MIT
#include "zopp/lift/lift.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

#include "zopp/lift/lift_cameras.hpp"
#include "zopp/lift/lift_instances.hpp"
#include "zopp/lift/lift_workspace.hpp"

namespace zopp::lift {
namespace {

// The labels and the counts from the combined and filtered per-point state.
void write_labels(std::size_t n, LiftResult& result, LiftWorkspace::Buffers& ws) {
    LiftCounts& counts = result.counts;
    ws.has_points.assign(ws.instance_ids.size(), 0U);
    for (std::size_t i = 0; i < n; ++i) {
        counts.in_view += ws.seen[i];
        counts.parallax_removed += ws.parallax_removed[i];
        core::PointLabel& label = result.labels[i];
        if (ws.instance[i] != kNone && ws.dbscan_removed[i] == 0) {
            label.class_id = ws.instance_class[i];
            label.instance_id = ws.instance_ids[static_cast<std::size_t>(ws.instance[i])];
            ws.has_points[static_cast<std::size_t>(ws.instance[i])] = 1;
            ++counts.thing_points;
        } else {
            counts.dbscan_removed += ws.dbscan_removed[i] == 1 ? 1U : 0U;
            counts.size_removed += ws.dbscan_removed[i] == 2 ? 1U : 0U;
            counts.behind_removed += ws.dbscan_removed[i] == 3 ? 1U : 0U;
            label.class_id = ws.stuff_class[i];
        }
        counts.labeled += label.class_id != 0 ? 1 : 0;
    }
    for (const std::uint8_t h : ws.has_points)
        counts.instances += h;
}

}  // namespace

void lift_points(std::span<const core::PointXYZI> points,
                 std::span<const LiftCamera> cameras,
                 const LiftConfig& config,
                 LiftResult& result,
                 LiftWorkspace& workspace) {
    LiftWorkspace::Buffers& ws = workspace.buffers();
    const std::size_t n = points.size();
    if (n > std::numeric_limits<std::uint32_t>::max()) {
        throw std::invalid_argument("lift: too many points in one frame");
    }
    for (const LiftCamera& camera : cameras) {
        const auto pixels = static_cast<std::size_t>(camera.sensor->model.width_px()) *
                            static_cast<std::size_t>(camera.sensor->model.height_px());
        if (camera.instance.size() != pixels ||
            (!camera.semantic.empty() && camera.semantic.size() != pixels)) {
            throw std::invalid_argument("lift: masks of camera " + camera.sensor->name +
                                        " do not match its calibrated size");
        }
    }
    LiftCounts& counts = result.counts;
    counts = {};
    counts.points = n;
    result.labels.assign(n, core::PointLabel{});

    // Points with NaN or infinite values take no part (and stay unlabeled).
    ws.skip.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        const bool finite = core::first_non_finite(points.subspan(i, 1)) == 1;
        ws.skip[i] = finite ? 0 : 1;
        counts.non_finite += finite ? 0 : 1;
    }

    // Dense instance indices: the global ids of every camera's tracks, sorted.
    ws.instance_ids.clear();
    for (const LiftCamera& camera : cameras)
        for (const core::MaskTrack& track : camera.tracks)
            if (track.global_id != 0) ws.instance_ids.push_back(track.global_id);
    std::sort(ws.instance_ids.begin(), ws.instance_ids.end());
    ws.instance_ids.erase(std::unique(ws.instance_ids.begin(), ws.instance_ids.end()),
                          ws.instance_ids.end());

    label_cameras(points, cameras, config, ws);
    combine_cameras(n, cameras, counts, ws);
    filter_instances(points, cameras, config, counts, ws);
    write_labels(n, result, ws);
}

}  // namespace zopp::lift
