// SPDX-License-Identifier: MIT
// Text from a sequence reaching HTML or file names is escaped or refused: the render report's
// index.html escapes a hostile sequence name, and sensor names that would leave the output
// folder ("../x") are refused by every reader that takes names from outside data.
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/temp_dir.hpp"
#include "support/test_sequence.hpp"
#include "zopp/io/atomic_file.hpp"
#include "zopp/io/convert/convert.hpp"
#include "zopp/io/error.hpp"
#include "zopp/io/sequence_io.hpp"
#include "zopp/commands/render_run.hpp"

namespace zopp {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

const std::string kHostile = "<script>alert(\"x\")</script> '$(touch pwned)' ../../etc";

TEST(ReportEscape, AHostileSequenceNameIsEscapedInTheReport) {
    test::TempDir dir;
    test::write_test_sequence(dir / "seq", 1);
    nlohmann::json info = nlohmann::json::parse(io::read_file_text(dir / "seq" / "sequence.json"));
    info["name"] = kHostile;
    io::write_text_atomic(dir / "seq" / "sequence.json", info.dump());
    commands::RenderOptions options;
    options.sequence = dir / "seq";
    options.out = dir / "render";
    const commands::RenderReport report = commands::render_run(options);
    const std::string html = io::read_file_text(report.index_html);
    EXPECT_THAT(html, Not(HasSubstr("<script")));
    EXPECT_THAT(html, Not(HasSubstr("\"x\"")));
    EXPECT_THAT(html, HasSubstr("&lt;script&gt;alert(&quot;x&quot;)&lt;/script&gt; &#39;$(touch "
                                "pwned)&#39; ../../etc"));
    // The name reaches no path: the report's files stay in the render folder.
    EXPECT_FALSE(std::filesystem::exists(dir / "etc"));
    EXPECT_FALSE(std::filesystem::exists(dir / "pwned"));
}

TEST(ReportEscape, SensorNamesThatAreNotFileNamesAreRefused) {
    for (const std::string name : {"../evil", "a/b", "$(touch pwned)", "<script>", "a\"b", ""}) {
        test::TempDir dir;
        test::write_test_sequence(dir / "seq", 1);
        nlohmann::json info =
            nlohmann::json::parse(io::read_file_text(dir / "seq" / "sequence.json"));
        info["cameras"][1]["name"] = name;
        io::write_text_atomic(dir / "seq" / "sequence.json", info.dump());
        try {
            (void)io::read_sequence_info(dir / "seq");
            ADD_FAILURE() << "accepted the camera name " << name;
        } catch (const io::InputError& error) {
            EXPECT_THAT(std::string(error.what()), HasSubstr("cameras[1].name")) << name;
        }
    }
}

// A nuScenes info.json from a hostile hand: camera names became frames/N/<name>.jpg, and the
// files it names were read (and the images copied into the output) from anywhere.
std::string nuscenes_error(const nlohmann::json& images, const std::string& lidar_path) {
    const nlohmann::json identity = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};
    const nlohmann::json info = {
        {"metainfo", {{"categories", {{"car", 0}}}}},
        {"data_list",
         {{{"token", "t"},
           {"timestamp", 1.0},
           {"ego2global", identity},
           {"images", images},
           {"lidar_points",
            {{"lidar2ego", identity}, {"lidar_path", lidar_path}, {"num_pts_feats", 5}}},
           {"instances", nlohmann::json::array()}}}}};
    test::TempDir dir;
    io::write_text_atomic(dir / "sample" / "derived" / "info.json", info.dump());
    try {
        io::convert_dataset("nuscenes", dir / "sample", dir / "out");
    } catch (const io::InputError& error) {
        EXPECT_FALSE(std::filesystem::exists(dir / "out"));
        return error.what();
    }
    return "no error";
}

TEST(ReportEscape, NuscenesNamesAndPathsStayInsideTheirFolders) {
    EXPECT_THAT(nuscenes_error({{"../../evil", {{"img_path", "a.jpg"}}}}, "a.bin"),
                HasSubstr("data_list[0].images.../../evil: \"../../evil\" may use only letters"));
    EXPECT_THAT(nuscenes_error(nlohmann::json::object(), "/etc/passwd"),
                HasSubstr("\"/etc/passwd\" is not a path inside the sample folder"));
    EXPECT_THAT(nuscenes_error(nlohmann::json::object(), "../../secret.bin"),
                HasSubstr("\"../../secret.bin\" is not a path inside the sample folder"));
}

}  // namespace
}  // namespace zopp
