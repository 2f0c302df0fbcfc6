// SPDX-License-Identifier: MIT
#include "zopp/io/export/export.hpp"

#include <algorithm>
#include <exception>
#include <mutex>
#include <system_error>
#include <unistd.h>

#include <tbb/parallel_for.h>

#include "zopp/io/error.hpp"
#include "zopp/io/export/writers.hpp"

namespace zopp::io::exports {

const std::vector<ExportFormat>& export_formats() {
    static const std::vector<ExportFormat> formats = {
        {"kitti", "KITTI 3D object: training/label_2, calib, velodyne", write_kitti_object},
        {"kitti-tracking", "KITTI tracking: training/label_02, calib, velodyne, oxts",
         write_kitti_tracking},
        {"nuscenes", "nuScenes detection + tracking results JSON, mmdet3d info", write_nuscenes},
        {"waymo", "Waymo Open Dataset Objects .bin (metrics / submission protos)", write_waymo},
        {"openpcdet", "OpenPCDet / mmdet3d custom: points, labels, ImageSets", write_openpcdet},
        {"openlabel", "ASAM OpenLABEL 1.0 JSON: cuboids, coordinate systems, streams",
         write_openlabel},
        {"xtreme1", "Xtreme1 pre-label result JSON, one per frame", write_xtreme1},
        {"cvat", "CVAT: KITTI raw tracklet_labels.xml", write_cvat},
        {"segments", "Segments.ai point cloud sequence sample + label attributes", write_segments},
        {"semantickitti", "SemanticKITTI: velodyne .bin, labels .label, poses, calib",
         write_semantickitti},
        {"lidarseg", "nuScenes-lidarseg .bin per-point labels (uint8, 32 classes)", write_lidarseg},
        {"mcap", "MCAP: foxglove.SceneUpdate boxes + foxglove.PointCloud, JSON", write_mcap},
    };
    return formats;
}

std::vector<std::string> export_format_names() {
    std::vector<std::string> names;
    for (const ExportFormat& format : export_formats())
        names.push_back(format.name);
    names.emplace_back("all");
    return names;
}

namespace {

const ExportFormat& find_format(const std::string& name) {
    for (const ExportFormat& format : export_formats())
        if (format.name == name) return format;
    throw InputError(name, "not an export format");
}

// A temporary folder beside out, renamed onto it at the end; removed if the export fails.
class Staging {
  public:
    explicit Staging(const std::filesystem::path& out) {
        const std::filesystem::path parent =
            out.has_parent_path() ? out.parent_path() : std::filesystem::path(".");
        std::filesystem::create_directories(parent);
        path_ =
            parent / ("." + out.filename().string() + ".exporting-" + std::to_string(::getpid()));
        std::filesystem::remove_all(path_);
        std::filesystem::create_directory(path_);
    }
    Staging(const Staging&) = delete;
    Staging& operator=(const Staging&) = delete;
    ~Staging() {
        std::error_code ignored;
        if (!path_.empty()) std::filesystem::remove_all(path_, ignored);
    }
    [[nodiscard]] const std::filesystem::path& path() const { return path_; }
    void commit(const std::filesystem::path& out) {
        std::error_code ignored;
        std::filesystem::remove(out, ignored);  // an empty folder (checked before)
        std::filesystem::rename(path_, out);
        path_.clear();
    }

  private:
    std::filesystem::path path_;
};

// The formats written side by side (each also parallel over its frames): most writers end in
// one serial step (a JSON document, an MCAP file), which the other formats' frames then overlap
// instead of leaving a core idle. Each format writes only its own folder, so the files do not
// depend on the order the tasks run in (a shared LiDAR scan is a hard link or a copy of the
// same bytes); the error reported is the first format's in the list, whatever finished first.
void write_formats(const ExportRun& run,
                   const std::vector<const ExportFormat*>& chosen,
                   const ExportOptions& options,
                   const std::filesystem::path& staging,
                   const ExportProgress& progress) {
    std::vector<double> done(chosen.size(), 0.0);
    std::mutex progress_mutex;
    std::vector<std::exception_ptr> failures(chosen.size());
    tbb::parallel_for(
        std::size_t{0}, chosen.size(),
        [&](std::size_t i) {
            try {
                const std::filesystem::path folder =
                    chosen.size() == 1 ? staging : staging / chosen[i]->name;
                std::filesystem::create_directories(folder);
                chosen[i]->write(run, options, folder, [&](double fraction) {
                    const std::lock_guard lock(progress_mutex);
                    done[i] = fraction;
                    double sum = 0.0;
                    for (const double d : done)
                        sum += d;
                    if (progress) progress(sum / static_cast<double>(chosen.size()));
                });
            } catch (...) {
                failures[i] = std::current_exception();
            }
        },
        tbb::simple_partitioner{});
    for (const std::exception_ptr& failure : failures)
        if (failure) std::rethrow_exception(failure);
}

}  // namespace

void export_run(const ExportRun& run,
                const std::vector<std::string>& formats,
                const ExportOptions& options,
                const std::filesystem::path& out,
                const ExportProgress& progress) {
    if (std::filesystem::exists(out) &&
        !(std::filesystem::is_directory(out) && std::filesystem::is_empty(out))) {
        throw InputError(out, "exists and is not an empty folder; refusing to overwrite it");
    }
    std::vector<const ExportFormat*> chosen;
    for (const std::string& name : formats) {
        if (name == "all") {
            for (const ExportFormat& format : export_formats())
                chosen.push_back(&format);
        } else {
            chosen.push_back(&find_format(name));
        }
    }
    if (chosen.empty()) throw InputError(out, "no export format given");
    std::sort(chosen.begin(), chosen.end());
    chosen.erase(std::unique(chosen.begin(), chosen.end()), chosen.end());
    Staging staging(out);
    {
        const std::lock_guard lock(run.scans->mutex);
        run.scans->first.clear();  // scans of an earlier export are not this one's
    }
    write_formats(run, chosen, options, staging.path(), progress);
    staging.commit(out);
}

}  // namespace zopp::io::exports
