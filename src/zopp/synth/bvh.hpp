// SPDX-License-Identifier: MIT
// A bounding volume hierarchy over primitives, for the closest hit of a ray. Built per frame
// (moving objects change it), over about a thousand primitives: a median split is enough.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "zopp/synth/primitive.hpp"

namespace zopp::synth {

struct BvhHit {
    double t = 0.0;
    Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
    std::uint32_t primitive = 0;  ///< index into the primitives the BVH was built over
};

class Bvh {
  public:
    Bvh() = default;
    /// Builds over primitives (which must outlive the BVH).
    explicit Bvh(std::span<const Primitive> primitives);

    /// The closest hit with t in (t_min, t_max).
    [[nodiscard]] std::optional<BvhHit> closest_hit(const Ray& ray,
                                                    double t_min,
                                                    double t_max) const;

  private:
    struct Node {
        Aabb bounds;
        std::uint32_t first = 0;  ///< leaf: first index in order_; inner: right child
        std::uint32_t count = 0;  ///< leaf: number of primitives; inner: 0
    };
    std::uint32_t build(std::uint32_t begin, std::uint32_t end, std::vector<Aabb>& boxes);

    std::span<const Primitive> primitives_;
    std::vector<Node> nodes_;
    std::vector<std::uint32_t> order_;
};

}  // namespace zopp::synth
