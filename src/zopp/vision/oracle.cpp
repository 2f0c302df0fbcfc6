// SPDX-License-Identifier: MIT
#include "zopp/vision/oracle.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <stdexcept>

#include <tbb/parallel_for.h>

#include "zopp/vision/random.hpp"

namespace zopp::vision {
namespace {

using core::ClassId;

// Purposes of the random draws (one hash coordinate), so that no two draws share a hash.
enum Draw : std::uint64_t {
    kDetect = 1,
    kLose,
    kSwitch,
    kGrow,
    kFlip,
    kNeighbour,
    kConfuse,
    kConfuseWhich,
    kProto,
    kObject,
    kTrack,
};

struct ObjectStats {
    std::uint32_t id = 0;
    int min_y = 0;
    int max_y = 0;
    int area = 0;
    [[nodiscard]] int height() const { return max_y - min_y + 1; }
};

// Per frame, the objects the truth shows and their extent.
std::vector<ObjectStats> frame_stats(const core::Image16& mask) {
    std::vector<ObjectStats> stats;
    std::size_t last = 0;
    for (int y = 0; y < mask.height_px; ++y) {
        for (int x = 0; x < mask.width_px; ++x) {
            const std::uint32_t id =
                mask.pixels[static_cast<std::size_t>(y) * static_cast<std::size_t>(mask.width_px) +
                            static_cast<std::size_t>(x)];
            if (id == 0) continue;
            if (last >= stats.size() || stats[last].id != id) {
                last = static_cast<std::size_t>(
                    std::find_if(stats.begin(), stats.end(),
                                 [&](const ObjectStats& s) { return s.id == id; }) -
                    stats.begin());
                if (last == stats.size()) stats.push_back({id, y, y, 0});
            }
            ObjectStats& s = stats[last];
            s.max_y = y;  // rows are scanned in order
            ++s.area;
        }
    }
    std::sort(stats.begin(), stats.end(),
              [](const ObjectStats& a, const ObjectStats& b) { return a.id < b.id; });
    return stats;
}

double smoothstep(double t) {
    t = std::clamp(t, 0.0, 1.0);
    return t * t * (3.0 - 2.0 * t);
}

const std::array<std::vector<ClassId>, 4>& similar_groups() {
    static const std::array<std::vector<ClassId>, 4> groups{
        std::vector<ClassId>{},
        {ClassId::kTruck, ClassId::kBus, ClassId::kOtherVehicle},
        {ClassId::kBicycle, ClassId::kMotorcycle},
        {ClassId::kBicyclist, ClassId::kMotorcyclist}};
    return groups;
}

// The class a pixel of gt class pixel_class shows when its object (gt class object_class) is
// tracked as track_class: the confusion carries over to the object's parts (a bicyclist taken
// for a motorcyclist has a motorcycle under it).
ClassId pixel_class(ClassId pixel_class, ClassId object_class, ClassId track_class) {
    if (object_class == track_class) return pixel_class;
    if (pixel_class == object_class) return track_class;
    if (similar_class_group(pixel_class) == 2 && similar_class_group(track_class) == 3) {
        return track_class == ClassId::kMotorcyclist ? ClassId::kMotorcycle : ClassId::kBicycle;
    }
    return pixel_class;
}

struct TrackInfo {
    std::uint32_t object = 0;
    ClassId object_class = ClassId::kUnlabeled;
    ClassId class_id = ClassId::kUnlabeled;
    double score = 1.0;
};

// Object id -> track id of one frame, sorted by object id.
using FrameAssignment = std::vector<std::pair<std::uint32_t, std::uint16_t>>;

std::uint16_t lookup(const FrameAssignment& assignment, std::uint32_t object) {
    const auto it = std::lower_bound(assignment.begin(), assignment.end(), object,
                                     [](const std::pair<std::uint32_t, std::uint16_t>& a,
                                        std::uint32_t o) { return a.first < o; });
    return it != assignment.end() && it->first == object ? it->second : 0;
}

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

int similar_class_group(ClassId id) {
    const auto& groups = similar_groups();
    for (std::size_t g = 1; g < groups.size(); ++g) {
        if (std::find(groups[g].begin(), groups[g].end(), id) != groups[g].end())
            return static_cast<int>(g);
    }
    return 0;
}

std::span<const std::string_view> builtin_profile_names() {
    static constexpr std::array<std::string_view, 3> kNames{"ideal", "samtrack", "harsh"};
    return kNames;
}

std::optional<NoiseProfile> builtin_profile(std::string_view name) {
    if (name == "samtrack") return NoiseProfile{};
    if (name == "ideal") {
        NoiseProfile p;
        p.min_height = 0.0;
        p.full_height = 1e-9;
        p.detect_max = 1.0;
        p.min_area = 0.0;
        p.memory_frames = 1 << 30;
        p.sam_gap_frames = 1;
        p.lose_small = 0.0;
        p.lose_base = 0.0;
        p.id_switch = 0.0;
        p.boundary_flip = 0.0;
        p.dilate = 0.0;
        p.erode = 0.0;
        p.class_confusion = 0.0;
        p.class_share = 0.0;
        p.track_noise = 0.0;
        return p;
    }
    if (name == "harsh") {
        NoiseProfile p;
        p.min_height = 0.03;
        p.full_height = 0.25;
        p.detect_max = 0.9;
        p.min_area = 3e-4;
        p.sam_gap_frames = 10;
        p.lose_small = 0.15;
        p.lose_base = 0.01;
        p.id_switch = 0.02;
        p.boundary_flip = 0.4;
        p.dilate = 0.4;
        p.erode = 0.4;
        p.class_confusion = 0.2;
        p.class_share = 0.85;
        p.track_noise = 0.7;
        return p;
    }
    return std::nullopt;
}

std::vector<Prompt> default_prompts() {
    std::vector<Prompt> prompts;
    for (const ClassId id : core::labeled_classes()) {
        std::string text(core::class_name(id));
        std::replace(text.begin(), text.end(), '_', ' ');
        prompts.push_back({std::move(text), id});
    }
    return prompts;
}

struct CameraOracle::Impl {
    OracleConfig config;
    std::uint64_t seed = 0;
    std::uint64_t cam = 0;
    std::vector<std::pair<std::uint32_t, ClassId>> classes;  ///< sorted by id
    std::array<int, core::kNumClasses> prompt_of{};  ///< first prompt of each class, -1: none
    std::vector<std::vector<ObjectStats>> stats;     ///< per frame (step 1)
    std::vector<std::array<int, 2>> sizes;           ///< per frame: width, height (-1: unseen)
    int width = 0;
    int height = 0;
    std::vector<TrackInfo> tracks = std::vector<TrackInfo>(1);  ///< index = track id; 0 unused
    std::vector<FrameAssignment> assignment;
    std::size_t id_switches = 0;
    bool tracked = false;

    ClassId class_of(std::uint32_t id) const {
        const auto it = std::lower_bound(classes.begin(), classes.end(), id,
                                         [](const std::pair<std::uint32_t, ClassId>& a,
                                            std::uint32_t o) { return a.first < o; });
        return it != classes.end() && it->first == id ? it->second : ClassId::kUnlabeled;
    }
    std::uint16_t new_track(std::uint32_t object, ClassId object_class, double s);
    void track();
    void render(std::size_t f,
                const core::Image16& gt,
                const core::Image8* gt_sem,
                core::Image16& out,
                core::Image8* out_sem) const;
    std::vector<core::MaskTrack> table(std::size_t& confused) const;
};

std::uint16_t CameraOracle::Impl::new_track(std::uint32_t object, ClassId object_class, double s) {
    if (tracks.size() > 65535) return 0;  // the id space of a uint16 mask is full
    const auto id = static_cast<std::uint16_t>(tracks.size());
    TrackInfo info{object, object_class, object_class, 0.5 + 0.5 * s};
    const int group = similar_class_group(object_class);
    if (group != 0 &&
        uniform01(hash_key({seed, cam, kConfuse, id})) < config.noise.class_confusion) {
        const std::vector<ClassId>& members = similar_groups()[static_cast<std::size_t>(group)];
        std::vector<ClassId> others;
        for (const ClassId c : members)
            if (c != object_class && prompt_of[static_cast<std::size_t>(c)] >= 0)
                others.push_back(c);
        if (!others.empty()) {
            const std::uint64_t pick = hash_key({seed, cam, kConfuseWhich, id}) % others.size();
            info.class_id = others[static_cast<std::size_t>(pick)];
        }
    }
    tracks.push_back(info);
    return id;
}

// 2. The tracker, frame by frame in time order: detection at keyframes, propagation, loss, id
// switches. Sequential (it is a recursion over time) and cheap: objects, not pixels.
void CameraOracle::Impl::track() {
    const NoiseProfile& noise = config.noise;
    const std::size_t n = stats.size();
    assignment.assign(n, {});
    const double height_span = std::max(1e-12, noise.full_height - noise.min_height);
    auto found_fraction = [&](int h) {
        return smoothstep((static_cast<double>(h) / height - noise.min_height) / height_span);
    };
    const double min_area_px = noise.min_area * width * height;
    struct ObjectState {
        std::uint16_t track = 0;
        std::size_t last_frame = 0;
    };
    std::map<std::uint32_t, ObjectState> state;
    const std::size_t gap = static_cast<std::size_t>(std::max(1, noise.sam_gap_frames));
    for (std::size_t f = 0; f < n; ++f) {
        const bool keyframe = f % gap == 0;
        for (const ObjectStats& s : stats[f]) {
            const ClassId object_class = class_of(s.id);
            if (!core::is_thing(object_class) ||
                prompt_of[static_cast<std::size_t>(object_class)] < 0)
                continue;
            ObjectState& st = state[s.id];
            const double found = found_fraction(s.height());
            const bool big_enough = s.area >= min_area_px;
            if (st.track != 0) {
                // DeAOT keeps an object through a short disappearance (its memory), not longer.
                const bool continuous =
                    f - st.last_frame <= static_cast<std::size_t>(std::max(1, noise.memory_frames));
                const double p_lose = noise.lose_base + noise.lose_small * (1.0 - found);
                if (!continuous || !big_enough ||
                    uniform01(hash_key({seed, cam, f, s.id, kLose})) < p_lose) {
                    st.track = 0;
                } else if (uniform01(hash_key({seed, cam, f, s.id, kSwitch})) < noise.id_switch) {
                    st.track = new_track(s.id, object_class, found);
                    if (st.track != 0) ++id_switches;
                }
            }
            if (st.track == 0 && keyframe && big_enough &&
                uniform01(hash_key({seed, cam, f, s.id, kDetect})) < noise.detect_max * found) {
                st.track = new_track(s.id, object_class, found);
            }
            if (st.track != 0) {
                st.last_frame = f;
                assignment[f].emplace_back(s.id, st.track);
            }
        }
    }
}

// 3. One frame's masks (each pixel's noise is a hash of its coordinates).
void CameraOracle::Impl::render(std::size_t f,
                                const core::Image16& gt,
                                const core::Image8* gt_sem,
                                core::Image16& out,
                                core::Image8* out_sem) const {
    const NoiseProfile& noise = config.noise;
    const std::size_t w = static_cast<std::size_t>(width);
    const std::size_t num_pixels = w * static_cast<std::size_t>(height);
    out.width_px = width;
    out.height_px = height;
    out.pixels.assign(num_pixels, 0);
    if (gt_sem) {
        out_sem->width_px = width;
        out_sem->height_px = height;
        out_sem->channels = 1;
        out_sem->pixels.assign(num_pixels, 0);
    }
    const FrameAssignment& assign = assignment[f];
    auto label = [&](std::size_t p) { return lookup(assign, gt.pixels[p]); };
    auto sem_at = [&](std::size_t p) -> ClassId {
        return gt_sem ? static_cast<ClassId>(
                            gt_sem->pixels[p * static_cast<std::size_t>(gt_sem->channels)])
                      : ClassId::kUnlabeled;
    };
    // The semantic class the output shows for source pixel q.
    auto semantic_of = [&](std::size_t q, std::uint16_t track) -> ClassId {
        const ClassId s = sem_at(q);
        if (track != 0) {
            const TrackInfo& info = tracks[track];
            if (gt.pixels[q] == info.object)
                return pixel_class(s, info.object_class, info.class_id);
            return info.class_id;
        }
        if (gt.pixels[q] != 0) return ClassId::kUnlabeled;  // a missed thing: nothing found
        return prompt_of[static_cast<std::size_t>(s)] >= 0 ? s : ClassId::kUnlabeled;
    };
    // Grow (1) / shrink (2) / neither (0) per track in this frame.
    auto growth = [&](std::uint16_t track) {
        if (track == 0) return 0;
        const double u = uniform01(hash_key({seed, cam, f, track, kGrow}));
        if (u < noise.dilate) return 1;
        if (u < noise.dilate + noise.erode) return 2;
        return 0;
    };
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            const std::size_t p = static_cast<std::size_t>(y) * w + static_cast<std::size_t>(x);
            const std::uint16_t a = label(p);
            const ClassId sa = sem_at(p);
            // The first differing 4-neighbour, in a per-pixel random order.
            const std::uint64_t h = hash_key({seed, cam, f, p, kNeighbour});
            std::size_t source = p;
            bool boundary = false;
            std::size_t q = p;
            for (int k = 0; k < 4 && !boundary; ++k) {
                const int dir = static_cast<int>((h + static_cast<std::uint64_t>(k)) % 4);
                const int nx = x + (dir == 0 ? 1 : dir == 1 ? -1 : 0);
                const int ny = y + (dir == 2 ? 1 : dir == 3 ? -1 : 0);
                if (nx < 0 || ny < 0 || nx >= width || ny >= height) continue;
                q = static_cast<std::size_t>(ny) * w + static_cast<std::size_t>(nx);
                boundary = label(q) != a || sem_at(q) != sa;
            }
            if (boundary) {
                const std::uint16_t b = label(q);
                if (a == 0 && b != 0 && growth(b) == 1) {
                    source = q;  // the neighbour's mask bleeds into the background
                } else if (a != 0 && b == 0 && growth(a) == 2) {
                    source = q;  // the mask shrinks
                } else if (uniform01(hash_key({seed, cam, f, p, kFlip})) < noise.boundary_flip) {
                    source = q;
                }
            }
            const std::uint16_t track = label(source);
            out.pixels[p] = track;
            if (out_sem) out_sem->pixels[p] = static_cast<std::uint8_t>(semantic_of(source, track));
        }
    }
}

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

CameraOracle::CameraOracle(const OracleConfig& config,
                           std::size_t camera_index,
                           std::size_t frames,
                           std::vector<std::pair<std::uint32_t, core::ClassId>> classes)
    : impl_(std::make_unique<Impl>()) {
    Impl& m = *impl_;
    m.config = config;
    m.seed = config.seed;
    m.cam = camera_index;
    m.classes = std::move(classes);
    m.prompt_of.fill(-1);
    for (std::size_t i = 0; i < config.prompts.size(); ++i) {
        const auto c = static_cast<std::size_t>(config.prompts[i].class_id);
        if (m.prompt_of[c] < 0) m.prompt_of[c] = static_cast<int>(i);
    }
    m.stats.resize(frames);
    m.sizes.assign(frames, {-1, -1});
}

CameraOracle::~CameraOracle() = default;

void CameraOracle::observe(std::size_t frame, const core::Image16& instance) {
    if (frame >= impl_->stats.size())
        throw std::invalid_argument("emulate_camera: frame beyond the sequence");
    impl_->stats[frame] = frame_stats(instance);
    impl_->sizes[frame] = {instance.width_px, instance.height_px};
}

void CameraOracle::track() {
    Impl& m = *impl_;
    if (!m.sizes.empty()) {
        m.width = m.sizes[0][0];
        m.height = m.sizes[0][1];
    }
    for (const std::array<int, 2>& size : m.sizes)
        if (size[0] != m.width || size[1] != m.height)
            throw std::invalid_argument("emulate_camera: frames differ in size");
    m.track();
    m.tracked = true;
}

void CameraOracle::render(std::size_t frame,
                          const core::Image16& instance,
                          const core::Image8* semantic,
                          core::Image16& out_instance,
                          core::Image8& out_semantic) const {
    const Impl& m = *impl_;
    if (!m.tracked) throw std::logic_error("CameraOracle::render before track");
    const bool bad_semantic = semantic != nullptr && !semantic->empty() &&
                              (semantic->width_px != m.width || semantic->height_px != m.height);
    if (instance.width_px != m.width || instance.height_px != m.height || bad_semantic)
        throw std::invalid_argument("emulate_camera: frames differ in size");
    const core::Image8* gt_sem = semantic != nullptr && !semantic->empty() ? semantic : nullptr;
    m.render(frame, instance, gt_sem, out_instance, gt_sem ? &out_semantic : nullptr);
}

CameraOracle::Table CameraOracle::table() const {
    Table t;
    t.id_switches = impl_->id_switches;
    t.tracks = impl_->table(t.confused_tracks);
    return t;
}

CameraOracleResult emulate_camera(const OracleConfig& config,
                                  std::size_t camera_index,
                                  const CameraTruth& truth) {
    const std::size_t n = truth.instance.size();
    CameraOracleResult result;
    result.instance.resize(n);
    result.semantic.resize(n);
    if (n == 0) return result;
    CameraOracle oracle(config, camera_index, n, truth.classes);
    // 1. What each frame shows (parallel, one result per frame).
    tbb::parallel_for(std::size_t{0}, n,
                      [&](std::size_t f) { oracle.observe(f, truth.instance[f]); });
    for (std::size_t f = 0; f < n && f < truth.semantic.size(); ++f) {
        const core::Image8& sem = truth.semantic[f];
        if (!sem.empty() && (sem.width_px != truth.instance[0].width_px ||
                             sem.height_px != truth.instance[0].height_px))
            throw std::invalid_argument("emulate_camera: frames differ in size");
    }
    oracle.track();
    tbb::parallel_for(std::size_t{0}, n, [&](std::size_t f) {
        const core::Image8* sem = f < truth.semantic.size() ? &truth.semantic[f] : nullptr;
        oracle.render(f, truth.instance[f], sem, result.instance[f], result.semantic[f]);
    });
    CameraOracle::Table table = oracle.table();
    result.tracks = std::move(table.tracks);
    result.id_switches = table.id_switches;
    result.confused_tracks = table.confused_tracks;
    return result;
}

}  // namespace zopp::vision
