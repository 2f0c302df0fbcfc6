// SPDX-License-Identifier: MIT
// The world frozen at one frame: every primitive near the ego in the world frame, a BVH over
// them, and the analytic street surface. Sensors cast rays into it.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "zopp/synth/bvh.hpp"
#include "zopp/synth/world.hpp"

namespace zopp::synth {

struct SceneHit {
    double t = 0.0;
    Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
    core::ClassId class_id = core::ClassId::kUnlabeled;
    std::uint32_t instance = 0;  ///< track id of a thing, 0 for stuff
    Material material;
};

class Scene {
  public:
    /// Gathers the primitives within reach_m (horizontally) of the ego at frame.
    Scene(const World& world, std::size_t frame, double reach_m = 250.0);
    Scene(const Scene&) = delete;
    Scene& operator=(const Scene&) = delete;

    /// The first surface along the ray with t in (t_min, t_max), if any.
    [[nodiscard]] std::optional<SceneHit> cast(const Ray& ray,
                                               double t_max,
                                               double t_min = 1e-4) const;

    [[nodiscard]] const std::vector<Primitive>& primitives() const { return primitives_; }
    [[nodiscard]] const World& world() const { return *world_; }
    [[nodiscard]] std::size_t frame() const { return frame_; }

  private:
    const World* world_;
    std::size_t frame_;
    std::vector<Primitive> primitives_;
    Bvh bvh_;
};

}  // namespace zopp::synth
