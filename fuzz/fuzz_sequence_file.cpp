// SPDX-License-Identifier: MIT
// The sequence folder's JSON files, one per build (ZOPP_FUZZ_FILE): the fuzzed bytes replace
// that file of a valid test sequence (tests/support/test_sequence.cpp), which is then read as
// zopp run reads it: 0 sequence.json (then a frame through SequenceReader), 1 poses.json,
// 2 gt/boxes.json, 3 masks/tracks.json.
#include "fuzz_support.hpp"
#include "support/test_sequence.hpp"
#include "zopp/io/boxes_io.hpp"
#include "zopp/io/mask_tracks_io.hpp"
#include "zopp/io/sequence_io.hpp"

namespace {

const std::filesystem::path& sequence() {
    static const std::filesystem::path folder = [] {
        const std::filesystem::path made = zopp::fuzz::fresh_folder("sequence");
        zopp::test::write_test_sequence(made, 3);
        zopp::test::write_test_ground_truth(made, 3);
        return made;
    }();
    return folder;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace zopp;
    const std::filesystem::path& folder = sequence();
    const std::span<const std::uint8_t> bytes(data, size);
    const core::SequenceInfo info = zopp::test::test_sequence_info(3);
#if ZOPP_FUZZ_FILE == 0
    fuzz::write_input(folder / "sequence.json", bytes);
    fuzz::expect_input_error([&] {
        const io::SequenceReader reader(folder);
        if (reader.frame_count() > 0) (void)reader.read_frame(0);
    });
#elif ZOPP_FUZZ_FILE == 1
    fuzz::write_input(folder / "poses.json", bytes);
    fuzz::expect_input_error([&] { (void)io::read_poses(folder, info); });
#elif ZOPP_FUZZ_FILE == 2
    fuzz::write_input(folder / "gt" / "boxes.json", bytes);
    fuzz::expect_input_error([&] { (void)io::read_boxes(folder / "gt" / "boxes.json", 3); });
#else
    fuzz::write_input(folder / "masks" / "tracks.json", bytes);
    fuzz::expect_input_error(
        [&] { (void)io::read_mask_tracks(folder / "masks" / "tracks.json", info); });
#endif
    return 0;
}
