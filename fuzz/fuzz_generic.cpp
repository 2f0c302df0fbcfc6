// SPDX-License-Identifier: MIT
// The generic importer's rig.json (ZOPP_FUZZ_POSES 0) or poses.csv (1): the fuzzed bytes replace
// that file of a small valid rig folder (two frames, a LiDAR as .bin, a camera as .png).
#include "fuzz_support.hpp"
#include "zopp/io/atomic_file.hpp"
#include "zopp/io/generic/generic_convert.hpp"
#include "zopp/io/image_io.hpp"

namespace {

constexpr const char* kRig = R"({"format": "zopp-rig/1", "name": "van",
 "lidars": [{"name": "top", "T_vehicle_lidar": [[1,0,0,0],[0,1,0,0],[0,0,1,1.8],[0,0,0,1]]}],
 "cameras": [{"name": "cam", "width": 8, "height": 6, "K": [5, 5, 4, 3], "distortion": {"model": "none"},
   "T_vehicle_camera": [[0,0,1,2],[-1,0,0,0],[0,-1,0,1.5],[0,0,0,1]]}]})";
constexpr const char* kPoses =
    "frame,timestamp_s,x,y,z,qw,qx,qy,qz\na,100.0,0,0,0,1,0,0,0\nb,100.1,1,0,0,1,0,0,0\n";

const std::filesystem::path& input() {
    static const std::filesystem::path folder = [] {
        const std::filesystem::path made = zopp::fuzz::fresh_folder("rig");
        const float points[8] = {1, 2, 3, 4, 5, 6, 7, 8};
        const auto* raw = reinterpret_cast<const std::uint8_t*>(points);
        const zopp::core::Image8 image{8, 6, 3, std::vector<std::uint8_t>(8 * 6 * 3, 90)};
        for (const char* frame : {"a", "b"}) {
            zopp::io::write_file_atomic(made / "frames" / frame / "top.bin", {raw, sizeof(points)});
            zopp::io::write_image8(made / "frames" / frame / "cam.png", image);
        }
        zopp::io::write_text_atomic(made / "rig.json", kRig);
        zopp::io::write_text_atomic(made / "poses.csv", kPoses);
        return made;
    }();
    return folder;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace zopp;
    fuzz::write_input(input() / (ZOPP_FUZZ_POSES ? "poses.csv" : "rig.json"), {data, size});
    const std::filesystem::path out = fuzz::fresh_folder("out");
    fuzz::expect_input_error([&] { (void)io::generic::convert_generic(input(), out); });
    return 0;
}
