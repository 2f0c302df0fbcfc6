// SPDX-License-Identifier: MIT
// The libtorch side of zopp::nn::Runtime (runtime.hpp): the only file of zopp that includes a
// libtorch header. Built as a shared module (zopp_nn_torch.so) that loader.cpp opens on first
// use, so no other part of zopp links libtorch.
#include <ATen/Parallel.h>
#include <c10/core/InferenceMode.h>
#include <set>
#include <stdexcept>
#include <torch/cuda.h>
#include <torch/script.h>
#include <torch/version.h>

#include "zopp/nn/runtime.hpp"

namespace zopp::nn {
namespace {

// TorchScript's messages carry a C++ backtrace; the first line is the message.
[[noreturn]] void rethrow(const c10::Error& error, const std::string& what) {
    std::string message = error.what_without_backtrace();
    const std::size_t newline = message.find('\n');
    if (newline != std::string::npos) message.resize(newline);
    throw std::runtime_error(what + ": " + message);
}

std::string dtype_name(const at::Tensor& t) {
    switch (t.scalar_type()) {
        case at::kFloat:
            return "float32";
        case at::kDouble:
            return "float64";
        case at::kHalf:
            return "float16";
        case at::kBFloat16:
            return "bfloat16";
        case at::kLong:
            return "int64";
        case at::kInt:
            return "int32";
        case at::kBool:
            return "bool";
        case at::kByte:
            return "uint8";
        default:
            return std::string(c10::toString(t.scalar_type()));
    }
}

class TorchValue final : public Value {
  public:
    explicit TorchValue(at::Tensor tensor) : tensor_(std::move(tensor)) {}
    [[nodiscard]] TensorInfo info() const override {
        return {tensor_.sizes().vec(), dtype_name(tensor_), tensor_.device().str()};
    }
    [[nodiscard]] std::vector<float> floats() const override {
        const at::Tensor t = tensor_.to(at::kCPU, at::kFloat).contiguous();
        return {t.data_ptr<float>(), t.data_ptr<float>() + t.numel()};
    }
    [[nodiscard]] std::vector<std::int64_t> ints() const override {
        const at::Tensor t = tensor_.to(at::kCPU, at::kLong).contiguous();
        return {t.data_ptr<std::int64_t>(), t.data_ptr<std::int64_t>() + t.numel()};
    }
    [[nodiscard]] ValuePtr slice(std::int64_t index) const override {
        return std::make_shared<TorchValue>(tensor_.narrow(0, index, 1));
    }
    [[nodiscard]] const at::Tensor& tensor() const { return tensor_; }

  private:
    at::Tensor tensor_;
};

class TorchModule final : public Module {
  public:
    TorchModule(torch::jit::Module module, torch::Device device)
        : module_(std::move(module)), device_(device) {
        module_.eval();
    }
    [[nodiscard]] bool has_method(const std::string& name) const override {
        return module_.find_method(name).has_value();
    }
    [[nodiscard]] std::optional<std::int64_t> int_attribute(
        const std::string& name) const override {
        if (!module_.hasattr(name)) return std::nullopt;
        const c10::IValue value = module_.attr(name);
        if (!value.isInt()) return std::nullopt;
        return value.toInt();
    }
    [[nodiscard]] std::optional<std::string> string_attribute(
        const std::string& name) const override {
        if (!module_.hasattr(name)) return std::nullopt;
        const c10::IValue value = module_.attr(name);
        if (!value.isString()) return std::nullopt;
        return value.toStringRef();
    }
    [[nodiscard]] std::optional<std::vector<std::string>> strings_attribute(
        const std::string& name) const override {
        if (!module_.hasattr(name)) return std::nullopt;
        const c10::IValue value = module_.attr(name);
        if (!value.isList()) return std::nullopt;
        std::vector<std::string> strings;
        for (const c10::IValue& element : value.toListRef()) {
            if (!element.isString()) return std::nullopt;
            strings.push_back(element.toStringRef());
        }
        return strings;
    }
    [[nodiscard]] std::vector<std::string> devices() const override {
        std::set<std::string> seen;
        for (const at::Tensor& p : module_.parameters())
            seen.insert(p.device().str());
        for (const at::Tensor& b : module_.buffers())
            seen.insert(b.device().str());
        return {seen.begin(), seen.end()};
    }
    [[nodiscard]] Outputs run(const std::string& method,
                              const std::vector<Input>& inputs) override {
        const c10::InferenceMode inference;
        std::vector<c10::IValue> arguments;
        for (const Input& input : inputs)
            arguments.emplace_back(to_tensor(input));
        c10::IValue result;
        try {
            result = module_.get_method(method)(std::move(arguments));
        } catch (const c10::Error& error) {
            rethrow(error, method);
        }
        Outputs outputs;
        outputs.returned = result.tagKind();
        if (!result.isGenericDict()) return outputs;
        for (const auto& entry : result.toGenericDict()) {
            const std::string key =
                entry.key().isString() ? entry.key().toStringRef() : entry.key().tagKind();
            if (entry.value().isTensor()) {
                outputs.tensors[key] = std::make_shared<TorchValue>(entry.value().toTensor());
            } else {
                outputs.other_keys.push_back(key + " (" + entry.value().tagKind() + ")");
            }
        }
        return outputs;
    }

  private:
    [[nodiscard]] at::Tensor to_tensor(const Input& input) const {
        if (const auto* value = std::get_if<ValuePtr>(&input))
            return dynamic_cast<const TorchValue&>(**value).tensor();
        const HostTensor& host = std::get<HostTensor>(input);
        // The host buffer outlives the call; from_blob avoids a copy on the CPU.
        at::Tensor t = torch::from_blob(const_cast<float*>(host.values.data()), host.shape,
                                        torch::TensorOptions().dtype(at::kFloat));
        return device_.is_cpu() ? t : t.to(device_);
    }

    mutable torch::jit::Module module_;
    torch::Device device_;
};

class TorchRuntime final : public Runtime {
  public:
    [[nodiscard]] std::string description() const override {
        std::string text = "libtorch " TORCH_VERSION;
        if (torch::cuda::is_available()) {
            text += " (CUDA, " + std::to_string(torch::cuda::device_count()) + " device(s))";
        } else {
            text += " (CPU only)";
        }
        return text;
    }
    [[nodiscard]] bool cuda_available() const override { return torch::cuda::is_available(); }
    void set_threads(int threads) override { at::set_num_threads(threads); }
    [[nodiscard]] std::unique_ptr<Module> load(const std::filesystem::path& path,
                                               const std::string& device) override {
        const torch::Device target =
            device == "cuda" ? torch::Device(torch::kCUDA, 0) : torch::Device(torch::kCPU);
        try {
            return std::make_unique<TorchModule>(torch::jit::load(path.string(), target), target);
        } catch (const c10::Error& error) {
            rethrow(error, "not a TorchScript module zopp can load");
        }
    }
};

}  // namespace
}  // namespace zopp::nn

extern "C" __attribute__((visibility("default"))) zopp::nn::Runtime* zopp_nn_runtime_v1() {
    static zopp::nn::TorchRuntime runtime;
    return &runtime;
}
