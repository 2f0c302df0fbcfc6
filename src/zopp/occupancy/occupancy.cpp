// SPDX-License-Identifier: MIT
#include "zopp/occupancy/occupancy.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_group.h>

#include "zopp/core/box.hpp"
#include "zopp/core/grid_trace.hpp"

namespace zopp::occupancy {
namespace {

using core::ClassId;
constexpr std::size_t kClasses = core::kNumClasses;
// The fused scene is split into a fixed number of shards by key hash: frames are integrated with
// one task per shard, each applying its own points in point order, so the sums (floating point
// included) do not depend on the thread count.
constexpr std::size_t kShards = 16;
constexpr std::uint64_t kEmptyKey = ~std::uint64_t{0};
constexpr double kTileM = 8.0;  // world surfels are grouped in 8 m x 8 m tiles for decoding

template <typename Body>
void parallel_for_all(std::size_t n, const Body& body) {
    // Isolated: a cancelled enclosing loop must not leave this one half done.
    tbb::task_group_context context(tbb::task_group_context::isolated);
    tbb::parallel_for(std::size_t{0}, n, body, context);
}

template <typename Body>
void parallel_ranges(std::size_t n, std::size_t grain, const Body& body) {
    tbb::task_group_context context(tbb::task_group_context::isolated);
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, n, grain),
        [&](const tbb::blocked_range<std::size_t>& r) { body(r.begin(), r.end()); }, context);
}

std::uint64_t mix(std::uint64_t x) {  // SplitMix64's finalizer
    x ^= x >> 30;
    x *= 0xbf58476d1ce4e5b9ULL;
    x ^= x >> 27;
    x *= 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
}

/// What one cell of the fused scene accumulates.
struct Accum {
    std::array<float, 3> offset{};  ///< sum of (point - cell centre)
    std::array<float, 3> view{};    ///< sum of unit vectors from the point to its sensor
    std::array<float, 6> moment{};  ///< sum of offset offset^T (xx, xy, xz, yy, yz, zz)
    std::uint32_t hits = 0;
    std::array<std::uint16_t, kClasses> votes{};  ///< saturating
};

/// Open addressing (linear probing) from a packed cell key to an Accum.
class CellTable {
  public:
    CellTable() { rehash(1024); }

    Accum& at(std::uint64_t key) {
        if ((data_.size() + 1) * 10 > keys_.size() * 7) rehash(keys_.size() * 2);
        std::size_t i = mix(key) & mask_;
        while (keys_[i] != kEmptyKey) {
            if (keys_[i] == key) return data_[slots_[i]];
            i = (i + 1) & mask_;
        }
        keys_[i] = key;
        slots_[i] = static_cast<std::uint32_t>(data_.size());
        data_.emplace_back();
        cell_keys_.push_back(key);
        return data_.back();
    }

    [[nodiscard]] std::size_t size() const { return data_.size(); }
    [[nodiscard]] std::uint64_t key(std::size_t i) const { return cell_keys_[i]; }
    [[nodiscard]] const Accum& data(std::size_t i) const { return data_[i]; }

    void clear() {
        *this = CellTable();
        keys_.shrink_to_fit();
    }

  private:
    void rehash(std::size_t capacity) {
        keys_.assign(capacity, kEmptyKey);
        slots_.assign(capacity, 0);
        mask_ = capacity - 1;
        for (std::size_t s = 0; s < cell_keys_.size(); ++s) {
            std::size_t i = mix(cell_keys_[s]) & mask_;
            while (keys_[i] != kEmptyKey)
                i = (i + 1) & mask_;
            keys_[i] = cell_keys_[s];
            slots_[i] = static_cast<std::uint32_t>(s);
        }
    }

    std::vector<std::uint64_t> keys_;
    std::vector<std::uint32_t> slots_;
    std::vector<std::uint64_t> cell_keys_;
    std::vector<Accum> data_;
    std::size_t mask_ = 0;
};

// Cell keys: 16 bits of map (0 = the static world, k = the k-th moving track) and 16 bits per
// axis of the cell index, offset by 2^15 (+-6.5 km at 0.2 m around the first pose).
constexpr std::int64_t kAxisOffset = 32768;

bool pack_key(std::uint32_t map, const std::array<std::int64_t, 3>& cell, std::uint64_t& key) {
    key = static_cast<std::uint64_t>(map) << 48;
    for (std::size_t axis = 0; axis < 3; ++axis) {
        const std::int64_t c = cell[axis] + kAxisOffset;
        if (c < 0 || c > 65535) return false;
        key |= static_cast<std::uint64_t>(c) << (32 - 16 * axis);
    }
    return true;
}

std::array<std::int64_t, 3> unpack_cell(std::uint64_t key) {
    std::array<std::int64_t, 3> cell{};
    for (std::size_t axis = 0; axis < 3; ++axis) {
        cell[axis] = static_cast<std::int64_t>((key >> (32 - 16 * axis)) & 0xffffU) - kAxisOffset;
    }
    return cell;
}

/// A finished cell: where its surface is, which side is outside, how sure, which class.
struct Surfel {
    Eigen::Vector3f mean;     ///< world frame (relative to the origin) or box frame
    Eigen::Vector3f outward;  ///< unit mean direction to the sensors
    Eigen::Matrix3f covariance = Eigen::Matrix3f::Zero();  ///< of the points about the mean
    std::uint32_t hits = 0;
    std::uint32_t votes = 0;  ///< votes of cls
    std::uint8_t cls = 0;     ///< the labelled class with most votes; 0 = none labelled
};

/// One integrated point, computed in parallel, applied by its shard.
struct Record {
    std::uint64_t key = kEmptyKey;
    std::array<float, 3> offset{};
    std::array<float, 3> view{};
    std::uint16_t cls = 0;
    std::uint16_t shard = 0;
};

/// A moving track's box in one frame.
struct FrameBox {
    std::uint32_t map = 0;  ///< 1-based index into the moving tracks
    core::Box3 box;
    core::SE3 T_box_vehicle;
    Eigen::Vector2d velocity_world_mps = Eigen::Vector2d::Zero();
};

struct MovingTrack {
    ClassId cls = ClassId::kUnlabeled;
    std::vector<Surfel> surfels;
};

/// Per decoded voxel: a candidate surfel placed in the frame.
struct Candidate {
    Eigen::Vector3f mean;
    Eigen::Vector3f outward;
    Eigen::Matrix3f covariance;
    std::uint32_t hits = 0;
    std::uint32_t votes = 0;
    std::int32_t next = -1;
    std::uint32_t voxel = 0;
    std::uint32_t box = 0;  ///< 0 = static, else 1 + index into the frame's boxes
    std::uint8_t cls = 0;
    bool valid = false;
};

double cell_center(std::int64_t cell, double size) {
    return (static_cast<double>(cell) + 0.5) * size;
}

}  // namespace

bool is_ground_class(ClassId id) {
    switch (id) {
        case ClassId::kCurb:
        case ClassId::kRoad:
        case ClassId::kLaneMarker:
        case ClassId::kOtherGround:
        case ClassId::kWalkable:
        case ClassId::kSidewalk:
            return true;
        default:
            return false;
    }
}

bool is_thin_class(ClassId id) {
    switch (id) {
        case ClassId::kPole:
        case ClassId::kSign:
        case ClassId::kTrafficLight:
        case ClassId::kConstructionCone:
        case ClassId::kBarrier:
        case ClassId::kBicycle:
        case ClassId::kMotorcycle:
        case ClassId::kPedestrian:
        case ClassId::kBicyclist:
        case ClassId::kMotorcyclist:
        case ClassId::kTreeTrunk:
            return true;
        default:
            return false;
    }
}

core::GridSpec grid_spec(const OccupancyConfig& config) {
    core::GridSpec spec;
    spec.min_m = {config.min_x_m, config.min_y_m, config.min_z_m};
    spec.max_m = {config.max_x_m, config.max_y_m, config.max_z_m};
    spec.voxel_m = config.voxel_m;
    return spec;
}

double decode_memory_bytes(const core::GridSpec& spec) {
    const std::array<std::size_t, 3> n = spec.dims();
    const double voxels =
        static_cast<double>(n[0]) * static_cast<double>(n[1]) * static_cast<double>(n[2]);
    // The grid (semantics, two masks, two flow floats) plus the decoder's arrays (candidate
    // head, carving counts, ray ends, fill marks, means) and the npz encoder's copy.
    constexpr double kGridBytes = 3.0 + 8.0;
    constexpr double kWorkBytes = 4.0 + 4.0 + 1.0 + 4.0 + 1.0 + 12.0 + 1.0;
    return voxels * (2.0 * kGridBytes + kWorkBytes);
}

void validate(const OccupancyConfig& c) {
    auto require = [](bool ok, const std::string& what) {
        if (!ok) throw std::invalid_argument(what);
    };
    require(std::isfinite(c.voxel_m) && c.voxel_m > 0.0, "voxel_m: must be positive");
    require(std::isfinite(c.world_voxel_m) && c.world_voxel_m > 0.0,
            "world_voxel_m: must be positive");
    const std::array<std::pair<double, double>, 3> extent{
        {{c.min_x_m, c.max_x_m}, {c.min_y_m, c.max_y_m}, {c.min_z_m, c.max_z_m}}};
    const std::array<const char*, 3> names{"x", "y", "z"};
    for (std::size_t axis = 0; axis < 3; ++axis) {
        require(std::isfinite(extent[axis].first) && std::isfinite(extent[axis].second) &&
                    extent[axis].second - extent[axis].first >= c.voxel_m,
                std::string("min_") + names[axis] + "_m, max_" + names[axis] +
                    "_m: the extent must hold at least one voxel");
    }
    require(c.min_hits >= 1, "min_hits: must be at least 1");
    require(c.min_class_votes >= 1, "min_class_votes: must be at least 1");
    require(c.box_margin_m >= 0.0 && c.ground_clearance_m >= 0.0,
            "box_margin_m, ground_clearance_m: must not be negative");
    require(c.carve_min_passes >= 0, "carve_min_passes: must not be negative");
    require(c.camera_ray_stride_px >= 1, "camera_ray_stride_px: must be at least 1");
    require(c.max_camera_rays >= 1, "max_camera_rays: must be at least 1");
    const core::GridSpec spec = grid_spec(c);
    const std::array<std::size_t, 3> n = spec.dims();
    const double voxels =
        static_cast<double>(n[0]) * static_cast<double>(n[1]) * static_cast<double>(n[2]);
    const double mb = decode_memory_bytes(spec) / (1024.0 * 1024.0);
    if (mb > c.max_memory_mb) {
        throw std::invalid_argument("max_memory_mb: the grid of " + std::to_string(n[0]) + " x " +
                                    std::to_string(n[1]) + " x " + std::to_string(n[2]) +
                                    " voxels needs about " + std::to_string(static_cast<long>(mb)) +
                                    " MB per frame, over the limit of " +
                                    std::to_string(static_cast<long>(c.max_memory_mb)) +
                                    " MB: use a larger voxel_m or a smaller extent");
    }
    // Linear voxel indices are 32-bit in the decoder.
    require(voxels < 4.0e9, "voxel_m: the grid has more than 2^32 voxels");
}

struct SceneReconstruction::Impl {
    OccupancyConfig config;
    core::GridSpec spec;
    std::array<std::size_t, 3> dims{};
    core::SequenceInfo info;
    std::vector<core::FramePose> poses;
    Eigen::Vector3d origin = Eigen::Vector3d::Zero();  ///< world cells are relative to this
    std::vector<std::vector<FrameBox>> boxes_by_frame;
    /// Boxes of vehicle tracks (moving or not) per frame, whose hidden inside is filled.
    struct FillBox {
        core::Box3 box;
        std::uint8_t cls = 0;
        std::int32_t moving_box = -1;  ///< index into boxes_by_frame[frame], for the flow
    };
    std::vector<std::vector<FillBox>> fill_boxes_by_frame;
    std::vector<MovingTrack> moving;        ///< index map - 1
    std::vector<std::uint32_t> moving_ids;  ///< sorted track ids of the moving tracks

    // Fusion.
    std::array<CellTable, kShards> shards;
    std::vector<Record> records;
    std::vector<std::uint32_t> order;  ///< records grouped by shard, in point order
    ReconstructionStats stats;
    bool finalized = false;

    // Decoding.
    std::vector<Surfel> world;  ///< sorted by tile, then cell
    struct Tile {
        std::int64_t x = 0;
        std::int64_t y = 0;
        std::size_t begin = 0;
        std::size_t end = 0;
    };
    std::vector<Tile> tiles;  ///< sorted by (x, y)
    struct CameraRays {
        Eigen::Vector3d origin;
        std::vector<Eigen::Vector3d> directions;  ///< vehicle frame, unit
    };
    std::vector<CameraRays> cameras;
    /// The decoder's per-voxel arrays, kept between frames (no page faults, no allocation in the
    /// loops); decode() is therefore not to be called from two threads at once.
    struct Workspace {
        std::vector<Candidate> candidates;
        std::vector<std::int32_t> head;
        std::vector<Eigen::Vector3f> static_mean;
        std::vector<std::uint8_t> has_static;
        std::vector<std::uint32_t> passes;
        std::vector<std::uint8_t> ends;
        std::vector<std::uint8_t> crossed;
        std::vector<std::int32_t> behind;
        std::vector<std::uint8_t> behind_cls;
        std::vector<std::uint32_t> behind_box;
        std::vector<std::uint8_t> ground;
    };
    mutable Workspace work;

    void integrate(std::size_t frame,
                   std::span<const core::PointCloud> clouds,
                   std::span<const core::PointLabel> labels);
    void finalize();
    core::OccupancyGrid decode(std::size_t frame, std::span<const core::PointCloud> clouds) const;
};

SceneReconstruction::SceneReconstruction(const OccupancyConfig& config,
                                         const core::SequenceInfo& info,
                                         const std::vector<core::FramePose>& poses,
                                         const std::vector<core::Track>& tracks)
    : impl_(std::make_unique<Impl>()) {
    validate(config);
    Impl& s = *impl_;
    s.config = config;
    s.spec = grid_spec(config);
    s.dims = s.spec.dims();
    s.info = info;
    s.poses = poses;
    if (!poses.empty()) s.origin = poses.front().T_world_vehicle.translation();
    s.boxes_by_frame.resize(poses.size());
    s.fill_boxes_by_frame.resize(poses.size());
    for (const core::Track& track : tracks) {
        const bool vehicle = core::detection_group(track.class_id) == "vehicle";
        if (!vehicle) continue;
        for (const core::TrackBox& b : track.boxes) {
            if (b.frame >= poses.size()) continue;  // reported below for moving tracks
            std::int32_t moving_box = -1;
            s.fill_boxes_by_frame[b.frame].push_back(
                {b.box, static_cast<std::uint8_t>(track.class_id), moving_box});
        }
    }

    // Moving tracks: their boxes per frame and their velocity over the ground (central
    // differences of the world-frame box centres; one-sided at the ends of the track).
    for (const core::Track& track : tracks) {
        if (track.motion != core::MotionState::kDynamic || track.boxes.empty()) continue;
        if (s.moving.size() >= 65535) throw std::invalid_argument("more than 65535 moving tracks");
        s.moving.push_back({track.class_id, {}});
        s.moving_ids.push_back(track.id);
        const auto map = static_cast<std::uint32_t>(s.moving.size());
        std::vector<Eigen::Vector3d> centers_world;
        std::vector<double> times;
        for (const core::TrackBox& b : track.boxes) {
            if (b.frame >= poses.size())
                throw std::invalid_argument("track " + std::to_string(track.id) +
                                            ": box of frame " + std::to_string(b.frame) +
                                            " beyond the sequence");
            centers_world.push_back(poses[b.frame].T_world_vehicle * b.box.center);
            times.push_back(poses[b.frame].timestamp_s);
        }
        const std::size_t n = track.boxes.size();
        for (std::size_t k = 0; k < n; ++k) {
            const core::TrackBox& b = track.boxes[k];
            const std::size_t lo = k > 0 ? k - 1 : k;
            const std::size_t hi = k + 1 < n ? k + 1 : k;
            Eigen::Vector2d velocity = Eigen::Vector2d::Zero();
            const double dt = times[hi] - times[lo];
            if (hi != lo && dt > 0.0)
                velocity = (centers_world[hi] - centers_world[lo]).head<2>() / dt;
            s.boxes_by_frame[b.frame].push_back({map, b.box, b.box.pose().inverse(), velocity});
            for (Impl::FillBox& fill : s.fill_boxes_by_frame[b.frame]) {
                if (fill.moving_box < 0 && fill.box.center == b.box.center &&
                    fill.box.heading_rad == b.box.heading_rad)
                    fill.moving_box =
                        static_cast<std::int32_t>(s.boxes_by_frame[b.frame].size() - 1);
            }
        }
    }
    s.stats.dynamic_tracks = s.moving.size();
    std::sort(s.moving_ids.begin(), s.moving_ids.end());

    // Camera rays: every stride-th pixel centre (the truth's sampling), unprojected once.
    for (const core::CameraSensor& camera : info.cameras) {
        Impl::CameraRays rays;
        rays.origin = camera.T_vehicle_camera.translation();
        const int w = camera.model.width_px();
        const int h = camera.model.height_px();
        int stride = config.camera_ray_stride_px;
        while (static_cast<long>(w / stride) * static_cast<long>(h / stride) >
               config.max_camera_rays)
            ++stride;
        for (int v = stride / 2; v < h; v += stride) {
            for (int u = stride / 2; u < w; u += stride) {
                const Eigen::Vector3d d = camera.model.unproject(
                    Eigen::Vector2d(static_cast<double>(u), static_cast<double>(v)), 1.0);
                rays.directions.push_back((camera.T_vehicle_camera.rotation() * d).normalized());
            }
        }
        s.cameras.push_back(std::move(rays));
    }
}

SceneReconstruction::~SceneReconstruction() = default;

void SceneReconstruction::integrate(std::size_t frame,
                                    std::span<const core::PointCloud> clouds,
                                    std::span<const core::PointLabel> labels) {
    impl_->integrate(frame, clouds, labels);
}

void SceneReconstruction::finalize() {
    impl_->finalize();
}

core::OccupancyGrid SceneReconstruction::decode(std::size_t frame,
                                                std::span<const core::PointCloud> clouds) const {
    return impl_->decode(frame, clouds);
}

const ReconstructionStats& SceneReconstruction::stats() const {
    return impl_->stats;
}

void SceneReconstruction::Impl::integrate(std::size_t frame,
                                          std::span<const core::PointCloud> clouds,
                                          std::span<const core::PointLabel> labels) {
    if (finalized) throw std::logic_error("integrate after finalize");
    if (frame >= poses.size())
        throw std::invalid_argument("frame " + std::to_string(frame) + " beyond the sequence");
    if (clouds.size() != info.lidars.size())
        throw std::invalid_argument("expected " + std::to_string(info.lidars.size()) +
                                    " LiDAR clouds, got " + std::to_string(clouds.size()));
    std::size_t total = 0;
    for (const core::PointCloud& cloud : clouds)
        total += cloud.size();
    if (labels.size() != total)
        throw std::invalid_argument(std::to_string(labels.size()) + " labels for " +
                                    std::to_string(total) + " points");

    const core::SE3& T_world_vehicle = poses[frame].T_world_vehicle;
    const Eigen::Matrix3d& R_world_vehicle = T_world_vehicle.rotation();
    const Eigen::Vector3d t_rel = T_world_vehicle.translation() - origin;
    const std::vector<FrameBox>& boxes = boxes_by_frame[frame];
    std::vector<core::PointInBox> inside;
    std::vector<double> bottom_z;
    inside.reserve(boxes.size());
    for (const FrameBox& b : boxes) {
        inside.emplace_back(b.box, config.box_margin_m);
        bottom_z.push_back(b.box.center.z() - 0.5 * b.box.size.z());
    }
    records.resize(total);
    const double cell_m = config.world_voxel_m;
    std::atomic<std::size_t> n_static{0};
    std::atomic<std::size_t> n_object{0};
    std::atomic<std::size_t> n_dropped{0};

    std::size_t base = 0;
    for (std::size_t l = 0; l < clouds.size(); ++l) {
        const core::PointCloud& cloud = clouds[l];
        const Eigen::Vector3d sensor = info.lidars[l].T_vehicle_lidar.translation();
        parallel_ranges(cloud.size(), 4096, [&](std::size_t begin, std::size_t end) {
            std::size_t local_static = 0;
            std::size_t local_object = 0;
            std::size_t local_dropped = 0;
            for (std::size_t i = begin; i < end; ++i) {
                Record& r = records[base + i];
                r.key = kEmptyKey;
                const core::PointLabel& label = labels[base + i];
                const Eigen::Vector3d p = cloud.xyz(i).cast<double>();
                const Eigen::Vector3d to_sensor = sensor - p;
                const double range = to_sensor.norm();
                if (!(range > 1e-6)) continue;
                const auto cls =
                    static_cast<ClassId>(label.class_id < kClasses ? label.class_id : 0U);
                r.cls = static_cast<std::uint16_t>(cls);
                // Moving object? The first moving box holding the point (ground points near
                // the box's bottom stay ground).
                std::size_t owner = boxes.size();
                for (std::size_t b = 0; b < boxes.size(); ++b) {
                    if (!inside[b](p)) continue;
                    if (!core::is_thing(cls) && p.z() < bottom_z[b] + config.ground_clearance_m)
                        continue;
                    owner = b;
                    break;
                }
                Eigen::Vector3d q;
                Eigen::Vector3d u;
                std::uint32_t map = 0;
                if (owner < boxes.size()) {
                    q = boxes[owner].T_box_vehicle * p;
                    u = boxes[owner].T_box_vehicle.rotation() * (to_sensor / range);
                    map = boxes[owner].map;
                    ++local_object;
                } else {
                    // A point labelled with a moving track that lies outside every moving box:
                    // the label or the box is wrong; it joins neither the object nor the world.
                    if (label.instance_id != 0 &&
                        std::binary_search(moving_ids.begin(), moving_ids.end(),
                                           label.instance_id)) {
                        ++local_dropped;
                        continue;
                    }
                    q = R_world_vehicle * p + t_rel;
                    u = R_world_vehicle * (to_sensor / range);
                    ++local_static;
                }
                std::array<std::int64_t, 3> cell{};
                for (std::size_t axis = 0; axis < 3; ++axis)
                    cell[axis] =
                        static_cast<std::int64_t>(std::floor(q[static_cast<int>(axis)] / cell_m));
                std::uint64_t key = 0;
                if (!pack_key(map, cell, key)) {
                    ++local_dropped;
                    continue;
                }
                r.key = key;
                for (std::size_t axis = 0; axis < 3; ++axis) {
                    const auto a = static_cast<int>(axis);
                    r.offset[axis] = static_cast<float>(q[a] - cell_center(cell[axis], cell_m));
                    r.view[axis] = static_cast<float>(u[a]);
                }
                r.shard = static_cast<std::uint16_t>(mix(key) >> 60);
            }
            n_static += local_static;
            n_object += local_object;
            n_dropped += local_dropped;
        });
        base += cloud.size();
    }

    // Each shard applies its records in point order (bucketed by a counting sort first).
    std::array<std::size_t, kShards + 1> start{};
    for (const Record& r : records)
        if (r.key != kEmptyKey) ++start[r.shard + 1U];
    for (std::size_t k = 0; k < kShards; ++k)
        start[k + 1] += start[k];
    order.resize(start[kShards]);
    std::array<std::size_t, kShards> fill{};
    for (std::size_t i = 0; i < records.size(); ++i) {
        const Record& r = records[i];
        if (r.key != kEmptyKey)
            order[start[r.shard] + fill[r.shard]++] = static_cast<std::uint32_t>(i);
    }
    parallel_for_all(kShards, [&](std::size_t shard) {
        CellTable& table = shards[shard];
        for (std::size_t k = start[shard]; k < start[shard + 1]; ++k) {
            const Record& r = records[order[k]];
            Accum& a = table.at(r.key);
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
    });
    stats.static_points += n_static;
    stats.object_points += n_object;
    stats.dropped_points += n_dropped;
    ++stats.frames_integrated;
}

namespace {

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

}  // namespace

void SceneReconstruction::Impl::finalize() {
    if (finalized) throw std::logic_error("finalize called twice");
    finalized = true;
    records = {};
    const double cell_m = config.world_voxel_m;
    struct Entry {
        std::uint64_t tile = 0;
        std::uint64_t key = 0;
        Surfel surfel;
    };
    std::vector<Entry> world_entries;
    std::vector<std::vector<std::pair<std::uint64_t, Surfel>>> track_entries(moving.size());
    for (CellTable& table : shards) {
        for (std::size_t i = 0; i < table.size(); ++i) {
            const std::uint64_t key = table.key(i);
            const auto map = static_cast<std::uint32_t>(key >> 48);
            const Surfel surfel = make_surfel(key, table.data(i), cell_m);
            if (map == 0) {
                const auto tx = static_cast<std::int64_t>(std::floor(surfel.mean.x() / kTileM));
                const auto ty = static_cast<std::int64_t>(std::floor(surfel.mean.y() / kTileM));
                const std::uint64_t tile =
                    (static_cast<std::uint64_t>(tx + (std::int64_t{1} << 31)) << 32) |
                    static_cast<std::uint64_t>(ty + (std::int64_t{1} << 31));
                world_entries.push_back({tile, key, surfel});
            } else {
                track_entries[map - 1].emplace_back(key, surfel);
            }
        }
        table.clear();
    }
    // A canonical order (the shards' insertion order is deterministic too, but this one does
    // not even depend on the shard count).
    std::sort(world_entries.begin(), world_entries.end(), [](const Entry& a, const Entry& b) {
        return a.tile != b.tile ? a.tile < b.tile : a.key < b.key;
    });
    world.reserve(world_entries.size());
    for (std::size_t i = 0; i < world_entries.size(); ++i) {
        if (i == 0 || world_entries[i].tile != world_entries[i - 1].tile) {
            const std::uint64_t t = world_entries[i].tile;
            tiles.push_back({static_cast<std::int64_t>(t >> 32) - (std::int64_t{1} << 31),
                             static_cast<std::int64_t>(t & 0xffffffffU) - (std::int64_t{1} << 31),
                             i, i});
        }
        world.push_back(world_entries[i].surfel);
        tiles.back().end = i + 1;
    }
    for (std::size_t m = 0; m < moving.size(); ++m) {
        auto& entries = track_entries[m];
        std::sort(entries.begin(), entries.end(),
                  [](const auto& a, const auto& b) { return a.first < b.first; });
        for (const auto& [key, surfel] : entries)
            moving[m].surfels.push_back(surfel);
        stats.object_surfels += entries.size();
    }
    stats.static_surfels = world.size();
}

core::OccupancyGrid SceneReconstruction::Impl::decode(
    std::size_t frame, std::span<const core::PointCloud> clouds) const {
    if (!finalized) throw std::logic_error("decode before finalize");
    if (frame >= poses.size())
        throw std::invalid_argument("frame " + std::to_string(frame) + " beyond the sequence");
    if (clouds.size() != info.lidars.size())
        throw std::invalid_argument("expected " + std::to_string(info.lidars.size()) +
                                    " LiDAR clouds, got " + std::to_string(clouds.size()));
    core::OccupancyGrid grid = core::OccupancyGrid::empty(spec);
    const std::size_t n = grid.num_voxels();
    const double v_m = spec.voxel_m;
    const core::SE3& T_world_vehicle = poses[frame].T_world_vehicle;
    const core::SE3 T_vehicle_world = T_world_vehicle.inverse();
    // World cells are relative to the origin: p_vehicle = R_vw * p_rel + t_vw_rel.
    const Eigen::Matrix3f R_vw = T_vehicle_world.rotation().cast<float>();
    const Eigen::Vector3f t_vw_rel = (T_vehicle_world * origin).cast<float>();
    const std::vector<FrameBox>& boxes = boxes_by_frame[frame];

    // 1. Candidates: the world surfels of the tiles the grid overlaps, and every moving
    //    object's surfels placed at its box of this frame.
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300);
    Eigen::Vector3d hi = Eigen::Vector3d::Constant(-1e300);
    for (int corner = 0; corner < 8; ++corner) {
        const Eigen::Vector3d c((corner & 1) ? spec.max_m.x() : spec.min_m.x(),
                                (corner & 2) ? spec.max_m.y() : spec.min_m.y(),
                                (corner & 4) ? spec.max_m.z() : spec.min_m.z());
        const Eigen::Vector3d w = T_world_vehicle * c - origin;
        lo = lo.cwiseMin(w);
        hi = hi.cwiseMax(w);
    }
    std::vector<std::size_t> tile_list;
    const auto tx0 = static_cast<std::int64_t>(std::floor(lo.x() / kTileM));
    const auto tx1 = static_cast<std::int64_t>(std::floor(hi.x() / kTileM));
    const auto ty0 = static_cast<std::int64_t>(std::floor(lo.y() / kTileM));
    const auto ty1 = static_cast<std::int64_t>(std::floor(hi.y() / kTileM));
    for (std::int64_t tx = tx0; tx <= tx1; ++tx) {
        auto it =
            std::lower_bound(tiles.begin(), tiles.end(), std::pair{tx, ty0},
                             [](const Tile& t, const std::pair<std::int64_t, std::int64_t>& k) {
                                 return t.x != k.first ? t.x < k.first : t.y < k.second;
                             });
        for (; it != tiles.end() && it->x == tx && it->y <= ty1; ++it)
            tile_list.push_back(static_cast<std::size_t>(it - tiles.begin()));
    }
    std::vector<std::size_t> offsets(tile_list.size() + boxes.size() + 1, 0);
    for (std::size_t i = 0; i < tile_list.size(); ++i)
        offsets[i + 1] = offsets[i] + tiles[tile_list[i]].end - tiles[tile_list[i]].begin;
    for (std::size_t b = 0; b < boxes.size(); ++b) {
        const std::size_t i = tile_list.size() + b;
        offsets[i + 1] = offsets[i] + moving[boxes[b].map - 1].surfels.size();
    }
    auto& candidates = work.candidates;
    candidates.resize(offsets.back());
    auto place = [&](const Surfel& surfel, const Eigen::Matrix3f& R, const Eigen::Vector3f& mean,
                     std::uint32_t box, Candidate& c) {
        c.mean = mean;
        c.outward = R * surfel.outward;
        c.covariance = R * surfel.covariance * R.transpose();
        c.hits = surfel.hits;
        c.votes = surfel.votes;
        c.cls = surfel.cls;
        c.box = box;
        const auto voxel = spec.voxel_of(mean.cast<double>());
        c.valid = voxel.has_value();
        if (c.valid)
            c.voxel = static_cast<std::uint32_t>(grid.index((*voxel)[0], (*voxel)[1], (*voxel)[2]));
    };
    parallel_for_all(tile_list.size() + boxes.size(), [&](std::size_t i) {
        Candidate* out = candidates.data() + offsets[i];
        if (i < tile_list.size()) {
            const Tile& tile = tiles[tile_list[i]];
            for (std::size_t j = tile.begin; j < tile.end; ++j, ++out) {
                const Surfel& s = world[j];
                place(s, R_vw, R_vw * s.mean + t_vw_rel, 0, *out);
            }
        } else {
            const std::size_t b = i - tile_list.size();
            const core::SE3 T_vehicle_box = boxes[b].box.pose();
            const Eigen::Matrix3f R = T_vehicle_box.rotation().cast<float>();
            const Eigen::Vector3f t = T_vehicle_box.translation().cast<float>();
            for (const Surfel& s : moving[boxes[b].map - 1].surfels) {
                place(s, R, R * s.mean + t, static_cast<std::uint32_t>(b + 1), *out);
                ++out;
            }
        }
    });

    // 2. Per voxel, the list of its candidates (linked in candidate order: deterministic).
    auto& head = work.head;
    head.assign(n, -1);
    for (std::size_t i = 0; i < candidates.size(); ++i) {
        Candidate& c = candidates[i];
        if (!c.valid) continue;
        c.next = head[c.voxel];
        head[c.voxel] = static_cast<std::int32_t>(i);
    }

    // 3. Where each voxel's static surface is (for carving).
    auto& static_mean = work.static_mean;
    static_mean.resize(n);
    auto& has_static = work.has_static;
    has_static.assign(n, 0);
    parallel_ranges(n, 4096, [&](std::size_t begin, std::size_t end) {
        for (std::size_t v = begin; v < end; ++v) {
            Eigen::Vector3f sum = Eigen::Vector3f::Zero();
            std::uint32_t hits = 0;
            for (std::int32_t i = head[v]; i >= 0;
                 i = candidates[static_cast<std::size_t>(i)].next) {
                const Candidate& c = candidates[static_cast<std::size_t>(i)];
                if (c.box != 0) continue;
                sum += static_cast<float>(c.hits) * c.mean;
                hits += c.hits;
            }
            if (hits == 0) continue;
            static_mean[v] = sum / static_cast<float>(hits);
            has_static[v] = 1;
        }
    });

    // Several threads may set the same flag: relaxed atomic stores (every writer writes 1), so
    // the result does not depend on the scheduling.
    auto mark = [](std::uint8_t& flag) {
        std::atomic_ref<std::uint8_t> ref(flag);
        if (ref.load(std::memory_order_relaxed) == 0) ref.store(1, std::memory_order_relaxed);
    };

    // 4. This frame's LiDAR rays: the LiDAR visibility mask (every voxel from the sensor to the
    //    return, the return's included) and free-space evidence: a ray that passes a voxel's
    //    fused static surface within half a world cell, and goes on, contradicts it.
    auto& passes = work.passes;
    passes.assign(n, 0);
    auto& ends = work.ends;
    ends.assign(n, 0);
    auto& crossed = work.crossed;
    crossed.assign(n, 0);
    const auto carve_radius = static_cast<float>(0.5 * config.world_voxel_m);
    const bool carving = config.carve_min_passes > 0;
    for (std::size_t l = 0; l < clouds.size(); ++l) {
        const core::PointCloud& cloud = clouds[l];
        const Eigen::Vector3d sensor = info.lidars[l].T_vehicle_lidar.translation();
        const Eigen::Vector3f sensor_f = sensor.cast<float>();
        parallel_ranges(cloud.size(), 2048, [&](std::size_t begin, std::size_t end) {
            for (std::size_t i = begin; i < end; ++i) {
                const Eigen::Vector3f p = cloud.xyz(i);
                const Eigen::Vector3f d = p - sensor_f;
                const float length = d.norm();
                if (!(length > 1e-6F)) continue;
                const Eigen::Vector3f dir = d / length;
                core::trace_segment(
                    spec, dims, sensor, p.cast<double>(), [&](std::size_t v, bool last) {
                        // Every ray starts in the same few voxels: storing only when the flag is
                        // not yet set keeps the threads from bouncing those cache lines.
                        mark(grid.mask_lidar[v]);
                        mark(last ? ends[v] : crossed[v]);
                        if (!last && carving && has_static[v]) {
                            const Eigen::Vector3f m = static_mean[v] - sensor_f;
                            const float t = m.dot(dir);
                            if (t > 0.0F && t < length - 2.0F * carve_radius &&
                                (m - t * dir).squaredNorm() < carve_radius * carve_radius) {
                                std::atomic_ref<std::uint32_t>(passes[v]).fetch_add(
                                    1, std::memory_order_relaxed);
                            }
                        }
                        return true;
                    });
            }
        });
    }

    // 5. Each voxel with candidates decides itself. Moving objects win over the background
    //    (things over stuff, as in the truth). A solid's surface occupies the voxel on its
    //    solid side: the voxel itself if its centre lies behind the surface, else the neighbour
    //    behind it (step 6).
    const auto min_hits = static_cast<std::uint32_t>(config.min_hits);
    const auto carve_passes = static_cast<std::uint32_t>(config.carve_min_passes);
    const auto min_votes = static_cast<std::uint32_t>(config.min_class_votes);
    auto& behind = work.behind;
    behind.assign(n, -1);
    auto& behind_cls = work.behind_cls;
    behind_cls.assign(n, 0);
    auto& behind_box = work.behind_box;
    behind_box.assign(n, 0);
    auto& ground = work.ground;
    ground.assign(n, 0);
    std::vector<Eigen::Vector2f> box_flow(boxes.size());
    for (std::size_t b = 0; b < boxes.size(); ++b) {
        const Eigen::Vector3d v =
            T_vehicle_world.rotation() *
            Eigen::Vector3d(boxes[b].velocity_world_mps.x(), boxes[b].velocity_world_mps.y(), 0.0);
        box_flow[b] = v.head<2>().cast<float>();
    }
    parallel_ranges(n, 4096, [&](std::size_t begin, std::size_t end) {
        std::array<std::uint32_t, kClasses> votes{};
        for (std::size_t v = begin; v < end; ++v) {
            if (head[v] < 0) continue;
            // The moving box with the most hits here, if any.
            std::uint32_t best_box = 0;
            std::uint32_t best_hits = 0;
            for (std::int32_t i = head[v]; i >= 0;
                 i = candidates[static_cast<std::size_t>(i)].next) {
                const Candidate& c = candidates[static_cast<std::size_t>(i)];
                if (c.box == 0) continue;
                std::uint32_t h = 0;
                for (std::int32_t k = head[v]; k >= 0;
                     k = candidates[static_cast<std::size_t>(k)].next) {
                    if (candidates[static_cast<std::size_t>(k)].box == c.box)
                        h += candidates[static_cast<std::size_t>(k)].hits;
                }
                if (h > best_hits || (h == best_hits && c.box < best_box)) {
                    best_hits = h;
                    best_box = c.box;
                }
            }
            const std::uint32_t source = best_box;  // 0 = the static world
            const std::size_t iz = v % dims[2];
            const std::size_t iy = (v / dims[2]) % dims[1];
            const std::size_t ix = v / (dims[1] * dims[2]);
            const Eigen::Vector3f center = spec.voxel_center(ix, iy, iz).cast<float>();
            // Moments about the voxel centre: the points' mean, scatter and outward side.
            Eigen::Vector3f mean = Eigen::Vector3f::Zero();
            Eigen::Matrix3f second = Eigen::Matrix3f::Zero();
            Eigen::Vector3f outward = Eigen::Vector3f::Zero();
            std::uint32_t hits = 0;
            votes.fill(0);
            for (std::int32_t i = head[v]; i >= 0;
                 i = candidates[static_cast<std::size_t>(i)].next) {
                const Candidate& c = candidates[static_cast<std::size_t>(i)];
                if (c.box != source) continue;
                const auto h = static_cast<float>(c.hits);
                const Eigen::Vector3f m = c.mean - center;
                mean += h * m;
                second += h * (c.covariance + m * m.transpose());
                outward += h * c.outward;
                hits += c.hits;
                if (c.cls != 0) votes[c.cls] += c.votes;
            }
            std::uint8_t cls = core::kOccUnknownClass;
            std::uint32_t top = 0;
            if (source != 0) {
                // The track's class, which the boxes stage decided from all its points; a rider's
                // track also holds its vehicle's points (Waymo's cyclist box), which keep theirs.
                const ClassId track_cls = moving[boxes[source - 1].map - 1].cls;
                cls = static_cast<std::uint8_t>(track_cls);
                const ClassId ridden = track_cls == ClassId::kBicyclist      ? ClassId::kBicycle
                                       : track_cls == ClassId::kMotorcyclist ? ClassId::kMotorcycle
                                                                             : track_cls;
                const auto r = static_cast<std::size_t>(ridden);
                if (votes[r] > votes[static_cast<std::size_t>(track_cls)] && votes[r] >= min_votes)
                    cls = static_cast<std::uint8_t>(ridden);
            } else {
                if (hits < min_hits) continue;
                if (carving && passes[v] >= carve_passes && ends[v] == 0) continue;
                for (std::size_t k = 1; k < kClasses; ++k) {
                    if (votes[k] > top) {
                        top = votes[k];
                        cls = static_cast<std::uint8_t>(k);
                    }
                }
                // Too few votes to name a class: occupied, class unknown (a stray wrong label
                // must not invent a class the scene does not have).
                if (top < min_votes) cls = core::kOccUnknownClass;
            }
            const auto id = static_cast<ClassId>(cls);
            bool here = true;
            if (cls != core::kOccUnknownClass && is_ground_class(id)) {
                ground[v] = 1;
            } else if ((cls == core::kOccUnknownClass || !is_thin_class(id))) {
                const float norm = outward.norm();
                if (norm > 1e-6F) {
                    // The surface's normal: the points' direction of least spread (a plane fit),
                    // turned to the sensors' side; where the points do not form a plane, the
                    // mean direction to the sensors.
                    const float inv_hits = 1.0F / static_cast<float>(hits);
                    const Eigen::Vector3f m = mean * inv_hits;
                    const Eigen::Matrix3f cov = second * inv_hits - m * m.transpose();
                    Eigen::Vector3f nrm = outward / norm;
                    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f> eig;
                    eig.computeDirect(cov);
                    const Eigen::Vector3f lambda = eig.eigenvalues();
                    if (lambda[0] < 0.25F * lambda[1]) {
                        Eigen::Vector3f plane = eig.eigenvectors().col(0);
                        if (plane.dot(nrm) < 0.0F) plane = -plane;
                        nrm = plane;
                    }
                    const float signed_distance = -m.dot(nrm);
                    if (signed_distance > 0.0F) {
                        here = false;
                        const auto target =
                            spec.voxel_of((center - static_cast<float>(v_m) * nrm).cast<double>());
                        if (target) {
                            const std::size_t t =
                                grid.index((*target)[0], (*target)[1], (*target)[2]);
                            if (t != v) {
                                behind[v] = static_cast<std::int32_t>(t);
                                behind_cls[v] = cls;
                                behind_box[v] = source;
                            }
                        }
                    }
                }
            }
            if (!here) continue;
            grid.semantics[v] = cls;
            if (source != 0) {
                grid.flow[2 * v] = box_flow[source - 1].x();
                grid.flow[2 * v + 1] = box_flow[source - 1].y();
            }
        }
    });

    // 6. Surfaces whose voxel centre lay outside the solid occupy the voxel behind, where that
    //    voxel has no surface of its own (in voxel order: deterministic).
    for (std::size_t v = 0; v < n; ++v) {
        if (behind[v] < 0) continue;
        const auto t = static_cast<std::size_t>(behind[v]);
        if (head[t] >= 0 || grid.semantics[t] != core::kOccFree) continue;
        grid.semantics[t] = behind_cls[v];
        if (behind_box[v] != 0) {
            grid.flow[2 * t] = box_flow[behind_box[v] - 1].x();
            grid.flow[2 * t + 1] = box_flow[behind_box[v] - 1].y();
        }
    }

    // 6b. Vehicles are solid: the inside of a vehicle's box that no surface claims and no ray
    //     of this frame crossed is the vehicle (the LiDAR sees one side; the cameras, lower,
    //     see parts of the body the LiDAR never hit).
    if (config.box_fill_shrink_m >= 0.0) {
        for (const FillBox& fill : fill_boxes_by_frame[frame]) {
            const core::PointInBox inside(fill.box, -config.box_fill_shrink_m);
            Eigen::Vector3d blo = Eigen::Vector3d::Constant(1e300);
            Eigen::Vector3d bhi = Eigen::Vector3d::Constant(-1e300);
            for (const Eigen::Vector3d& corner : core::box_corners(fill.box)) {
                blo = blo.cwiseMin(corner);
                bhi = bhi.cwiseMax(corner);
            }
            std::array<std::size_t, 3> a{};
            std::array<std::size_t, 3> b{};
            bool any = true;
            for (std::size_t axis = 0; axis < 3 && any; ++axis) {
                const auto i = static_cast<int>(axis);
                const double first = std::floor((blo[i] - spec.min_m[i]) / v_m);
                const double last = std::floor((bhi[i] - spec.min_m[i]) / v_m);
                const auto count = static_cast<double>(dims[axis]);
                if (last < 0.0 || first >= count) any = false;
                a[axis] = static_cast<std::size_t>(std::max(first, 0.0));
                b[axis] = static_cast<std::size_t>(std::min(last, count - 1.0));
            }
            if (!any) continue;
            for (std::size_t ix = a[0]; ix <= b[0]; ++ix) {
                for (std::size_t iy = a[1]; iy <= b[1]; ++iy) {
                    for (std::size_t iz = a[2]; iz <= b[2]; ++iz) {
                        const std::size_t v = grid.index(ix, iy, iz);
                        if (head[v] >= 0 || crossed[v] || grid.semantics[v] != core::kOccFree)
                            continue;
                        if (!inside(spec.voxel_center(ix, iy, iz))) continue;
                        grid.semantics[v] = fill.cls;
                        if (fill.moving_box >= 0) {
                            const auto mb = static_cast<std::size_t>(fill.moving_box);
                            grid.flow[2 * v] = box_flow[mb].x();
                            grid.flow[2 * v + 1] = box_flow[mb].y();
                        }
                    }
                }
            }
        }
    }

    // 6c. Buildings go up: above a facade, space no ray of this frame crossed is building too
    //     (the LiDAR's beams reach only a few metres up; facades rise above the grid).
    const auto building = static_cast<std::uint8_t>(ClassId::kBuilding);
    if (config.extend_buildings) {
        parallel_ranges(dims[0] * dims[1], 256, [&](std::size_t begin, std::size_t end) {
            for (std::size_t column = begin; column < end; ++column) {
                const std::size_t base = column * dims[2];
                bool below_is_building = false;
                for (std::size_t z = 0; z < dims[2]; ++z) {
                    const std::size_t v = base + z;
                    if (grid.semantics[v] == building) {
                        below_is_building = true;
                    } else if (grid.semantics[v] != core::kOccFree || crossed[v] || ends[v]) {
                        below_is_building = false;
                    } else if (below_is_building) {
                        grid.semantics[v] = building;
                    }
                }
            }
        });
    }

    // 6d. Ground where the LiDAR left gaps (its rings are over a metre apart at 25 m): a column
    //     with nothing in it takes the ground of its neighbours, grown ground_fill_steps voxels
    //     out from observed ground (the majority class and the lowest layer among them).
    if (config.ground_fill_steps > 0) {
        const std::size_t nx = dims[0];
        const std::size_t ny = dims[1];
        const std::size_t nz = dims[2];
        // Per column: the top ground layer + 1 (0 = no ground) and its class; empty columns.
        std::vector<std::uint8_t> layer(nx * ny, 0);
        std::vector<std::uint8_t> layer_cls(nx * ny, 0);
        std::vector<std::uint8_t> empty(nx * ny, 0);
        for (std::size_t column = 0; column < nx * ny; ++column) {
            bool nothing = true;
            for (std::size_t z = nz; z-- > 0;) {
                const std::size_t v = column * nz + z;
                if (grid.semantics[v] != core::kOccFree) nothing = false;
                if (ground[v] && layer[column] == 0) {
                    layer[column] = static_cast<std::uint8_t>(std::min<std::size_t>(z + 1, 255));
                    layer_cls[column] = grid.semantics[v];
                }
            }
            empty[column] = nothing ? 1 : 0;
        }
        std::vector<std::uint8_t> next_layer = layer;
        std::vector<std::uint8_t> next_cls = layer_cls;
        for (int step = 0; step < config.ground_fill_steps; ++step) {
            std::atomic<bool> changed{false};
            parallel_ranges(nx, 8, [&](std::size_t x_begin, std::size_t x_end) {
                for (std::size_t ix = x_begin; ix < x_end; ++ix) {
                    for (std::size_t iy = 0; iy < ny; ++iy) {
                        const std::size_t column = ix * ny + iy;
                        if (!empty[column] || layer[column] != 0) continue;
                        std::array<std::uint8_t, kClasses> count{};
                        std::uint8_t lowest = 255;
                        int neighbours = 0;
                        for (int dx = -1; dx <= 1; ++dx) {
                            for (int dy = -1; dy <= 1; ++dy) {
                                const auto jx = static_cast<std::int64_t>(ix) + dx;
                                const auto jy = static_cast<std::int64_t>(iy) + dy;
                                if ((dx == 0 && dy == 0) || jx < 0 || jy < 0 ||
                                    jx >= static_cast<std::int64_t>(nx) ||
                                    jy >= static_cast<std::int64_t>(ny))
                                    continue;
                                const std::size_t j = static_cast<std::size_t>(jx) * ny +
                                                      static_cast<std::size_t>(jy);
                                if (layer[j] == 0) continue;
                                ++neighbours;
                                if (layer_cls[j] < kClasses) ++count[layer_cls[j]];
                                lowest = std::min(lowest, layer[j]);
                            }
                        }
                        if (neighbours < 3) continue;
                        std::size_t best = 0;
                        for (std::size_t k = 1; k < kClasses; ++k)
                            if (count[k] > count[best]) best = k;
                        next_layer[column] = lowest;
                        next_cls[column] = static_cast<std::uint8_t>(best);
                        changed.store(true, std::memory_order_relaxed);
                    }
                }
            });
            layer = next_layer;
            layer_cls = next_cls;
            if (!changed) break;
        }
        for (std::size_t column = 0; column < nx * ny; ++column) {
            if (!empty[column] || layer[column] == 0) continue;
            const std::size_t top = std::min<std::size_t>(layer[column], nz);
            ground[column * nz + top - 1] = 1;
            grid.semantics[column * nz + top - 1] = layer_cls[column];
        }
    }

    // 7. Ground: every voxel below a ground surface is ground too (the truth's rule: a voxel
    //    whose bottom lies below the surface).
    parallel_ranges(dims[0] * dims[1], 256, [&](std::size_t begin, std::size_t end) {
        for (std::size_t column = begin; column < end; ++column) {
            const std::size_t base = column * dims[2];
            std::uint8_t cls = core::kOccFree;
            for (std::size_t z = dims[2]; z-- > 0;) {
                const std::size_t v = base + z;
                if (ground[v]) {
                    cls = grid.semantics[v];
                } else if (cls != core::kOccFree && grid.semantics[v] == core::kOccFree) {
                    grid.semantics[v] = cls;
                }
            }
        }
    });

    // 8. Camera visibility: every voxel a camera ray crosses up to the first occupied one (that
    //    one included), or to the grid's edge.
    const double reach_m = (spec.max_m - spec.min_m).norm() * 2.0;
    for (const CameraRays& camera : cameras) {
        parallel_ranges(camera.directions.size(), 512, [&](std::size_t begin, std::size_t end) {
            for (std::size_t i = begin; i < end; ++i) {
                core::trace_segment(spec, dims, camera.origin,
                                    camera.origin + reach_m * camera.directions[i],
                                    [&](std::size_t v, bool) {
                                        mark(grid.mask_camera[v]);
                                        return grid.semantics[v] == core::kOccFree;
                                    });
            }
        });
    }
    return grid;
}

}  // namespace zopp::occupancy
