// SPDX-License-Identifier: MIT
// Builders for synthetic Waymo Frame records (tests and the conversion benchmark).
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <zlib.h>

#include "zopp/io/waymo/waymo_frame.pb.h"

namespace zopp::test {

/// zlib(serialised FloatTensor [height, width, channels]), as Waymo stores range images.
inline std::string compressed_tensor(int height,
                                     int width,
                                     int channels,
                                     const std::vector<float>& values) {
    zopp::waymo_wire::FloatTensor tensor;
    tensor.mutable_shape()->add_dims(height);
    tensor.mutable_shape()->add_dims(width);
    tensor.mutable_shape()->add_dims(channels);
    for (const float v : values)
        tensor.add_data(v);
    const std::string raw = tensor.SerializeAsString();
    uLongf size = compressBound(static_cast<uLong>(raw.size()));
    std::string out(size, '\0');
    compress2(reinterpret_cast<Bytef*>(out.data()), &size,
              reinterpret_cast<const Bytef*>(raw.data()), static_cast<uLong>(raw.size()), 6);
    out.resize(size);
    return out;
}

/// A row-major 4x4 into a Matrix4 message.
inline void set_matrix(zopp::waymo_wire::Matrix4* matrix, const double (&m)[16]) {
    matrix->clear_values();
    for (const double v : m)
        matrix->add_values(v);
}

/// A laser's calibration: a yaw-only extrinsic at (tx, ty, tz); explicit beam inclinations, or
/// (when empty) uniform ones over [min_rad, max_rad].
inline void add_laser_calibration(zopp::waymo_wire::Context* context,
                                  int laser,
                                  double yaw_rad,
                                  double tx,
                                  double ty,
                                  double tz,
                                  const std::vector<double>& inclinations,
                                  double min_rad,
                                  double max_rad) {
    zopp::waymo_wire::LaserCalib* calib = context->add_laser_calibrations();
    calib->set_laser(laser);
    const double c = std::cos(yaw_rad);
    const double s = std::sin(yaw_rad);
    const double m[16] = {c, -s, 0, tx, s, c, 0, ty, 0, 0, 1, tz, 0, 0, 0, 1};
    set_matrix(calib->mutable_extrinsic(), m);
    for (const double v : inclinations)
        calib->add_beam_inclinations(v);
    calib->set_beam_inclination_min(min_rad);
    calib->set_beam_inclination_max(max_rad);
}

/// The conversion benchmark's frame: 5 lasers with ~170k valid points (TOP 64 x 2650 with both
/// returns partly valid, like a real frame; four short-range lasers) and 5 small JPEG stand-ins
/// of 1920x1280 cameras. expected receives the number of valid range-image cells.
inline zopp::waymo_wire::Frame waymo_bench_frame(std::size_t& expected) {
    namespace wire = zopp::waymo_wire;
    wire::Frame frame;
    frame.mutable_context()->set_name("bench");
    frame.set_timestamp_micros(1);
    const double identity[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    set_matrix(frame.mutable_pose(), identity);
    std::vector<double> beams(64);
    for (int i = 0; i < 64; ++i)
        beams[static_cast<std::size_t>(i)] = -0.3 + 0.005 * i;
    add_laser_calibration(frame.mutable_context(), 1, 0.01, 1.4, 0.0, 2.2, beams, 0, 0);
    for (int laser = 2; laser <= 5; ++laser) {
        add_laser_calibration(frame.mutable_context(), laser, laser * 1.5, 1.0, 0.5, 1.0, {}, -1.57,
                              0.52);
    }
    expected = 0;
    auto range_image = [&](int h, int w, std::size_t every) {
        std::vector<float> values(static_cast<std::size_t>(h * w * 4), -1.0F);
        for (std::size_t i = 0; i < static_cast<std::size_t>(h * w); ++i) {
            if (i % every != 0) continue;
            values[i * 4] = 5.0F + static_cast<float>(i % 70);
            values[i * 4 + 1] = 0.1F;
            ++expected;
        }
        return compressed_tensor(h, w, 4, values);
    };
    wire::Laser* top = frame.add_lasers();
    top->set_laser(1);
    top->mutable_ri_return1()->set_range_image_compressed(range_image(64, 2650, 1));
    top->mutable_ri_return2()->set_range_image_compressed(range_image(64, 2650, 20));
    std::vector<float> poses(64 * 2650 * 6, 0.0F);
    top->mutable_ri_return1()->set_range_image_pose_compressed(
        compressed_tensor(64, 2650, 6, poses));
    for (int laser = 2; laser <= 5; ++laser) {
        wire::Laser* l = frame.add_lasers();
        l->set_laser(laser);
        l->mutable_ri_return1()->set_range_image_compressed(range_image(200, 600, 40));
    }
    for (int camera = 1; camera <= 5; ++camera) {
        wire::CameraCalib* calib = frame.mutable_context()->add_camera_calibrations();
        calib->set_camera(camera);
        for (const double v : {2000.0, 2000.0, 960.0, 640.0, 0.0, 0.0, 0.0, 0.0, 0.0})
            calib->add_intrinsic(v);
        set_matrix(calib->mutable_extrinsic(), identity);
        calib->set_width(1920);
        calib->set_height(1280);
        wire::CameraImage* image = frame.add_images();
        image->set_camera(camera);
        image->set_image(std::string("\xFF\xD8\xFF\xE0", 4) + std::string(1000, 'x') + "\xFF\xD9");
    }
    return frame;
}

}  // namespace zopp::test
