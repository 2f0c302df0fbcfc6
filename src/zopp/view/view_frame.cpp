// SPDX-License-Identifier: MIT
#include "zopp/view/view_frame.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <opencv2/imgproc.hpp>

#include "zopp/core/box.hpp"
#include "zopp/render/camera_view.hpp"
#include "zopp/render/palette.hpp"

namespace zopp::view {
namespace {

constexpr float kMaxCoordinate_cm = 32767.0F;

// Little-endian stores, whatever the host's byte order (typed arrays read little-endian on
// every browser platform).
void put16(std::uint8_t* out, std::uint16_t v) {
    out[0] = static_cast<std::uint8_t>(v & 0xFF);
    out[1] = static_cast<std::uint8_t>(v >> 8);
}

bool to_centimetres(const core::PointXYZI& p, std::array<std::int16_t, 3>& cm) {
    const float xyz[3] = {p.x, p.y, p.z};
    for (std::size_t a = 0; a < 3; ++a) {
        const float v = std::round(xyz[a] * 100.0F);
        if (!(std::abs(v) <= kMaxCoordinate_cm)) return false;  // also rejects NaN
        cm[a] = static_cast<std::int16_t>(v);
    }
    return true;
}

}  // namespace

std::vector<std::size_t> downsample_indices(std::size_t n, std::size_t cap) {
    std::vector<std::size_t> indices;
    if (cap == 0 || n <= cap) {
        indices.resize(n);
        for (std::size_t i = 0; i < n; ++i)
            indices[i] = i;
        return indices;
    }
    indices.resize(cap);
    for (std::size_t i = 0; i < cap; ++i)  // n * cap fits: both are point counts
        indices[i] = i * n / cap;
    return indices;
}

PackedPoints pack_points(std::span<const core::PointXYZI> points,
                         std::span<const core::PointLabel> labels,
                         std::size_t cap,
                         double intensity_scale) {
    const std::vector<std::size_t> kept = downsample_indices(points.size(), cap);
    std::vector<std::array<std::int16_t, 3>> xyz;
    std::vector<std::size_t> source;
    xyz.reserve(kept.size());
    source.reserve(kept.size());
    for (const std::size_t i : kept) {
        std::array<std::int16_t, 3> cm{};
        if (!to_centimetres(points[i], cm)) continue;
        xyz.push_back(cm);
        source.push_back(i);
    }
    const std::size_t n = xyz.size();
    PackedPoints packed{n, points.size(), std::vector<std::uint8_t>(10 * n)};
    std::uint8_t* out = packed.bytes.data();
    for (std::size_t k = 0; k < n; ++k) {
        const std::size_t i = source[k];
        for (std::size_t a = 0; a < 3; ++a)
            put16(out + 6 * k + 2 * a, static_cast<std::uint16_t>(xyz[k][a]));
        const bool labeled = i < labels.size();
        put16(out + 6 * n + 2 * k,
              labeled ? static_cast<std::uint16_t>(labels[i].instance_id & 0xFFFF) : 0);
        const double level = std::clamp(points[i].intensity * intensity_scale, 0.0, 1.0);
        out[8 * n + k] = static_cast<std::uint8_t>(std::lround(level * 255.0));
        out[9 * n + k] = labeled ? static_cast<std::uint8_t>(labels[i].class_id) : 0;
    }
    return packed;
}

double intensity_scale_of(std::span<const core::PointXYZI> points) {
    std::vector<float> values;
    values.reserve(points.size());
    for (const core::PointXYZI& p : points)
        if (p.intensity > 0.0F && std::isfinite(p.intensity)) values.push_back(p.intensity);
    if (values.empty()) return 1.0;
    const auto nth = values.begin() + static_cast<std::ptrdiff_t>((values.size() - 1) * 99 / 100);
    std::nth_element(values.begin(), nth, values.end());
    return 1.0 / static_cast<double>(*nth);
}

std::vector<std::int16_t> box_segments(const core::CameraSensor& camera,
                                       const core::Box3& box_vehicle,
                                       double scale) {
    static constexpr int kEdges[12][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6},
                                          {6, 7}, {7, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
    const std::array<Eigen::Vector3d, 8> corners = core::box_corners(box_vehicle);
    std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> lines;
    for (const auto& edge : kEdges)
        lines.emplace_back(corners[static_cast<std::size_t>(edge[0])],
                           corners[static_cast<std::size_t>(edge[1])]);
    // The heading mark: bottom centre to the middle of the front bottom edge (corners 0, 3).
    const Eigen::Vector3d bottom =
        box_vehicle.center - Eigen::Vector3d(0, 0, 0.5 * box_vehicle.size.z());
    lines.emplace_back(bottom, 0.5 * (corners[0] + corners[3]));
    auto pixel = [&](double v) {
        return static_cast<std::int16_t>(std::clamp(std::round(v * scale), -32767.0, 32767.0));
    };
    std::vector<std::int16_t> segments;
    bool inside = false;
    for (const auto& [a, b] : lines) {
        const std::vector<Eigen::Vector2d> pixels = render::project_segment(camera, a, b);
        if (pixels.size() < 2) continue;
        for (const Eigen::Vector2d& p : pixels)
            inside = inside || camera.model.in_image(p);
        for (const Eigen::Vector2d* p : {&pixels.front(), &pixels.back()}) {
            segments.push_back(pixel(p->x()));
            segments.push_back(pixel(p->y()));
        }
    }
    if (!inside) segments.clear();
    return segments;
}

core::Image8 blend_mask(const core::Image8& image, const core::Image16& mask, double alpha) {
    core::Image8 out = image;
    if (mask.width_px != image.width_px || mask.height_px != image.height_px) return out;
    const auto pixels =
        static_cast<std::size_t>(image.width_px) * static_cast<std::size_t>(image.height_px);
    const auto channels = static_cast<std::size_t>(image.channels);
    std::uint16_t last_id = 0;
    render::Rgb color{};
    for (std::size_t i = 0; i < pixels; ++i) {
        const std::uint16_t id = mask.pixels[i];
        if (id == 0) continue;
        if (id != last_id) color = render::instance_color(id), last_id = id;
        for (std::size_t c = 0; c < channels; ++c) {
            const double target = channels == 3 ? color[c] : (color[0] + color[1] + color[2]) / 3;
            std::uint8_t& v = out.pixels[i * channels + c];
            v = static_cast<std::uint8_t>(std::lround((1.0 - alpha) * v + alpha * target));
        }
    }
    return out;
}

core::Image8 fit_width(const core::Image8& image, int width_px) {
    if (width_px <= 0 || image.width_px <= width_px) return image;
    const int height_px =
        std::max(1, static_cast<int>(std::lround(static_cast<double>(image.height_px) * width_px /
                                                 image.width_px)));
    const int type = image.channels == 3 ? CV_8UC3 : CV_8UC1;
    const cv::Mat source(image.height_px, image.width_px, type,
                         const_cast<std::uint8_t*>(image.pixels.data()));
    core::Image8 out{width_px, height_px, image.channels, {}};
    out.pixels.resize(static_cast<std::size_t>(width_px) * static_cast<std::size_t>(height_px) *
                      static_cast<std::size_t>(image.channels));
    cv::Mat target(height_px, width_px, type, out.pixels.data());
    cv::resize(source, target, target.size(), 0, 0, cv::INTER_AREA);
    return out;
}

}  // namespace zopp::view
