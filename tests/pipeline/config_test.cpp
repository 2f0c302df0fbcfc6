// SPDX-License-Identifier: MIT
#include "zopp/pipeline/config.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/temp_dir.hpp"
#include "zopp/io/atomic_file.hpp"
#include "zopp/io/error.hpp"

namespace zopp::pipeline {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

// Defaults shaped like real stage sections (the paper's parallax filter values).
const Json kDefaults = {
    {"lift",
     {{"parallax_filter", true}, {"kernel_px", 15}, {"depth_ratio", 0.25}, {"steps_px", {10, 5}}}},
    {"vision", {{"backend", "oracle"}, {"profile", "samtrack"}}},
    {"prompts", Json::object()},
};

TEST(Config, DefaultsWhenNothingIsGiven) {
    EXPECT_EQ(resolve_config(kDefaults, std::nullopt, {}), kDefaults);
}

TEST(Config, OverridesKeepTypes) {
    const Json config =
        resolve_config(kDefaults, std::nullopt,
                       {"lift.parallax_filter=false", "lift.kernel_px=21", "lift.depth_ratio=1",
                        "vision.profile=harsh", "lift.steps_px=[8, 4]", "vision.backend=123"});
    EXPECT_EQ(config["lift"]["parallax_filter"], false);
    EXPECT_EQ(config["lift"]["kernel_px"], 21);
    EXPECT_TRUE(config["lift"]["depth_ratio"].is_number_float());  // 1 read as 1.0
    EXPECT_EQ(config["lift"]["depth_ratio"], 1.0);
    EXPECT_EQ(config["vision"]["profile"], "harsh");
    EXPECT_EQ(config["lift"]["steps_px"], Json({8, 4}));
    EXPECT_EQ(config["vision"]["backend"], "123");  // a string setting keeps the text
}

TEST(Config, UnknownKeysAreErrorsWithSuggestions) {
    EXPECT_THAT([] { (void)resolve_config(kDefaults, std::nullopt, {"lift.kernel=21"}); },
                ThrowsMessage<io::InputError>(
                    "--set: lift.kernel: unknown setting (did you mean 'kernel_px'?)"));
    EXPECT_THAT(
        [] { (void)resolve_config(kDefaults, std::nullopt, {"lfit.kernel_px=21"}); },
        ThrowsMessage<io::InputError>(HasSubstr("lfit: unknown setting (did you mean 'lift'?)")));
}

TEST(Config, TypeMismatchesAreErrors) {
    EXPECT_THAT(
        [] { (void)resolve_config(kDefaults, std::nullopt, {"lift.kernel_px=1.5"}); },
        ThrowsMessage<io::InputError>("--set: lift.kernel_px: expected an integer, got 1.5"));
    EXPECT_THAT(
        [] { (void)resolve_config(kDefaults, std::nullopt, {"lift.parallax_filter=maybe"}); },
        ThrowsMessage<io::InputError>(HasSubstr("expected true or false")));
    EXPECT_THROW((void)resolve_config(kDefaults, std::nullopt, {"lift.kernel_px"}),
                 std::invalid_argument);
    EXPECT_THROW((void)resolve_config(kDefaults, std::nullopt, {"=3"}), std::invalid_argument);
}

TEST(Config, YamlFileThenOverrides) {
    test::TempDir dir;
    io::write_text_atomic(dir / "zopp.yaml",
                          "# my settings\n"
                          "lift:\n"
                          "  kernel_px: 11\n"
                          "  depth_ratio: 0.3\n"
                          "prompts:\n"
                          "  car: [car, sedan]\n");
    const Json config = resolve_config(kDefaults, dir / "zopp.yaml", {"lift.kernel_px=13"});
    EXPECT_EQ(config["lift"]["kernel_px"], 13);  // --set wins over the file
    EXPECT_EQ(config["lift"]["depth_ratio"], 0.3);
    EXPECT_EQ(config["lift"]["parallax_filter"], true);           // untouched default
    EXPECT_EQ(config["prompts"]["car"], Json({"car", "sedan"}));  // free-form section
}

TEST(Config, JsonFileWorksToo) {
    test::TempDir dir;
    io::write_text_atomic(dir / "c.json", R"({"vision": {"profile": "ideal"}})");
    EXPECT_EQ(resolve_config(kDefaults, dir / "c.json", {})["vision"]["profile"], "ideal");
}

TEST(Config, BadFilesNameTheFile) {
    test::TempDir dir;
    io::write_text_atomic(dir / "bad.yaml", "lift:\n  kernel_px: [1, 2\n");
    EXPECT_THAT([&] { (void)resolve_config(kDefaults, dir / "bad.yaml", {}); },
                ThrowsMessage<io::InputError>(HasSubstr("bad.yaml: not valid YAML/JSON at line")));
    io::write_text_atomic(dir / "typo.yaml", "lift:\n  kernl_px: 3\n");
    EXPECT_THAT(
        [&] { (void)resolve_config(kDefaults, dir / "typo.yaml", {}); },
        ThrowsMessage<io::InputError>(HasSubstr("typo.yaml: lift.kernl_px: unknown setting")));
    EXPECT_THAT([&] { (void)resolve_config(kDefaults, dir / "missing.yaml", {}); },
                ThrowsMessage<io::InputError>(HasSubstr("missing.yaml: file not found")));
}

}  // namespace
}  // namespace zopp::pipeline
