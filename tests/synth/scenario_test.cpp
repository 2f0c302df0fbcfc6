// SPDX-License-Identifier: MIT
// Scenarios as configuration: the built-in files, their agreement with the struct defaults, and
// the errors for unknown keys, wrong types and bad values.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/temp_dir.hpp"
#include "zopp/io/atomic_file.hpp"
#include "zopp/io/error.hpp"
#include "zopp/pipeline/synth_scenario.hpp"

namespace {

using ::testing::HasSubstr;
namespace pipeline = zopp::pipeline;

std::string error_of(const std::string& name_or_file) {
    try {
        (void)pipeline::load_scenario(name_or_file);
    } catch (const zopp::io::InputError& error) {
        return error.what();
    }
    return "";
}

TEST(SynthScenario, DefaultYamlRestatesTheStructDefaults) {
    const auto from_file = pipeline::scenario_to_json(pipeline::load_scenario("default"));
    const auto from_struct = pipeline::scenario_to_json(zopp::synth::Scenario{});
    EXPECT_EQ(from_file, from_struct) << from_file.dump(1);
    // ... and lists every key, so that it documents them all.
    const auto text = pipeline::builtin_scenario_text("default");
    for (const auto& [section, keys] : from_struct.items()) {
        if (!keys.is_object()) continue;
        for (const auto& [key, value] : keys.items()) {
            EXPECT_NE(text.find(key + ":"), std::string_view::npos) << section << "." << key;
        }
    }
}

TEST(SynthScenario, BuiltInsLoadAndDiffer) {
    EXPECT_EQ(pipeline::builtin_scenario_names(),
              (std::vector<std::string>{"default", "dense", "sparse-far"}));
    const auto dense = pipeline::load_scenario("dense");
    const auto sparse = pipeline::load_scenario("sparse-far");
    EXPECT_EQ(dense.name, "dense");
    EXPECT_EQ(sparse.name, "sparse-far");
    EXPECT_GT(dense.population.moving_vehicles, zopp::synth::Scenario{}.population.moving_vehicles);
    EXPECT_GT(sparse.population.distance_scale, 1.0);
}

TEST(SynthScenario, UserFilesAreLaidOverTheDefaults) {
    zopp::test::TempDir dir;
    zopp::io::write_text_atomic(dir / "mine.yaml",
                                "lidar:\n  beams: 32\ncameras: {width_px: 64}\n");
    const auto scenario = pipeline::load_scenario((dir / "mine.yaml").string());
    EXPECT_EQ(scenario.name, "mine");  // named after the file
    EXPECT_EQ(scenario.lidar.beams, 32);
    EXPECT_EQ(scenario.cameras.width_px, 64);
    EXPECT_EQ(scenario.cameras.height_px, 200);  // untouched default
    zopp::io::write_text_atomic(dir / "mine.json",
                                R"({"name": "j", "lidar": {"max_range_m": 60}})");
    EXPECT_EQ(pipeline::load_scenario((dir / "mine.json").string()).lidar.max_range_m, 60.0);
}

TEST(SynthScenario, BadScenariosAreInputErrors) {
    zopp::test::TempDir dir;
    EXPECT_THAT(error_of("busy"), HasSubstr("--scenario: unknown scenario 'busy' (built-in: "
                                            "default, dense, sparse-far"));
    EXPECT_THAT(error_of((dir / "missing.yaml").string()), HasSubstr("file not found"));
    zopp::io::write_text_atomic(dir / "typo.yaml", "lidar:\n  beam: 32\n");
    EXPECT_THAT(error_of((dir / "typo.yaml").string()),
                HasSubstr("lidar.beam: unknown setting (did you mean 'beams'?)"));
    zopp::io::write_text_atomic(dir / "broken.yaml", "lidar: [1, 2\n");
    EXPECT_THAT(error_of((dir / "broken.yaml").string()), HasSubstr("not valid YAML/JSON"));
    zopp::io::write_text_atomic(dir / "type.yaml", "lidar:\n  beams: many\n");
    EXPECT_THAT(error_of((dir / "type.yaml").string()),
                HasSubstr("lidar.beams: expected an integer"));
    zopp::io::write_text_atomic(dir / "range.yaml", "lidar:\n  dropout: 1.5\n");
    EXPECT_THAT(error_of((dir / "range.yaml").string()),
                HasSubstr("range.yaml: lidar.dropout: must lie in [0, 1)"));
    zopp::io::write_text_atomic(dir / "list.yaml", "- 1\n- 2\n");
    EXPECT_THAT(error_of((dir / "list.yaml").string()), HasSubstr("expected a map"));
}

}  // namespace
