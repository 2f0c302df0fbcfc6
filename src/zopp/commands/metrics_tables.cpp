// SPDX-License-Identifier: MIT
// The terminal tables of a zopp-metrics/1 document (zopp eval's output).
#include <cmath>
#include <cstdio>

#include "zopp/commands/evaluate.hpp"

namespace zopp::commands {

using Json = nlohmann::json;

std::string format_metrics_tables(const Json& metrics) {
    std::string out;
    char line[256];
    // Undefined values (null) print as NaN, which printf shows as "nan".
    auto pct = [](const Json& v) { return v.is_number() ? 100.0 * v.get<double>() : std::nan(""); };
    for (const char* det_key : {"det", "det_camera"}) {
        if (!metrics.contains(det_key)) continue;
        out += std::string(det_key) == "det"
                   ? "Detection (AP/APH in %, Waymo IoU criterion; distance AP nuScenes-style)\n"
                   : "Detection in the cameras' field of view (the paper's dagger setting)\n";
        std::snprintf(line, sizeof(line),
                      "  %-18s %7s %7s %7s %7s %7s | %6s %6s %6s %6s %6s | %7s\n", "group", "L1 AP",
                      "L1 APH", "L2 AP", "L2 APH", "recall", "d0.5", "d1", "d2", "d4", "mean",
                      "n_gt");
        out += line;
        for (const auto& [group, m] : metrics[det_key].items()) {
            const Json& d = m["distance"];
            std::snprintf(
                line, sizeof(line),
                "  %-18s %7.1f %7.1f %7.1f %7.1f %7.1f | %6.1f %6.1f %6.1f %6.1f %6.1f | %7s\n",
                group.c_str(), pct(m["iou"]["l1"]["ap"]), pct(m["iou"]["l1"]["aph"]),
                pct(m["iou"]["l2"]["ap"]), pct(m["iou"]["l2"]["aph"]),
                pct(m["iou"]["l2"]["recall"]), pct(d["0.5"]["ap"]), pct(d["1"]["ap"]),
                pct(d["2"]["ap"]), pct(d["4"]["ap"]), pct(d["mean"]["ap"]),
                m["num_gt"]["l2"].dump().c_str());
            out += line;
        }
    }
    for (const char* track_key : {"track", "track_camera"}) {
        if (!metrics.contains(track_key)) continue;
        out += std::string(track_key) == "track" ? "Tracking (%)\n"
                                                 : "Tracking in the cameras' field of view (%)\n";
        std::snprintf(line, sizeof(line), "  %-18s %7s %7s %7s %7s %7s\n", "group", "MOTA", "MOTP",
                      "HOTA", "IDsw", "motion");
        out += line;
        for (const auto& [group, m] : metrics[track_key].items()) {
            std::snprintf(line, sizeof(line), "  %-18s %7.1f %7.1f %7.1f %7s %7.1f\n",
                          group.c_str(), pct(m["mota"]), pct(m["motp"]), pct(m["hota"]),
                          m["id_switches"].dump().c_str(),
                          m.contains("motion_accuracy") ? pct(m["motion_accuracy"]) : std::nan(""));
            out += line;
        }
    }
    if (metrics.contains("assoc")) {
        const Json& m = metrics["assoc"];
        std::snprintf(line, sizeof(line),
                      "Association (%%): object purity %.1f, id purity %.1f over %s objects / %s "
                      "global ids\n  2D: mask IoU %.1f, recall %.1f, small recall %.1f, class "
                      "confusion %.1f, id switches %s (%s of %s long tracks)\n",
                      pct(m["object_purity"]), pct(m["id_purity"]), m["objects"].dump().c_str(),
                      m["global_ids"].dump().c_str(), pct(m["mask_iou"]), pct(m["recall"]),
                      pct(m["small_recall"]), pct(m["class_confusion"]),
                      m["id_switches"].dump().c_str(), m["long_tracks_switched"].dump().c_str(),
                      m["long_tracks"].dump().c_str());
        out += line;
    }
    for (const char* task : {"seg", "seg_camera", "occ"}) {
        if (!metrics.contains(task)) continue;
        const Json& m = metrics[task];
        std::snprintf(line, sizeof(line), "%s: mIoU %.1f%%", task, pct(m["miou"]));
        out += line;
        if (m.contains("flow_epe")) {
            std::snprintf(line, sizeof(line), ", flow EPE %.3f m/s over %s voxels",
                          m["flow_epe"].get<double>(), m["flow_voxels"].dump().c_str());
            out += line;
        }
        out += "\n ";
        for (const auto& [name, value] : m["iou"].items()) {
            std::snprintf(line, sizeof(line), " %s %.1f", name.c_str(), pct(value));
            out += line;
        }
        out += "\n";
    }
    return out;
}

}  // namespace zopp::commands
