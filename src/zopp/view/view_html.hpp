// SPDX-License-Identifier: MIT
// The self-contained HTML file of `zopp view`: the page template and viewer script (embedded at
// build time from src/zopp/view/assets/), three.js inlined, and the scene's data as JSON and
// base64 blocks that the page decodes frame by frame when it shows them (docs/viewer.md).
#pragma once

#include <string>
#include <string_view>

#include "zopp/view/view_scene.hpp"

namespace zopp::view {

/// The JavaScript libraries the page inlines (Debian's libjs-three: three.min.js and
/// examples/js/controls/OrbitControls.js).
struct ScriptLibraries {
    std::string_view three_js;
    std::string_view orbit_controls_js;
};

/// The whole HTML document. Every text taken from the data (sequence, run and class names) is
/// escaped for where it lands; nothing in the page is fetched from the network.
[[nodiscard]] std::string view_html(const ViewScene& scene, const ScriptLibraries& libraries);

/// Text for an HTML text node or attribute value: & < > " ' escaped.
[[nodiscard]] std::string html_escape(std::string_view text);

/// Text safe inside a <script> element: "</script" (any case) becomes "<\/script" and "<!--"
/// becomes "<\!--", the same text inside the JavaScript string, regex and JSON literals where
/// they can occur, so inlined code or data can never end the element early.
[[nodiscard]] std::string script_escape(std::string_view text);

}  // namespace zopp::view
