// SPDX-License-Identifier: MIT
// Decode steps 5-6: each voxel with candidates decides itself. Moving objects win over the
// background (things over stuff, as in the truth). A solid's surface occupies the voxel on its
// solid side: the voxel itself if its centre lies behind the surface, else the neighbour behind
// it.
#include <array>

#include <Eigen/Eigenvalues>

#include "zopp/occupancy/decode.hpp"
#include "zopp/parallel/parallel_for.hpp"

namespace zopp::occupancy::detail {
namespace {

using core::ClassId;
using Votes = std::array<std::uint32_t, kClasses>;

// The moving box with the most hits in the voxel (ties: the lower box), 0 if none.
std::uint32_t best_moving_box(std::int32_t head, const std::vector<Candidate>& candidates) {
    auto at = [&](std::int32_t i) -> const Candidate& {
        return candidates[static_cast<std::size_t>(i)];
    };
    std::uint32_t best_box = 0;
    std::uint32_t best_hits = 0;
    for (std::int32_t i = head; i >= 0; i = at(i).next) {
        const Candidate& c = at(i);
        if (c.box == 0) continue;
        std::uint32_t h = 0;
        for (std::int32_t k = head; k >= 0; k = at(k).next)
            if (at(k).box == c.box) h += at(k).hits;
        if (h > best_hits || (h == best_hits && c.box < best_box)) {
            best_hits = h;
            best_box = c.box;
        }
    }
    return best_box;
}

// Moments of one source's candidates about the voxel centre: the points' mean, scatter and
// outward side, their hits and class votes.
struct Moments {
    Eigen::Vector3f mean = Eigen::Vector3f::Zero();
    Eigen::Matrix3f second = Eigen::Matrix3f::Zero();
    Eigen::Vector3f outward = Eigen::Vector3f::Zero();
    std::uint32_t hits = 0;
};

Moments voxel_moments(std::int32_t head,
                      const std::vector<Candidate>& candidates,
                      std::uint32_t source,
                      const Eigen::Vector3f& center,
                      Votes& votes) {
    Moments m;
    votes.fill(0);
    for (std::int32_t i = head; i >= 0; i = candidates[static_cast<std::size_t>(i)].next) {
        const Candidate& c = candidates[static_cast<std::size_t>(i)];
        if (c.box != source) continue;
        const auto h = static_cast<float>(c.hits);
        const Eigen::Vector3f d = c.mean - center;
        m.mean += h * d;
        m.second += h * (c.covariance + d * d.transpose());
        m.outward += h * c.outward;
        m.hits += c.hits;
        if (c.cls != 0) votes[c.cls] += c.votes;
    }
    return m;
}

// A moving voxel's class: the track's, which the boxes stage decided from all its points; a
// rider's track also holds its vehicle's points (Waymo's cyclist box), which keep theirs.
std::uint8_t moving_class(ClassId track_cls, const Votes& votes, std::uint32_t min_votes) {
    const ClassId ridden = track_cls == ClassId::kBicyclist      ? ClassId::kBicycle
                           : track_cls == ClassId::kMotorcyclist ? ClassId::kMotorcycle
                                                                 : track_cls;
    const auto r = static_cast<std::size_t>(ridden);
    if (votes[r] > votes[static_cast<std::size_t>(track_cls)] && votes[r] >= min_votes)
        return static_cast<std::uint8_t>(ridden);
    return static_cast<std::uint8_t>(track_cls);
}

// A static voxel's class: the most voted; too few votes to name a class: occupied, class
// unknown (a stray wrong label must not invent a class the scene does not have).
std::uint8_t static_class(const Votes& votes, std::uint32_t min_votes) {
    std::uint8_t cls = core::kOccUnknownClass;
    std::uint32_t top = 0;
    for (std::size_t k = 1; k < kClasses; ++k) {
        if (votes[k] > top) {
            top = votes[k];
            cls = static_cast<std::uint8_t>(k);
        }
    }
    return top < min_votes ? core::kOccUnknownClass : cls;
}

// The surface's normal: the points' direction of least spread (a plane fit), turned to the
// sensors' side; where the points do not form a plane, the mean direction to the sensors.
// Returns the signed distance of the voxel centre behind the surface (> 0: outside the solid)
// and the normal.
float centre_outside(const Moments& m, float outward_norm, Eigen::Vector3f& nrm) {
    const float inv_hits = 1.0F / static_cast<float>(m.hits);
    const Eigen::Vector3f mean = m.mean * inv_hits;
    const Eigen::Matrix3f cov = m.second * inv_hits - mean * mean.transpose();
    nrm = m.outward / outward_norm;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f> eig;
    eig.computeDirect(cov);
    const Eigen::Vector3f lambda = eig.eigenvalues();
    if (lambda[0] < 0.25F * lambda[1]) {
        Eigen::Vector3f plane = eig.eigenvectors().col(0);
        if (plane.dot(nrm) < 0.0F) plane = -plane;
        nrm = plane;
    }
    return -mean.dot(nrm);
}

struct Thresholds {
    std::uint32_t min_hits;
    std::uint32_t carve_passes;
    std::uint32_t min_votes;
    bool carving;
};

// Decides voxel v (which has candidates).
void decide_voxel(std::size_t v,
                  const Thresholds& th,
                  const FrameBoxes& boxes,
                  Votes& votes,
                  Workspace& work,
                  core::OccupancyGrid& grid) {
    const std::int32_t head = work.head[v];
    const std::uint32_t source = best_moving_box(head, work.candidates);  // 0 = static world
    const std::array<std::size_t, 3>& dims = grid.dims;
    const std::size_t iz = v % dims[2];
    const std::size_t iy = (v / dims[2]) % dims[1];
    const std::size_t ix = v / (dims[1] * dims[2]);
    const Eigen::Vector3f center = grid.spec.voxel_center(ix, iy, iz).cast<float>();
    const Moments m = voxel_moments(head, work.candidates, source, center, votes);
    std::uint8_t cls = 0;
    if (source != 0) {
        cls = moving_class(boxes.track_cls[source - 1], votes, th.min_votes);
    } else {
        if (m.hits < th.min_hits) return;
        if (th.carving && work.lidar.passes[v] >= th.carve_passes && !work.lidar.ends(v)) return;
        cls = static_class(votes, th.min_votes);
    }
    const auto id = static_cast<ClassId>(cls);
    if (cls != core::kOccUnknownClass && is_ground_class(id)) {
        work.ground[v] = 1;
    } else if (cls == core::kOccUnknownClass || !is_thin_class(id)) {
        const float norm = m.outward.norm();
        Eigen::Vector3f nrm;
        if (norm > 1e-6F && centre_outside(m, norm, nrm) > 0.0F) {
            const auto v_m = static_cast<float>(grid.spec.voxel_m);
            const auto target = grid.spec.voxel_of((center - v_m * nrm).cast<double>());
            if (target) {
                const std::size_t t = grid.index((*target)[0], (*target)[1], (*target)[2]);
                if (t != v) {
                    work.behind.target[v] = static_cast<std::int32_t>(t);
                    work.behind.cls[v] = cls;
                    work.behind.box[v] = source;
                }
            }
            return;
        }
    }
    grid.semantics[v] = cls;
    if (source != 0) set_flow(grid, v, boxes.flow[source - 1]);
}

}  // namespace

void decide_voxels(const OccupancyConfig& config,
                   const FrameBoxes& boxes,
                   Workspace& work,
                   core::OccupancyGrid& grid) {
    const std::size_t n = grid.num_voxels();
    const Thresholds th{static_cast<std::uint32_t>(config.min_hits),
                        static_cast<std::uint32_t>(config.carve_min_passes),
                        static_cast<std::uint32_t>(config.min_class_votes),
                        config.carve_min_passes > 0};
    work.behind.target.assign(n, -1);
    work.behind.cls.assign(n, 0);
    work.behind.box.assign(n, 0);
    work.ground.assign(n, 0);
    parallel::parallel_ranges(n, 4096, [&](std::size_t begin, std::size_t end) {
        Votes votes{};
        for (std::size_t v = begin; v < end; ++v)
            if (work.head[v] >= 0) decide_voxel(v, th, boxes, votes, work, grid);
    });
}

void occupy_behind(const FrameBoxes& boxes, const Workspace& work, core::OccupancyGrid& grid) {
    // Where that voxel has no surface of its own (in voxel order: deterministic).
    const std::size_t n = grid.num_voxels();
    for (std::size_t v = 0; v < n; ++v) {
        if (work.behind.target[v] < 0) continue;
        const auto t = static_cast<std::size_t>(work.behind.target[v]);
        if (work.head[t] >= 0 || grid.semantics[t] != core::kOccFree) continue;
        grid.semantics[t] = work.behind.cls[v];
        if (work.behind.box[v] != 0) set_flow(grid, t, boxes.flow[work.behind.box[v] - 1]);
    }
}

}  // namespace zopp::occupancy::detail
