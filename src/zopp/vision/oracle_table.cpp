// SPDX-License-Identifier: MIT
// Step 4 of the oracle: the track table with its appearance embeddings.
#include <cmath>

#include "zopp/vision/oracle_impl.hpp"
#include "zopp/vision/random.hpp"

namespace zopp::vision {
namespace {

using namespace oracle_detail;

std::vector<float> unit_random_vector(std::uint64_t key, int dim) {
    std::vector<double> v(static_cast<std::size_t>(dim));
    double norm2 = 0.0;
    for (std::size_t i = 0; i < v.size(); ++i) {
        v[i] = gaussian(hash_key({key, i}));
        norm2 += v[i] * v[i];
    }
    const double inv = norm2 > 0.0 ? 1.0 / std::sqrt(norm2) : 0.0;
    std::vector<float> out(v.size());
    for (std::size_t i = 0; i < v.size(); ++i)
        out[i] = static_cast<float>(v[i] * inv);
    return out;
}

}  // namespace

// 4. The track table, with appearance embeddings: a class prototype shared by the objects of a
// class (objects of a class look alike: the paper's traffic lights), an object part, and
// per-track noise (another view, another model run).
std::vector<core::MaskTrack> CameraOracle::Impl::table(std::size_t& confused) const {
    const NoiseProfile& noise = config.noise;
    std::vector<core::MaskTrack> out;
    const int dim = std::max(1, noise.embedding_dim);
    const double share = std::clamp(noise.class_share, 0.0, 1.0);
    for (std::size_t id = 1; id < tracks.size(); ++id) {
        const TrackInfo& info = tracks[id];
        const std::vector<float> proto = unit_random_vector(
            hash_key({seed, kProto, static_cast<std::uint64_t>(info.object_class)}), dim);
        const std::vector<float> object =
            unit_random_vector(hash_key({seed, kObject, info.object}), dim);
        std::vector<double> e(static_cast<std::size_t>(dim));
        double norm2 = 0.0;
        for (std::size_t i = 0; i < e.size(); ++i) {
            e[i] = std::sqrt(share) * proto[i] + std::sqrt(1.0 - share) * object[i] +
                   noise.track_noise / std::sqrt(static_cast<double>(dim)) *
                       gaussian(hash_key({seed, cam, kTrack, id, i}));
            norm2 += e[i] * e[i];
        }
        core::MaskTrack track;
        track.id = static_cast<std::uint16_t>(id);
        track.class_id = info.class_id;
        track.prompt = config
                           .prompts[static_cast<std::size_t>(
                               prompt_of[static_cast<std::size_t>(info.class_id)])]
                           .text;
        track.score = std::round(info.score * 1000.0) / 1000.0;
        track.global_id = 0;
        track.embedding.resize(e.size());
        const double inv = norm2 > 0.0 ? 1.0 / std::sqrt(norm2) : 0.0;
        for (std::size_t i = 0; i < e.size(); ++i)
            track.embedding[i] = static_cast<float>(std::round(e[i] * inv * 1e4) / 1e4);
        if (info.class_id != info.object_class) ++confused;
        out.push_back(std::move(track));
    }
    // Tracks that never reached a pixel (an object shrunk away entirely) still exist in the
    // table, as a real tracker's table would list them.
    return out;
}

}  // namespace zopp::vision
