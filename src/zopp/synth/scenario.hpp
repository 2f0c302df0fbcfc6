// SPDX-License-Identifier: MIT
// A scenario: every parameter of the synthetic world and its sensors. The defaults are the
// built-in `default` scenario (scenarios/default.yaml restates them with comments); other
// scenarios are files laid over these defaults. The key tables of pipeline/synth_scenario.cpp name
// every key once, so the configuration tree, the reader and the documentation cannot drift apart.
#pragma once

#include <cstdint>
#include <string>

namespace zopp::synth {

/// The street: a straight road along world +x with cross streets, curbs, sidewalks, buildings.
struct StreetConfig {
    int lanes_per_direction = 2;
    double lane_width_m = 3.5;
    double parking_lane_width_m = 2.5;  ///< on each side, part of the road, parked cars stand here
    double curb_height_m = 0.15;
    double curb_width_m = 0.3;  ///< the curb's top strip, labelled curb, part of the sidewalk
    double sidewalk_width_m = 4.0;
    double walkable_width_m = 3.0;  ///< walkable ground between sidewalk and buildings (minimum)
    double cross_street_spacing_m = 120.0;  ///< distance between cross streets along the street
    double cross_street_width_m = 12.0;     ///< road width of a cross street
    double first_cross_street_m = 30.0;     ///< world x of the first cross street (ego starts at 0)
    double building_setback_max_m = 6.0;    ///< extra setback beyond the walkable strip, random
    double building_height_min_m = 6.0;
    double building_height_max_m = 24.0;
    double building_length_min_m = 8.0;
    double building_length_max_m = 30.0;
    double building_gap_max_m = 6.0;  ///< gaps between buildings show the ground beyond
    double tree_pit_size_m = 1.2;     ///< square of other_ground around each street tree
    double lane_marker_width_m = 0.15;
};

/// The ego vehicle: drives the street along +x in a lane of its direction.
struct EgoConfig {
    double speed_mps = 8.0;
    int lane = 0;                    ///< 0 = the lane next to the centre line
    double lateral_wobble_m = 0.15;  ///< slow sine drift inside the lane, so poses are not trivial
    double wobble_period_s = 7.0;
};

/// How many objects of each kind, per 100 m of street, over the stretch the ego sees (from
/// view_behind_m behind its start to view_ahead_m ahead of its end).
struct PopulationConfig {
    double view_behind_m = 60.0;
    double view_ahead_m = 90.0;
    double parked_vehicles = 9.0;
    double moving_vehicles = 6.0;
    double oncoming_fraction = 0.5;   ///< of moving vehicles, in the opposite direction
    double turning_fraction = 0.3;    ///< of moving vehicles near a cross street, turning into it
    double stopping_fraction = 0.35;  ///< of moving agents, stopping for a while then starting
    double lane_change_fraction = 0.2;
    double pedestrians = 9.0;
    double crossing_fraction = 0.3;   ///< of pedestrians, crossing the street
    double standing_fraction = 0.25;  ///< of pedestrians, standing still
    double cyclists = 2.0;
    double motorcyclists = 1.5;
    double parked_bicycles = 1.5;
    double trees = 8.0;
    double bushes = 6.0;
    double poles = 6.0;
    double signs = 4.0;
    double cones = 4.0;
    double truck_fraction = 0.12;  ///< vehicle shapes: the rest are cars
    double bus_fraction = 0.06;
    double other_vehicle_fraction = 0.06;
    double vehicle_speed_min_mps = 5.0;
    double vehicle_speed_max_mps = 12.0;
    double distance_scale = 1.0;  ///< >1 spreads objects away from the ego path (sparse-far)
};

/// The spinning LiDAR on the roof.
struct LidarConfig {
    std::string name = "TOP";
    double x_m = 1.5;
    double height_m = 2.1;  ///< above the ground; higher than the cameras: parallax occlusion
    int beams = 64;
    double min_elevation_deg = -17.6;
    double max_elevation_deg = 2.4;
    int azimuth_steps = 2650;  ///< rays per beam per revolution
    double max_range_m = 75.0;
    double min_range_m = 1.0;
    double range_noise_m = 0.02;  ///< standard deviation, truncated at 3 sigma
    double dropout = 0.03;        ///< probability that a return is lost
    double intensity_noise = 0.03;
};

/// The five cameras (FRONT, FRONT_LEFT, FRONT_RIGHT, SIDE_LEFT, SIDE_RIGHT).
struct CameraConfig {
    int width_px = 320;
    int height_px = 200;
    double x_m = 1.6;
    double height_m = 1.6;
    double front_hfov_deg = 50.0;  ///< FRONT, FRONT_LEFT, FRONT_RIGHT
    double side_hfov_deg = 60.0;   ///< SIDE_LEFT, SIDE_RIGHT
    double front_side_yaw_deg = 45.0;
    double side_yaw_deg = 90.0;
    double k1 = -0.05;  ///< radial-tangential distortion (0 everywhere: an ideal pinhole)
    double k2 = 0.01;
    double p1 = 0.0;
    double p2 = 0.0;
    double k3 = 0.0;
    double texture_noise = 0.06;  ///< amplitude of the surface texture (fraction of albedo)
    double pixel_noise = 2.0;     ///< sensor noise, standard deviation in grey levels
    double sun_elevation_deg = 50.0;
    double sun_azimuth_deg = 30.0;
};

/// The Occ3D grid of the ground truth, in each frame's vehicle frame.
struct OccupancyConfig {
    double voxel_m = 0.4;
    double min_x_m = -40.0;
    double min_y_m = -40.0;
    double min_z_m = -1.0;
    double max_x_m = 40.0;
    double max_y_m = 40.0;
    double max_z_m = 5.4;
    int camera_ray_stride_px = 2;  ///< camera visibility traced through every n-th pixel
};

/// What goes into boxes.json.
struct TruthConfig {
    double box_range_m = 75.0;  ///< thing objects farther than this from the LiDAR are not boxed
    double parallax_margin_m = 0.5;  ///< depth gap that counts a point as hidden from a camera
};

struct Scenario {
    std::string name = "default";
    int frames = 50;
    double frame_rate_hz = 10.0;
    StreetConfig street;
    EgoConfig ego;
    PopulationConfig population;
    LidarConfig lidar;
    CameraConfig cameras;
    OccupancyConfig occupancy;
    TruthConfig truth;
};

/// The first problem of a scenario ("lidar.beams: must be at least 1"), or empty if it is usable.
[[nodiscard]] std::string validate_scenario(const Scenario& scenario);

}  // namespace zopp::synth
