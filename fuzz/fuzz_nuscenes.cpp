// SPDX-License-Identifier: MIT
// nuScenes JSON tables (ZOPP_FUZZ_KEYFRAMES 0: the mmdetection3d info.json; 1: the keyframe
// layout's frames.json): the fuzzed bytes replace that file beside the real sample's other files
// (symlinked from ../shared/data, never modified; the sweeps thinned), and convert_nuscenes
// reads it all.
#include <vector>

#include "fuzz_support.hpp"
#include "zopp/io/atomic_file.hpp"
#include "zopp/io/npy.hpp"
#include "zopp/io/nuscenes/nuscenes_convert.hpp"

namespace {

#if ZOPP_FUZZ_KEYFRAMES
constexpr const char* kSample = "nuscenes/seq11_lidarseg_boxes_surroundocc";
constexpr const char* kTable = "frames.json";
#else
constexpr const char* kSample = "nuscenes/scene-0061_keyframe_mmdet3d_demo";
constexpr const char* kTable = "info.json";
#endif

// Every kThin-th point of the sample's sweeps (as fuzz_av2_tables does): whole, one conversion
// of the 11-frame sample took 19 s of CPU under ASan, so nearly every input was a "hang".
constexpr std::size_t kThin = 50;

std::vector<std::uint8_t> thin_records(const std::vector<std::uint8_t>& all, std::size_t bytes) {
    std::vector<std::uint8_t> thin;
    for (std::size_t at = 0; at + bytes <= all.size(); at += kThin * bytes)
        thin.insert(thin.end(), all.begin() + static_cast<std::ptrdiff_t>(at),
                    all.begin() + static_cast<std::ptrdiff_t>(at + bytes));
    return thin;
}

// The sweeps of a linked sample replaced by thinned copies: .npy rows (N x C, pc/ and
// pc_seman/ alike, so their rows still match) and .pcd.bin records of 5 float32.
void thin_sweeps(const std::filesystem::path& folder) {
    for (const auto& entry : std::filesystem::recursive_directory_iterator(folder)) {
        if (!entry.is_symlink()) continue;
        const std::filesystem::path& path = entry.path();
        const std::string name = path.filename().string();
        const bool npy = name.ends_with(".npy") && (path.parent_path().filename() == "pc" ||
                                                    path.parent_path().filename() == "pc_seman");
        if (!npy && !name.ends_with(".pcd.bin")) continue;
        std::vector<std::uint8_t> bytes =
            zopp::io::read_file_bytes(std::filesystem::read_symlink(path));
        if (npy) {
            zopp::io::NpyArray array = zopp::io::decode_npy(bytes);
            if (array.shape.size() != 2 || array.shape[0] == 0) continue;
            const std::size_t row_bytes = array.data.size() / array.shape[0];
            array.data = thin_records(array.data, row_bytes);
            array.shape[0] = array.data.size() / row_bytes;
            bytes = zopp::io::encode_npy(array);
        } else {
            bytes = thin_records(bytes, 5 * sizeof(float));
        }
        zopp::fuzz::write_input(path, bytes);
    }
}

const std::filesystem::path& input() {
    static const std::filesystem::path folder = [] {
        const std::filesystem::path made = zopp::fuzz::fresh_folder("sample");
        zopp::fuzz::link_tree(zopp::fuzz::shared_sample(kSample), made, 1);
        std::filesystem::remove(made / "derived" / "info.json");
        std::filesystem::remove(made / "derived" / "frames.json");
        thin_sweeps(made);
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
