// SPDX-License-Identifier: MIT
// The street layout: a straight road along world +x (the ego's direction, right-hand traffic, so
// the ego's lanes are at y < 0), cross streets at regular x, curbs as a height step between the
// road (z = 0) and everything else (z = curb height), with lane markers, crosswalks, sidewalks,
// tree pits and walkable ground. Analytic, so ground rays need no triangles.
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "zopp/core/taxonomy.hpp"
#include "zopp/synth/primitive.hpp"
#include "zopp/synth/scenario.hpp"

namespace zopp::synth {

struct GroundHit {
    double t = 0.0;
    Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
    core::ClassId class_id = core::ClassId::kRoad;
};

class StreetLayout {
  public:
    explicit StreetLayout(const StreetConfig& config);

    /// Half the width of the main road, parking lanes included (the curb line is at |y| = this).
    [[nodiscard]] double road_half_m() const { return road_half_m_; }
    [[nodiscard]] double cross_half_m() const { return cross_half_m_; }
    [[nodiscard]] const StreetConfig& config() const { return config_; }
    /// The y of the centre of a lane: direction +1 drives along +x (y < 0), -1 along -x.
    [[nodiscard]] double lane_center_y(int direction, int lane) const;
    /// The x of the cross street nearest to x.
    [[nodiscard]] double nearest_cross_x(double x) const;
    /// The inner edge of the building zone, |y| from the centre line.
    [[nodiscard]] double building_zone_y() const;

    [[nodiscard]] bool in_road(double x, double y) const;
    [[nodiscard]] bool in_cross_band(double x, double margin_m = 0.0) const;
    [[nodiscard]] double height_m(double x, double y) const;
    [[nodiscard]] core::ClassId ground_class(double x, double y) const;
    /// The camera material of the ground at (x, y) of class class_id.
    [[nodiscard]] Material ground_material(double x, double y, core::ClassId class_id) const;

    /// Tree pits (other_ground squares in the sidewalk), centres; call before rendering.
    void add_tree_pit(double x, double y);

    [[nodiscard]] std::optional<GroundHit> intersect(const Ray& ray,
                                                     double t_min,
                                                     double t_max) const;

  private:
    [[nodiscard]] bool is_marker(double x, double y, bool& yellow) const;
    [[nodiscard]] bool in_tree_pit(double x, double y) const;

    StreetConfig config_;
    double road_half_m_;
    double cross_half_m_;
    std::vector<Eigen::Vector2d> tree_pits_;  ///< sorted by x
};

}  // namespace zopp::synth
