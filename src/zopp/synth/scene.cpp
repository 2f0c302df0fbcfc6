// SPDX-License-Identifier: MIT
#include "zopp/synth/scene.hpp"

namespace zopp::synth {

Scene::Scene(const World& world, std::size_t frame, double reach_m)
    : world_(&world), frame_(frame) {
    const Eigen::Vector3d ego = world.ego_poses[frame].T_world_vehicle.translation();
    auto near = [&](const Aabb& box) {
        const double dx = std::max({box.min.x() - ego.x(), ego.x() - box.max.x(), 0.0});
        const double dy = std::max({box.min.y() - ego.y(), ego.y() - box.max.y(), 0.0});
        return dx * dx + dy * dy <= reach_m * reach_m;
    };
    for (const Primitive& p : world.stuff) {
        if (near(p.bounds())) primitives_.push_back(p);
    }
    for (const Agent& agent : world.agents) {
        const core::Box3 box = world.box_world(agent, frame);
        const double r = 0.5 * box.size.head<2>().norm();
        const Aabb around{box.center - Eigen::Vector3d(r, r, 0.0),
                          box.center + Eigen::Vector3d(r, r, 0.0)};
        if (near(around)) world.agent_primitives(agent, frame, primitives_);
    }
    bvh_ = Bvh(primitives_);
}

std::optional<SceneHit> Scene::cast(const Ray& ray, double t_max, double t_min) const {
    std::optional<SceneHit> best;
    if (auto ground = world_->street.intersect(ray, t_min, t_max)) {
        const Eigen::Vector3d p = ray.origin + ground->t * ray.direction;
        best = SceneHit{ground->t, ground->normal, ground->class_id, 0,
                        world_->street.ground_material(p.x(), p.y(), ground->class_id)};
        t_max = ground->t;
    }
    if (auto hit = bvh_.closest_hit(ray, t_min, t_max)) {
        const Primitive& p = primitives_[hit->primitive];
        best = SceneHit{hit->t, hit->normal, p.class_id, p.instance, p.material};
    }
    return best;
}

}  // namespace zopp::synth
