// SPDX-License-Identifier: MIT
// The world generator: places the ego's drive, the static world and the moving agents of a
// scenario, in a fixed order of random draws (the same scenario and seed give the same world).
// Internal to zopp::synth (generate_world in world.cpp is the interface). Its methods live in
// generator.cpp (the ego and bookkeeping), generator_static.cpp (buildings, vegetation, poles,
// lights, parked objects) and generator_agents.cpp (pedestrians, traffic, two-wheelers).
#pragma once

#include <cstdint>
#include <numbers>
#include <optional>
#include <vector>

#include "zopp/synth/footprint.hpp"
#include "zopp/synth/world.hpp"

namespace zopp::synth::detail {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kStrideM = 1.4;  // a walking pedestrian's legs swing once per stride

class Generator {
  public:
    Generator(const Scenario& scenario, std::uint64_t seed, World& world);

    void run();

  private:
    const Scenario& s_;
    World& w_;
    Rng rng_;
    std::vector<double> times_;
    double duration_s_ = 0.0;
    double ego_end_x_ = 0.0;
    double x_lo_ = 0.0;
    double x_hi_ = 0.0;
    double max_closing_m_ = 1.0;
    bool near_ego_ = false;  ///< random_x() draws along the ego's drive only
    std::vector<Taken> taken_;
    std::vector<Pose2> ego_;

    const StreetLayout& street() const { return w_.street; }
    double road_half() const { return street().road_half_m(); }
    double lanes_half() const { return s_.street.lanes_per_direction * s_.street.lane_width_m; }

    // Objects per 100 m over the visible stretch, rounded stochastically.
    int count(double per_100m);

    // ---- ego ----
    void make_ego();

    // ---- bookkeeping ----
    // What an object occupies on the ground: the extent of its parts that start below 2 m. An
    // arm or a traffic light over the road leaves the lanes free for traffic; a light hanging at
    // 4.7 m has no footprint at all (an empty one).
    static Footprint footprint(const ObjectModel& model,
                               const std::vector<AgentState>& states,
                               double margin);

    bool is_free(const Footprint& fp) const;

    // sparse-far: things keep a distance from the ego's path.
    bool far_enough(const std::vector<AgentState>& states) const;

    // Adds the agent if its footprint is free (check = true); returns whether it was added.
    bool add_agent(ObjectModel model,
                   std::vector<AgentState> states,
                   core::MotionState motion,
                   double margin,
                   bool check = true);

    bool add_static(ObjectModel model, const Pose2& pose, double margin, bool check = true);

    void add_stuff(const std::vector<Part>& parts, const Pose2& pose);

    std::vector<AgentState> drive(const Path& path, const SpeedProfile& profile, bool walking);

    double random_x();

    // Half of the stopping agents brake to a standstill, wait and drive on; the other half wait
    // at the start (in a queue, at a light) and then pull away. Both happen within the sequence.
    void stop_or_start(SpeedProfile& profile);
    // A sidewalk position keeps clear of the cross streets and their corners.
    bool near_cross(double x, double margin) const;

    // ---- static world ----
    void make_buildings();

    void make_trees_and_bushes();

    // Places an object whose local point `anchor` (object frame) must land on `at`.
    static Pose2 anchored(const Eigen::Vector2d& at, const Eigen::Vector2d& anchor, double yaw);

    void make_poles_and_signs();

    void make_traffic_lights();

    ObjectModel random_vehicle(bool parked);

    void make_parked_vehicles();

    void make_cones();

    void make_parked_bicycles();

    double sidewalk_y(double side);

    void make_pedestrians(bool walking);

    // The smallest right-turn radius into cross street xk that clears the inside curb corner.
    std::optional<double> turn_radius(double lane_y, double half_width) const;

    void make_moving_vehicles();

    void make_two_wheelers(bool motor);

    // A vehicle (or two-wheeler) driving the street: straight, changing lanes or turning right
    // into a cross street, maybe stopping and starting again.
    bool try_drive(ObjectModel model, double margin, bool bicycle);
};

}  // namespace zopp::synth::detail
