// SPDX-License-Identifier: MIT
#include "zopp/io/occupancy_io.hpp"

#include <string>
#include <type_traits>

#include "zopp/core/taxonomy.hpp"
#include "zopp/io/error.hpp"
#include "zopp/io/npz.hpp"

namespace zopp::io {
namespace {

std::string shape_text(const std::vector<std::size_t>& shape) {
    std::string text = "(";
    for (std::size_t i = 0; i < shape.size(); ++i)
        text += (i ? ", " : "") + std::to_string(shape[i]);
    return text + ")";
}

template <typename T>
std::vector<T> take(const std::filesystem::path& path,
                    std::map<std::string, NpyArray>& arrays,
                    const std::string& key,
                    const std::vector<std::size_t>& shape) {
    const auto it = arrays.find(key);
    if (it == arrays.end()) throw InputError(path, "array '" + key + "' missing");
    if (it->second.descr != npy_descr<T>()) {
        throw InputError(path, "array '" + key + "' has dtype " + it->second.descr + ", expected " +
                                   npy_descr<T>());
    }
    if (it->second.shape != shape) {
        throw InputError(path, "array '" + key + "' has shape " + shape_text(it->second.shape) +
                                   ", expected " + shape_text(shape));
    }
    if constexpr (std::is_same_v<T, std::uint8_t>) {
        return std::move(it->second.data);  // the bytes are the elements: no copy
    } else {
        return it->second.as<T>();
    }
}

}  // namespace

void write_occupancy(const std::filesystem::path& path,
                     const core::OccupancyGrid& grid,
                     int level) {
    const std::vector<std::size_t> shape{grid.dims[0], grid.dims[1], grid.dims[2]};
    const std::vector<std::size_t> flow_shape{grid.dims[0], grid.dims[1], grid.dims[2], 2};
    const std::vector<double> min_m{grid.spec.min_m.x(), grid.spec.min_m.y(), grid.spec.min_m.z()};
    const std::vector<double> max_m{grid.spec.max_m.x(), grid.spec.max_m.y(), grid.spec.max_m.z()};
    const std::vector<double> voxel_m{grid.spec.voxel_m};
    write_npz(path,
              {{"semantics", NpyArray::from<std::uint8_t>(shape, grid.semantics)},
               {"mask_lidar", NpyArray::from<std::uint8_t>(shape, grid.mask_lidar)},
               {"mask_camera", NpyArray::from<std::uint8_t>(shape, grid.mask_camera)},
               {"flow", NpyArray::from<float>(flow_shape, grid.flow)},
               {"grid_min_m", NpyArray::from<double>({3}, min_m)},
               {"grid_max_m", NpyArray::from<double>({3}, max_m)},
               {"voxel_m", NpyArray::from<double>({1}, voxel_m)}},
              level);
}

core::OccupancyGrid read_occupancy(const std::filesystem::path& path) {
    std::map<std::string, NpyArray> arrays = read_npz(path);
    core::GridSpec spec;
    if (arrays.contains("grid_min_m")) {
        const auto min_m = take<double>(path, arrays, "grid_min_m", {3});
        const auto max_m = take<double>(path, arrays, "grid_max_m", {3});
        spec.min_m = Eigen::Vector3d(min_m[0], min_m[1], min_m[2]);
        spec.max_m = Eigen::Vector3d(max_m[0], max_m[1], max_m[2]);
        spec.voxel_m = take<double>(path, arrays, "voxel_m", {1})[0];
        if (!(spec.voxel_m > 0.0) || !(spec.max_m.array() > spec.min_m.array()).all()) {
            throw InputError(path, "grid extent or voxel size is not positive");
        }
    }
    core::OccupancyGrid grid;
    grid.spec = spec;
    grid.dims = spec.dims();
    const std::vector<std::size_t> shape{grid.dims[0], grid.dims[1], grid.dims[2]};
    grid.semantics = take<std::uint8_t>(path, arrays, "semantics", shape);
    grid.mask_lidar = take<std::uint8_t>(path, arrays, "mask_lidar", shape);
    grid.mask_camera = take<std::uint8_t>(path, arrays, "mask_camera", shape);
    grid.flow = take<float>(path, arrays, "flow", {grid.dims[0], grid.dims[1], grid.dims[2], 2});
    for (std::size_t i = 0; i < grid.semantics.size(); ++i) {
        const std::uint8_t value = grid.semantics[i];
        if (value != core::kOccUnknownClass && value >= core::kNumClasses) {
            throw InputError(path, "semantics[" + std::to_string(i) +
                                       "] = " + std::to_string(value) + " is not a class id");
        }
    }
    return grid;
}

}  // namespace zopp::io
