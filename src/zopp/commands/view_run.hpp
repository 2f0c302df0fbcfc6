// SPDX-License-Identifier: MIT
// zopp view: one self-contained HTML file (docs/viewer.md) that shows a sequence's LiDAR, ego
// path and cameras with a run's boxes, point labels and masks, and the ground truth's boxes
// where the sequence has them.
#pragma once

#include <filesystem>
#include <optional>
#include <vector>

#include "zopp/view/view_scene.hpp"

namespace zopp::commands {

/// Where `zopp view` finds three.js when --three-dir is not given: Debian's libjs-three.
inline constexpr const char* kDefaultThreeDir = "/usr/share/javascript/three";

struct ViewOptions {
    std::filesystem::path sequence;
    std::optional<std::filesystem::path> run;  ///< absent: the truth alone
    std::filesystem::path out;                 ///< the .html file
    std::vector<std::size_t> frames;           ///< empty: every frame
    view::ViewConfig config;
    std::filesystem::path three_dir = kDefaultThreeDir;  ///< holds three.min.js
    bool show_progress = false;
};

struct ViewReport {
    std::size_t frames = 0;
    std::size_t run_boxes = 0;
    std::size_t truth_boxes = 0;
    std::uintmax_t bytes = 0;  ///< of the HTML file
};

/// Throws io::InputError naming the file for bad input (a run from another sequence, a missing
/// three.js) and writes nothing then.
[[nodiscard]] ViewReport view_run(const ViewOptions& options);

}  // namespace zopp::commands
