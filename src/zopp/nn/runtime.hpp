// SPDX-License-Identifier: MIT
// The inference runtime seen from zopp: a TorchScript module behind a plain C++ interface, so
// that nothing outside the plugin (src/zopp/nn/torch_plugin.cpp, built as a shared module) sees
// a libtorch header or links libtorch. A process that links libtorch loads 288 shared libraries
// and pays 0.7-0.9 s and ~245 MB at start-up (measured, Debian libtorch 1.13): zopp loads the
// plugin with dlopen on first use (loader.hpp), so its other commands never pay that.
//
// Only standard types cross the boundary (the plugin and zopp are built by one compiler against
// one libstdc++); errors cross as std::runtime_error.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace zopp::nn {

/// A float32 tensor on the host, row-major (C order).
struct HostTensor {
    std::vector<std::int64_t> shape;
    std::vector<float> values;
};

/// What a module returned for one tensor: shape, dtype ("float32", "int64", ...) and device
/// ("cpu", "cuda:0").
struct TensorInfo {
    std::vector<std::int64_t> shape;
    std::string dtype;
    std::string device;
};

/// A tensor that stays where the module put it (on the GPU, say) until zopp asks for it.
class Value {
  public:
    virtual ~Value() = default;
    [[nodiscard]] virtual TensorInfo info() const = 0;
    /// The values converted to float32 / int64 on the host.
    [[nodiscard]] virtual std::vector<float> floats() const = 0;
    [[nodiscard]] virtual std::vector<std::int64_t> ints() const = 0;
    /// Element `index` of the first dimension, keeping it: [B, ...] -> [1, ...].
    [[nodiscard]] virtual std::shared_ptr<const Value> slice(std::int64_t index) const = 0;
};
using ValuePtr = std::shared_ptr<const Value>;

/// One positional argument of a method: host values or a value a module returned.
using Input = std::variant<HostTensor, ValuePtr>;

/// What a method returned. The contracts (docs/vision.md) ask for Dict[str, Tensor]; anything
/// else is described in `returned` ("Tuple", "Tensor", ...) so the check can say what came back.
struct Outputs {
    std::string returned;                     ///< "Dict" when a dict came back
    std::map<std::string, ValuePtr> tensors;  ///< the dict's tensor entries
    std::vector<std::string> other_keys;      ///< dict entries that are not tensors
};

/// A loaded TorchScript module.
class Module {
  public:
    virtual ~Module() = default;
    [[nodiscard]] virtual bool has_method(const std::string& name) const = 0;
    /// Attributes the contracts read (input_size, prompts, ...); nullopt if absent or another type.
    [[nodiscard]] virtual std::optional<std::int64_t> int_attribute(
        const std::string& name) const = 0;
    [[nodiscard]] virtual std::optional<std::string> string_attribute(
        const std::string& name) const = 0;
    [[nodiscard]] virtual std::optional<std::vector<std::string>> strings_attribute(
        const std::string& name) const = 0;
    /// Devices of the module's parameters and buffers ("cpu", "cuda:0"), without repeats.
    [[nodiscard]] virtual std::vector<std::string> devices() const = 0;
    /// Runs a method; host inputs are moved to the module's device first. Throws
    /// std::runtime_error with TorchScript's message (first line) on failure.
    [[nodiscard]] virtual Outputs run(const std::string& method,
                                      const std::vector<Input>& inputs) = 0;
};

/// The runtime: one per process.
class Runtime {
  public:
    virtual ~Runtime() = default;
    /// "libtorch 1.13.0 (CPU only)", "libtorch 2.3.1 (CUDA 12.1, 1 device)".
    [[nodiscard]] virtual std::string description() const = 0;
    [[nodiscard]] virtual bool cuda_available() const = 0;
    /// Intra-op threads of every later call (libtorch's default is 1 on Debian's build).
    virtual void set_threads(int threads) = 0;
    /// Loads a TorchScript file onto device ("cpu" or "cuda"); throws std::runtime_error.
    [[nodiscard]] virtual std::unique_ptr<Module> load(const std::filesystem::path& path,
                                                       const std::string& device) = 0;
};

/// The plugin's one exported symbol: a function returning its process-wide Runtime.
inline constexpr const char* kRuntimeSymbol = "zopp_nn_runtime_v1";
using RuntimeEntry = Runtime* (*)();

}  // namespace zopp::nn
