// SPDX-License-Identifier: MIT
#include "zopp/pipeline/synth_scenario.hpp"

#include <string>
#include <type_traits>

#include "zopp/io/error.hpp"
#include "zopp/pipeline/builtin_scenarios.hpp"
#include "zopp/pipeline/config.hpp"
#include "zopp/pipeline/config_table.hpp"

namespace zopp::pipeline {
namespace {

using Json = nlohmann::json;

// The scenario's keys, one table per section (pipeline/config_table.hpp): the tree both ways
// and the tables of docs/synth.md come from here; the defaults are synth::Scenario's.
template <typename Visit>
void for_each_key(synth::Scenario& s, Visit&& visit) {  // the top level
    visit("name", s.name, "the scenario's name (a file without one: its stem)");
    visit("frames", s.frames, "frames when --frames is not given");
    visit("frame_rate_hz", s.frame_rate_hz, "LiDAR and camera rate");
}

template <typename Visit>
void for_each_key(synth::StreetConfig& c, Visit&& visit) {
    visit("lanes_per_direction", c.lanes_per_direction, "driving lanes each way");
    visit("lane_width_m", c.lane_width_m, "width of a driving lane");
    visit("parking_lane_width_m", c.parking_lane_width_m,
          "per side, part of the road; parked vehicles stand here");
    visit("curb_height_m", c.curb_height_m, "the step between road and sidewalk");
    visit("curb_width_m", c.curb_width_m, "the curb's top strip (class curb)");
    visit("sidewalk_width_m", c.sidewalk_width_m, "sidewalk width, curb included");
    visit("walkable_width_m", c.walkable_width_m,
          "walkable ground between sidewalk and buildings (minimum)");
    visit("cross_street_spacing_m", c.cross_street_spacing_m, "distance between cross streets");
    visit("cross_street_width_m", c.cross_street_width_m, "road width of a cross street");
    visit("first_cross_street_m", c.first_cross_street_m,
          "world x of the first cross street; the ego starts at x = 0");
    visit("building_setback_max_m", c.building_setback_max_m,
          "random extra setback beyond the walkable strip");
    visit("building_height_min_m", c.building_height_min_m, "building heights, uniform");
    visit("building_height_max_m", c.building_height_max_m, "upper bound");
    visit("building_length_min_m", c.building_length_min_m, "building lengths, uniform");
    visit("building_length_max_m", c.building_length_max_m, "upper bound");
    visit("building_gap_max_m", c.building_gap_max_m, "gaps between buildings show what is beyond");
    visit("tree_pit_size_m", c.tree_pit_size_m, "other_ground square around each street tree");
    visit("lane_marker_width_m", c.lane_marker_width_m, "width of the painted lane markers");
}

template <typename Visit>
void for_each_key(synth::EgoConfig& c, Visit&& visit) {
    visit("speed_mps", c.speed_mps, "the ego's speed along +x");
    visit("lane", c.lane, "its lane; 0 = next to the centre line");
    visit("lateral_wobble_m", c.lateral_wobble_m,
          "slow sine drift inside the lane, so poses are not trivial");
    visit("wobble_period_s", c.wobble_period_s, "period of that drift");
}

template <typename Visit>
void for_each_key(synth::PopulationConfig& c, Visit&& visit) {
    visit("view_behind_m", c.view_behind_m, "populated from this far behind the ego's start");
    visit("view_ahead_m", c.view_ahead_m, "to this far ahead of its end");
    visit("parked_vehicles", c.parked_vehicles, "per 100 m of street");
    visit("moving_vehicles", c.moving_vehicles, "per 100 m");
    visit("oncoming_fraction", c.oncoming_fraction, "of moving vehicles, the other direction");
    visit("turning_fraction", c.turning_fraction,
          "of moving vehicles near a cross street, turning into it");
    visit("stopping_fraction", c.stopping_fraction,
          "of moving agents, braking to a standstill, waiting, starting again");
    visit("lane_change_fraction", c.lane_change_fraction, "of moving vehicles, changing lane");
    visit("pedestrians", c.pedestrians, "per 100 m");
    visit("crossing_fraction", c.crossing_fraction, "of pedestrians, crossing the street");
    visit("standing_fraction", c.standing_fraction, "of pedestrians, standing still");
    visit("cyclists", c.cyclists, "per 100 m");
    visit("motorcyclists", c.motorcyclists, "per 100 m");
    visit("parked_bicycles", c.parked_bicycles, "per 100 m");
    visit("trees", c.trees, "per 100 m");
    visit("bushes", c.bushes, "per 100 m");
    visit("poles", c.poles, "per 100 m");
    visit("signs", c.signs, "per 100 m");
    visit("cones", c.cones, "per 100 m");
    visit("truck_fraction", c.truck_fraction, "of vehicles, trucks (the rest are cars)");
    visit("bus_fraction", c.bus_fraction, "of vehicles, buses");
    visit("other_vehicle_fraction", c.other_vehicle_fraction, "of vehicles, other vehicles");
    visit("vehicle_speed_min_mps", c.vehicle_speed_min_mps, "moving vehicles' speeds, uniform");
    visit("vehicle_speed_max_mps", c.vehicle_speed_max_mps, "upper bound");
    visit("distance_scale", c.distance_scale,
          "> 1 keeps things (distance_scale - 1) * 20 m from the ego path (sparse-far)");
}

template <typename Visit>
void for_each_key(synth::LidarConfig& c, Visit&& visit) {
    visit("name", c.name, "the LiDAR's name in sequence.json");
    visit("x_m", c.x_m, "mount position along x, vehicle frame");
    visit("height_m", c.height_m,
          "above the ground; higher than the cameras: parallax occlusion is real");
    visit("beams", c.beams, "rows of the scan");
    visit("min_elevation_deg", c.min_elevation_deg, "lowest beam");
    visit("max_elevation_deg", c.max_elevation_deg, "highest beam");
    visit("azimuth_steps", c.azimuth_steps, "rays per beam per revolution");
    visit("max_range_m", c.max_range_m, "no return beyond");
    visit("min_range_m", c.min_range_m, "no return closer");
    visit("range_noise_m", c.range_noise_m, "standard deviation, truncated at 3 sigma");
    visit("dropout", c.dropout, "base probability of a lost return");
    visit("intensity_noise", c.intensity_noise, "standard deviation of the intensity");
}

template <typename Visit>
void for_each_key(synth::CameraConfig& c, Visit&& visit) {
    visit("width_px", c.width_px, "image width of every camera");
    visit("height_px", c.height_px, "image height of every camera");
    visit("x_m", c.x_m, "mount position along x, vehicle frame");
    visit("height_m", c.height_m, "above the ground");
    visit("front_hfov_deg", c.front_hfov_deg, "FRONT, FRONT_LEFT, FRONT_RIGHT");
    visit("side_hfov_deg", c.side_hfov_deg, "SIDE_LEFT, SIDE_RIGHT");
    visit("front_side_yaw_deg", c.front_side_yaw_deg, "yaw of FRONT_LEFT / FRONT_RIGHT");
    visit("side_yaw_deg", c.side_yaw_deg, "yaw of SIDE_LEFT / SIDE_RIGHT");
    visit("k1", c.k1, "radial-tangential distortion; all 0 = an ideal pinhole");
    visit("k2", c.k2, "radial distortion");
    visit("p1", c.p1, "tangential distortion");
    visit("p2", c.p2, "tangential distortion");
    visit("k3", c.k3, "radial distortion");
    visit("texture_noise", c.texture_noise, "surface texture amplitude (fraction of albedo)");
    visit("pixel_noise", c.pixel_noise, "sensor noise, standard deviation in grey levels");
    visit("sun_elevation_deg", c.sun_elevation_deg, "the sun's elevation (shading, shadows)");
    visit("sun_azimuth_deg", c.sun_azimuth_deg, "the sun's azimuth");
}

template <typename Visit>
void for_each_key(synth::OccupancyConfig& c, Visit&& visit) {
    visit("voxel_m", c.voxel_m, "voxel edge of the truth grid (Occ3D)");
    visit("min_x_m", c.min_x_m, "grid extent along x, vehicle frame");
    visit("min_y_m", c.min_y_m, "along y");
    visit("min_z_m", c.min_z_m, "along z");
    visit("max_x_m", c.max_x_m, "grid extent along x, vehicle frame");
    visit("max_y_m", c.max_y_m, "along y");
    visit("max_z_m", c.max_z_m, "along z");
    visit("camera_ray_stride_px", c.camera_ray_stride_px,
          "camera visibility traced through every n-th pixel");
}

template <typename Visit>
void for_each_key(synth::TruthConfig& c, Visit&& visit) {
    visit("box_range_m", c.box_range_m, "things farther than this from the LiDAR get no box");
    visit("parallax_margin_m", c.parallax_margin_m,
          "depth gap that makes a LiDAR point hidden from a camera");
}

constexpr auto kKeys = [](auto& c, auto&& visit) { for_each_key(c, visit); };

// The sections in file order: f(name, section) for each ("" = the top level).
template <typename ScenarioT, typename F>
void for_each_section(ScenarioT& s, F&& f) {
    f("", s);
    f("street", s.street);
    f("ego", s.ego);
    f("population", s.population);
    f("lidar", s.lidar);
    f("cameras", s.cameras);
    f("occupancy", s.occupancy);
    f("truth", s.truth);
}
}  // namespace

Json scenario_to_json(const synth::Scenario& scenario) {
    Json tree = Json::object();
    for_each_section(scenario, [&](const char* name, const auto& section) {
        if (name[0] == '\0') {
            tree.update(config_to_json(scenario, kKeys));
        } else {
            tree[name] = config_to_json(section, kKeys);
        }
    });
    return tree;
}

synth::Scenario scenario_from_json(const Json& tree, const std::filesystem::path& source) {
    synth::Scenario scenario;
    for_each_section(scenario, [&](const char* name, auto& section) {
        if (name[0] == '\0') {
            read_config_keys(tree, "", scenario, kKeys, source);
        } else {
            read_config_keys(tree.at(name), name, section, kKeys, source);
        }
    });
    if (const std::string problem = synth::validate_scenario(scenario); !problem.empty()) {
        throw io::InputError(source, problem);
    }
    return scenario;
}

std::string scenario_config_tables() {
    std::string out;
    synth::Scenario defaults;
    for_each_section(defaults, [&](const char* name, auto& section) {
        using Section = std::decay_t<decltype(section)>;
        out += (out.empty() ? "" : "\n") + std::string(name[0] ? "`" : "") +
               (name[0] ? std::string(name) + "`" : std::string("The top level")) + ":\n\n" +
               config_markdown_table<Section>(kKeys);
    });
    return out;
}

std::vector<std::string> builtin_scenario_names() {
    std::vector<std::string> names;
    for (const EmbeddedFile& file : kBuiltinScenarios)
        names.emplace_back(file.name);
    return names;
}

std::string_view builtin_scenario_text(std::string_view name) {
    for (const EmbeddedFile& file : kBuiltinScenarios) {
        if (file.name == name) return file.text;
    }
    return {};
}

synth::Scenario load_scenario(const std::string& name_or_file) {
    const Json defaults = scenario_to_json(synth::Scenario{});
    const std::string_view builtin = builtin_scenario_text(name_or_file);
    if (!builtin.empty()) {
        const std::filesystem::path source = "scenarios/" + name_or_file + ".yaml";
        const Json overlay = parse_config_text(std::string(builtin), source);
        return scenario_from_json(overlay_config(defaults, overlay, source), source);
    }
    const std::filesystem::path path = name_or_file;
    const bool looks_like_file = name_or_file.find('/') != std::string::npos ||
                                 path.has_extension() || std::filesystem::exists(path);
    if (!looks_like_file) {
        std::string names;
        for (const std::string& name : builtin_scenario_names())
            names += (names.empty() ? "" : ", ") + name;
        throw io::InputError("--scenario", "unknown scenario '" + name_or_file + "' (built-in: " +
                                               names + "; or the path of a .yaml or .json file)");
    }
    Json overlay = load_config_file(path);
    if (!overlay.contains("name")) overlay["name"] = path.stem().string();
    return scenario_from_json(overlay_config(defaults, overlay, path), path);
}

}  // namespace zopp::pipeline
