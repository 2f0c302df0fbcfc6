// SPDX-License-Identifier: MIT
// The config tables of the docs are generated from the stage adapters' key tables
// (pipeline/config_table.hpp): each doc holds its table between two markers, and this test fails
// when the doc and the code differ (a key added, renamed, or a default changed without the doc).
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "zopp/io/error.hpp"
#include "zopp/pipeline/stages/associate_stage.hpp"
#include "zopp/pipeline/stages/boxes_stage.hpp"
#include "zopp/pipeline/stages/lift_stage.hpp"
#include "zopp/pipeline/stages/occupancy_stage.hpp"
#include "zopp/pipeline/stages/vision_stage.hpp"
#include "zopp/pipeline/stages/vision_stage_detail.hpp"
#include "zopp/pipeline/stages/vision_stage_torch.hpp"
#include "zopp/pipeline/synth_scenario.hpp"

namespace {

// The text between "<!-- generated: NAME -->\n" and "<!-- end generated -->" in a doc.
std::string generated_block(const std::string& doc, const std::string& name) {
    std::ifstream in(std::string(ZOPP_SOURCE_DIR) + "/docs/" + doc);
    std::stringstream text;
    text << in.rdbuf();
    const std::string s = text.str();
    const std::string begin = "<!-- generated: " + name + " -->\n";
    const std::size_t a = s.find(begin);
    if (a == std::string::npos) return "(no marker '" + begin + "' in docs/" + doc + ")";
    const std::size_t b = s.find("<!-- end generated -->", a);
    if (b == std::string::npos) return "(no end marker after '" + begin + "')";
    return s.substr(a + begin.size(), b - a - begin.size());
}

TEST(ConfigDocs, OccupancyTableIsGeneratedFromTheKeys) {
    EXPECT_EQ(generated_block("occupancy.md", "occupancy_config_table"),
              zopp::pipeline::occupancy_config_table())
        << "docs/occupancy.md: replace the table between the markers with the text above";
}

TEST(ConfigDocs, AssociateTableIsGeneratedFromTheKeys) {
    EXPECT_EQ(generated_block("vision.md", "association_config_table"),
              zopp::pipeline::association_config_table())
        << "docs/vision.md: replace the table between the markers with the text above";
}

TEST(ConfigDocs, BoxesTablesAreGeneratedFromTheKeys) {
    EXPECT_EQ(generated_block("boxes.md", "boxes_config_tables"),
              zopp::pipeline::boxes_config_tables())
        << "docs/boxes.md: replace the tables between the markers with the text above";
}

TEST(ConfigDocs, VisionTablesAreGeneratedFromTheKeys) {
    EXPECT_EQ(generated_block("vision.md", "vision_config_tables"),
              zopp::pipeline::vision_config_tables())
        << "docs/vision.md: replace the tables between the markers with the text above";
}

TEST(ConfigDocs, VisionKeysReadBackAndNameTheKey) {
    // The vision section's tables: a changed key reads back, a missing one keeps its default,
    // a wrong type or unknown name is one error naming "vision[.sub].KEY".
    using namespace zopp::pipeline;
    nlohmann::json v = vision_detail::vision_defaults();
    v["backend"] = "import";
    v["import_path"] = "/some/dir";
    v["tracker"]["lost_frames"] = 9;
    const vision_detail::VisionSettings s = vision_detail::vision_settings_from(v);
    EXPECT_EQ(s.backend, vision_detail::VisionBackend::kImport);
    EXPECT_EQ(s.import_path, "/some/dir");
    EXPECT_EQ(s.import_format, vision_detail::ImportFormat::kAuto);
    EXPECT_EQ(torch_vision_config(v).tracker.lost_frames, 9);
    EXPECT_EQ(torch_vision_config({{"device", "cuda"}}).tracker.lost_frames,
              zopp::vision::TrackerConfig{}.lost_frames);
    const auto message = [](const auto& read) -> std::string {
        try {
            read();
        } catch (const zopp::io::InputError& e) {
            return e.what();
        }
        return "(no error)";
    };
    EXPECT_NE(message([] {
                  (void)vision_detail::vision_settings_from({{"backend", "gpu"}});
              }).find("vision.backend: unknown value 'gpu' (auto, oracle, import, torch)"),
              std::string::npos);
    EXPECT_NE(message([] {
                  (void)torch_vision_config({{"detection", {{"nms_iou", "high"}}}});
              }).find("vision.detection.nms_iou: expected a number"),
              std::string::npos);
}

TEST(ConfigDocs, LiftTableIsGeneratedFromTheKeys) {
    EXPECT_EQ(generated_block("lift.md", "lift_config_table"), zopp::pipeline::lift_config_table())
        << "docs/lift.md: replace the table between the markers with the text above";
}

TEST(ConfigDocs, ScenarioTablesAreGeneratedFromTheKeys) {
    EXPECT_EQ(generated_block("synth.md", "scenario_config_tables"),
              zopp::pipeline::scenario_config_tables())
        << "docs/synth.md: replace the tables between the markers with the text above";
}

TEST(ConfigDocs, ScenarioKeysReadBackAndNameTheFile) {
    // Every key of every section written is read back to the same value; an int out of range is
    // an error naming the file and "section.key".
    using zopp::pipeline::scenario_from_json;
    using zopp::pipeline::scenario_to_json;
    nlohmann::json tree = scenario_to_json({});
    tree["frames"] = 7;
    tree["lidar"]["beams"] = 16;
    tree["cameras"]["k1"] = 0.0;
    const zopp::synth::Scenario scenario = scenario_from_json(tree, "s.yaml");
    EXPECT_EQ(scenario.frames, 7);
    EXPECT_EQ(scenario.lidar.beams, 16);
    EXPECT_EQ(scenario_to_json(scenario), tree);
    tree["lidar"]["beams"] = 1LL << 40;
    try {
        (void)scenario_from_json(tree, "s.yaml");
        FAIL() << "no error";
    } catch (const zopp::io::InputError& e) {
        EXPECT_NE(std::string(e.what()).find("s.yaml"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("lidar.beams: integer out of range"),
                  std::string::npos)
            << e.what();
    }
}

TEST(ConfigDocs, BothDirectionsComeFromOneTable) {
    // Every key written is read back to the same value; a missing key keeps its default; a bad
    // enum name is an error naming the key.
    using zopp::pipeline::association_config_from_json;
    using zopp::pipeline::association_config_to_json;
    nlohmann::json section = association_config_to_json({});
    section["method"] = "paper";
    section["min_points"] = 7;
    const auto config = association_config_from_json(section);
    EXPECT_EQ(config.method, zopp::associate::Method::kPaper);
    EXPECT_EQ(config.min_points, 7);
    EXPECT_EQ(association_config_to_json(config), section);
    EXPECT_EQ(association_config_from_json(nlohmann::json::object()).min_similarity,
              zopp::associate::AssociationConfig{}.min_similarity);
    section["method"] = "nosuch";
    try {
        (void)association_config_from_json(section);
        FAIL() << "no error";
    } catch (const zopp::io::InputError& e) {
        EXPECT_NE(std::string(e.what()).find("associate.method: unknown value 'nosuch'"),
                  std::string::npos)
            << e.what();
    }
}

}  // namespace
