// SPDX-License-Identifier: MIT
#include "zopp/io/convert/convert.hpp"

#include <atomic>
#include <chrono>
#include <system_error>
#include <unistd.h>

#include "zopp/io/av2/av2_convert.hpp"
#include "zopp/io/error.hpp"
#include "zopp/io/generic/generic_convert.hpp"
#include "zopp/io/kitti/kitti_convert.hpp"
#include "zopp/io/nuscenes/nuscenes_convert.hpp"
#include "zopp/io/waymo/waymo_convert.hpp"

namespace zopp::io {
namespace {

// A temporary folder beside out (same file system, so the final rename is atomic); removed on
// destruction unless released.
class StagingFolder {
  public:
    explicit StagingFolder(const std::filesystem::path& out) {
        static std::atomic<unsigned> counter{0};
        const std::filesystem::path parent =
            out.has_parent_path() ? out.parent_path() : std::filesystem::path(".");
        std::filesystem::create_directories(parent);
        // Appended, not a chain of operator+: GCC 12 at -O3 reports a false -Wrestrict on it.
        std::string name = ".";
        name.append(out.filename().string())
            .append(".converting-")
            .append(std::to_string(::getpid()))
            .append("-")
            .append(std::to_string(counter++));
        path_ = parent / name;
        std::filesystem::remove_all(path_);
        std::filesystem::create_directory(path_);
    }
    StagingFolder(const StagingFolder&) = delete;
    StagingFolder& operator=(const StagingFolder&) = delete;
    ~StagingFolder() {
        if (!path_.empty()) {
            std::error_code ignored;
            std::filesystem::remove_all(path_, ignored);
        }
    }
    [[nodiscard]] const std::filesystem::path& path() const { return path_; }
    void commit_to(const std::filesystem::path& out) {
        std::error_code ignored;
        std::filesystem::remove(out, ignored);  // an empty folder only (checked before)
        std::filesystem::rename(path_, out);
        path_.clear();
    }

  private:
    std::filesystem::path path_;
};

}  // namespace

const std::vector<std::string>& convertible_datasets() {
    static const std::vector<std::string> names = {"waymo", "nuscenes", "av2", "kitti", "generic"};
    return names;
}

ConvertReport convert_dataset(std::string_view from,
                              const std::filesystem::path& input,
                              const std::filesystem::path& out,
                              const ConvertProgress& progress) {
    if (std::filesystem::exists(out) &&
        !(std::filesystem::is_directory(out) && std::filesystem::is_empty(out))) {
        throw InputError(out, "exists and is not an empty folder; refusing to overwrite it");
    }
    if (!std::filesystem::exists(input)) throw InputError(input, "no such file or folder");
    StagingFolder staging(out);
    ConvertReport report;
    if (from == "waymo") {
        waymo::convert_waymo(input, staging.path(), progress);
    } else if (from == "nuscenes") {
        nuscenes::convert_nuscenes(input, staging.path(), progress);
    } else if (from == "av2") {
        av2::convert_av2(input, staging.path(), progress);
    } else if (from == "kitti") {
        kitti::convert_kitti(input, staging.path(), progress);
    } else if (from == "generic") {
        const generic::GenericConvertStats stats =
            generic::convert_generic(input, staging.path(), progress);
        if (stats.non_finite_dropped > 0) {
            report.notes.push_back(std::to_string(stats.non_finite_dropped) +
                                   " non-finite points (NaN or inf: no return) left out of " +
                                   std::to_string(stats.files_with_non_finite) +
                                   " point files, the first " + stats.first_non_finite.string());
        }
    } else {
        throw InputError(input, "unknown dataset \"" + std::string(from) + "\"");
    }
    staging.commit_to(out);
    return report;
}

}  // namespace zopp::io
