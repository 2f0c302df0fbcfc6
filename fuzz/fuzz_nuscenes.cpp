// SPDX-License-Identifier: MIT
// nuScenes JSON tables (ZOPP_FUZZ_KEYFRAMES 0: the mmdetection3d info.json; 1: the keyframe
// layout's frames.json): the fuzzed bytes replace that file beside the real sample's other files
// (symlinked from ../shared/data, never modified), and convert_nuscenes reads it all.
#include "fuzz_support.hpp"
#include "zopp/io/nuscenes/nuscenes_convert.hpp"

namespace {

#if ZOPP_FUZZ_KEYFRAMES
constexpr const char* kSample = "nuscenes/seq11_lidarseg_boxes_surroundocc";
constexpr const char* kTable = "frames.json";
#else
constexpr const char* kSample = "nuscenes/scene-0061_keyframe_mmdet3d_demo";
constexpr const char* kTable = "info.json";
#endif

const std::filesystem::path& input() {
    static const std::filesystem::path folder = [] {
        const std::filesystem::path made = zopp::fuzz::fresh_folder("sample");
        zopp::fuzz::link_tree(zopp::fuzz::shared_sample(kSample), made, 1);
        std::filesystem::remove(made / "derived" / "info.json");
        std::filesystem::remove(made / "derived" / "frames.json");
        return made;
    }();
    return folder;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace zopp;
    fuzz::write_input(input() / "derived" / kTable, {data, size});
    const std::filesystem::path out = fuzz::fresh_folder("out");
    fuzz::expect_input_error([&] { io::nuscenes::convert_nuscenes(input(), out); });
    return 0;
}
