// SPDX-License-Identifier: MIT
// zopp view and the report in a real browser: a tiny demo run, `zopp view` of it, and Debian's
// chromium headless (SwiftShader WebGL) on the file. The page's own script reports, in
// #zopp-status, the boxes it drew in the frame shown, its error count and how many pixels of
// the canvas are not background; the test compares them with boxes.json, and checks the
// screenshot too. Skips where chromium is not installed (scripts/setup.sh installs it).
#include <cstdlib>
#include <filesystem>
#include <regex>
#include <sstream>
#include <string>
#include <sys/wait.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/run_zopp.hpp"
#include "support/temp_dir.hpp"
#include "zopp/io/atomic_file.hpp"
#include "zopp/io/boxes_io.hpp"
#include "zopp/io/image_io.hpp"
#include "zopp/io/sequence_io.hpp"

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using zopp::test::run_zopp;

constexpr const char* kChromium = "/usr/bin/chromium";
constexpr int kShownFrame = 2;

std::string tiny_scenario(const zopp::test::TempDir& dir) {
    const fs::path path = dir / "tiny.yaml";
    zopp::io::write_text_atomic(path,
                                "name: tiny\n"
                                "lidar: {beams: 32, azimuth_steps: 600}\n"
                                "cameras: {width_px: 192, height_px: 128}\n"
                                "occupancy: {voxel_m: 0.8}\n");
    return path.string();
}

// Runs chromium headless with the flags of docs/viewer.md; returns its exit status.
int chromium(const zopp::test::TempDir& dir,
             const std::string& arguments,
             const fs::path& out,
             const fs::path& log) {
    const std::string command =
        std::string("timeout 180 ") + kChromium +
        " --headless --no-sandbox --disable-gpu --enable-unsafe-swiftshader"
        " --disable-background-networking --disable-component-update --disable-sync"
        " --no-first-run --user-data-dir=" +
        (dir / "profile").string() + " --window-size=1280,800 --enable-logging=stderr --v=0 " +
        arguments + " >" + out.string() + " 2>" + log.string() + " </dev/null";
    const int status = std::system(command.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// The value of data-NAME on the #zopp-status element of a dumped DOM ("" if absent).
std::string status_value(const std::string& dom, const std::string& name) {
    const std::size_t at = dom.find("id=\"zopp-status\"");
    if (at == std::string::npos) return "";
    const std::size_t end = dom.find('>', at);
    const std::string tag = dom.substr(at, end - at);
    const std::smatch m = [&] {
        std::smatch match;
        std::regex_search(tag, match, std::regex("data-" + name + "=\"([^\"]*)\""));
        return match;
    }();
    return m.empty() ? "" : m[1].str();
}

bool have_chromium() {
    return fs::exists(kChromium);
}

std::size_t boxes_in_frame(const fs::path& boxes_json, std::size_t frames, std::size_t frame) {
    std::size_t n = 0;
    for (const zopp::core::Track& track : zopp::io::read_boxes(boxes_json, frames))
        for (const zopp::core::TrackBox& box : track.boxes)
            n += box.frame == frame ? 1U : 0U;
    return n;
}

// One demo run for every check (ctest runs each test in its own process): the viewer's DOM
// report, its screenshot, and the report's charts.
TEST(ViewBrowser, DrawsTheBoxesOfTheFrameWithNoConsoleErrorAndTheReportHasCharts) {
    const zopp::test::TempDir dir;
    const fs::path sequence = dir / "demo" / "sequence";
    const fs::path run = dir / "demo" / "run";
    const fs::path html = dir / "view.html";
    const auto demo = run_zopp(dir, "demo --out " + (dir / "demo").string() +
                                        " --frames 4 --scenario " + tiny_scenario(dir));
    ASSERT_EQ(demo.status, 0) << demo.err;
    const std::string report = zopp::io::read_file_text(dir / "demo" / "report" / "index.html");
    EXPECT_THAT(report, HasSubstr("precision / recall, L2"));
    EXPECT_THAT(report, HasSubstr("AP per range"));
    EXPECT_THAT(report, HasSubstr("BEV centre error (m)"));
    EXPECT_THAT(report, HasSubstr("seconds per frame, per stage"));
    EXPECT_THAT(report, HasSubstr("<pre>"));  // the tables stay beside the charts
    const auto view =
        run_zopp(dir, "view " + sequence.string() + " " + run.string() + " --out " + html.string());
    ASSERT_EQ(view.status, 0) << view.err;
    EXPECT_THAT(view.out, HasSubstr("4 frames"));
    if (!have_chromium()) {
        GTEST_SKIP() << kChromium << " is absent (Debian's chromium; scripts/setup.sh installs "
                     << "it): the browser checks are skipped";
    }
    const std::string url = "file://" + html.string() + "#frame=" + std::to_string(kShownFrame);
    const fs::path dom_path = dir / "dom.html";
    const fs::path log_path = dir / "chromium.log";
    ASSERT_EQ(
        chromium(dir, "--virtual-time-budget=20000 --dump-dom '" + url + "'", dom_path, log_path),
        0)
        << zopp::io::read_file_text(log_path);
    const std::string dom = zopp::io::read_file_text(dom_path);
    const std::string log = zopp::io::read_file_text(log_path);
    ASSERT_EQ(status_value(dom, "ready"), "1") << "the viewer did not finish: " << log;
    EXPECT_EQ(status_value(dom, "errors"), "0") << status_value(dom, "error-text");
    EXPECT_EQ(status_value(dom, "frame"), std::to_string(kShownFrame));
    const std::size_t frames = zopp::io::read_sequence_info(sequence).frame_count;
    const std::size_t run_boxes = boxes_in_frame(run / "boxes.json", frames, kShownFrame);
    const std::size_t truth_boxes =
        boxes_in_frame(sequence / "gt" / "boxes.json", frames, kShownFrame);
    ASSERT_GT(run_boxes, 0U) << "the demo run should have boxes in frame " << kShownFrame;
    EXPECT_EQ(status_value(dom, "boxes"), std::to_string(run_boxes));
    EXPECT_EQ(status_value(dom, "truth-boxes"), std::to_string(truth_boxes));
    EXPECT_GT(std::stoul("0" + status_value(dom, "nonblank")), 5000U) << "the canvas is blank";
    // The browser's own log of console messages (all at INFO level, whatever the kind): the page
    // logs nothing of its own, so any message but SwiftShader's "GL Driver Message"
    // performance notes (readPixels stalls) is a failure, uncaught exceptions included.
    std::istringstream lines(log);
    for (std::string line; std::getline(lines, line);) {
        if (line.find(":CONSOLE") == std::string::npos) continue;
        EXPECT_THAT(line, HasSubstr("GL Driver Message")) << "console: " << line;
    }

    // The screenshot: the scene, not a blank page.
    const fs::path png = dir / "view.png";
    ASSERT_EQ(
        chromium(dir, "--virtual-time-budget=20000 --screenshot=" + png.string() + " '" + url + "'",
                 dir / "shot.out", dir / "shot.log"),
        0)
        << zopp::io::read_file_text(dir / "shot.log");
    const zopp::core::Image8 image = zopp::io::read_image8(png);
    ASSERT_EQ(image.width_px, 1280);
    // The 3D stage is the left two thirds below the control bar: count its pixels that differ
    // from the background (#111418) by more than a little.
    std::size_t lit = 0;
    std::size_t total = 0;
    for (int y = 60; y < image.height_px; ++y) {
        for (int x = 0; x < image.width_px * 6 / 10; ++x) {
            const std::size_t i =
                3 * (static_cast<std::size_t>(y) * 1280 + static_cast<std::size_t>(x));
            const int d = std::abs(image.pixels[i] - 0x11) + std::abs(image.pixels[i + 1] - 0x14) +
                          std::abs(image.pixels[i + 2] - 0x18);
            lit += d > 30 ? 1U : 0U;
            ++total;
        }
    }
    EXPECT_GT(lit, total / 200) << "only " << lit << " of " << total
                                << " pixels are not background";
}

TEST(ViewCli, BadInputIsOneClearLineAndNoFile) {
    const zopp::test::TempDir dir;
    const fs::path sequence = dir / "seq";
    const auto synth = run_zopp(
        dir, "synth --out " + sequence.string() + " --frames 1 --scenario " + tiny_scenario(dir));
    ASSERT_EQ(synth.status, 0) << synth.err;
    auto result =
        run_zopp(dir, "view " + (dir / "missing").string() + " --out " + (dir / "x.html").string());
    EXPECT_EQ(result.status, 1);
    EXPECT_THAT(result.err, HasSubstr("missing"));
    EXPECT_FALSE(fs::exists(dir / "x.html"));
    result = run_zopp(dir, "view " + sequence.string() + " --out " + (dir / "y.html").string() +
                               " --three-dir " + (dir / "nothree").string());
    EXPECT_EQ(result.status, 1);
    EXPECT_THAT(result.err, HasSubstr("three.js not found"));
    EXPECT_FALSE(fs::exists(dir / "y.html"));
    // A sequence alone (no run): its truth, one frame.
    result = run_zopp(dir, "view " + sequence.string() + " --out " + (dir / "z.html").string());
    EXPECT_EQ(result.status, 0) << result.err;
    EXPECT_THAT(result.out, HasSubstr("1 frames, 0 run boxes"));
}

}  // namespace
