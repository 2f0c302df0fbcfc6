// SPDX-License-Identifier: MIT
// Config files and --set values from a hostile or careless hand: duplicate keys (YAML forbids
// them; yaml-cpp kept the last silently), alias expansion without end, deep nesting.
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "zopp/io/error.hpp"
#include "zopp/pipeline/config.hpp"

namespace zopp {
namespace {

using ::testing::HasSubstr;

std::string error_of(const std::string& text) {
    try {
        (void)pipeline::parse_config_text(text, "config.yaml");
    } catch (const io::InputError& error) {
        return error.what();
    }
    return "no error";
}

TEST(ConfigHostile, DuplicateKeysAreErrorsNamingTheLine) {
    EXPECT_EQ(error_of("lift:\n  a: 1\nboxes: {}\nlift:\n  b: 2\n"),
              "config.yaml: line 4: duplicate key 'lift'");
    EXPECT_EQ(error_of("lift: {a: 1, a: 2}\n"), "config.yaml: line 1: duplicate key 'a'");
}

TEST(ConfigHostile, AnAliasBombIsRefusedNotExpanded) {
    // 10 levels of 10 aliases: 10^10 values if expanded.
    std::string text = "a: &a [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\n";
    for (char c = 'b'; c <= 'j'; ++c) {
        text += std::string(1, c) + ": &" + c + " [";
        for (int i = 0; i < 10; ++i)
            text += std::string(i ? ", " : "") + "*" + static_cast<char>(c - 1);
        text += "]\n";
    }
    EXPECT_THAT(error_of(text), HasSubstr("more than 100000 values"));
}

TEST(ConfigHostile, DeepNestingIsRefused) {
    EXPECT_THAT(error_of("a: " + std::string(40, '[') + std::string(40, ']') + "\n"),
                HasSubstr("nested deeper than 32 levels"));
}

// Found by fuzz_config_file and fuzz_config_set: a byte that is not UTF-8 made nlohmann::json
// throw its own type_error (no file name) when the value was shown in an error or written.
TEST(ConfigHostile, TextThatIsNotUtf8IsAnErrorNamingTheLine) {
    // Plain, double-quoted and flow (JSON) scalars, and a key: each an InputError naming the
    // file and line (error_of lets any other exception fail the test).
    for (const std::string text : {"lift:\n  name: a\xff\n", "lift: {name: \"a\xff" "b\"}\n",
                                   "{\"lift\": {\"name\": \"\xc3\"}}\n", "\xfe: 1\n"}) {
        EXPECT_THAT(error_of(text), HasSubstr("config.yaml: line")) << text;
    }
}

TEST(ConfigHostile, KeysMustBeNames) {
    EXPECT_THAT(error_of("? [a, b]\n: 1\n"), HasSubstr("a key must be a plain name"));
}

}  // namespace
}  // namespace zopp
