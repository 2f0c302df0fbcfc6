// SPDX-License-Identifier: MIT
#include "zopp/nn/loader.hpp"

#include <cstdlib>
#include <dlfcn.h>
#include <mutex>
#include <stdexcept>
#include <string>

namespace zopp::nn {
namespace {

Runtime* open_plugin() {
    const std::filesystem::path path = plugin_path();
    if (!std::filesystem::exists(path)) {
        throw std::runtime_error(
            "the libtorch plugin " + path.string() +
            " is missing: this zopp was built without libtorch (install libtorch-dev, or point "
            "Torch_DIR at another libtorch, and rebuild; docs/vision.md)");
    }
    // libtorch's OpenMP threads spin while they wait; beside zopp's TBB workers on a shared
    // machine that spinning took a 2-thread vision run from 7 s to 29 s (measured, 2 loaded
    // cores). Waiting passively unless the user chose otherwise; libgomp reads it when loaded.
    setenv("OMP_WAIT_POLICY", "PASSIVE", 0);
    // RTLD_LOCAL: libtorch's symbols stay out of zopp's namespace.
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
        const char* error = dlerror();
        throw std::runtime_error("cannot open the libtorch plugin " + path.string() + ": " +
                                 (error ? error : "unknown error"));
    }
    void* symbol = dlsym(handle, kRuntimeSymbol);
    if (!symbol) {
        throw std::runtime_error(path.string() + " is not a zopp plugin (no " +
                                 std::string(kRuntimeSymbol) + ")");
    }
    return reinterpret_cast<RuntimeEntry>(symbol)();
}

}  // namespace

std::filesystem::path plugin_path() {
    if (const char* overridden = std::getenv("ZOPP_NN_PLUGIN"); overridden && *overridden)
        return overridden;
    std::error_code error;
    const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", error);
    const std::filesystem::path bin = error ? std::filesystem::current_path() : exe.parent_path();
    return (bin / ".." / "lib" / "zopp" / "zopp_nn_torch.so").lexically_normal();
}

Runtime& torch_runtime() {
    static std::once_flag once;
    static Runtime* runtime = nullptr;
    static std::string failure;
    std::call_once(once, [] {
        try {
            runtime = open_plugin();
        } catch (const std::runtime_error& error) {
            failure = error.what();
        }
    });
    if (!runtime) throw std::runtime_error(failure);
    return *runtime;
}

}  // namespace zopp::nn
