// SPDX-License-Identifier: MIT
// boxes_accuracy GT_BOXES PRED_BOXES [GROUP...]: the box accuracy table of docs/boxes.md (AP on
// 3D and BEV IoU at 0.7 and 0.5, recall at 1 m and 2 m, median errors pred - truth of the
// matched boxes, the share of yaw errors over 30 degrees) per points-in-box bucket.
// Used by scripts/boxes_real_bench.sh; not a Google Benchmark.
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "zopp/eval/box_accuracy.hpp"
#include "zopp/io/boxes_io.hpp"

namespace {

void print_group(const std::string& group, const zopp::eval::GroupAccuracy& acc) {
    static const char* kBuckets[] = {"<50", "50-200", ">200", "all"};
    std::printf("%s\n", group.c_str());
    std::printf(
        "| points | boxes | AP3D@0.7 | AP3D@0.5 | BEV@0.7 | BEV@0.5 | rec@1m | rec@2m | length | "
        "width | height | bottom | top | yaw deg | yaw>30 |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (std::size_t b = 0; b < acc.size(); ++b) {
        const zopp::eval::BucketAccuracy& a = acc[b];
        if (a.num_gt == 0) continue;
        const zopp::eval::BoxErrors& e = a.median;
        std::printf(
            "| %s | %zu | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f | %+.2f | %+.2f | %+.2f | "
            "%+.2f | %+.2f | %+.1f | %.1f%% |\n",
            kBuckets[b], a.num_gt, 100 * a.ap3d_07, 100 * a.ap3d_05, 100 * a.bev_07, 100 * a.bev_05,
            100 * a.recall_1m, 100 * a.recall_2m, e.length_m, e.width_m, e.height_m, e.bottom_m,
            e.top_m, e.yaw_deg, 100 * a.yaw_over_30);
    }
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 3) {
        std::fprintf(stderr, "usage: boxes_accuracy GT_BOXES_JSON PRED_BOXES_JSON [GROUP...]\n");
        return 1;
    }
    try {
        const auto truth = zopp::io::read_boxes(argv[1]);
        const auto pred = zopp::io::read_boxes(argv[2]);
        std::vector<std::string> groups;
        for (int i = 3; i < argc; ++i)
            groups.emplace_back(argv[i]);
        if (groups.empty()) groups = {"vehicle", "pedestrian"};
        for (const std::string& g : groups)
            print_group(g, zopp::eval::box_accuracy(truth, pred, g));
    } catch (const std::exception& e) {
        std::fprintf(stderr, "boxes_accuracy: %s\n", e.what());
        return 1;
    }
    return 0;
}
