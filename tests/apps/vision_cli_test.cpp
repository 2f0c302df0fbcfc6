// SPDX-License-Identifier: MIT
// The vision and associate stages end to end through the zopp binary: oracle run on a synth
// sequence, SAM-Track import of a fixture made here, the assoc eval task, and bad input.
#include <algorithm>
#include <map>
#include <set>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/run_zopp.hpp"
#include "support/temp_dir.hpp"
#include "support/test_sequence.hpp"
#include "zopp/io/atomic_file.hpp"
#include "zopp/io/image_io.hpp"
#include "zopp/io/mask_tracks_io.hpp"
#include "zopp/io/samtrack_io.hpp"
#include "zopp/io/sequence_io.hpp"

namespace {

namespace fs = std::filesystem;
using zopp::test::run_zopp;
using Json = nlohmann::json;

class VisionCli : public ::testing::Test {
  protected:
    static void SetUpTestSuite() {
        dir_ = new zopp::test::TempDir();
        zopp::io::write_text_atomic(*dir_ / "small.yaml",
                                    "name: small\n"
                                    "lidar: {beams: 32, azimuth_steps: 600}\n"
                                    "cameras: {width_px: 160, height_px: 100}\n"
                                    "occupancy: {voxel_m: 0.8}\n");
        const auto r = run_zopp(*dir_, "synth --out " + seq().string() + " --frames 8 --scenario " +
                                           (*dir_ / "small.yaml").string());
        ASSERT_EQ(r.status, 0) << r.err;
    }
    static void TearDownTestSuite() {
        delete dir_;
        dir_ = nullptr;
    }
    static fs::path seq() { return *dir_ / "seq"; }

    // A SAM-Track-format folder made from the truth: per camera, ids renumbered 1..k.
    static void write_samtrack_fixture(const fs::path& out) {
        const zopp::io::SequenceReader sequence(seq());
        const auto& info = sequence.info();
        const fs::path gt = seq() / "gt" / "masks";
        const auto table = zopp::io::read_mask_tracks(gt / "tracks.json", info);
        for (std::size_t c = 0; c < info.cameras.size(); ++c) {
            std::map<std::uint16_t, std::uint16_t> renumber;
            Json objects = Json::object();
            for (const auto& t : table.cameras[c]) {
                const auto id = static_cast<std::uint16_t>(renumber.size() + 1);
                renumber[t.id] = id;
                std::string prompt(zopp::core::class_name(t.class_id));
                std::replace(prompt.begin(), prompt.end(), '_', ' ');
                objects[std::to_string(id)] = prompt;
            }
            for (std::size_t f = 0; f < info.frame_count; ++f) {
                zopp::core::Image16 ids =
                    zopp::io::read_camera_masks(gt, info, c, f, &table).instance;
                for (auto& p : ids.pixels)
                    if (p != 0) p = renumber.at(p);
                zopp::io::write_samtrack_mask(
                    zopp::io::samtrack_frame_path(out, info.cameras[c].name, f), ids);
            }
            zopp::io::write_text_atomic(zopp::io::samtrack_objects_path(out, info.cameras[c].name),
                                        objects.dump());
        }
    }

    static Json eval_assoc(const fs::path& pred) {
        const fs::path json = *dir_ / "metrics.json";
        const auto r = run_zopp(*dir_, "eval --gt " + seq().string() + " --pred " + pred.string() +
                                           " --tasks assoc --json " + json.string());
        EXPECT_EQ(r.status, 0) << r.err;
        return Json::parse(zopp::io::read_file_text(json));
    }

    static zopp::test::TempDir* dir_;
};
zopp::test::TempDir* VisionCli::dir_ = nullptr;

TEST_F(VisionCli, RunUntilAssociateWritesMasksAndGlobalIds) {
    const fs::path run = *dir_ / "run";
    const auto r =
        run_zopp(*dir_, "run " + seq().string() + " --out " + run.string() + " --until associate");
    ASSERT_EQ(r.status, 0) << r.err;
    const zopp::io::SequenceReader sequence(seq());
    const auto& info = sequence.info();
    for (const auto& camera : info.cameras) {
        for (std::size_t f = 0; f < info.frame_count; ++f) {
            EXPECT_TRUE(fs::exists(zopp::io::instance_mask_path(run / "masks", camera.name, f)));
            EXPECT_TRUE(fs::exists(zopp::io::semantic_mask_path(run / "masks", camera.name, f)));
        }
    }
    const auto table = zopp::io::read_mask_tracks(run / "masks" / "tracks.json", info);
    std::size_t tracks = 0;
    for (const auto& list : table.cameras)
        for (const auto& t : list) {
            ++tracks;
            EXPECT_GT(t.global_id, 0u);
            EXPECT_FALSE(t.embedding.empty());
        }
    EXPECT_GT(tracks, 0u);
    const Json record = Json::parse(zopp::io::read_file_text(run / "run.json"));
    const Json& counts = record["stages"]["vision"]["counts"];
    EXPECT_EQ(counts["backend_oracle"], 1.0);
    EXPECT_EQ(counts["profile_samtrack"], 1.0);
    EXPECT_TRUE(record["stages"].contains("associate"));
    EXPECT_FALSE(record["stages"].contains("lift"));
    // The assoc task scores it; the truth against itself scores 1.
    const Json m = eval_assoc(run)["assoc"];
    for (const char* key :
         {"object_purity", "id_purity", "mask_iou", "small_recall", "class_confusion"}) {
        ASSERT_TRUE(m.contains(key)) << key;
        EXPECT_GE(m[key].get<double>(), 0.0);
        EXPECT_LE(m[key].get<double>(), 1.0);
    }
    EXPECT_LT(m["mask_iou"].get<double>(), 1.0);  // samtrack noise is visible
    const Json truth = eval_assoc(seq() / "gt")["assoc"];
    EXPECT_EQ(truth["object_purity"], 1.0);
    EXPECT_EQ(truth["id_purity"], 1.0);
    EXPECT_EQ(truth["mask_iou"], 1.0);
    EXPECT_EQ(truth["recall"], 1.0);
}

TEST_F(VisionCli, SamTrackFixtureImports) {
    const fs::path fixture = *dir_ / "samtrack_ok";
    write_samtrack_fixture(fixture);
    const fs::path run = *dir_ / "run_import";
    const auto r = run_zopp(*dir_, "run " + seq().string() + " --out " + run.string() +
                                       " --until associate --set vision.backend=import --set "
                                       "vision.import_path=" +
                                       fixture.string());
    ASSERT_EQ(r.status, 0) << r.err;
    const zopp::io::SequenceReader sequence(seq());
    const auto& info = sequence.info();
    const auto gt = zopp::io::read_mask_tracks(seq() / "gt" / "masks" / "tracks.json", info);
    const auto imported = zopp::io::read_mask_tracks(run / "masks" / "vision_tracks.json", info);
    for (std::size_t c = 0; c < info.cameras.size(); ++c) {
        ASSERT_EQ(imported.cameras[c].size(), gt.cameras[c].size());
        for (std::size_t k = 0; k < gt.cameras[c].size(); ++k)
            EXPECT_EQ(imported.cameras[c][k].class_id, gt.cameras[c][k].class_id);
    }
    const Json record = Json::parse(zopp::io::read_file_text(run / "run.json"));
    EXPECT_EQ(record["stages"]["vision"]["counts"]["import_samtrack"], 1.0);
    const Json m = eval_assoc(run)["assoc"];
    EXPECT_EQ(m["mask_iou"], 1.0);
    EXPECT_EQ(m["recall"], 1.0);
    EXPECT_EQ(m["class_accuracy"], 1.0);
}

TEST_F(VisionCli, BadSamTrackInputIsOneClearError) {
    const zopp::io::SequenceReader sequence(seq());
    const std::string front = sequence.info().cameras[0].name;
    auto run_import = [&](const fs::path& fixture) {
        return run_zopp(*dir_, "run " + seq().string() + " --out " + (fixture.string() + "_run") +
                                   " --until vision --set vision.backend=import --set "
                                   "vision.import_path=" +
                                   fixture.string());
    };
    {  // a mask of the wrong size
        const fs::path fixture = *dir_ / "bad_size";
        write_samtrack_fixture(fixture);
        zopp::io::write_samtrack_mask(zopp::io::samtrack_frame_path(fixture, front, 3),
                                      {10, 10, std::vector<std::uint16_t>(100, 0)});
        const auto r = run_import(fixture);
        EXPECT_EQ(r.status, 1);
        EXPECT_NE(r.err.find("00003.png: 10x10 pixels, but camera " + front), std::string::npos)
            << r.err;
    }
    {  // an id objects.json does not list
        const fs::path fixture = *dir_ / "bad_id";
        write_samtrack_fixture(fixture);
        zopp::io::write_samtrack_mask(zopp::io::samtrack_frame_path(fixture, front, 2),
                                      {160, 100, std::vector<std::uint16_t>(16000, 250)});
        const auto r = run_import(fixture);
        EXPECT_EQ(r.status, 1);
        EXPECT_NE(r.err.find("pixel id 250 is not in"), std::string::npos) << r.err;
    }
    {  // a camera the sequence does not have
        const fs::path fixture = *dir_ / "bad_camera";
        write_samtrack_fixture(fixture);
        fs::create_directories(fixture / "REAR");
        const auto r = run_import(fixture);
        EXPECT_EQ(r.status, 1);
        EXPECT_NE(r.err.find("the sequence has no camera \"REAR\""), std::string::npos) << r.err;
    }
}

TEST_F(VisionCli, WithoutMasksOrBackendTheErrorSaysHowToSupply2DResults) {
    const fs::path bare = *dir_ / "bare";
    zopp::test::write_test_sequence(bare);
    const auto r = run_zopp(*dir_, "run " + bare.string() + " --out " +
                                       (*dir_ / "bare_run").string() + " --until associate");
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find("no 2D results"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("vision.backend=import"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(*dir_ / "bare_run" / "masks" / "tracks.json"));
}

TEST_F(VisionCli, SameOutputWithOneOrTwoThreads) {
    for (const char* threads : {"1", "2"}) {
        const auto r = run_zopp(*dir_, "run " + seq().string() + " --out " +
                                           (*dir_ / (std::string("threads") + threads)).string() +
                                           " --until associate --threads " + threads);
        ASSERT_EQ(r.status, 0) << r.err;
    }
    const zopp::io::SequenceReader sequence(seq());
    const fs::path one = *dir_ / "threads1" / "masks";
    const fs::path two = *dir_ / "threads2" / "masks";
    EXPECT_EQ(zopp::io::read_file_text(one / "tracks.json"),
              zopp::io::read_file_text(two / "tracks.json"));
    for (const auto& camera : sequence.info().cameras) {
        for (std::size_t f = 0; f < sequence.info().frame_count; ++f) {
            EXPECT_EQ(zopp::io::read_file_bytes(zopp::io::instance_mask_path(one, camera.name, f)),
                      zopp::io::read_file_bytes(zopp::io::instance_mask_path(two, camera.name, f)));
            EXPECT_EQ(zopp::io::read_file_bytes(zopp::io::semantic_mask_path(one, camera.name, f)),
                      zopp::io::read_file_bytes(zopp::io::semantic_mask_path(two, camera.name, f)));
        }
    }
}

// The import path's fixes (issue 18): synonyms, --set prompts, re-import fingerprints, absent
// cameras, frames beyond the sequence, wrong naming, ids without pixels.
class VisionImportCli : public VisionCli {
  protected:
    static zopp::test::CliResult import(const fs::path& fixture,
                                        const fs::path& run,
                                        const std::string& extra = "") {
        return run_zopp(*dir_, "run " + seq().string() + " --out " + run.string() +
                                   " --until vision --set vision.backend=import --set "
                                   "vision.import_path=" +
                                   fixture.string() + extra);
    }
    static std::string front() {
        return zopp::io::SequenceReader(seq()).info().cameras.front().name;
    }
};

TEST_F(VisionImportCli, DatasetNamesAndPhrasesArePrompts) {
    const fs::path fixture = *dir_ / "samtrack_synonyms";
    write_samtrack_fixture(fixture);
    const zopp::io::SequenceReader sequence(seq());
    const std::map<std::string, std::string> synonyms{{"car", "cars"},
                                                      {"pedestrian", "a pedestrian"},
                                                      {"construction cone", "traffic_cone"},
                                                      {"other vehicle", "construction_vehicle"},
                                                      {"bicycle", "the bike"}};
    for (const auto& camera : sequence.info().cameras) {
        const fs::path path = zopp::io::samtrack_objects_path(fixture, camera.name);
        Json objects = Json::parse(zopp::io::read_file_text(path));
        for (auto& [id, prompt] : objects.items())
            if (synonyms.count(prompt.get<std::string>()))
                prompt = synonyms.at(prompt.get<std::string>());
        zopp::io::write_text_atomic(path, objects.dump());
    }
    const auto r = import(fixture, *dir_ / "run_synonyms");
    ASSERT_EQ(r.status, 0) << r.err;
    const auto gt =
        zopp::io::read_mask_tracks(seq() / "gt" / "masks" / "tracks.json", sequence.info());
    const auto got = zopp::io::read_mask_tracks(
        *dir_ / "run_synonyms" / "masks" / "vision_tracks.json", sequence.info());
    std::multiset<int> gt_classes;
    std::multiset<int> got_classes;
    for (const auto& list : gt.cameras)
        for (const auto& t : list)
            gt_classes.insert(static_cast<int>(t.class_id));
    for (const auto& list : got.cameras)
        for (const auto& t : list)
            got_classes.insert(static_cast<int>(t.class_id));
    EXPECT_EQ(got_classes, gt_classes);
    // The rest keeps the clear error.
    const fs::path path = zopp::io::samtrack_objects_path(fixture, front());
    Json objects = Json::parse(zopp::io::read_file_text(path));
    if (objects.empty()) GTEST_SKIP() << "no objects in " << front();
    objects.begin().value() = "bus stop";
    zopp::io::write_text_atomic(path, objects.dump());
    const auto bad = import(fixture, *dir_ / "run_synonyms_bad");
    EXPECT_EQ(bad.status, 1);
    EXPECT_NE(bad.err.find("prompt \"bus stop\" maps to no class"), std::string::npos) << bad.err;
}

TEST_F(VisionImportCli, PromptsCanBeSetOnTheCommandLine) {
    const fs::path run = *dir_ / "run_set_prompt";
    const auto r = run_zopp(*dir_, "run " + seq().string() + " --out " + run.string() +
                                       " --until vision --set prompts.person=pedestrian");
    ASSERT_EQ(r.status, 0) << r.err;
    const zopp::io::SequenceReader sequence(seq());
    const auto got =
        zopp::io::read_mask_tracks(run / "masks" / "vision_tracks.json", sequence.info());
    std::size_t tracks = 0;
    for (const auto& list : got.cameras)
        for (const auto& t : list) {
            EXPECT_EQ(t.prompt, "person");
            EXPECT_EQ(t.class_id, zopp::core::ClassId::kPedestrian);
            ++tracks;
        }
    EXPECT_GT(tracks, 0u);
}

TEST_F(VisionImportCli, ReplacedMasksAreImportedAgain) {
    const fs::path fixture = *dir_ / "samtrack_replaced";
    write_samtrack_fixture(fixture);
    const fs::path run = *dir_ / "run_replaced";
    ASSERT_EQ(import(fixture, run).status, 0);
    const auto kept = import(fixture, run);
    EXPECT_NE(kept.err.find("vision     kept from the last run"), std::string::npos) << kept.err;
    // Frame 0 of the first camera emptied: the stage must run again and show it.
    const fs::path mask = zopp::io::samtrack_frame_path(fixture, front(), 0);
    zopp::core::Image16 ids = zopp::io::read_samtrack_mask(mask);
    std::fill(ids.pixels.begin(), ids.pixels.end(), 0);
    zopp::io::write_samtrack_mask(mask, ids);
    const auto again = import(fixture, run);
    ASSERT_EQ(again.status, 0) << again.err;
    EXPECT_EQ(again.err.find("vision     kept"), std::string::npos) << again.err;
    const auto out = zopp::io::read_png16(zopp::io::instance_mask_path(run / "masks", front(), 0));
    EXPECT_TRUE(std::all_of(out.pixels.begin(), out.pixels.end(), [](auto p) { return p == 0; }));
}

TEST_F(VisionImportCli, AnAbsentCameraFolderIsNoDetections) {
    const fs::path fixture = *dir_ / "samtrack_absent";
    write_samtrack_fixture(fixture);
    fs::remove_all(fixture / front());
    const fs::path run = *dir_ / "run_absent";
    const auto r = import(fixture, run);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.err.find("note: " + (fixture / front()).string() + ": no folder"),
              std::string::npos)
        << r.err;
    const Json record = Json::parse(zopp::io::read_file_text(run / "run.json"));
    EXPECT_EQ(record["stages"]["vision"]["counts"]["import_cameras_absent"], 1.0);
    const auto out = zopp::io::read_png16(zopp::io::instance_mask_path(run / "masks", front(), 0));
    EXPECT_TRUE(std::all_of(out.pixels.begin(), out.pixels.end(), [](auto p) { return p == 0; }));
}

TEST_F(VisionImportCli, MasksBeyondTheSequenceAreRefused) {
    const fs::path fixture = *dir_ / "samtrack_beyond";
    write_samtrack_fixture(fixture);
    const std::size_t n = zopp::io::SequenceReader(seq()).frame_count();
    for (std::size_t f = n; f < n + 3; ++f)
        fs::copy_file(zopp::io::samtrack_frame_path(fixture, front(), 0),
                      zopp::io::samtrack_frame_path(fixture, front(), f));
    const auto r = import(fixture, *dir_ / "run_beyond");
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find("holds 3 mask(s) beyond the sequence's " + std::to_string(n) +
                         " frames (up to index " + std::to_string(n + 2) + ")"),
              std::string::npos)
        << r.err;
}

TEST_F(VisionImportCli, WrongNamingSaysWhatWasFound) {
    const fs::path fixture = *dir_ / "samtrack_naming";
    write_samtrack_fixture(fixture);
    const std::size_t n = zopp::io::SequenceReader(seq()).frame_count();
    for (std::size_t f = n; f-- > 0;) {  // 6 digits, from 1
        char name[32];
        std::snprintf(name, sizeof(name), "%06zu.png", f + 1);
        fs::rename(zopp::io::samtrack_frame_path(fixture, front(), f), fixture / front() / name);
    }
    const auto r = import(fixture, *dir_ / "run_naming");
    EXPECT_EQ(r.status, 1);
    char expected[160];
    std::snprintf(expected, sizeof(expected),
                  "00000.png: missing; the folder holds %zu PNG(s) named 000001.png .. %06zu.png",
                  n, n);
    EXPECT_NE(r.err.find(expected), std::string::npos) << r.err;
}

TEST_F(VisionImportCli, AnIdWithoutPixelsIsNoTrack) {
    const fs::path fixture = *dir_ / "samtrack_empty_id";
    write_samtrack_fixture(fixture);
    const fs::path path = zopp::io::samtrack_objects_path(fixture, front());
    Json objects = Json::parse(zopp::io::read_file_text(path));
    objects["250"] = "car";
    zopp::io::write_text_atomic(path, objects.dump());
    const fs::path run = *dir_ / "run_empty_id";
    const auto r = import(fixture, run);
    ASSERT_EQ(r.status, 0) << r.err;
    const zopp::io::SequenceReader sequence(seq());
    const auto got =
        zopp::io::read_mask_tracks(run / "masks" / "vision_tracks.json", sequence.info());
    EXPECT_EQ(got.find(0, 250), nullptr);
    const Json record = Json::parse(zopp::io::read_file_text(run / "run.json"));
    EXPECT_GE(record["stages"]["vision"]["counts"]["import_ids_without_pixels"].get<double>(), 1.0);
}

}  // namespace
