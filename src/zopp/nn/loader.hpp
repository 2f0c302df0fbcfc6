// SPDX-License-Identifier: MIT
// Finds and opens the libtorch plugin (zopp_nn_torch.so) on first use, so that only a run that
// asks for vision.backend=torch (or zopp models check) loads libtorch.
#pragma once

#include <filesystem>

#include "zopp/nn/runtime.hpp"

namespace zopp::nn {

/// Where the plugin is looked for: $ZOPP_NN_PLUGIN if set, else <executable's folder>/../lib/
/// zopp/zopp_nn_torch.so (the build tree's layout and an installed prefix's).
[[nodiscard]] std::filesystem::path plugin_path();

/// The process's torch runtime, the plugin opened on the first call. Throws std::runtime_error
/// saying how to get one if the plugin is missing or cannot be opened.
[[nodiscard]] Runtime& torch_runtime();

}  // namespace zopp::nn
