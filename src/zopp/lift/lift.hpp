// SPDX-License-Identifier: MIT
// The lift stage's algorithm (paper section 3.2): per-point semantic class and instance id from
// the 2D mask tracks of every camera. Every point is projected into every camera; per camera the
// parallax occlusion filter (Algorithm 1) removes far points from each thing mask, near to far;
// the labels of all cameras are combined (the same global id seen by two cameras is one object,
// "we could directly combine the object points together with the same instance ID"); each
// instance's points near the ground (zopp::ground) lose the label; the rest are cleaned with
// DBSCAN in 3D, and clusters whose depth makes the object larger than its class can be, or that
// lie further behind the instance's largest cluster than its class can be deep, lose it too
// (size_filter.hpp). Things take their track's class and global
// id, stuff the class of the 2D semantic mask; points no camera sees stay unlabeled.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "zopp/core/labels.hpp"
#include "zopp/core/mask_tracks.hpp"
#include "zopp/core/point_cloud.hpp"
#include "zopp/core/sequence.hpp"
#include "zopp/ground/ground_model.hpp"
#include "zopp/lift/dbscan.hpp"
#include "zopp/lift/parallax_filter.hpp"
#include "zopp/lift/projection.hpp"

namespace zopp::lift {

/// Which DBSCAN clusters of an instance keep the instance's label.
enum class ClusterKeep : std::uint8_t {
    kLargest,  ///< only the largest cluster (ties: the lower label); the rest are outliers
    kAll,      ///< every cluster; only DBSCAN's noise points are removed
};

struct LiftConfig {
    bool parallax_filter = true;  ///< run Algorithm 1 (off: the paper's "before" ablation)
    ParallaxFilterConfig parallax;
    bool dbscan_filter = true;  ///< DBSCAN noise filtering of each instance's points
    DbscanConfig dbscan;
    /// The radius follows the instance's own point spacing: an instance's DBSCAN uses
    /// max(dbscan.eps_m, dbscan_eps_per_m x its mean range, this times the dbscan_eps_quantile
    /// of the distances from its points to their (min_points - 1)-th nearest neighbour;
    /// neighbourhood.hpp). That
    /// k-distance is the sensor's sampling step on the object (ring spacing x range, more on
    /// oblique surfaces), whatever the LiDAR. The median measures the object's best-sampled
    /// surfaces (the face towards the sensor); three times it because an object's other
    /// surfaces are sampled more sparsely, adjacent rings on a surface inclined at angle a to
    /// the beam lying 1 / cos a as far apart: 3 covers surfaces up to 70 degrees (a truck's
    /// chassis and top edge, a car's roof from 20 m). The sweep 2 / 3 / 4 on the nuScenes
    /// box-hull keyframe and synthetic seeds 1-10 is in docs/lift.md (session 7). 0: off.
    double dbscan_eps_spacing = 3.0;
    /// Which quantile of the k-distances measures the object's spacing: the median, so that up
    /// to half of a mask's points may bleed onto sparser background. A lower quantile (0.25)
    /// sheds more of that bleed and more of the object (nuScenes box-hull keyframe: stray points
    /// 291 -> 192, object points kept 538 -> 451 of 601; docs/lift.md).
    double dbscan_eps_quantile = 0.5;
    /// The radius grown in proportion to range (metres per metre of mean horizontal range), a
    /// sensor-specific constant (about 3 x the vertical beam spacing of the sensor in radians).
    /// 0 (the default): off, the spacing term above adapts to any sensor.
    double dbscan_eps_per_m = 0.0;
    ClusterKeep dbscan_keep = ClusterKeep::kAll;
    /// Instances with fewer points than dbscan.min_points skip DBSCAN (one cluster, which the
    /// split at the class diagonal and the size and depth-gap filters then judge) rather than
    /// being all noise. Off by default (DBSCAN's definition: every such instance is removed):
    /// it lifts a far cyclist's 4 returns, but also the few stray returns of a car's mask in the
    /// frames where the car is hidden, and those wrecked the boxes stage (ideal 2D, default
    /// drive: vehicle AP 87.6 -> 70.4; docs/lift.md).
    bool dbscan_keep_small = false;
    /// Points of an instance less than ground_clearance_m above the ground model (built from the
    /// frame's points outside every instance) lose the instance label before DBSCAN: a mask's
    /// lower edge bleeds onto the road (issue 17: 136 of 159 stray points of a box-hull run).
    bool ground_filter = true;
    /// The ground model's own tolerance (ground.inlier_tol_m, a kerb's step) plus the LiDAR's
    /// range noise (2-3 cm) rounded up: closer than that a return is not told from the ground.
    double ground_clearance_m = 0.2;
    /// The ground model is built from the points outside every instance (true), or from all
    /// points (false: the road and kerb inside a mask count, the model's slope envelope alone
    /// keeps an object's body out of it).
    bool ground_exclude_instances = true;
    ground::GroundConfig ground;
    /// Depth-size consistency (size_filter.hpp): after DBSCAN, a cluster of an instance whose
    /// depth would make the object larger than size_margin x its class's largest possible size
    /// (class_extent.hpp) is background seen through the mask and loses the label.
    bool size_filter = true;
    /// Room for what makes an object's points span more than the object (docs/lift.md): a
    /// mask's rim (SAM bleed, a box hull's top face) and the far end of a long object, which the
    /// angle set by its near end makes look larger than it is (a 10 m truck seen obliquely from
    /// 12 m: x 1.6 at its far end, less its height's headroom under the limit).
    double size_margin = 1.5;
    /// Depth-gap consistency (size_filter.hpp, reject_clusters_behind): after the size filter, a
    /// cluster more than the class's largest footprint diagonal behind another cluster of the
    /// instance with at least as many points is background seen through the mask (no object of
    /// the class is that deep) and loses the label.
    bool depth_gap_filter = true;
    /// Where an instance's DBSCAN radius exceeds its class's footprint diagonal (a sparse
    /// instance: its k-distance spans the gaps between its returns), each cluster is split into
    /// its single-linkage components at that diagonal before the size and depth-gap filters
    /// (size_filter.hpp, split_clusters_wider_than): no object holds two returns farther apart
    /// than its own diagonal with nothing of it between. Off by default: on the nuScenes
    /// box-hull keyframe it sheds 6 of 161 strays and no object point, but on synthetic seed 8
    /// the boxes stage then calls a walking pedestrian static (its "motion" had come from two
    /// background returns 21 m behind it), pedestrian AP 40.9 -> 27.7 (docs/lift.md, Session 8).
    bool split_wide_clusters = false;
};

/// One camera's masks for the frame.
struct LiftCamera {
    const core::CameraSensor* sensor = nullptr;
    std::span<const std::uint16_t> instance;  ///< width x height, row-major, pixel = track id
    std::span<const std::uint8_t> semantic;   ///< width x height class ids, or empty (no labels)
    std::span<const core::MaskTrack> tracks;  ///< this camera's tracks, sorted by id
};

struct LiftCounts {
    std::size_t points = 0;
    std::size_t non_finite = 0;        ///< skipped: NaN or infinite coordinates or intensity
    std::size_t in_view = 0;           ///< points some camera sees
    std::size_t labeled = 0;           ///< points given a class (things and stuff)
    std::size_t thing_points = 0;      ///< points given an instance id
    std::size_t parallax_removed = 0;  ///< points removed from a thing mask of some camera
    std::size_t ground_removed = 0;    ///< instance points within the clearance of the ground
    std::size_t dbscan_removed = 0;    ///< points whose instance label DBSCAN dropped
    std::size_t size_removed = 0;      ///< points of clusters the size filter rejected
    std::size_t behind_removed = 0;    ///< points of clusters the depth-gap filter rejected
    std::size_t instances = 0;         ///< distinct instance ids with points
    ParallaxFilterStats parallax;      ///< summed over cameras and masks
};

struct LiftResult {
    std::vector<core::PointLabel> labels;  ///< one per input point
    LiftCounts counts;
};

/// Reusable buffers; one per concurrent caller.
class LiftWorkspace {
  public:
    LiftWorkspace();
    ~LiftWorkspace();
    LiftWorkspace(const LiftWorkspace&) = delete;
    LiftWorkspace& operator=(const LiftWorkspace&) = delete;
    struct Buffers;
    Buffers& buffers() { return *buffers_; }

  private:
    Buffers* buffers_;
};

/// Labels the points of one frame (vehicle frame, the frame's LiDARs concatenated). Throws
/// std::invalid_argument if a camera's mask sizes do not match its calibration.
void lift_points(std::span<const core::PointXYZI> points_vehicle,
                 std::span<const LiftCamera> cameras,
                 const LiftConfig& config,
                 LiftResult& result,
                 LiftWorkspace& workspace);

[[nodiscard]] inline LiftResult lift_points(std::span<const core::PointXYZI> points_vehicle,
                                            std::span<const LiftCamera> cameras,
                                            const LiftConfig& config) {
    LiftResult result;
    LiftWorkspace workspace;
    lift_points(points_vehicle, cameras, config, result, workspace);
    return result;
}

}  // namespace zopp::lift
