// SPDX-License-Identifier: MIT
#include "zopp/io/waymo/waymo_lidar.hpp"

#include <cstdint>
#include <google/protobuf/io/gzip_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "zopp/io/waymo/range_image.hpp"

namespace zopp::io::waymo::detail {
namespace {

constexpr std::int64_t kMaxTensorBytes = std::int64_t{64} << 20;

RangeTensor decode_tensor(const RecordContext& where,
                          const std::string& compressed,
                          const std::string& field,
                          int min_channels) {
    // Inflated straight into the parser (protobuf's zlib stream): no intermediate buffer.
    auto owned = std::make_shared<wire::FloatTensor>();
    wire::FloatTensor& tensor = *owned;
    {
        google::protobuf::io::ArrayInputStream raw(compressed.data(),
                                                   static_cast<int>(compressed.size()));
        google::protobuf::io::GzipInputStream inflated(&raw,
                                                       google::protobuf::io::GzipInputStream::ZLIB);
        // A few KB of zlib can inflate to gigabytes: the message is read through a limit far
        // above any real range image (TOP, 64 x 2650 x 6 floats of pixel pose, is 4 MB).
        google::protobuf::io::LimitingInputStream limited(&inflated, kMaxTensorBytes);
        if (!tensor.ParseFromZeroCopyStream(&limited)) {
            if (limited.ByteCount() >= kMaxTensorBytes) {
                where.fail(field + ": inflates to more than " +
                           std::to_string(kMaxTensorBytes >> 20) +
                           " MiB, far beyond a range image");
            }
            where.fail(field + ": not a zlib-compressed MatrixFloat message");
        }
    }
    if (tensor.shape().dims_size() != 3) where.fail(field + ": expected a [H, W, C] shape");
    RangeTensor out;
    out.height = tensor.shape().dims(0);
    out.width = tensor.shape().dims(1);
    out.channels = tensor.shape().dims(2);
    if (out.height <= 0 || out.width <= 0 || out.channels < min_channels) {
        where.fail(field + ": bad shape [" + std::to_string(out.height) + ", " +
                   std::to_string(out.width) + ", " + std::to_string(out.channels) + "]");
    }
    const std::size_t expected = static_cast<std::size_t>(out.height) *
                                 static_cast<std::size_t>(out.width) *
                                 static_cast<std::size_t>(out.channels);
    if (static_cast<std::size_t>(tensor.data_size()) != expected) {
        where.fail(field + ": " + std::to_string(tensor.data_size()) + " values for the shape's " +
                   std::to_string(expected));
    }
    out.values = tensor.data().data();
    out.owner = std::move(owned);
    return out;
}

}  // namespace

core::PointCloud laser_points(const RecordContext& where,
                              const wire::Laser& laser,
                              const LaserCalibration& calibration,
                              const core::SE3& T_world_vehicle) {
    core::PointCloud cloud;
    const std::string field = "lasers[" + calibration.name + "]";
    std::optional<RangeTensor> pixel_pose;
    if (laser.ri_return1().has_range_image_pose_compressed()) {
        pixel_pose = decode_tensor(where, laser.ri_return1().range_image_pose_compressed(),
                                   field + ".ri_return1.range_image_pose_compressed", 6);
    }
    for (int ret = 1; ret <= 2; ++ret) {
        const wire::RangeImage& image = ret == 1 ? laser.ri_return1() : laser.ri_return2();
        if (!image.has_range_image_compressed()) continue;
        const std::string image_field = field + ".ri_return" + std::to_string(ret);
        const RangeTensor tensor = decode_tensor(where, image.range_image_compressed(),
                                                 image_field + ".range_image_compressed", 2);
        if (!calibration.beam_inclinations.empty() &&
            static_cast<int>(calibration.beam_inclinations.size()) != tensor.height) {
            where.fail(image_field + ": " + std::to_string(tensor.height) +
                       " rows, the calibration has " +
                       std::to_string(calibration.beam_inclinations.size()) + " beam inclinations");
        }
        if (pixel_pose &&
            (pixel_pose->height != tensor.height || pixel_pose->width != tensor.width)) {
            where.fail(image_field + ": range image pose has another size than the range image");
        }
        const std::vector<double> inclinations =
            row_inclinations_rad(calibration.beam_inclinations, calibration.inclination_min,
                                 calibration.inclination_max, tensor.height);
        append_range_image_points(tensor, inclinations, calibration.T_vehicle_laser,
                                  pixel_pose ? &*pixel_pose : nullptr, T_world_vehicle, cloud);
    }
    return cloud;
}

}  // namespace zopp::io::waymo::detail
