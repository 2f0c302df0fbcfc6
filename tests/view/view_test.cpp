// SPDX-License-Identifier: MIT
// The viewer's pure parts: base64, point packing, box projection, masks, HTML escaping.
#include <cstring>

#include <gtest/gtest.h>

#include "support/test_sequence.hpp"
#include "zopp/view/base64.hpp"
#include "zopp/view/view_frame.hpp"
#include "zopp/view/view_html.hpp"

namespace zopp::view {
namespace {

std::string b64(std::string_view text) {
    const auto* data = reinterpret_cast<const std::uint8_t*>(text.data());
    return base64_encode({data, text.size()});
}

TEST(Base64, MatchesTheRfc4648TestVectors) {  // RFC 4648 section 10
    EXPECT_EQ(b64(""), "");
    EXPECT_EQ(b64("f"), "Zg==");
    EXPECT_EQ(b64("fo"), "Zm8=");
    EXPECT_EQ(b64("foo"), "Zm9v");
    EXPECT_EQ(b64("foob"), "Zm9vYg==");
    EXPECT_EQ(b64("fooba"), "Zm9vYmE=");
    EXPECT_EQ(b64("foobar"), "Zm9vYmFy");
    const std::uint8_t high[3] = {0xFB, 0xFF, 0xBF};
    EXPECT_EQ(base64_encode(high), "+/+/");
}

TEST(Downsample, KeepsAllUpToTheCapAndSpreadsTheCapEvenly) {
    EXPECT_EQ(downsample_indices(5, 10).size(), 5U);
    EXPECT_EQ(downsample_indices(5, 0).size(), 5U);  // 0 = no cap
    const std::vector<std::size_t> kept = downsample_indices(1000, 100);
    ASSERT_EQ(kept.size(), 100U);
    for (std::size_t i = 0; i < kept.size(); ++i)
        EXPECT_EQ(kept[i], 10 * i);
    const std::vector<std::size_t> odd = downsample_indices(7, 3);  // floor(i * 7 / 3)
    EXPECT_EQ(odd, (std::vector<std::size_t>{0, 2, 4}));
}

std::int16_t i16(const std::vector<std::uint8_t>& b, std::size_t at) {
    return static_cast<std::int16_t>(b[at] | (b[at + 1] << 8));
}

TEST(PackPoints, LaysOutCentimetresIdsIntensityAndClassAsDocumented) {
    const std::vector<core::PointXYZI> points{
        {1.234F, -2.0F, 0.5F, 0.5F}, {400.0F, 0.0F, 0.0F, 1.0F}, {-0.01F, 3.0F, -1.0F, 2.0F}};
    const std::vector<core::PointLabel> labels{{1, 0, 70000}, {2, 0, 5}, {9, 0, 3}};
    const PackedPoints p = pack_points(points, labels, 0, 1.0);
    ASSERT_EQ(p.count, 2U);  // the point 400 m away does not fit in int16 centimetres
    EXPECT_EQ(p.total, 3U);
    ASSERT_EQ(p.bytes.size(), 20U);
    EXPECT_EQ(i16(p.bytes, 0), 123);
    EXPECT_EQ(i16(p.bytes, 2), -200);
    EXPECT_EQ(i16(p.bytes, 4), 50);
    EXPECT_EQ(i16(p.bytes, 6), -1);
    EXPECT_EQ(i16(p.bytes, 8), 300);
    EXPECT_EQ(i16(p.bytes, 10), -100);
    EXPECT_EQ(p.bytes[12] | (p.bytes[13] << 8), 70000 & 0xFFFF);  // instance, low 16 bits
    EXPECT_EQ(p.bytes[14] | (p.bytes[15] << 8), 3);
    EXPECT_EQ(p.bytes[16], 128);  // intensity 0.5 -> 128
    EXPECT_EQ(p.bytes[17], 255);  // 2.0 clamped
    EXPECT_EQ(p.bytes[18], 1);    // class ids
    EXPECT_EQ(p.bytes[19], 9);
    const PackedPoints unlabeled = pack_points(points, {}, 1, 1.0);
    ASSERT_EQ(unlabeled.count, 1U);
    EXPECT_EQ(unlabeled.bytes[9], 0);
}

TEST(IntensityScale, MapsThe99thPercentileToOne) {
    std::vector<core::PointXYZI> points;
    for (int i = 1; i <= 100; ++i)
        points.push_back({0, 0, 0, static_cast<float>(i)});
    EXPECT_DOUBLE_EQ(intensity_scale_of(points), 1.0 / 99.0);
    EXPECT_DOUBLE_EQ(intensity_scale_of(std::vector<core::PointXYZI>(3)), 1.0);
}

TEST(BoxSegments, ABoxAheadIsOutlinedInsideTheImageAndOneBehindIsNot) {
    const core::SequenceInfo info = test::test_sequence_info(1);
    const core::CameraSensor& camera = info.cameras[0];
    const Eigen::Vector3d ahead = camera.T_vehicle_camera * Eigen::Vector3d(0.0, 0.0, 12.0);
    const core::Box3 box{ahead, {4.5, 1.9, 1.6}, 0.3};
    const std::vector<std::int16_t> segments = box_segments(camera, box, 0.5);
    ASSERT_FALSE(segments.empty());
    EXPECT_EQ(segments.size(), 13U * 4U);  // x0, y0, x1, y1 per edge and the heading mark
    for (std::size_t i = 0; i < segments.size(); i += 2) {  // scaled into the half-size image
        EXPECT_GT(segments[i], -camera.model.width_px() / 2);
        EXPECT_LT(segments[i], camera.model.width_px());
    }
    const Eigen::Vector3d behind = camera.T_vehicle_camera * Eigen::Vector3d(0.0, 0.0, -12.0);
    EXPECT_TRUE(box_segments(camera, {behind, {4.5, 1.9, 1.6}, 0.3}, 1.0).empty());
}

TEST(BlendMask, TintsOnlyMaskedPixels) {
    const core::Image8 image{2, 1, 3, {100, 100, 100, 100, 100, 100}};
    const core::Image16 mask{2, 1, {0, 7}};
    const core::Image8 out = blend_mask(image, mask, 1.0);
    EXPECT_EQ(std::vector<std::uint8_t>(out.pixels.begin(), out.pixels.begin() + 3),
              (std::vector<std::uint8_t>{100, 100, 100}));
    EXPECT_NE(std::vector<std::uint8_t>(out.pixels.begin() + 3, out.pixels.end()),
              (std::vector<std::uint8_t>{100, 100, 100}));
    EXPECT_EQ(fit_width(image, 1).width_px, 1);
    EXPECT_EQ(fit_width(image, 4).width_px, 2);  // never scaled up
}

TEST(ViewHtml, EscapesEveryTextFromTheData) {
    EXPECT_EQ(html_escape("a<b>&\"'"), "a&lt;b&gt;&amp;&quot;&#39;");
    EXPECT_EQ(script_escape("x = '</SCRIPT>'; <!-- y"), "x = '<\\/SCRIPT>'; <\\!-- y");
    ViewScene scene;
    scene.sequence_name = "</script><script>alert(1)</script>";
    scene.run_name = "<b>run</b>";
    scene.frames.resize(1);
    scene.frames[0].points = pack_points(std::vector<core::PointXYZI>{{1, 2, 3, 0}}, {}, 0, 1.0);
    const std::string html = view_html(scene, {"var THREE = {};", "/* </script> */"});
    EXPECT_EQ(html.find("<script>alert(1)"), std::string::npos);
    EXPECT_EQ(html.find("<b>run</b>"), std::string::npos);
    EXPECT_NE(html.find("<title>zopp view: &lt;/script&gt;"), std::string::npos);
    EXPECT_NE(html.find("/* <\\/script> */"), std::string::npos);
    // The data are in the page; nothing is fetched (no src= or href= anywhere, no requests).
    EXPECT_NE(html.find("id=\"zp0\""), std::string::npos);
    for (const char* fetching : {" src=", " href=", "fetch(", "XMLHttpRequest", "import("})
        EXPECT_EQ(html.find(fetching), std::string::npos) << fetching;
}

// The issue-20 hostile names (markup, both quotes, a command substitution, a path) through the
// page's title and its script data: each appears only escaped, never as markup or a new string.
TEST(ViewHtml, HostileNamesAppearOnlyEscaped) {
    const std::string hostile = "<script>alert(\"x\")</script> '$(touch pwned)' ../../etc";
    ViewScene scene;
    scene.sequence_name = hostile;
    scene.run_name = hostile;
    scene.frames.resize(1);
    scene.frames[0].points = pack_points(std::vector<core::PointXYZI>{{1, 2, 3, 0}}, {}, 0, 1.0);
    const std::string html = view_html(scene, {"var THREE = {};", ""});
    EXPECT_EQ(html.find("<script>alert"), std::string::npos);
    EXPECT_EQ(html.find("alert(\"x\")</script>"), std::string::npos);
    EXPECT_NE(html.find("&lt;script&gt;alert(&quot;x&quot;)&lt;/script&gt; &#39;$(touch "
                        "pwned)&#39; ../../etc"),
              std::string::npos);
    // In the page's JSON data every '<' is \u003c, so no tag can close or open the script.
    EXPECT_NE(
        html.find(
            R"("sequence":"\u003cscript>alert(\"x\")\u003c/script> '$(touch pwned)' ../../etc")"),
        std::string::npos);
}

}  // namespace
}  // namespace zopp::view
