// SPDX-License-Identifier: MIT
// The per-sequence table of a dataset evaluation (evaluate_dataset) and its worst sequences.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "zopp/commands/evaluate.hpp"

namespace zopp::commands {
namespace {

using Json = nlohmann::json;

double percent(const Json& v) {
    return v.is_number() ? 100.0 * v.get<double>() : std::nan("");
}

double at_path(const Json& doc, std::initializer_list<const char*> keys) {
    const Json* node = &doc;
    for (const char* key : keys) {
        if (!node->is_object() || !node->contains(key)) return std::nan("");
        node = &(*node)[key];
    }
    return percent(*node);
}

// The headline of a sequence: its mean L2 APH over the groups with ground truth (det), else its
// seg mIoU, else its occupancy mIoU: the number the worst sequences are ranked by.
double headline(const Json& doc, std::string& name) {
    if (doc.contains("det")) {
        name = "mean L2 APH";
        double sum = 0;
        int count = 0;
        for (const auto& [group, m] : doc["det"].items()) {
            const double v = at_path(m, {"iou", "l2", "aph"});
            if (!std::isnan(v)) sum += v, ++count;
        }
        return count == 0 ? std::nan("") : sum / count;
    }
    name = doc.contains("seg") ? "seg mIoU" : "occ mIoU";
    return doc.contains("seg") ? at_path(doc, {"seg", "miou"}) : at_path(doc, {"occ", "miou"});
}

}  // namespace

std::string format_sequence_tables(const Json& metrics, std::size_t worst) {
    if (!metrics.contains("sequences")) return {};
    std::string out = "Per sequence (%; pooled numbers above are not their mean)\n";
    char line[512];
    std::snprintf(line, sizeof(line), "  %-28s %6s %9s %8s %8s %8s %8s %8s\n", "sequence", "frames",
                  "mean APH", "veh APH", "ped APH", "veh MOTA", "seg mIoU", "occ mIoU");
    out += line;
    std::vector<std::pair<double, std::string>> ranked;
    std::string rank_name = "headline";
    for (const auto& [name, doc] : metrics["sequences"].items()) {
        const double head = headline(doc, rank_name);
        std::snprintf(line, sizeof(line), "  %-28s %6s %9.1f %8.1f %8.1f %8.1f %8.1f %8.1f\n",
                      name.c_str(), doc["frames"].dump().c_str(),
                      doc.contains("det") ? head : std::nan(""),
                      at_path(doc, {"det", "vehicle", "iou", "l2", "aph"}),
                      at_path(doc, {"det", "pedestrian", "iou", "l2", "aph"}),
                      at_path(doc, {"track", "vehicle", "mota"}), at_path(doc, {"seg", "miou"}),
                      at_path(doc, {"occ", "miou"}));
        out += line;
        ranked.emplace_back(head, name);
    }
    // Lowest first; sequences without the number (nan) after all others.
    std::stable_sort(ranked.begin(), ranked.end(), [](const auto& a, const auto& b) {
        if (std::isnan(a.first) != std::isnan(b.first)) return !std::isnan(a.first);
        return a.first < b.first;
    });
    ranked.resize(std::min(ranked.size(), worst));
    if (ranked.empty()) return out;
    out += "Worst " + std::to_string(ranked.size()) + " by " + rank_name + ":";
    for (const auto& [value, name] : ranked) {
        std::snprintf(line, sizeof(line), " %s (%.1f)", name.c_str(), value);
        out += line;
    }
    return out + "\n";
}

}  // namespace zopp::commands
