// SPDX-License-Identifier: MIT
#include "zopp/synth/scenario.hpp"

#include <cmath>
#include <string>

namespace zopp::synth {
namespace {

std::string text(double value) {
    std::string s = std::to_string(value);
    while (!s.empty() && s.back() == '0')
        s.pop_back();
    if (!s.empty() && s.back() == '.') s.pop_back();
    return s;
}

// Records the first failed check only: the problem a user sees.
class Checks {
  public:
    void check(bool ok, const std::string& key, const std::string& what) {
        if (!ok && problem_.empty()) problem_ = key + ": " + what;
    }
    void positive(double value, const std::string& key) {
        check(std::isfinite(value) && value > 0.0, key, "must be positive, got " + text(value));
    }
    void non_negative(double value, const std::string& key) {
        check(std::isfinite(value) && value >= 0.0, key,
              "must not be negative, got " + text(value));
    }
    void fraction(double value, const std::string& key) {
        check(std::isfinite(value) && value >= 0.0 && value <= 1.0, key,
              "must lie in [0, 1], got " + text(value));
    }
    [[nodiscard]] const std::string& problem() const { return problem_; }

  private:
    std::string problem_;
};

void check_drive(const Scenario& s, Checks& c) {
    c.check(s.frames >= 1 && s.frames <= 100000, "frames", "must lie in 1..100000");
    c.positive(s.frame_rate_hz, "frame_rate_hz");
}

void check_street(const Scenario& s, Checks& c) {
    const StreetConfig& st = s.street;
    c.check(st.lanes_per_direction >= 1 && st.lanes_per_direction <= 6,
            "street.lanes_per_direction", "must lie in 1..6");
    c.positive(st.lane_width_m, "street.lane_width_m");
    c.non_negative(st.parking_lane_width_m, "street.parking_lane_width_m");
    c.check(st.curb_height_m >= 0.0 && st.curb_height_m < 1.0, "street.curb_height_m",
            "must lie in [0, 1) m");
    c.non_negative(st.curb_width_m, "street.curb_width_m");
    c.positive(st.sidewalk_width_m, "street.sidewalk_width_m");
    c.check(st.curb_width_m < st.sidewalk_width_m, "street.curb_width_m",
            "must be narrower than the sidewalk");
    c.non_negative(st.walkable_width_m, "street.walkable_width_m");
    c.positive(st.cross_street_spacing_m, "street.cross_street_spacing_m");
    c.non_negative(st.cross_street_width_m, "street.cross_street_width_m");
    c.check(st.cross_street_width_m < st.cross_street_spacing_m - 20.0,
            "street.cross_street_width_m", "must be at least 20 m less than the spacing");
    c.check(std::isfinite(st.first_cross_street_m), "street.first_cross_street_m", "not finite");
    c.non_negative(st.building_setback_max_m, "street.building_setback_max_m");
    c.positive(st.building_height_min_m, "street.building_height_min_m");
    c.check(st.building_height_max_m >= st.building_height_min_m, "street.building_height_max_m",
            "must be at least building_height_min_m");
    c.check(st.building_length_min_m >= 2.0, "street.building_length_min_m", "must be >= 2 m");
    c.check(st.building_length_max_m >= st.building_length_min_m, "street.building_length_max_m",
            "must be at least building_length_min_m");
    c.non_negative(st.building_gap_max_m, "street.building_gap_max_m");
    c.positive(st.tree_pit_size_m, "street.tree_pit_size_m");
    c.positive(st.lane_marker_width_m, "street.lane_marker_width_m");
}

void check_ego(const Scenario& s, Checks& c) {
    c.check(std::isfinite(s.ego.speed_mps) && s.ego.speed_mps >= 0.0 && s.ego.speed_mps <= 40.0,
            "ego.speed_mps", "must lie in [0, 40]");
    c.check(s.ego.lane >= 0 && s.ego.lane < s.street.lanes_per_direction, "ego.lane",
            "must be a lane of the ego's direction (0 .. lanes_per_direction - 1)");
    c.non_negative(s.ego.lateral_wobble_m, "ego.lateral_wobble_m");
    c.positive(s.ego.wobble_period_s, "ego.wobble_period_s");
}

void check_population(const Scenario& s, Checks& c) {
    const PopulationConfig& p = s.population;
    c.non_negative(p.view_behind_m, "population.view_behind_m");
    c.non_negative(p.view_ahead_m, "population.view_ahead_m");
    for (const auto& [value, key] : {std::pair{p.parked_vehicles, "parked_vehicles"},
                                     {p.moving_vehicles, "moving_vehicles"},
                                     {p.pedestrians, "pedestrians"},
                                     {p.cyclists, "cyclists"},
                                     {p.motorcyclists, "motorcyclists"},
                                     {p.parked_bicycles, "parked_bicycles"},
                                     {p.trees, "trees"},
                                     {p.bushes, "bushes"},
                                     {p.poles, "poles"},
                                     {p.signs, "signs"},
                                     {p.cones, "cones"}}) {
        c.check(std::isfinite(value) && value >= 0.0 && value <= 200.0,
                std::string("population.") + key, "must lie in [0, 200] per 100 m");
    }
    for (const auto& [value, key] : {std::pair{p.oncoming_fraction, "oncoming_fraction"},
                                     {p.turning_fraction, "turning_fraction"},
                                     {p.stopping_fraction, "stopping_fraction"},
                                     {p.lane_change_fraction, "lane_change_fraction"},
                                     {p.crossing_fraction, "crossing_fraction"},
                                     {p.standing_fraction, "standing_fraction"},
                                     {p.truck_fraction, "truck_fraction"},
                                     {p.bus_fraction, "bus_fraction"},
                                     {p.other_vehicle_fraction, "other_vehicle_fraction"}}) {
        c.fraction(value, std::string("population.") + key);
    }
    c.check(p.truck_fraction + p.bus_fraction + p.other_vehicle_fraction <= 1.0,
            "population.truck_fraction", "truck, bus and other_vehicle fractions exceed 1");
    c.positive(p.vehicle_speed_min_mps, "population.vehicle_speed_min_mps");
    c.check(p.vehicle_speed_max_mps >= p.vehicle_speed_min_mps && p.vehicle_speed_max_mps <= 40.0,
            "population.vehicle_speed_max_mps", "must lie in [vehicle_speed_min_mps, 40]");
    c.check(p.distance_scale >= 1.0 && p.distance_scale <= 5.0, "population.distance_scale",
            "must lie in [1, 5]");

    // The populated stretch and what it holds: generation is quadratic in the object count.
    const double stretch_m =
        p.view_behind_m + p.view_ahead_m + s.ego.speed_mps * (s.frames - 1) / s.frame_rate_hz;
    const double per_100m = p.parked_vehicles + p.moving_vehicles + p.pedestrians + p.cyclists +
                            p.motorcyclists + p.parked_bicycles + p.trees + p.bushes +
                            2.0 * p.poles + 2.0 * p.signs + p.cones;
    c.check(per_100m * stretch_m / 100.0 <= 20000.0, "frames",
            "the drive would hold more than 20000 objects: use fewer frames or lower densities");
}

void check_lidar(const Scenario& s, Checks& c) {
    const LidarConfig& l = s.lidar;
    c.check(!l.name.empty(), "lidar.name", "must not be empty");
    c.positive(l.height_m, "lidar.height_m");
    c.check(l.beams >= 1 && l.beams <= 512, "lidar.beams", "must lie in 1..512");
    c.check(l.min_elevation_deg < l.max_elevation_deg && l.min_elevation_deg > -90.0 &&
                l.max_elevation_deg < 90.0,
            "lidar.max_elevation_deg", "must exceed min_elevation_deg, both within (-90, 90)");
    c.check(l.azimuth_steps >= 8 && l.azimuth_steps <= 20000, "lidar.azimuth_steps",
            "must lie in 8..20000");
    c.positive(l.max_range_m, "lidar.max_range_m");
    c.check(l.min_range_m >= 0.0 && l.min_range_m < l.max_range_m, "lidar.min_range_m",
            "must lie in [0, max_range_m)");
    c.non_negative(l.range_noise_m, "lidar.range_noise_m");
    c.check(l.dropout >= 0.0 && l.dropout < 1.0, "lidar.dropout", "must lie in [0, 1)");
    c.non_negative(l.intensity_noise, "lidar.intensity_noise");
}

void check_cameras(const Scenario& s, Checks& c) {
    const CameraConfig& cam = s.cameras;
    c.check(cam.width_px >= 8 && cam.width_px <= 8192, "cameras.width_px", "must lie in 8..8192");
    c.check(cam.height_px >= 8 && cam.height_px <= 8192, "cameras.height_px",
            "must lie in 8..8192");
    c.positive(cam.height_m, "cameras.height_m");
    c.check(cam.front_hfov_deg > 5.0 && cam.front_hfov_deg < 150.0, "cameras.front_hfov_deg",
            "must lie in (5, 150)");
    c.check(cam.side_hfov_deg > 5.0 && cam.side_hfov_deg < 150.0, "cameras.side_hfov_deg",
            "must lie in (5, 150)");
    for (const auto& [value, key] : {std::pair{cam.k1, "k1"},
                                     {cam.k2, "k2"},
                                     {cam.p1, "p1"},
                                     {cam.p2, "p2"},
                                     {cam.k3, "k3"}}) {
        c.check(std::isfinite(value) && std::abs(value) < 1.0, std::string("cameras.") + key,
                "must lie in (-1, 1)");
    }
    c.non_negative(cam.texture_noise, "cameras.texture_noise");
    c.non_negative(cam.pixel_noise, "cameras.pixel_noise");
}

void check_occupancy(const Scenario& s, Checks& c) {
    const OccupancyConfig& o = s.occupancy;
    c.check(o.voxel_m >= 0.05 && o.voxel_m <= 5.0, "occupancy.voxel_m", "must lie in [0.05, 5]");
    c.check(o.max_x_m > o.min_x_m && o.max_y_m > o.min_y_m && o.max_z_m > o.min_z_m,
            "occupancy.max_x_m", "each max must exceed its min");
    const double voxels = (o.max_x_m - o.min_x_m) * (o.max_y_m - o.min_y_m) *
                          (o.max_z_m - o.min_z_m) / (o.voxel_m * o.voxel_m * o.voxel_m);
    c.check(voxels <= 5.0e7, "occupancy.voxel_m", "the grid would exceed 50 million voxels");
    c.check(o.camera_ray_stride_px >= 1 && o.camera_ray_stride_px <= 64,
            "occupancy.camera_ray_stride_px", "must lie in 1..64");
}

void check_truth(const Scenario& s, Checks& c) {
    c.positive(s.truth.box_range_m, "truth.box_range_m");
    c.non_negative(s.truth.parallax_margin_m, "truth.parallax_margin_m");
}

}  // namespace

std::string validate_scenario(const Scenario& s) {
    Checks c;
    for (const auto& check_section : {check_drive, check_street, check_ego, check_population,
                                      check_lidar, check_cameras, check_occupancy, check_truth})
        check_section(s, c);
    return c.problem();
}

}  // namespace zopp::synth
