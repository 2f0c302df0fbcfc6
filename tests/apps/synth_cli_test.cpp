// SPDX-License-Identifier: MIT
// zopp synth on the real binary: a valid sequence that zopp info accepts, byte-identical output
// for the same seed (whatever the thread count), and one clear line, exit 1 and no partial
// folder for each kind of bad input.
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/run_zopp.hpp"
#include "support/temp_dir.hpp"
#include "zopp/io/atomic_file.hpp"
#include "zopp/io/boxes_io.hpp"
#include "zopp/io/image_io.hpp"
#include "zopp/io/occupancy_io.hpp"
#include "zopp/io/points_io.hpp"
#include "zopp/io/sequence_io.hpp"

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

using Result = zopp::test::CliResult;
using zopp::test::run_zopp;

// A small world, so the tests stay fast: fewer rays and pixels, coarser occupancy.
std::string tiny_scenario(const zopp::test::TempDir& dir) {
    const fs::path path = dir / "tiny.yaml";
    zopp::io::write_text_atomic(path,
                                "name: tiny\n"
                                "lidar: {beams: 32, azimuth_steps: 400}\n"
                                "cameras: {width_px: 64, height_px: 40}\n"
                                "occupancy: {voxel_m: 0.8}\n");
    return path.string();
}

// FNV-1a over every file's relative path and bytes, in path order.
std::uint64_t hash_folder(const fs::path& root) {
    std::vector<fs::path> files;
    for (const auto& entry : fs::recursive_directory_iterator(root)) {
        if (entry.is_regular_file()) files.push_back(fs::relative(entry.path(), root));
    }
    std::sort(files.begin(), files.end());
    std::uint64_t hash = 1469598103934665603ULL;
    auto feed = [&hash](const std::uint8_t* data, std::size_t n) {
        for (std::size_t i = 0; i < n; ++i) {
            hash ^= data[i];
            hash *= 1099511628211ULL;
        }
    };
    for (const fs::path& file : files) {
        const std::string name = file.string();
        feed(reinterpret_cast<const std::uint8_t*>(name.data()), name.size() + 1);
        const std::vector<std::uint8_t> bytes = zopp::io::read_file_bytes(root / file);
        feed(bytes.data(), bytes.size());
    }
    return hash;
}

// Nothing named like the output or its temporary sibling is left in the folder.
bool leftovers(const fs::path& folder, const std::string& stem) {
    for (const auto& entry : fs::directory_iterator(folder)) {
        if (entry.path().filename().string().rfind(stem, 0) == 0) return true;
    }
    return false;
}

TEST(SynthCli, WritesAValidSequenceWithFullTruth) {
    zopp::test::TempDir dir;
    const std::string out = (dir / "seq").string();
    const Result result =
        run_zopp(dir, "synth --out " + out + " --frames 3 --scenario " + tiny_scenario(dir));
    ASSERT_EQ(result.status, 0) << result.err;
    EXPECT_THAT(result.out, HasSubstr("scenario tiny, seed 1, 3 frames"));
    EXPECT_EQ(result.err, "");
    const Result info = run_zopp(dir, "info " + out);
    EXPECT_EQ(info.status, 0) << info.err;
    EXPECT_THAT(info.out, HasSubstr("boxes"));
    EXPECT_THAT(info.out, HasSubstr("points masks occupancy"));

    const zopp::io::SequenceReader sequence(out);
    ASSERT_EQ(sequence.info().cameras.size(), 5U);
    const auto tracks = zopp::io::read_boxes(fs::path(out) / "gt/boxes.json", 3);
    EXPECT_GT(tracks.size(), 20U);
    for (std::size_t f = 0; f < 3; ++f) {
        const auto labels = zopp::io::read_point_labels(
            fs::path(out) / "gt/points" / (zopp::io::frame_stem(f) + ".bin"),
            sequence.read_lidar(f, 0).size());
        EXPECT_FALSE(labels.empty());
        for (const char* camera : {"FRONT", "SIDE_RIGHT"}) {
            const fs::path masks = fs::path(out) / "gt/masks" / camera;
            EXPECT_TRUE(fs::exists(masks / (zopp::io::frame_stem(f) + ".png")));
            EXPECT_TRUE(fs::exists(masks / (zopp::io::frame_stem(f) + "_semantic.png")));
        }
        const auto grid = zopp::io::read_occupancy(fs::path(out) / "gt/occupancy" /
                                                   (zopp::io::frame_stem(f) + ".npz"));
        EXPECT_EQ(grid.dims, (std::array<std::size_t, 3>{100, 100, 8}));  // voxel_m 0.8
        EXPECT_GT(std::count(grid.mask_camera.begin(), grid.mask_camera.end(), 1), 100);
        const auto mask = zopp::io::read_png16(fs::path(out) / "gt/masks/FRONT" /
                                               (zopp::io::frame_stem(f) + ".png"));
        EXPECT_EQ(mask.width_px, 64);
    }
    const auto mask_tracks =
        nlohmann::json::parse(zopp::io::read_file_text(fs::path(out) / "gt/masks/tracks.json"));
    EXPECT_EQ(mask_tracks["format"], "zopp-mask-tracks/1");
    ASSERT_TRUE(mask_tracks["cameras"].contains("FRONT"));
    ASSERT_FALSE(mask_tracks["cameras"]["FRONT"].empty());
    const auto& first = mask_tracks["cameras"]["FRONT"][0];
    EXPECT_EQ(first["prompt"], first["class"]);
    EXPECT_EQ(first["global_id"], first["id"]);
    const auto stats =
        nlohmann::json::parse(zopp::io::read_file_text(fs::path(out) / "gt/stats.json"));
    EXPECT_EQ(stats["format"], "zopp-synth-stats/1");
    EXPECT_EQ(stats["frames"].size(), 3U);
    EXPECT_TRUE(stats["frames"][0]["parallax_occluded_points"].contains("per_camera"));
    EXPECT_FALSE(leftovers(dir.path(), "seq.tmp"));
}

TEST(SynthCli, SameSeedSameBytesOtherSeedOtherBytes) {
    zopp::test::TempDir dir;
    const std::string scenario = tiny_scenario(dir);
    auto make = [&](const std::string& name, const std::string& extra) {
        const Result result = run_zopp(dir, "synth --out " + (dir / name).string() +
                                                " --frames 2 --scenario " + scenario + extra);
        EXPECT_EQ(result.status, 0) << result.err;
        return hash_folder(dir / name);
    };
    const std::uint64_t a = make("a", " --seed 5");
    EXPECT_EQ(a, make("b", " --seed 5 --threads 1"));
    EXPECT_EQ(a, make("c", " --seed 5 --threads 2"));
    EXPECT_NE(a, make("d", " --seed 6"));
}

void expect_bad(const std::string& arguments, const std::string& message) {
    zopp::test::TempDir dir;
    fs::create_directories(dir / "work");
    const std::string frames = arguments.find("--frames") == std::string::npos ? "--frames 1 " : "";
    const Result result =
        run_zopp(dir, "synth " + frames + arguments + " --out " + (dir / "work" / "seq").string());
    EXPECT_EQ(result.status, 1) << arguments << "\n" << result.err;
    EXPECT_EQ(std::count(result.err.begin(), result.err.end(), '\n'), 1) << result.err;
    EXPECT_THAT(result.err, HasSubstr("zopp: error: "));
    EXPECT_THAT(result.err, HasSubstr(message));
    EXPECT_FALSE(leftovers(dir / "work", "seq")) << arguments;
}

TEST(SynthCli, BadInputIsOneLineAndNoOutput) {
    zopp::test::TempDir dir;
    expect_bad("--scenario busy", "--scenario: unknown scenario 'busy'");
    const fs::path broken = dir / "broken.yaml";
    zopp::io::write_text_atomic(broken, "lidar: {beams: 64\n");
    expect_bad("--scenario " + broken.string(), broken.string() + ": not valid YAML/JSON");
    const fs::path typo = dir / "typo.yaml";
    zopp::io::write_text_atomic(typo, "lidar: {beam: 64}\n");
    expect_bad("--scenario " + typo.string(), "lidar.beam: unknown setting");
    expect_bad("--scenario " + (dir / "missing.yaml").string(), "file not found");
    expect_bad("--frames 0", "--frames: must lie in 1..100000, got 0");
}

TEST(SynthCli, RefusesAnExistingFolderAndAnUnwritablePlace) {
    zopp::test::TempDir dir;
    fs::create_directories(dir / "full");
    zopp::io::write_text_atomic(dir / "full" / "keep.txt", "mine");
    const Result full = run_zopp(dir, "synth --frames 1 --out " + (dir / "full").string());
    EXPECT_EQ(full.status, 1);
    EXPECT_THAT(full.err, HasSubstr("already exists and is not empty"));
    EXPECT_EQ(zopp::io::read_file_text(dir / "full" / "keep.txt"), "mine");
    // A regular file where a parent folder should be: no folder can be made there, even as root.
    zopp::io::write_text_atomic(dir / "file", "x");
    const Result blocked =
        run_zopp(dir, "synth --frames 1 --out " + (dir / "file" / "seq").string());
    EXPECT_EQ(blocked.status, 1);
    EXPECT_EQ(std::count(blocked.err.begin(), blocked.err.end(), '\n'), 1) << blocked.err;
    EXPECT_THAT(blocked.err, HasSubstr("zopp: error: " + (dir / "file").string()));
    // An empty folder is fine: it is replaced by the finished sequence.
    fs::create_directories(dir / "empty");
    const Result empty = run_zopp(dir, "synth --frames 1 --scenario " + tiny_scenario(dir) +
                                           " --out " + (dir / "empty").string());
    EXPECT_EQ(empty.status, 0) << empty.err;
    EXPECT_TRUE(fs::exists(dir / "empty" / "sequence.json"));
}

TEST(SynthCli, InterruptLeavesNothingBehind) {
    zopp::test::TempDir dir;
    fs::create_directories(dir / "work");
    // 50 default frames take far longer than the 1.5 s before the interrupt.
    const std::string command = "cd " + (dir / "work").string() + " && (" + ZOPP_EXE +
                                " synth --out seq >/dev/null 2>../err.txt & pid=$!; sleep 1.5; "
                                "kill -INT $pid; wait $pid; echo $? >../status.txt)";
    ASSERT_EQ(std::system(command.c_str()), 0);
    EXPECT_EQ(zopp::io::read_file_text(dir / "status.txt"), "130\n");
    EXPECT_THAT(zopp::io::read_file_text(dir / "err.txt"), HasSubstr("interrupted"));
    EXPECT_FALSE(leftovers(dir / "work", "seq"));
}

TEST(SynthCli, HelpTeaches) {
    zopp::test::TempDir dir;
    const Result help = run_zopp(dir, "synth --help");
    EXPECT_EQ(help.status, 0);
    EXPECT_THAT(help.out, HasSubstr("--scenario"));
    EXPECT_THAT(help.out, HasSubstr("sparse-far"));
    EXPECT_THAT(help.out, HasSubstr("parallax"));
    EXPECT_THAT(run_zopp(dir, "--help").out, HasSubstr("synth"));
    EXPECT_EQ(run_zopp(dir, "synth").status, 2);  // --out missing
}

}  // namespace
