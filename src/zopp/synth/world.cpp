// SPDX-License-Identifier: MIT
#include "zopp/synth/world.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

namespace zopp::synth {
namespace {

using core::ClassId;
constexpr double kPi = std::numbers::pi;
constexpr double kStrideM = 1.4;  // a walking pedestrian's legs swing once per stride

// ---- 2D footprints, to keep objects from overlapping each other and the ego --------------------

struct Rect {
    Eigen::Vector2d center;
    double half_length;
    double half_width;
    double c;
    double s;
    double radius;  ///< of the circumscribed circle, for a cheap first test
};

Rect make_rect(const Pose2& pose, double half_length, double half_width) {
    return {{pose.x, pose.y},
            half_length,
            half_width,
            std::cos(pose.yaw_rad),
            std::sin(pose.yaw_rad),
            std::hypot(half_length, half_width)};
}

// Separating axis test on the four edge normals.
bool overlap(const Rect& a, const Rect& b) {
    const Eigen::Vector2d d = b.center - a.center;
    const double reach = a.radius + b.radius;
    if (d.squaredNorm() > reach * reach) return false;
    const Eigen::Vector2d axes[4] = {{a.c, a.s}, {-a.s, a.c}, {b.c, b.s}, {-b.s, b.c}};
    for (const Eigen::Vector2d& axis : axes) {
        const double ra = a.half_length * std::abs(axis.dot(Eigen::Vector2d(a.c, a.s))) +
                          a.half_width * std::abs(axis.dot(Eigen::Vector2d(-a.s, a.c)));
        const double rb = b.half_length * std::abs(axis.dot(Eigen::Vector2d(b.c, b.s))) +
                          b.half_width * std::abs(axis.dot(Eigen::Vector2d(-b.s, b.c)));
        if (std::abs(d.dot(axis)) > ra + rb) return false;
    }
    return true;
}

/// The rectangles an object covers: one if it is static, one per frame if it moves.
using Footprint = std::vector<Rect>;

/// A footprint with the bounding rectangle of all its frames, to skip far pairs cheaply (the
/// generation stays fast for long sequences with thousands of objects).
struct Taken {
    Footprint rects;
    Eigen::Vector2d lo;
    Eigen::Vector2d hi;
};

Taken with_bounds(Footprint rects) {
    Taken t{std::move(rects), Eigen::Vector2d::Constant(1e300), Eigen::Vector2d::Constant(-1e300)};
    for (const Rect& r : t.rects) {
        const double reach = r.half_length + r.half_width;
        t.lo = t.lo.cwiseMin(r.center - Eigen::Vector2d::Constant(reach));
        t.hi = t.hi.cwiseMax(r.center + Eigen::Vector2d::Constant(reach));
    }
    return t;
}

// Whether two footprints overlap in any frame. max_closing_m bounds how much the gap between
// two objects can shrink from one frame to the next, so frames where they are far apart are
// skipped in strides (long sequences stay fast).
bool overlap(const Footprint& a, const Footprint& b, double max_closing_m) {
    const std::size_t n = std::max(a.size(), b.size());
    std::size_t i = 0;
    while (i < n) {
        const Rect& ra = a[std::min(i, a.size() - 1)];
        const Rect& rb = b[std::min(i, b.size() - 1)];
        const double gap = (rb.center - ra.center).norm() - ra.radius - rb.radius;
        if (gap <= 0.0) {
            if (overlap(ra, rb)) return true;
            ++i;
        } else {
            i += 1 + static_cast<std::size_t>(gap / max_closing_m);
        }
    }
    return false;
}

// ---- the generator ----------------------------------------------------------------------------

class Generator {
  public:
    Generator(const Scenario& scenario, std::uint64_t seed, World& world)
        : s_(scenario), w_(world), rng_(hash_key(seed, 0x5EED)) {
        const auto n = static_cast<std::size_t>(scenario.frames);
        times_.resize(n);
        for (std::size_t f = 0; f < n; ++f)
            times_[f] = static_cast<double>(f) / scenario.frame_rate_hz;
        duration_s_ = times_.back();
        ego_end_x_ = scenario.ego.speed_mps * duration_s_;
        x_lo_ = -scenario.population.view_behind_m;
        x_hi_ = ego_end_x_ + scenario.population.view_ahead_m;
        // Nothing moves faster than the fastest vehicle, a cyclist (7 m/s) or the ego.
        const double fastest = std::max(
            {scenario.population.vehicle_speed_max_mps + 1.0, 7.0, scenario.ego.speed_mps + 1.0});
        max_closing_m_ = 2.0 * fastest / scenario.frame_rate_hz + 1e-6;
    }

    void run() {
        make_ego();
        make_buildings();
        make_trees_and_bushes();
        make_poles_and_signs();
        make_traffic_lights();
        make_parked_vehicles();
        make_cones();
        make_parked_bicycles();
        make_pedestrians(/*walking=*/false);
        make_moving_vehicles();
        make_two_wheelers(/*motor=*/true);
        make_two_wheelers(/*motor=*/false);
        make_pedestrians(/*walking=*/true);
    }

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
    int count(double per_100m) {
        const double expected = per_100m * (x_hi_ - x_lo_) / 100.0;
        return static_cast<int>(std::floor(expected + rng_.uniform()));
    }

    // ---- ego ----
    void make_ego() {
        const double y0 = street().lane_center_y(+1, s_.ego.lane);
        const double omega = 2.0 * kPi / s_.ego.wobble_period_s;
        const double a = s_.ego.lateral_wobble_m;
        const double v = s_.ego.speed_mps;
        for (std::size_t f = 0; f < times_.size(); ++f) {
            const double t = times_[f];
            Pose2 pose{v * t, y0 + a * std::sin(omega * t), 0.0};
            pose.yaw_rad = std::atan2(a * omega * std::cos(omega * t), std::max(v, 1e-3));
            if (v < 1e-6) pose.yaw_rad = 0.0;
            ego_.push_back(pose);
            core::FramePose frame;
            frame.index = f;
            frame.timestamp_s = t;
            frame.T_world_vehicle = core::SE3::from_yaw(pose.yaw_rad, {pose.x, pose.y, 0.0});
            w_.ego_poses.push_back(frame);
        }
        // The ego's body (rear axle origin, 4.8 m long, 2 m wide) plus a margin.
        Footprint ego;
        for (const Pose2& pose : ego_) {
            Rect r = make_rect(pose, 2.4 + 0.8, 1.0 + 0.4);
            r.center += 1.4 * Eigen::Vector2d(r.c, r.s);
            ego.push_back(r);
        }
        taken_.push_back(with_bounds(std::move(ego)));
    }

    // ---- bookkeeping ----
    // What an object occupies on the ground: the extent of its parts that start below 2 m. An
    // arm or a traffic light over the road leaves the lanes free for traffic; a light hanging at
    // 4.7 m has no footprint at all (an empty one).
    static Footprint footprint(const ObjectModel& model,
                               const std::vector<AgentState>& states,
                               double margin) {
        constexpr double kHeadroomM = 2.0;
        Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e300);
        Eigen::Vector2d hi = Eigen::Vector2d::Constant(-1e300);
        for (const Part& part : model.parts) {
            const bool frustum = part.shape == Shape::kFrustum;
            const double bottom = frustum ? part.center.z() : part.center.z() - part.half.z();
            if (bottom >= kHeadroomM) continue;
            const Eigen::Vector2d reach =
                frustum ? Eigen::Vector2d::Constant(std::max(part.half.x(), part.half.y()))
                        : Eigen::Vector2d(part.half.x() + part.swing_m, part.half.y());
            lo = lo.cwiseMin(part.center.head<2>() - reach);
            hi = hi.cwiseMax(part.center.head<2>() + reach);
        }
        Footprint fp;
        if (lo.x() > hi.x()) return fp;
        const Eigen::Vector2d offset = 0.5 * (lo + hi);
        const Eigen::Vector2d half = 0.5 * (hi - lo) + Eigen::Vector2d::Constant(margin);
        for (const AgentState& st : states) {
            const double c = std::cos(st.pose.yaw_rad);
            const double sn = std::sin(st.pose.yaw_rad);
            const Pose2 center{st.pose.x + c * offset.x() - sn * offset.y(),
                               st.pose.y + sn * offset.x() + c * offset.y(), st.pose.yaw_rad};
            fp.push_back(make_rect(center, half.x(), half.y()));
        }
        return fp;
    }

    bool is_free(const Footprint& fp) const {
        const Taken candidate = with_bounds(fp);
        return std::none_of(taken_.begin(), taken_.end(), [&](const Taken& other) {
            const bool near = (candidate.lo.array() <= other.hi.array()).all() &&
                              (other.lo.array() <= candidate.hi.array()).all();
            return near && overlap(candidate.rects, other.rects, max_closing_m_);
        });
    }

    // sparse-far: things keep a distance from the ego's path.
    bool far_enough(const std::vector<AgentState>& states) const {
        const double min_d = (s_.population.distance_scale - 1.0) * 20.0;
        if (min_d <= 0.0) return true;
        for (std::size_t f = 0; f < ego_.size(); ++f) {
            const Pose2& p = states[std::min(f, states.size() - 1)].pose;
            if (std::hypot(p.x - ego_[f].x, p.y - ego_[f].y) < min_d) return false;
        }
        return true;
    }

    // Adds the agent if its footprint is free (check = true); returns whether it was added.
    bool add_agent(ObjectModel model,
                   std::vector<AgentState> states,
                   core::MotionState motion,
                   double margin,
                   bool check = true) {
        Footprint fp = footprint(model, states, margin);
        if (check && ((!fp.empty() && !is_free(fp)) || !far_enough(states))) return false;
        if (!fp.empty()) taken_.push_back(with_bounds(std::move(fp)));
        Agent agent;
        agent.id = static_cast<std::uint32_t>(w_.agents.size() + 1);
        agent.model = std::move(model);
        agent.motion = motion;
        agent.states = std::move(states);
        w_.agents.push_back(std::move(agent));
        return true;
    }

    bool add_static(ObjectModel model, const Pose2& pose, double margin, bool check = true) {
        return add_agent(std::move(model), {AgentState{pose, 0.0, 0.0}}, core::MotionState::kStatic,
                         margin, check);
    }

    void add_stuff(const std::vector<Part>& parts, const Pose2& pose) {
        const double c = std::cos(pose.yaw_rad);
        const double sn = std::sin(pose.yaw_rad);
        const double z0 = street().height_m(pose.x, pose.y);
        for (const Part& part : parts) {
            Primitive p;
            p.shape = part.shape;
            p.center = {pose.x + c * part.center.x() - sn * part.center.y(),
                        pose.y + sn * part.center.x() + c * part.center.y(), z0 + part.center.z()};
            p.half = part.half;
            p.set_yaw(pose.yaw_rad + part.yaw_rad);
            p.class_id = part.class_id;
            p.instance = 0;
            p.material = part.material;
            w_.stuff.push_back(p);
        }
    }

    std::vector<AgentState> drive(const Path& path, const SpeedProfile& profile, bool walking) {
        const Travel travel = integrate_travel(profile, times_);
        std::vector<AgentState> states(times_.size());
        for (std::size_t f = 0; f < times_.size(); ++f) {
            states[f].pose = path.at(travel.s_m[f]);
            states[f].speed_mps = travel.speed_mps[f];
            states[f].phase_rad = walking ? 2.0 * kPi * travel.s_m[f] / kStrideM : 0.0;
        }
        return states;
    }

    double random_x() {
        if (near_ego_) return rng_.uniform(-20.0, ego_end_x_ + 30.0);
        return rng_.uniform(x_lo_, x_hi_);
    }

    // Half of the stopping agents brake to a standstill, wait and drive on; the other half wait
    // at the start (in a queue, at a light) and then pull away. Both happen within the sequence.
    void stop_or_start(SpeedProfile& profile) {
        if (rng_.chance(0.5)) {
            profile.start_at_s = rng_.uniform(0.1, 0.6) * duration_s_ + 1e-3;
        } else {
            profile.stops = true;
            profile.stop_at_s = rng_.uniform(0.0, 0.35) * duration_s_;
            profile.stop_duration_s = rng_.uniform(0.5, 2.0);
        }
    }
    // A sidewalk position keeps clear of the cross streets and their corners.
    bool near_cross(double x, double margin) const {
        return street().in_cross_band(x, margin + s_.street.sidewalk_width_m);
    }

    // ---- static world ----
    void make_buildings() {
        const StreetConfig& st = s_.street;
        const double clear = street().cross_half_m() + st.sidewalk_width_m + st.walkable_width_m;
        for (const double side : {-1.0, 1.0}) {
            double x = x_lo_ - 60.0;
            while (x < x_hi_ + 60.0) {
                const double length =
                    rng_.uniform(st.building_length_min_m, st.building_length_max_m);
                const double xk = street().nearest_cross_x(x + 0.5 * length);
                if (street().cross_half_m() > 0.0 && x < xk + clear && x + length > xk - clear) {
                    x = std::max(x, xk + clear) + 0.5;
                    continue;
                }
                const double depth = rng_.uniform(10.0, 18.0);
                const double height =
                    rng_.uniform(st.building_height_min_m, st.building_height_max_m);
                const double front =
                    street().building_zone_y() + 2.0 + rng_.uniform(0.0, st.building_setback_max_m);
                const Pose2 pose{x + 0.5 * length, side * (front + 0.5 * depth),
                                 side > 0.0 ? 0.0 : kPi};
                add_stuff(make_building(rng_, length, depth, height), pose);
                x += length + rng_.uniform(0.0, st.building_gap_max_m);
            }
        }
    }

    void make_trees_and_bushes() {
        const StreetConfig& st = s_.street;
        const int trees = count(s_.population.trees);
        for (int i = 0; i < trees; ++i) {
            for (int attempt = 0; attempt < 20; ++attempt) {
                const double side = rng_.sign();
                const double x = random_x();
                if (near_cross(x, 2.0)) continue;
                const double y =
                    side * (road_half() + st.curb_width_m + 0.5 * st.tree_pit_size_m + 0.2);
                const Pose2 pose{x, y, rng_.uniform(-kPi, kPi)};
                Footprint fp{make_rect(pose, 0.35 + 1.5, 0.35 + 0.3)};
                if (!is_free(fp)) continue;
                taken_.push_back(with_bounds(fp));
                add_stuff(make_tree(rng_), pose);
                w_.street.add_tree_pit(x, y);
                break;
            }
        }
        const int bushes = count(s_.population.bushes);
        for (int i = 0; i < bushes; ++i) {
            const double side = rng_.sign();
            const double x = random_x();
            if (near_cross(x, 1.0)) continue;
            const double y = side * (road_half() + st.sidewalk_width_m + 0.5 * st.walkable_width_m +
                                     rng_.uniform(-0.3, 0.3));
            add_stuff(make_bush(rng_), Pose2{x, y, rng_.uniform(-kPi, kPi)});
        }
    }

    // Places an object whose local point `anchor` (object frame) must land on `at`.
    static Pose2 anchored(const Eigen::Vector2d& at, const Eigen::Vector2d& anchor, double yaw) {
        const double c = std::cos(yaw);
        const double sn = std::sin(yaw);
        return {at.x() - (c * anchor.x() - sn * anchor.y()),
                at.y() - (sn * anchor.x() + c * anchor.y()), yaw};
    }

    void make_poles_and_signs() {
        const StreetConfig& st = s_.street;
        const int poles = count(s_.population.poles);
        for (int i = 0; i < poles; ++i) {
            for (int attempt = 0; attempt < 20; ++attempt) {
                const double side = rng_.sign();
                const double x = random_x();
                if (near_cross(x, 1.0)) continue;
                ObjectModel pole =
                    make_lamp_pole(rng_, rng_.uniform(6.5, 9.0), rng_.uniform(1.0, 2.0));
                const double x_pole = pole.parts.front().center.x();
                const double yaw =
                    side > 0.0 ? -0.5 * kPi : 0.5 * kPi;  // the arm reaches over the road
                const Pose2 pose =
                    anchored({x, side * (road_half() + st.curb_width_m + 0.3)}, {x_pole, 0.0}, yaw);
                if (add_static(std::move(pole), pose, 0.3)) break;
            }
        }
        const int signs = count(s_.population.signs);
        for (int i = 0; i < signs; ++i) {
            for (int attempt = 0; attempt < 20; ++attempt) {
                const double side = rng_.sign();
                const double x = random_x();
                if (near_cross(x, 0.5)) continue;
                const double height = rng_.uniform(2.3, 3.0);
                const double y = side * (road_half() + st.curb_width_m + 0.25);
                ObjectModel post = make_post(height, 0.04);
                if (!add_static(std::move(post), Pose2{x, y, 0.0}, 0.4)) continue;
                // The plate faces the traffic of its side of the street, just in front of the post.
                ObjectModel plate = make_sign_plate(rng_, 0.0);
                const double bottom = height - plate.size.z() + 0.05;
                plate.box_bottom_m = bottom;
                for (Part& part : plate.parts)
                    part.center.z() += bottom;
                const double facing = side < 0.0 ? -1.0 : 1.0;  // +x direction the plate faces
                add_static(std::move(plate), Pose2{x + facing * 0.08, y, facing > 0 ? 0.0 : kPi},
                           0.0, /*check=*/false);
                break;
            }
        }
    }

    void make_traffic_lights() {
        const StreetConfig& st = s_.street;
        if (street().cross_half_m() <= 0.0) return;
        for (double xk = street().nearest_cross_x(x_lo_); xk <= x_hi_;
             xk += st.cross_street_spacing_m) {
            if (xk < x_lo_) continue;
            for (const double d : {1.0, -1.0}) {
                // A corner pole before the intersection, its arm over the lanes of direction d.
                const Eigen::Vector2d at(xk - d * (street().cross_half_m() + 1.2),
                                         -d * (road_half() + 0.6));
                const double arm = road_half() + 0.6 - 0.5 * lanes_half();
                ObjectModel pole = make_lamp_pole(rng_, 6.2, arm);
                pole.parts.pop_back();  // no lamp head on a traffic light pole
                const double x_pole = pole.parts.front().center.x();
                const double pole_yaw = d * 0.5 * kPi;
                add_static(std::move(pole), anchored(at, {x_pole, 0.0}, pole_yaw), 0.3, false);
                const double facing_yaw = d > 0.0 ? kPi : 0.0;  // towards the approaching traffic
                // Overhead lights at 4.7 m: above the LiDAR's field of view at any distance in
                // range, so only the cameras see them.
                for (const double along : {arm - 0.3, 0.55 * arm}) {
                    add_static(make_traffic_light(4.7),
                               Pose2{at.x(), at.y() + d * along, facing_yaw}, 0.0, false);
                }
                // A low light on the pole itself, which the LiDAR does see.
                add_static(make_traffic_light(2.3), Pose2{at.x() - d * 0.32, at.y(), facing_yaw},
                           0.0, false);
            }
        }
    }

    ObjectModel random_vehicle(bool parked) {
        const PopulationConfig& p = s_.population;
        const double u = rng_.uniform();
        if (u < p.truck_fraction) return make_truck(rng_);
        if (u < p.truck_fraction + p.bus_fraction) {
            return parked ? make_car(rng_) : make_bus(rng_);
        }
        if (u < p.truck_fraction + p.bus_fraction + p.other_vehicle_fraction) {
            return make_other_vehicle(rng_);
        }
        return make_car(rng_);
    }

    void make_parked_vehicles() {
        const StreetConfig& st = s_.street;
        if (st.parking_lane_width_m < 2.0) return;
        const int n = count(s_.population.parked_vehicles);
        for (int i = 0; i < n; ++i) {
            for (int attempt = 0; attempt < 20; ++attempt) {
                const double side = rng_.sign();
                ObjectModel model = random_vehicle(true);
                const double x = random_x();
                if (street().in_cross_band(x, 0.5 * model.size.x() + 6.0)) continue;
                const double y = side * (road_half() - 0.5 * st.parking_lane_width_m +
                                         rng_.uniform(-0.15, 0.15));
                const double yaw = (side < 0.0 ? 0.0 : kPi) + rng_.uniform(-0.04, 0.04);
                if (add_static(std::move(model), Pose2{x, y, yaw}, 0.3)) break;
            }
        }
    }

    void make_cones() {
        int n = count(s_.population.cones);
        while (n > 0) {
            const int group = std::min(n, 3 + static_cast<int>(rng_.below(3)));
            const double side = rng_.sign();
            const double x0 = random_x();
            const double y = side * (lanes_half() + 0.35);
            for (int j = 0; j < group; ++j) {
                const double x = x0 + 2.5 * j;
                if (street().in_cross_band(x, 1.0)) continue;
                add_static(make_cone(rng_), Pose2{x, y, rng_.uniform(-kPi, kPi)}, 0.1);
            }
            n -= group;
        }
    }

    void make_parked_bicycles() {
        const int n = count(s_.population.parked_bicycles);
        for (int i = 0; i < n; ++i) {
            for (int attempt = 0; attempt < 20; ++attempt) {
                const double side = rng_.sign();
                const double x = random_x();
                if (near_cross(x, 0.5)) continue;
                const double y = side * (road_half() + s_.street.sidewalk_width_m - 0.7);
                const double yaw = rng_.chance(0.5) ? rng_.uniform(-0.3, 0.3) : 0.5 * kPi;
                if (add_static(make_parked_bicycle(rng_), Pose2{x, y, yaw}, 0.15)) break;
            }
        }
    }

    double sidewalk_y(double side) {
        const StreetConfig& st = s_.street;
        return side *
               (road_half() + st.curb_width_m + 0.5 +
                rng_.uniform(0.0, std::max(0.0, st.sidewalk_width_m - st.curb_width_m - 1.0)));
    }

    void make_pedestrians(bool walking) {
        const PopulationConfig& p = s_.population;
        const double share = walking ? 1.0 - p.standing_fraction : p.standing_fraction;
        const int n = count(p.pedestrians * share);
        for (int i = 0; i < n; ++i) {
            for (int attempt = 0; attempt < 30; ++attempt) {
                const double side = rng_.sign();
                if (!walking) {
                    const Pose2 pose{random_x(), sidewalk_y(side), rng_.uniform(-kPi, kPi)};
                    if (add_static(make_pedestrian(rng_, false), pose, 0.2)) break;
                    continue;
                }
                const double d = rng_.sign();
                SpeedProfile profile;
                profile.speed_mps = rng_.uniform(1.0, 1.6);
                profile.brake_mps2 = 1.5;
                profile.accel_mps2 = 1.0;
                const bool crossing = rng_.chance(p.crossing_fraction);
                if (!crossing && rng_.chance(p.stopping_fraction)) stop_or_start(profile);
                const double y = sidewalk_y(side);
                Pose2 start{random_x(), y, d > 0.0 ? 0.0 : kPi};
                Path path(start);
                if (crossing) {
                    // Walk, turn towards the road, cross it, turn back and walk on.
                    double x_cross = random_x();
                    if (rng_.chance(0.5) && street().cross_half_m() > 0.0) {
                        const double xk = street().nearest_cross_x(x_cross);
                        x_cross = xk + rng_.sign() * (street().cross_half_m() + 2.5);
                    }
                    const double walk = profile.speed_mps * rng_.uniform(0.1, 0.5) * duration_s_;
                    start.x = x_cross - d * (walk + 1.0);
                    path = Path(start);
                    const double sigma = -side * d;
                    path.straight(walk).turn(sigma * 0.5 * kPi, 1.0);
                    path.straight(2.0 * std::abs(y) - 2.0).turn(-sigma * 0.5 * kPi, 1.0);
                }
                path.straight(1000.0);
                auto states = drive(path, profile, true);
                if (add_agent(make_pedestrian(rng_, true), std::move(states),
                              core::MotionState::kDynamic, 0.25)) {
                    break;
                }
            }
        }
    }

    // The smallest right-turn radius into cross street xk that clears the inside curb corner.
    std::optional<double> turn_radius(double lane_y, double half_width) const {
        const double ch = street().cross_half_m();
        const double e = road_half() - std::abs(lane_y);  // lane centre to curb
        for (double r = 4.0; r <= 25.0; r += 0.5) {
            const Eigen::Vector2d delta(r - 0.5 * ch, r - e);
            if (delta.norm() < r - half_width - 0.4) return r;
        }
        return std::nullopt;
    }

    void make_moving_vehicles() {
        const PopulationConfig& p = s_.population;
        const int n = count(p.moving_vehicles);
        // With enough traffic, the first three are a truck, a bus and an other_vehicle (where
        // their fractions allow them), so every vehicle class appears; the rest are drawn.
        std::vector<ObjectModel (*)(Rng&)> first;
        if (n >= 6) {
            if (p.truck_fraction > 0.0) first.push_back(&make_truck);
            if (p.bus_fraction > 0.0) first.push_back(&make_bus);
            if (p.other_vehicle_fraction > 0.0) first.push_back(&make_other_vehicle);
        }
        for (int i = 0; i < n; ++i) {
            for (int attempt = 0; attempt < 30; ++attempt) {
                const auto k = static_cast<std::size_t>(i);
                // The guaranteed ones start near the ego's drive, so that they are seen.
                near_ego_ = k < first.size();
                ObjectModel model = near_ego_ ? first[k](rng_) : random_vehicle(false);
                const bool placed = try_drive(std::move(model), 0.5, false);
                near_ego_ = false;
                if (placed) break;
            }
        }
    }

    void make_two_wheelers(bool motor) {
        const int n = count(motor ? s_.population.motorcyclists : s_.population.cyclists);
        for (int i = 0; i < n; ++i) {
            for (int attempt = 0; attempt < 30; ++attempt) {
                ObjectModel model = motor ? make_motorcyclist(rng_) : make_cyclist(rng_);
                near_ego_ = i == 0;  // the first one is seen, so every class appears
                const bool placed = try_drive(std::move(model), 0.4, !motor);
                near_ego_ = false;
                if (placed) break;
            }
        }
    }

    // A vehicle (or two-wheeler) driving the street: straight, changing lanes or turning right
    // into a cross street, maybe stopping and starting again.
    bool try_drive(ObjectModel model, double margin, bool bicycle) {
        const PopulationConfig& p = s_.population;
        const StreetConfig& st = s_.street;
        const double d = rng_.chance(p.oncoming_fraction) ? -1.0 : 1.0;
        const int lanes = st.lanes_per_direction;
        int lane = static_cast<int>(rng_.below(static_cast<std::uint64_t>(lanes)));
        double y = street().lane_center_y(static_cast<int>(d), lane);
        SpeedProfile profile;
        if (bicycle) {
            lane = lanes - 1;
            y = -d * (lanes_half() - 0.9);
            profile.speed_mps = rng_.uniform(3.5, 7.0);
        } else {
            profile.speed_mps = rng_.uniform(p.vehicle_speed_min_mps, p.vehicle_speed_max_mps);
        }
        const double yaw0 = d > 0.0 ? 0.0 : kPi;
        const double u = rng_.uniform();
        const bool turning = !bicycle && u < p.turning_fraction && street().cross_half_m() > 2.0;
        const bool changing =
            !bicycle && !turning && u < p.turning_fraction + p.lane_change_fraction && lanes >= 2;
        if (!turning && rng_.chance(p.stopping_fraction)) stop_or_start(profile);
        Path path(Pose2{random_x(), y, yaw0});
        if (turning) {
            const auto radius = turn_radius(y, 0.5 * model.size.y());
            if (!radius) return false;
            // At the cross street nearest to (a random point of) the ego's drive, to be seen.
            const double xk = street().nearest_cross_x(rng_.uniform(-20.0, ego_end_x_ + 40.0));
            const double x_arc = xk - d * 0.5 * street().cross_half_m() - d * *radius;
            const double before = profile.speed_mps * rng_.uniform(0.15, 0.85) * duration_s_;
            path = Path(Pose2{x_arc - d * before, y, yaw0});
            path.straight(before).turn(-0.5 * kPi, *radius);
        } else if (changing) {
            const bool outward = lane + 1 < lanes;  // away from the centre line: to the right
            const double theta = 0.2;
            const double radius = st.lane_width_m / (2.0 * (1.0 - std::cos(theta)));
            const double before = profile.speed_mps * rng_.uniform(0.1, 0.6) * duration_s_;
            const double sign = outward ? -1.0 : 1.0;
            path.straight(before).turn(sign * theta, radius).turn(-sign * theta, radius);
        }
        path.straight(2000.0);
        auto states = drive(path, profile, false);
        return add_agent(std::move(model), std::move(states), core::MotionState::kDynamic, margin);
    }
};

}  // namespace

core::SequenceInfo make_sensors(const Scenario& scenario) {
    core::SequenceInfo info;
    info.name = "synth-" + scenario.name;
    info.frame_count = static_cast<std::size_t>(scenario.frames);
    info.frame_rate_hz = scenario.frame_rate_hz;
    const LidarConfig& l = scenario.lidar;
    info.lidars.push_back(
        {l.name, core::SE3(Eigen::Matrix3d::Identity(), {l.x_m, 0.0, l.height_m})});

    const CameraConfig& c = scenario.cameras;
    core::Distortion distortion;
    if (c.k1 != 0.0 || c.k2 != 0.0 || c.p1 != 0.0 || c.p2 != 0.0 || c.k3 != 0.0) {
        distortion = {core::DistortionModel::kRadialTangential, c.k1, c.k2, c.p1, c.p2, c.k3};
    }
    struct Mount {
        double yaw_deg;
        double dx_m;
        double y_m;
        double hfov_deg;
    };
    const Mount mounts[5] = {{0.0, 0.0, 0.0, c.front_hfov_deg},
                             {c.front_side_yaw_deg, -0.1, 0.25, c.front_hfov_deg},
                             {-c.front_side_yaw_deg, -0.1, -0.25, c.front_hfov_deg},
                             {c.side_yaw_deg, -0.3, 0.45, c.side_hfov_deg},
                             {-c.side_yaw_deg, -0.3, -0.45, c.side_hfov_deg}};
    for (std::size_t i = 0; i < 5; ++i) {
        const Mount& m = mounts[i];
        const double yaw = m.yaw_deg * kPi / 180.0;
        const double fx = 0.5 * c.width_px / std::tan(0.5 * m.hfov_deg * kPi / 180.0);
        const core::Intrinsics k{fx, fx, 0.5 * (c.width_px - 1), 0.5 * (c.height_px - 1)};
        // Camera axes in the vehicle frame: x right, y down, z forward (OpenCV).
        Eigen::Matrix3d R;
        R.col(0) = Eigen::Vector3d(std::sin(yaw), -std::cos(yaw), 0.0);
        R.col(1) = Eigen::Vector3d(0.0, 0.0, -1.0);
        R.col(2) = Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0.0);
        info.cameras.push_back({kCameraNames[i],
                                core::PinholeCamera(c.width_px, c.height_px, k, distortion),
                                core::SE3(R, {c.x_m + m.dx_m, m.y_m, c.height_m})});
    }
    return info;
}

World generate_world(const Scenario& scenario, std::uint64_t seed) {
    World world;
    world.scenario = scenario;
    world.seed = seed;
    world.frame_count = static_cast<std::size_t>(scenario.frames);
    world.street = StreetLayout(scenario.street);
    world.sensors = make_sensors(scenario);
    Generator(scenario, seed, world).run();
    return world;
}

core::Box3 World::box_world(const Agent& agent, std::size_t frame) const {
    const AgentState& st = agent.state(frame);
    const double z0 = street.height_m(st.pose.x, st.pose.y);
    core::Box3 box;
    box.center = {st.pose.x, st.pose.y, z0 + agent.model.box_bottom_m + 0.5 * agent.model.size.z()};
    box.size = agent.model.size;
    box.heading_rad = std::remainder(st.pose.yaw_rad, 2.0 * kPi);
    if (box.heading_rad <= -kPi) box.heading_rad += 2.0 * kPi;
    return box;
}

void World::agent_primitives(const Agent& agent,
                             std::size_t frame,
                             std::vector<Primitive>& out) const {
    const AgentState& st = agent.state(frame);
    const double c = std::cos(st.pose.yaw_rad);
    const double sn = std::sin(st.pose.yaw_rad);
    const double z0 = street.height_m(st.pose.x, st.pose.y);
    for (const Part& part : agent.model.parts) {
        const double lx =
            part.center.x() + part.swing_m * std::sin(st.phase_rad + part.swing_phase_rad);
        const double ly = part.center.y();
        Primitive p;
        p.shape = part.shape;
        p.center = {st.pose.x + c * lx - sn * ly, st.pose.y + sn * lx + c * ly,
                    z0 + part.center.z()};
        p.half = part.half;
        p.set_yaw(st.pose.yaw_rad + part.yaw_rad);
        p.class_id = part.class_id;
        p.instance = agent.id;
        p.material = part.material;
        out.push_back(p);
    }
}

Eigen::Vector2d World::velocity_world(const Agent& agent, std::size_t frame) const {
    const AgentState& st = agent.state(frame);
    return st.speed_mps * Eigen::Vector2d(std::cos(st.pose.yaw_rad), std::sin(st.pose.yaw_rad));
}

}  // namespace zopp::synth
