// SPDX-License-Identifier: MIT
#include "zopp/pipeline/stages/associate_stage.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "zopp/io/error.hpp"
#include "zopp/io/mask_tracks_io.hpp"
#include "zopp/pipeline/config_table.hpp"
#include "zopp/pipeline/for_frames.hpp"
#include "zopp/pipeline/progress.hpp"

namespace zopp::pipeline {
namespace {

using Json = nlohmann::json;

// One track's observation in one frame, with the camera and id it belongs to.
struct FrameObservation {
    std::size_t camera = 0;
    std::uint16_t id = 0;
    associate::Observation observation;
};

double azimuth_of_pixel(const core::CameraSensor& camera, double u, double v) {
    const Eigen::Vector3d ray = camera.model.unproject(Eigen::Vector2d(u, v), 1.0);
    const Eigen::Vector3d d = camera.T_vehicle_camera.rotation() * ray;
    return std::atan2(d.y(), d.x());
}

// Each track's leftmost and rightmost mask pixel (and their rows) in one image.
struct Extent {
    int min_x = INT32_MAX, min_x_row = 0, max_x = -1, max_x_row = 0;
};

std::map<std::uint16_t, Extent> mask_extents(const io::Image16& instance) {
    const int w = instance.width_px;
    const int h = instance.height_px;
    std::map<std::uint16_t, Extent> extents;
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            const std::uint16_t id =
                instance.pixels[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) +
                                static_cast<std::size_t>(x)];
            if (id == 0) continue;
            Extent& e = extents[id];
            if (x < e.min_x) {
                e.min_x = x;
                e.min_x_row = y;
            }
            if (x > e.max_x) {
                e.max_x = x;
                e.max_x_row = y;
            }
        }
    }
    return extents;
}

// (3d) The indices of the points that project into each track's mask.
std::map<std::uint16_t, std::vector<std::uint32_t>> mask_hits(
    const core::CameraSensor& camera,
    const io::Image16& instance,
    const std::vector<core::PointXYZI>& points) {
    const int w = instance.width_px;
    std::map<std::uint16_t, std::vector<std::uint32_t>> hits;
    const core::SE3 T_camera_vehicle = camera.T_vehicle_camera.inverse();
    for (std::size_t i = 0; i < points.size(); ++i) {
        const Eigen::Vector3d p =
            T_camera_vehicle * Eigen::Vector3f(points[i].x, points[i].y, points[i].z);
        const auto pixel = camera.model.project(p);
        if (!pixel || !camera.model.in_image(*pixel)) continue;
        const auto x = static_cast<std::size_t>(std::lround(pixel->x()));
        const auto y = static_cast<std::size_t>(std::lround(pixel->y()));
        const std::uint16_t id = instance.pixels[y * static_cast<std::size_t>(w) + x];
        if (id != 0) hits[id].push_back(static_cast<std::uint32_t>(i));
    }
    return hits;
}

// The per-axis median of the points' world positions.
Eigen::Vector3d median_world(const std::vector<std::uint32_t>& indices,
                             const std::vector<core::PointXYZI>& points,
                             const core::SE3& T_world_vehicle) {
    Eigen::Vector3d median = Eigen::Vector3d::Zero();
    std::array<std::vector<double>, 3> axes;
    for (const std::uint32_t i : indices) {
        const Eigen::Vector3d pw =
            T_world_vehicle * Eigen::Vector3f(points[i].x, points[i].y, points[i].z);
        for (int k = 0; k < 3; ++k)
            axes[static_cast<std::size_t>(k)].push_back(pw[k]);
    }
    for (int k = 0; k < 3; ++k) {
        auto& axis = axes[static_cast<std::size_t>(k)];
        std::nth_element(axis.begin(), axis.begin() + static_cast<std::ptrdiff_t>(axis.size() / 2),
                         axis.end());
        median[k] = axis[axis.size() / 2];
    }
    return median;
}

// The observations of every track in frame f: the panoramic extent of its mask and (3d) the
// LiDAR points that project into it.
std::vector<FrameObservation> observe_frame(const io::SequenceReader& sequence,
                                            const std::filesystem::path& masks_dir,
                                            const core::MaskTrackTable& table,
                                            std::size_t f,
                                            bool with_points) {
    const core::SequenceInfo& info = sequence.info();
    const std::vector<core::PointXYZI> points =
        with_points ? sequence.read_points(f) : std::vector<core::PointXYZI>();
    const core::SE3& T_world_vehicle = sequence.poses()[f].T_world_vehicle;
    std::vector<FrameObservation> out;
    for (std::size_t c = 0; c < info.cameras.size(); ++c) {
        const core::CameraSensor& camera = info.cameras[c];
        const io::CameraMasks masks = io::read_camera_masks(masks_dir, info, c, f, &table);
        const std::map<std::uint16_t, Extent> extents = mask_extents(masks.instance);
        if (extents.empty()) continue;
        std::map<std::uint16_t, std::vector<std::uint32_t>> hits;
        if (with_points) hits = mask_hits(camera, masks.instance, points);
        for (const auto& [id, e] : extents) {
            FrameObservation fo;
            fo.camera = c;
            fo.id = id;
            associate::Observation& o = fo.observation;
            o.frame = static_cast<std::uint32_t>(f);
            // Pixel edges, not centres: a one-column mask still has a width.
            o.azimuth_left_rad = azimuth_of_pixel(camera, e.min_x - 0.5, e.min_x_row);
            o.azimuth_right_rad = azimuth_of_pixel(camera, e.max_x + 0.5, e.max_x_row);
            if (const auto it = hits.find(id); it != hits.end()) {
                o.points = it->second;
                o.median_world = median_world(o.points, points, T_world_vehicle);
            }
            out.push_back(std::move(fo));
        }
    }
    return out;
}

class AssociateStage final : public Stage {
  public:
    [[nodiscard]] std::string_view name() const override { return "associate"; }
    [[nodiscard]] std::vector<std::string> config_sections() const override {
        return {"associate"};
    }
    [[nodiscard]] Json default_config() const override {
        return {{"associate", association_config_to_json({})}};
    }
    [[nodiscard]] std::vector<std::filesystem::path> outputs(
        const core::SequenceInfo&) const override {
        return {"masks/tracks.json"};
    }

    void run(StageContext& context) const override {
        const core::SequenceInfo& info = context.sequence.info();
        associate::AssociationConfig config = association_config_from_json(
            context.config.contains("associate") ? context.config["associate"]
                                                 : association_config_to_json({}));
        config.frame_rate_hz = info.frame_rate_hz;
        const std::filesystem::path masks_dir = context.run_dir / "masks";
        const std::filesystem::path in_path = masks_dir / "vision_tracks.json";
        if (!std::filesystem::exists(in_path)) {
            throw io::InputError(in_path, "missing: run the vision stage first");
        }
        core::MaskTrackTable table = io::read_mask_tracks(in_path, info);
        const std::size_t n = info.frame_count;
        const bool with_points = config.method == associate::Method::k3d;
        std::vector<std::vector<FrameObservation>> per_frame(n);
        ProgressBar progress("associate", n, context.show_progress);
        for_frames(n, &progress, [&](std::size_t f) {
            per_frame[f] = observe_frame(context.sequence, masks_dir, table, f, with_points);
        });
        progress.finish();

        // Tracks in camera order, then id order; observations in frame order.
        std::vector<associate::TrackObservations> tracks;
        std::vector<std::vector<std::size_t>> index(info.cameras.size());
        for (std::size_t c = 0; c < info.cameras.size(); ++c) {
            for (const core::MaskTrack& t : table.cameras[c]) {
                associate::TrackObservations obs;
                obs.camera = c;
                obs.id = t.id;
                obs.class_id = t.class_id;
                obs.embedding = t.embedding;
                index[c].push_back(tracks.size());
                tracks.push_back(std::move(obs));
            }
        }
        double observations = 0;
        for (std::size_t f = 0; f < n; ++f) {
            for (FrameObservation& fo : per_frame[f]) {
                const auto& list = table.cameras[fo.camera];
                const auto it = std::lower_bound(
                    list.begin(), list.end(), fo.id,
                    [](const core::MaskTrack& t, std::uint16_t id) { return t.id < id; });
                const std::size_t k = index[fo.camera][static_cast<std::size_t>(it - list.begin())];
                tracks[k].frames.push_back(std::move(fo.observation));
                ++observations;
            }
        }
        const associate::AssociationResult result = associate::associate_tracks(config, tracks);
        for (std::size_t k = 0; k < tracks.size(); ++k) {
            const std::size_t c = tracks[k].camera;
            auto& list = table.cameras[c];
            const auto it = std::find_if(list.begin(), list.end(), [&](const core::MaskTrack& t) {
                return t.id == tracks[k].id;
            });
            it->global_id = result.global_ids[k];
        }
        io::write_mask_tracks(masks_dir / "tracks.json", info, table);
        context.counts["tracks"] = static_cast<double>(tracks.size());
        context.counts["observations"] = observations;
        context.counts["objects"] = static_cast<double>(result.num_objects);
        context.counts["view_links"] = static_cast<double>(result.view_links);
        context.counts["temporal_links"] = static_cast<double>(result.temporal_links);
        context.counts["rejected_links"] = static_cast<double>(result.rejected_links);
        context.counts[with_points ? "method_3d" : "method_paper"] = 1;
    }
};

}  // namespace

namespace {

constexpr EnumNames<associate::Method, 2> kMethodNames{
    {{"paper", associate::Method::kPaper}, {"3d", associate::Method::k3d}}};

// The section's keys (pipeline/config_table.hpp): JSON both ways and the table of
// docs/vision.md come from here. frame_rate_hz is the sequence's, not a setting.
template <typename Visit>
void for_each_key(associate::AssociationConfig& c, Visit&& visit) {
    visit("method", c.method, kMethodNames, "\"paper\" or \"3d\"");
    visit("appearance_weight", c.appearance_weight, "weight of the appearance cue");
    visit("location_weight", c.location_weight, "weight of the panoramic location cue");
    visit("overlap_weight", c.overlap_weight, "weight of the 3D cue (3d only)");
    visit("location_scale_rad", c.location_scale_rad, "panoramic gap at which location is 0");
    visit("overlap_full", c.overlap_full, "shared-point share at which the 3D cue is 1");
    visit("distance_scale_m", c.distance_scale_m, "median distance at which the 3D cue is 0");
    visit("min_points", c.min_points, "fewer LiDAR points in a mask: no 3D cue");
    visit("min_similarity", c.min_similarity, "a pair is matched in a frame from this");
    visit("min_vote_fraction", c.min_vote_fraction,
          "share of common frames a pair must be matched in to be joined");
    visit("max_gap_frames", c.max_gap_frames, "longest gap a link across time bridges");
    visit("link_min_similarity", c.link_min_similarity, "a link across time needs this");
    visit("link_scale_per_frame_rad", c.link_scale_per_frame_rad,
          "location scale growth per frame of gap");
    visit("link_penalty_per_frame", c.link_penalty_per_frame,
          "link_min_similarity growth per frame of gap");
    visit("max_speed_mps", c.max_speed_mps, "3d: distance tolerance growth over the gap");
}

constexpr auto kKeys = [](associate::AssociationConfig& c, auto&& visit) {
    for_each_key(c, visit);
};

}  // namespace

Json association_config_to_json(const associate::AssociationConfig& c) {
    return config_to_json(c, kKeys);
}

associate::AssociationConfig association_config_from_json(const Json& j) {
    return config_from_json<associate::AssociationConfig>(j, "associate", kKeys);
}

std::string association_config_table() {
    return config_markdown_table<associate::AssociationConfig>(kKeys);
}

std::unique_ptr<Stage> make_associate_stage() {
    return std::make_unique<AssociateStage>();
}

}  // namespace zopp::pipeline
