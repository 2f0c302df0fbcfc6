// SPDX-License-Identifier: MIT
// masks/tracks.json and mask PNGs round-trip; SAM-Track's palette PNGs and objects.json read
// back as written; bad input is one clear error.
#include <gtest/gtest.h>

#include "support/temp_dir.hpp"
#include "support/test_sequence.hpp"
#include "zopp/io/atomic_file.hpp"
#include "zopp/io/error.hpp"
#include "zopp/io/mask_tracks_io.hpp"
#include "zopp/io/samtrack_io.hpp"

namespace {

using zopp::core::ClassId;
namespace fs = std::filesystem;

template <typename F>
std::string error_of(F&& f) {
    try {
        f();
    } catch (const zopp::io::InputError& e) {
        return e.what();
    }
    return "";
}

TEST(MaskTracksIo, RoundTripWithEmbeddingsAndGlobalIds) {
    zopp::test::TempDir dir;
    const zopp::core::SequenceInfo info = zopp::test::test_sequence_info();
    ASSERT_GE(info.cameras.size(), 1u);
    zopp::core::MaskTrackTable table;
    table.cameras.resize(info.cameras.size());
    table.cameras[0] = {{3, ClassId::kCar, "car", 0.75, 12, {0.5F, -0.25F, 1.0F}},
                        {9, ClassId::kTrafficLight, "traffic light", 1.0, 4, {}}};
    const fs::path path = dir / "masks" / "tracks.json";
    zopp::io::write_mask_tracks(path, info, table);
    const zopp::core::MaskTrackTable back = zopp::io::read_mask_tracks(path, info);
    ASSERT_EQ(back.cameras.size(), info.cameras.size());
    ASSERT_EQ(back.cameras[0].size(), 2u);
    for (std::size_t i = 0; i < 2; ++i) {
        const auto& a = table.cameras[0][i];
        const auto& b = back.cameras[0][i];
        EXPECT_EQ(a.id, b.id);
        EXPECT_EQ(a.class_id, b.class_id);
        EXPECT_EQ(a.prompt, b.prompt);
        EXPECT_DOUBLE_EQ(a.score, b.score);
        EXPECT_EQ(a.global_id, b.global_id);
        EXPECT_EQ(a.embedding, b.embedding);
    }
    // Masks: written, read back, checked against the table.
    const auto& camera = info.cameras[0];
    zopp::core::Image16 ids{
        camera.model.width_px(), camera.model.height_px(),
        std::vector<std::uint16_t>(
            static_cast<std::size_t>(camera.model.width_px() * camera.model.height_px()), 0)};
    ids.pixels[5] = 3;
    ids.pixels[6] = 9;
    zopp::io::write_png16(zopp::io::instance_mask_path(dir / "masks", camera.name, 0), ids);
    const auto masks = zopp::io::read_camera_masks(dir / "masks", info, 0, 0, &back);
    EXPECT_EQ(masks.instance.pixels, ids.pixels);
    // An id the table lacks is an error naming the PNG.
    ids.pixels[7] = 5;
    zopp::io::write_png16(zopp::io::instance_mask_path(dir / "masks", camera.name, 0), ids);
    const std::string e1 =
        error_of([&] { (void)zopp::io::read_camera_masks(dir / "masks", info, 0, 0, &back); });
    EXPECT_NE(e1.find("pixel id 5 has no entry"), std::string::npos) << e1;
    EXPECT_NE(e1.find("000000.png"), std::string::npos) << e1;
    // A mask of the wrong size.
    zopp::core::Image16 small{4, 4, std::vector<std::uint16_t>(16, 0)};
    zopp::io::write_png16(zopp::io::instance_mask_path(dir / "masks", camera.name, 0), small);
    const std::string e2 =
        error_of([&] { (void)zopp::io::read_camera_masks(dir / "masks", info, 0, 0, &back); });
    EXPECT_NE(e2.find("4x4 pixels"), std::string::npos) << e2;
}

TEST(MaskTracksIo, UnknownCameraIsAnError) {
    zopp::test::TempDir dir;
    const zopp::core::SequenceInfo info = zopp::test::test_sequence_info();
    zopp::io::write_text_atomic(dir / "tracks.json",
                                R"({"format": "zopp-mask-tracks/1", "cameras": {"REAR": []}})");
    const std::string e =
        error_of([&] { (void)zopp::io::read_mask_tracks(dir / "tracks.json", info); });
    EXPECT_NE(e.find("no camera \"REAR\""), std::string::npos) << e;
}

TEST(SamTrackIo, PaletteMaskRoundTripsAsIndices) {
    zopp::test::TempDir dir;
    zopp::core::Image16 ids{
        7, 3, {0, 1, 2, 255, 4, 5, 6, 0, 0, 0, 9, 9, 9, 9, 17, 17, 0, 0, 1, 1, 1}};
    const fs::path path = zopp::io::samtrack_frame_path(dir.path(), "FRONT", 12);
    EXPECT_EQ(path.filename(), "00012.png");
    zopp::io::write_samtrack_mask(path, ids);
    const zopp::core::Image16 back = zopp::io::read_samtrack_mask(path);
    EXPECT_EQ(back.width_px, 7);
    EXPECT_EQ(back.height_px, 3);
    EXPECT_EQ(back.pixels, ids.pixels);
    zopp::core::Image16 too_big{1, 1, {256}};
    EXPECT_THROW(zopp::io::write_samtrack_mask(dir / "x.png", too_big), zopp::io::InputError);
    zopp::io::write_text_atomic(dir / "bad.png", "not a png");
    EXPECT_NE(
        error_of([&] { (void)zopp::io::read_samtrack_mask(dir / "bad.png"); }).find("not a PNG"),
        std::string::npos);
}

TEST(SamTrackIo, ObjectsJsonMapsIdsToPrompts) {
    zopp::test::TempDir dir;
    zopp::io::write_text_atomic(
        dir / "objects.json",
        R"({"2": {"prompt": "the red truck", "score": 0.5, "embedding": [1, 0]}, "1": "car"})");
    const auto objects = zopp::io::read_samtrack_objects(dir / "objects.json");
    ASSERT_EQ(objects.size(), 2u);
    EXPECT_EQ(objects[0].id, 1);
    EXPECT_EQ(objects[0].prompt, "car");
    EXPECT_EQ(objects[1].prompt, "the red truck");
    EXPECT_DOUBLE_EQ(objects[1].score, 0.5);
    EXPECT_EQ(objects[1].embedding, (std::vector<float>{1.0F, 0.0F}));
    zopp::io::write_text_atomic(dir / "bad.json", R"({"300": "car"})");
    EXPECT_NE(
        error_of([&] { (void)zopp::io::read_samtrack_objects(dir / "bad.json"); }).find("1..255"),
        std::string::npos);
    EXPECT_NE(
        error_of([&] { (void)zopp::io::read_samtrack_objects(dir / "none.json"); }).find("prompt"),
        std::string::npos);
}

}  // namespace
