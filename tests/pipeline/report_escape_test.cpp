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
#include "zopp/io/error.hpp"
#include "zopp/io/sequence_io.hpp"
#include "zopp/pipeline/render_run.hpp"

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
    pipeline::RenderOptions options;
    options.sequence = dir / "seq";
    options.out = dir / "render";
    const pipeline::RenderReport report = pipeline::render_run(options);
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

}  // namespace
}  // namespace zopp
