// SPDX-License-Identifier: MIT
#include "zopp/synth/bvh.hpp"

#include <algorithm>
#include <array>

namespace zopp::synth {
namespace {

constexpr std::uint32_t kLeafSize = 3;

// Slab test; the entry distance of the ray into the box, or +infinity if it misses.
double enter_box(const Aabb& box,
                 const Eigen::Vector3d& origin,
                 const Eigen::Vector3d& inverse_direction,
                 double t_min,
                 double t_max) {
    double t0 = t_min;
    double t1 = t_max;
    for (int axis = 0; axis < 3; ++axis) {
        double a = (box.min[axis] - origin[axis]) * inverse_direction[axis];
        double b = (box.max[axis] - origin[axis]) * inverse_direction[axis];
        if (a > b) std::swap(a, b);
        t0 = a > t0 ? a : t0;  // NaN (0 * inf) keeps the old bound
        t1 = b < t1 ? b : t1;
        if (t0 > t1) return 1e300;
    }
    return t0;
}

}  // namespace

Bvh::Bvh(std::span<const Primitive> primitives) : primitives_(primitives) {
    std::vector<Aabb> boxes(primitives.size());
    order_.resize(primitives.size());
    for (std::size_t i = 0; i < primitives.size(); ++i) {
        boxes[i] = primitives[i].bounds();
        order_[i] = static_cast<std::uint32_t>(i);
    }
    nodes_.reserve(2 * primitives.size() + 1);
    if (!primitives.empty()) build(0, static_cast<std::uint32_t>(primitives.size()), boxes);
}

std::uint32_t Bvh::build(std::uint32_t begin, std::uint32_t end, std::vector<Aabb>& boxes) {
    const auto index = static_cast<std::uint32_t>(nodes_.size());
    nodes_.emplace_back();
    Aabb bounds;
    Aabb centers;
    for (std::uint32_t i = begin; i < end; ++i) {
        bounds.grow(boxes[order_[i]]);
        const Eigen::Vector3d c = boxes[order_[i]].center();
        centers.grow(Aabb{c, c});
    }
    nodes_[index].bounds = bounds;
    if (end - begin <= kLeafSize) {
        nodes_[index].first = begin;
        nodes_[index].count = end - begin;
        return index;
    }
    int axis = 0;
    (centers.max - centers.min).maxCoeff(&axis);
    const std::uint32_t middle = begin + (end - begin) / 2;
    // Ties broken by index, so the tree does not depend on the sort's implementation.
    std::nth_element(order_.begin() + begin, order_.begin() + middle, order_.begin() + end,
                     [&](std::uint32_t a, std::uint32_t b) {
                         const double ca = boxes[a].center()[axis];
                         const double cb = boxes[b].center()[axis];
                         return ca < cb || (ca == cb && a < b);
                     });
    build(begin, middle, boxes);  // the left child is index + 1
    const std::uint32_t right = build(middle, end, boxes);
    nodes_[index].first = right;
    nodes_[index].count = 0;
    return index;
}

std::optional<BvhHit> Bvh::closest_hit(const Ray& ray, double t_min, double t_max) const {
    if (nodes_.empty()) return std::nullopt;
    const Eigen::Vector3d inverse = ray.direction.cwiseInverse();
    std::optional<BvhHit> best;
    double best_t = t_max;
    std::array<std::uint32_t, 64> stack{};
    std::size_t top = 0;
    if (enter_box(nodes_[0].bounds, ray.origin, inverse, t_min, best_t) >= 1e300) {
        return std::nullopt;
    }
    stack[top++] = 0;
    while (top > 0) {
        const Node& node = nodes_[stack[--top]];
        if (node.count > 0) {
            for (std::uint32_t i = node.first; i < node.first + node.count; ++i) {
                const std::uint32_t p = order_[i];
                if (auto hit = intersect(primitives_[p], ray, t_min, best_t)) {
                    best_t = hit->t;
                    best = BvhHit{hit->t, hit->normal, p};
                }
            }
            continue;
        }
        const std::uint32_t left = static_cast<std::uint32_t>(&node - nodes_.data()) + 1;
        const std::uint32_t right = node.first;
        const double t_left = enter_box(nodes_[left].bounds, ray.origin, inverse, t_min, best_t);
        const double t_right = enter_box(nodes_[right].bounds, ray.origin, inverse, t_min, best_t);
        // Push the farther child first, so the nearer one is visited first.
        if (t_left < t_right) {
            if (t_right < 1e300) stack[top++] = right;
            if (t_left < 1e300) stack[top++] = left;
        } else {
            if (t_left < 1e300) stack[top++] = left;
            if (t_right < 1e300) stack[top++] = right;
        }
    }
    return best;
}

}  // namespace zopp::synth
