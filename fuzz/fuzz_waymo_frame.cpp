// SPDX-License-Identifier: MIT
// The Waymo Frame decode: the fuzzed bytes are one Frame message, framed here as a valid TFRecord
// (correct CRCs) so that every input reaches the protobuf parse, the calibrations, the zlib range
// images, the laser labels and the camera panoptic PNGs of convert_waymo.
#include <vector>

#include "fuzz_support.hpp"
#include "zopp/io/waymo/tfrecord.hpp"
#include "zopp/io/waymo/waymo_convert.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace zopp;
    std::vector<std::uint8_t> file;
    io::waymo::append_tfrecord(file, {data, size});
    const std::filesystem::path segment = fuzz::scratch() / "segment.tfrecord";
    fuzz::write_input(segment, file);
    const std::filesystem::path out = fuzz::fresh_folder("out");
    fuzz::expect_input_error([&] { io::waymo::convert_waymo(segment, out); });
    return 0;
}
