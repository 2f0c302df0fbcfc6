// SPDX-License-Identifier: MIT
#include "zopp/occupancy/fusion.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

#include "zopp/core/box.hpp"
#include "zopp/core/taxonomy.hpp"
#include "zopp/parallel/parallel_for.hpp"

namespace zopp::occupancy::detail {
namespace {

using core::ClassId;

// kStaticOut, kObjectOut: a static or object point whose cell lies beyond the key range; it
// counts as both (as it always has: run.json's counts stay what they were) and is dropped.
enum class PointKind { kNone, kStatic, kObject, kDropped, kStaticOut, kObjectOut };

/// A frame's moving boxes, ready for point tests.
struct FrameBoxes {
    const std::vector<FrameBox>& boxes;
    std::vector<core::PointInBox> inside;
    std::vector<double> bottom_z;
};

FrameBoxes frame_boxes(const FusionFrame& frame) {
    FrameBoxes out{*frame.boxes, {}, {}};
    out.inside.reserve(out.boxes.size());
    for (const FrameBox& b : out.boxes) {
        out.inside.emplace_back(b.box, frame.box_margin_m);
        out.bottom_z.push_back(b.box.center.z() - 0.5 * b.box.size.z());
    }
    return out;
}

// The first moving box holding the point (ground points near the box's bottom stay ground), or
// boxes.size().
std::size_t owner_box(const FrameBoxes& boxes,
                      const Eigen::Vector3d& p,
                      ClassId cls,
                      double ground_clearance_m) {
    for (std::size_t b = 0; b < boxes.boxes.size(); ++b) {
        if (!boxes.inside[b](p)) continue;
        if (!core::is_thing(cls) && p.z() < boxes.bottom_z[b] + ground_clearance_m) continue;
        return b;
    }
    return boxes.boxes.size();
}

// The record of one point (its key stays kEmptyKey unless it is fused).
PointKind record_point(const FusionFrame& frame,
                       const FrameBoxes& boxes,
                       const Eigen::Vector3d& sensor,
                       const Eigen::Vector3d& p,
                       const core::PointLabel& label,
                       Record& r) {
    r.key = kEmptyKey;
    const Eigen::Vector3d to_sensor = sensor - p;
    const double range = to_sensor.norm();
    if (!(range > 1e-6)) return PointKind::kNone;
    const auto cls = static_cast<ClassId>(label.class_id < kClasses ? label.class_id : 0U);
    r.cls = static_cast<std::uint16_t>(cls);
    const std::size_t owner = owner_box(boxes, p, cls, frame.ground_clearance_m);
    Eigen::Vector3d q;
    Eigen::Vector3d u;
    std::uint32_t map = 0;
    PointKind kind = PointKind::kStatic;
    if (owner < boxes.boxes.size()) {
        const FrameBox& box = boxes.boxes[owner];
        q = box.T_box_vehicle * p;
        u = box.T_box_vehicle.rotation() * (to_sensor / range);
        map = box.map;
        kind = PointKind::kObject;
    } else {
        // A point labelled with a moving track that lies outside every moving box: the label or
        // the box is wrong; it joins neither the object nor the world.
        if (label.instance_id != 0 &&
            std::binary_search(frame.moving_ids.begin(), frame.moving_ids.end(), label.instance_id))
            return PointKind::kDropped;
        q = frame.T_world_vehicle.rotation() * p + frame.t_rel;
        u = frame.T_world_vehicle.rotation() * (to_sensor / range);
    }
    std::array<std::int64_t, 3> cell{};
    for (std::size_t axis = 0; axis < 3; ++axis)
        cell[axis] =
            static_cast<std::int64_t>(std::floor(q[static_cast<int>(axis)] / frame.cell_m));
    std::uint64_t key = 0;
    if (!pack_key(map, cell, key))
        return kind == PointKind::kObject ? PointKind::kObjectOut : PointKind::kStaticOut;
    r.key = key;
    if (map == 0)
        r.tile = tile_key(tile_index(cell_center(cell[0], frame.cell_m)),
                          tile_index(cell_center(cell[1], frame.cell_m)));
    for (std::size_t axis = 0; axis < 3; ++axis) {
        const auto a = static_cast<int>(axis);
        r.offset[axis] = static_cast<float>(q[a] - cell_center(cell[axis], frame.cell_m));
        r.view[axis] = static_cast<float>(u[a]);
    }
    r.shard = static_cast<std::uint16_t>(shard_of(key));
    return kind;
}

// Every point's record, in parallel; the counts of each kind.
PointCounts record_points(const FusionFrame& frame,
                          std::span<const core::LidarSensor> lidars,
                          std::span<const core::PointCloud> clouds,
                          std::span<const core::PointLabel> labels,
                          std::vector<Record>& records) {
    const FrameBoxes boxes = frame_boxes(frame);
    std::atomic<std::size_t> n_static{0};
    std::atomic<std::size_t> n_object{0};
    std::atomic<std::size_t> n_dropped{0};
    std::size_t base = 0;
    for (std::size_t l = 0; l < clouds.size(); ++l) {
        const core::PointCloud& cloud = clouds[l];
        const Eigen::Vector3d sensor = lidars[l].T_vehicle_lidar.translation();
        parallel::parallel_ranges(cloud.size(), 4096, [&](std::size_t begin, std::size_t end) {
            std::array<std::size_t, 6> local{};
            for (std::size_t i = begin; i < end; ++i) {
                const PointKind kind =
                    record_point(frame, boxes, sensor, cloud.xyz(i).cast<double>(),
                                 labels[base + i], records[base + i]);
                ++local[static_cast<std::size_t>(kind)];
            }
            auto count = [&](PointKind kind) { return local[static_cast<std::size_t>(kind)]; };
            const std::size_t out = count(PointKind::kStaticOut) + count(PointKind::kObjectOut);
            n_static += count(PointKind::kStatic) + count(PointKind::kStaticOut);
            n_object += count(PointKind::kObject) + count(PointKind::kObjectOut);
            n_dropped += count(PointKind::kDropped) + out;
        });
        base += cloud.size();
    }
    return {n_static, n_object, n_dropped};
}

}  // namespace

void accumulate(const Record& r, Accum& a) {
    for (std::size_t axis = 0; axis < 3; ++axis) {
        a.offset[axis] += r.offset[axis];
        a.view[axis] += r.view[axis];
    }
    const auto& o = r.offset;
    a.moment[0] += o[0] * o[0];
    a.moment[1] += o[0] * o[1];
    a.moment[2] += o[0] * o[2];
    a.moment[3] += o[1] * o[1];
    a.moment[4] += o[1] * o[2];
    a.moment[5] += o[2] * o[2];
    ++a.hits;
    std::uint16_t& vote = a.votes[r.cls];
    if (vote < std::numeric_limits<std::uint16_t>::max()) ++vote;
}

// Each shard applies its records in point order (bucketed by a counting sort first).
void apply_records(std::span<const Record> records, MapsToFuse maps, Fusion& fusion) {
    const auto fused = [maps](const Record& r) {
        return r.key != kEmptyKey && (maps == MapsToFuse::kAll || map_of(r.key) != 0);
    };
    std::array<std::size_t, kShards + 1> start{};
    for (const Record& r : records)
        if (fused(r)) ++start[r.shard + 1U];
    for (std::size_t k = 0; k < kShards; ++k)
        start[k + 1] += start[k];
    fusion.order.resize(start[kShards]);
    std::array<std::size_t, kShards> fill{};
    for (std::size_t i = 0; i < records.size(); ++i) {
        const Record& r = records[i];
        if (fused(r))
            fusion.order[start[r.shard] + fill[r.shard]++] = static_cast<std::uint32_t>(i);
    }
    parallel::parallel_for_all(kShards, [&](std::size_t shard) {
        CellTable& table = fusion.shards[shard];
        for (std::size_t k = start[shard]; k < start[shard + 1]; ++k) {
            const Record& r = records[fusion.order[k]];
            accumulate(r, table.at(r.key));
        }
    });
}

Surfel make_surfel(std::uint64_t key, const Accum& a, double cell_m) {
    Surfel surfel;
    const std::array<std::int64_t, 3> cell = unpack_cell(key);
    const float inv = 1.0F / static_cast<float>(a.hits);
    Eigen::Vector3f view(a.view[0], a.view[1], a.view[2]);
    const float norm = view.norm();
    surfel.outward = norm > 1e-6F ? Eigen::Vector3f(view / norm) : Eigen::Vector3f::Zero();
    for (std::size_t axis = 0; axis < 3; ++axis) {
        surfel.mean[static_cast<int>(axis)] =
            static_cast<float>(cell_center(cell[axis], cell_m)) + a.offset[axis] * inv;
    }
    surfel.hits = a.hits;
    const Eigen::Vector3f mean_offset(a.offset[0] * inv, a.offset[1] * inv, a.offset[2] * inv);
    Eigen::Matrix3f second;
    second << a.moment[0], a.moment[1], a.moment[2], a.moment[1], a.moment[3], a.moment[4],
        a.moment[2], a.moment[4], a.moment[5];
    surfel.covariance = second * inv - mean_offset * mean_offset.transpose();
    for (std::size_t c = 1; c < kClasses; ++c) {  // ties go to the lower class id
        if (a.votes[c] > surfel.votes) {
            surfel.votes = a.votes[c];
            surfel.cls = static_cast<std::uint8_t>(c);
        }
    }
    return surfel;
}

std::uint64_t surfel_tile(const Surfel& surfel) {
    return tile_key(tile_index(surfel.mean.x()), tile_index(surfel.mean.y()));
}

namespace {

struct WorldEntry {
    std::uint64_t tile = 0;
    std::uint64_t key = 0;
    Surfel surfel;
};

// The world's surfels in a canonical order (the shards' insertion order is deterministic too,
// but this one does not even depend on the shard count), grouped in tiles.
WorldSurfels group_in_tiles(std::vector<WorldEntry>& entries) {
    std::sort(entries.begin(), entries.end(), [](const WorldEntry& a, const WorldEntry& b) {
        return a.tile != b.tile ? a.tile < b.tile : a.key < b.key;
    });
    WorldSurfels out;
    out.surfels.reserve(entries.size());
    for (std::size_t i = 0; i < entries.size(); ++i) {
        if (i == 0 || entries[i].tile != entries[i - 1].tile) {
            const std::uint64_t t = entries[i].tile;
            out.tiles.push_back(
                {static_cast<std::int64_t>(t >> 32) - (std::int64_t{1} << 31),
                 static_cast<std::int64_t>(t & 0xffffffffU) - (std::int64_t{1} << 31), i, i});
        }
        out.surfels.push_back(entries[i].surfel);
        out.tiles.back().end = i + 1;
    }
    return out;
}

}  // namespace

PointCounts record_frame(const FusionFrame& frame,
                         std::span<const core::LidarSensor> lidars,
                         std::span<const core::PointCloud> clouds,
                         std::span<const core::PointLabel> labels,
                         std::vector<Record>& records) {
    records.resize(labels.size());
    return record_points(frame, lidars, clouds, labels, records);
}

PointCounts fuse_frame(const FusionFrame& frame,
                       std::span<const core::LidarSensor> lidars,
                       std::span<const core::PointCloud> clouds,
                       std::span<const core::PointLabel> labels,
                       Fusion& fusion) {
    const PointCounts counts = record_frame(frame, lidars, clouds, labels, fusion.records);
    apply_records(fusion.records, MapsToFuse::kAll, fusion);
    return counts;
}

std::vector<std::span<const Surfel>> tile_spans(const WorldSurfels& world, const TileRect& rect) {
    const std::vector<Tile>& tiles = world.tiles;
    std::vector<std::span<const Surfel>> out;
    for (std::int64_t tx = rect.x0; tx <= rect.x1; ++tx) {
        auto it =
            std::lower_bound(tiles.begin(), tiles.end(), std::pair{tx, rect.y0},
                             [](const Tile& t, const std::pair<std::int64_t, std::int64_t>& k) {
                                 return t.x != k.first ? t.x < k.first : t.y < k.second;
                             });
        for (; it != tiles.end() && it->x == tx && it->y <= rect.y1; ++it)
            out.emplace_back(world.surfels.data() + it->begin, it->end - it->begin);
    }
    return out;
}

WorldSurfels finalize_fusion(Fusion& fusion, std::vector<MovingTrack>& moving, double cell_m) {
    fusion.records = std::vector<Record>();  // frees it (`= {}` would not)
    std::vector<WorldEntry> world_entries;
    std::vector<std::vector<std::pair<std::uint64_t, Surfel>>> track_entries(moving.size());
    for (CellTable& table : fusion.shards) {
        for (std::size_t i = 0; i < table.size(); ++i) {
            const std::uint64_t key = table.key(i);
            const std::uint32_t map = map_of(key);
            const Surfel surfel = make_surfel(key, table.data(i), cell_m);
            if (map == 0) {
                world_entries.push_back({surfel_tile(surfel), key, surfel});
            } else {
                track_entries[map - 1].emplace_back(key, surfel);
            }
        }
        table.clear();
    }
    for (std::size_t m = 0; m < moving.size(); ++m) {
        auto& entries = track_entries[m];
        std::sort(entries.begin(), entries.end(),
                  [](const auto& a, const auto& b) { return a.first < b.first; });
        for (const auto& [key, surfel] : entries)
            moving[m].surfels.push_back(surfel);
    }
    return group_in_tiles(world_entries);
}

}  // namespace zopp::occupancy::detail
