// SPDX-License-Identifier: MIT
#include "zopp/io/json_fields.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "zopp/io/error.hpp"

namespace zopp::io {
namespace {

using ::testing::ThrowsMessage;

TEST(DumpJson, ShortValuesOnOneLineLongOnesBroken) {
    const Json doc = {{"format", "x/1"},
                      {"T", matrix_to_json(Eigen::Matrix4d::Identity())},
                      {"list", Json::array({1, 2, 3})}};
    EXPECT_EQ(dump_json(doc),
              "{\n"
              "  \"T\": [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, "
              "0.0, 0.0, 1.0]],\n"
              "  \"format\": \"x/1\",\n"
              "  \"list\": [1, 2, 3]\n"
              "}\n");
    Json wide = Json::array();
    for (int i = 0; i < 40; ++i)
        wide.push_back(0.125 * i);
    const std::string text = dump_json({{"wide", wide}});
    std::size_t longest = 0;
    std::size_t start = 0;
    for (std::size_t end = text.find('\n'); end != std::string::npos;
         end = text.find('\n', start)) {
        longest = std::max(longest, end - start);
        start = end + 1;
    }
    EXPECT_LE(longest, 100U);
    EXPECT_EQ(Json::parse(text)["wide"], wide);
}

TEST(DumpJson, NumbersReadBackExactly) {
    for (const double value : {0.1, 1.0 / 3.0, 1e-300, 123456789.123456789, -0.0, 5e-324}) {
        const Json back = Json::parse(dump_json({{"v", value}}));
        EXPECT_EQ(back["v"].get<double>(), value);
    }
}

TEST(JsonField, MessagesNameTheField) {
    const Json doc = Json::parse(R"({"a": {"n": -3, "list": [1, "x"], "m": [[1, 0], [0, 1]]}})");
    const JsonField root = root_field("f.json", doc);
    EXPECT_THAT([&] { (void)root["a"]["n"].unsigned_integer(); },
                ThrowsMessage<InputError>("f.json: a.n: expected a non-negative integer, got -3"));
    EXPECT_THAT([&] { (void)root["a"]["list"].at(1).number(); },
                ThrowsMessage<InputError>("f.json: a.list[1]: expected a number, got string"));
    EXPECT_THAT([&] { (void)root["a"]["zz"]; }, ThrowsMessage<InputError>("f.json: a.zz: missing"));
    EXPECT_THAT(
        [&] { (void)root["a"]["m"].matrix4(); },
        ThrowsMessage<InputError>("f.json: a.m: expected a 4x4 matrix (4 rows), got 2 rows"));
    EXPECT_THAT([&] { (void)root["a"]["n"].number_at_least(0.0, true); },
                ThrowsMessage<InputError>("f.json: a.n: expected a number > 0, got -3"));
    EXPECT_FALSE(root["a"].optional("zz").has_value());
}

TEST(JsonField, ReflectionIsNamed) {
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    m(1, 1) = -1.0;
    const Json doc = {{"T", matrix_to_json(m)}};
    EXPECT_THAT([&] { (void)root_field("f.json", doc)["T"].transform(); },
                ThrowsMessage<InputError>(
                    "f.json: T: not a rigid transform: rotation is a reflection (det < 0)"));
}

}  // namespace
}  // namespace zopp::io
