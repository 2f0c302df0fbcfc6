// SPDX-License-Identifier: MIT
#include "zopp/synth/primitive.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

namespace zopp::synth {
namespace {

// World vector into the primitive's yawed frame (rotation by -yaw about z).
Eigen::Vector3d to_local(const Primitive& p, const Eigen::Vector3d& v) {
    return {p.cos_yaw * v.x() + p.sin_yaw * v.y(), -p.sin_yaw * v.x() + p.cos_yaw * v.y(), v.z()};
}

Eigen::Vector3d to_world(const Primitive& p, const Eigen::Vector3d& v) {
    return {p.cos_yaw * v.x() - p.sin_yaw * v.y(), p.sin_yaw * v.x() + p.cos_yaw * v.y(), v.z()};
}

std::optional<SurfaceHit> intersect_box(const Primitive& p,
                                        const Eigen::Vector3d& o,
                                        const Eigen::Vector3d& d,
                                        double t_min,
                                        double t_max) {
    double t_near = -1e300;
    double t_far = 1e300;
    int near_axis = 0;
    for (int axis = 0; axis < 3; ++axis) {
        const double h = p.half[axis];
        if (std::abs(d[axis]) < 1e-12) {
            if (std::abs(o[axis]) > h) return std::nullopt;
            continue;
        }
        const double inv = 1.0 / d[axis];
        double t0 = (-h - o[axis]) * inv;
        double t1 = (h - o[axis]) * inv;
        if (t0 > t1) std::swap(t0, t1);
        if (t0 > t_near) {
            t_near = t0;
            near_axis = axis;
        }
        t_far = std::min(t_far, t1);
        if (t_near > t_far) return std::nullopt;
    }
    if (!(t_near > t_min) || t_near >= t_max) return std::nullopt;
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    n[near_axis] = d[near_axis] > 0.0 ? -1.0 : 1.0;
    return SurfaceHit{t_near, to_world(p, n)};
}

std::optional<SurfaceHit> intersect_ellipsoid(const Primitive& p,
                                              const Eigen::Vector3d& o,
                                              const Eigen::Vector3d& d,
                                              double t_min,
                                              double t_max) {
    const Eigen::Vector3d q = o.cwiseQuotient(p.half);
    const Eigen::Vector3d e = d.cwiseQuotient(p.half);
    const double a = e.squaredNorm();
    const double b = q.dot(e);
    const double c = q.squaredNorm() - 1.0;
    const double disc = b * b - a * c;
    if (disc < 0.0 || c < 0.0) return std::nullopt;  // missed, or the ray starts inside
    const double t = (-b - std::sqrt(disc)) / a;
    if (!(t > t_min) || t >= t_max) return std::nullopt;
    const Eigen::Vector3d local = o + t * d;
    const Eigen::Vector3d n =
        local.cwiseQuotient(p.half.cwiseProduct(p.half)).normalized();  // gradient of the quadric
    return SurfaceHit{t, to_world(p, n)};
}

std::optional<SurfaceHit> intersect_frustum(const Primitive& p,
                                            const Eigen::Vector3d& o,
                                            const Eigen::Vector3d& d,
                                            double t_min,
                                            double t_max) {
    const double r0 = p.half.x();
    const double r1 = p.half.y();
    const double h = p.half.z();
    const double k = (r1 - r0) / h;  // radius gained per metre of height
    double best = t_max;
    Eigen::Vector3d best_normal = Eigen::Vector3d::UnitZ();
    bool found = false;
    // Side: x^2 + y^2 = (r0 + k z)^2 for z in [0, h].
    const double rz = r0 + k * o.z();
    const double a = d.x() * d.x() + d.y() * d.y() - k * k * d.z() * d.z();
    const double b = o.x() * d.x() + o.y() * d.y() - rz * k * d.z();
    const double c = o.x() * o.x() + o.y() * o.y() - rz * rz;
    if (std::abs(a) > 1e-12) {
        const double disc = b * b - a * c;
        if (disc >= 0.0) {
            const double root = std::sqrt(disc);
            for (const double t : {(-b - root) / a, (-b + root) / a}) {
                if (!(t > t_min) || t >= best) continue;
                const Eigen::Vector3d q = o + t * d;
                const double radius = r0 + k * q.z();
                if (q.z() < 0.0 || q.z() > h || radius < 0.0) continue;
                const Eigen::Vector3d n(q.x(), q.y(), -k * radius);
                if (n.dot(d) >= 0.0) continue;  // the far wall, seen from inside
                best = t;
                best_normal = n.normalized();
                found = true;
            }
        }
    }
    // Caps.
    if (std::abs(d.z()) > 1e-12) {
        for (const auto& [z, radius, nz] : {std::tuple{h, r1, 1.0}, std::tuple{0.0, r0, -1.0}}) {
            if (radius <= 0.0 || nz * d.z() >= 0.0) continue;
            const double t = (z - o.z()) / d.z();
            if (!(t > t_min) || t >= best) continue;
            const Eigen::Vector3d q = o + t * d;
            if (q.x() * q.x() + q.y() * q.y() > radius * radius) continue;
            best = t;
            best_normal = Eigen::Vector3d(0.0, 0.0, nz);
            found = true;
        }
    }
    if (!found) return std::nullopt;
    return SurfaceHit{best, to_world(p, best_normal)};
}

}  // namespace

void Primitive::set_yaw(double yaw_rad) {
    cos_yaw = std::cos(yaw_rad);
    sin_yaw = std::sin(yaw_rad);
}

Aabb Primitive::bounds() const {
    Aabb box;
    if (shape == Shape::kFrustum) {
        const double r = std::max(half.x(), half.y());
        box.min = center - Eigen::Vector3d(r, r, 0.0);
        box.max = center + Eigen::Vector3d(r, r, half.z());
        return box;
    }
    const double ex = std::abs(cos_yaw) * half.x() + std::abs(sin_yaw) * half.y();
    const double ey = std::abs(sin_yaw) * half.x() + std::abs(cos_yaw) * half.y();
    const Eigen::Vector3d extent(ex, ey, half.z());
    box.min = center - extent;
    box.max = center + extent;
    return box;
}

bool Primitive::contains(const Eigen::Vector3d& point) const {
    const Eigen::Vector3d q = to_local(*this, point - center);
    switch (shape) {
        case Shape::kBox:
            return std::abs(q.x()) <= half.x() && std::abs(q.y()) <= half.y() &&
                   std::abs(q.z()) <= half.z();
        case Shape::kEllipsoid:
            return q.cwiseQuotient(half).squaredNorm() <= 1.0;
        case Shape::kFrustum: {
            if (q.z() < 0.0 || q.z() > half.z()) return false;
            const double radius = half.x() + (half.y() - half.x()) * q.z() / half.z();
            return q.x() * q.x() + q.y() * q.y() <= radius * radius;
        }
    }
    return false;
}

double Primitive::min_extent_m() const {
    if (shape == Shape::kFrustum) {
        return std::min(2.0 * std::max(half.x(), half.y()), half.z());
    }
    return 2.0 * half.minCoeff();
}

std::optional<SurfaceHit> intersect(const Primitive& primitive,
                                    const Ray& ray,
                                    double t_min,
                                    double t_max) {
    const Eigen::Vector3d o = to_local(primitive, ray.origin - primitive.center);
    const Eigen::Vector3d d = to_local(primitive, ray.direction);
    switch (primitive.shape) {
        case Shape::kBox:
            return intersect_box(primitive, o, d, t_min, t_max);
        case Shape::kEllipsoid:
            return intersect_ellipsoid(primitive, o, d, t_min, t_max);
        case Shape::kFrustum:
            return intersect_frustum(primitive, o, d, t_min, t_max);
    }
    return std::nullopt;
}

}  // namespace zopp::synth
