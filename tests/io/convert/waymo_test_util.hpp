// SPDX-License-Identifier: MIT
// Builders for synthetic Waymo Frame records (tests and the conversion benchmark).
#pragma once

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

}  // namespace zopp::test
