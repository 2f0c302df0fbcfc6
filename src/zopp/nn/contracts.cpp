// SPDX-License-Identifier: MIT
#include "zopp/nn/contracts.hpp"

#include <algorithm>
#include <cmath>

namespace zopp::nn {
namespace {

std::string join_keys(const Outputs& outputs) {
    std::string keys;
    for (const auto& [key, value] : outputs.tensors)
        keys += (keys.empty() ? "" : ", ") + key;
    for (const std::string& key : outputs.other_keys)
        keys += (keys.empty() ? "" : ", ") + key;
    return keys.empty() ? "nothing" : keys;
}

std::string describe_spec(const TensorSpec& spec) {
    std::string text = spec.dtype + " [";
    for (std::size_t i = 0; i < spec.dims.size(); ++i) {
        text += i ? ", " : "";
        const std::string& name = spec.dim_names[i];
        if (spec.dims[i] < 0) {
            text += name;
        } else if (name.empty() || name == std::to_string(spec.dims[i])) {
            text += std::to_string(spec.dims[i]);
        } else {
            text += name + "=" + std::to_string(spec.dims[i]);
        }
    }
    return text + "]";
}

std::int64_t need_int(const Module& module, const std::string& kind, const std::string& name) {
    const std::optional<std::int64_t> value = module.int_attribute(name);
    if (!value) throw ContractError(kind + ": missing the int attribute '" + name + "'");
    if (*value <= 0 || *value > 8192) {
        throw ContractError(kind + ": attribute '" + name + "' = " + std::to_string(*value) +
                            " is not a size in 1..8192");
    }
    return *value;
}

void need_contract(const Module& module, const std::string& kind, const std::string& contract) {
    const std::optional<std::string> value = module.string_attribute("contract");
    if (!value) {
        throw ContractError(kind + ": missing the str attribute 'contract' (\"" + contract +
                            "\"); export the model with tools/export/");
    }
    if (*value != contract) {
        throw ContractError(kind + ": the module's contract is \"" + *value + "\", expected \"" +
                            contract + "\"");
    }
}

void need_method(const Module& module, const std::string& kind, const std::string& method) {
    if (!module.has_method(method))
        throw ContractError(kind + ": the module has no method '" + method + "'");
}

}  // namespace

std::string describe(const TensorInfo& info) {
    std::string text = info.dtype + " [";
    for (std::size_t i = 0; i < info.shape.size(); ++i)
        text += (i ? ", " : "") + std::to_string(info.shape[i]);
    return text + "]";
}

DetectorSpec check_detector_module(const Module& module) {
    need_contract(module, "detector", kDetectorContract);
    need_method(module, "detector", "forward");
    DetectorSpec spec;
    spec.input_size = need_int(module, "detector", "input_size");
    const auto prompts = module.strings_attribute("prompts");
    if (!prompts) throw ContractError("detector: missing the List[str] attribute 'prompts'");
    if (prompts->empty()) throw ContractError("detector: attribute 'prompts' is empty");
    spec.prompts = *prompts;
    return spec;
}

SegmenterSpec check_segmenter_module(const Module& module) {
    need_contract(module, "segmenter", kSegmenterContract);
    need_method(module, "segmenter", "encode");
    need_method(module, "segmenter", "decode");
    SegmenterSpec spec;
    spec.input_size = need_int(module, "segmenter", "input_size");
    spec.mask_size = need_int(module, "segmenter", "mask_size");
    return spec;
}

ValuePtr expect_output(const Outputs& outputs, const std::string& method, const TensorSpec& spec) {
    if (outputs.returned != "GenericDict" && outputs.returned != "Dict") {
        throw ContractError(method + " returned a " + outputs.returned +
                            ", expected Dict[str, Tensor] (docs/vision.md)");
    }
    const auto it = outputs.tensors.find(spec.name);
    if (it == outputs.tensors.end()) {
        throw ContractError(method + ": missing output '" + spec.name + "' (" +
                            describe_spec(spec) + "); it returned " + join_keys(outputs));
    }
    const TensorInfo info = it->second->info();
    bool ok = info.dtype == spec.dtype && info.shape.size() == spec.dims.size();
    for (std::size_t i = 0; ok && i < spec.dims.size(); ++i)
        ok = spec.dims[i] < 0 || spec.dims[i] == info.shape[i];
    if (!ok) {
        std::string how;
        if (info.shape.size() != spec.dims.size()) {
            how = " (rank " + std::to_string(info.shape.size()) + ", expected " +
                  std::to_string(spec.dims.size()) + ")";
        } else if (info.dtype != spec.dtype) {
            how = " (dtype " + info.dtype + ", expected " + spec.dtype + ")";
        }
        throw ContractError(method + ": output '" + spec.name + "' must be " + describe_spec(spec) +
                            ", got " + describe(info) + how);
    }
    return it->second;
}

std::int64_t check_detector_outputs(const Outputs& outputs,
                                    std::int64_t batch,
                                    const DetectorSpec& spec) {
    const std::string method = "detector forward";
    const ValuePtr boxes =
        expect_output(outputs, method, {"boxes", "float32", {batch, -1, 4}, {"B", "N", "4"}});
    const std::int64_t n = boxes->info().shape[1];
    const ValuePtr scores =
        expect_output(outputs, method, {"scores", "float32", {batch, n}, {"B", "N"}});
    const ValuePtr labels =
        expect_output(outputs, method, {"labels", "int64", {batch, n}, {"B", "N"}});
    if (outputs.tensors.count("label_scores")) {
        (void)expect_output(outputs, method, {"label_scores", "float32", {batch, n}, {"B", "N"}});
    }
    for (const float s : scores->floats()) {
        if (!(s >= -1e-4F && s <= 1.0001F)) {
            throw ContractError(method + ": output 'scores' holds " + std::to_string(s) +
                                ", outside [0, 1] (probabilities, not logits)");
        }
    }
    const auto p = static_cast<std::int64_t>(spec.prompts.size());
    for (const std::int64_t label : labels->ints()) {
        if (label < -1 || label >= p) {
            throw ContractError(method + ": output 'labels' holds " + std::to_string(label) +
                                ", outside -1.." + std::to_string(p - 1) + " (the prompt index)");
        }
    }
    for (const float v : boxes->floats()) {
        if (!std::isfinite(v)) throw ContractError(method + ": output 'boxes' is not finite");
    }
    return n;
}

std::vector<std::int64_t> check_encoder_outputs(const Outputs& outputs, std::int64_t batch) {
    const ValuePtr embeddings =
        expect_output(outputs, "segmenter encode",
                      {"embeddings", "float32", {batch, -1, -1, -1}, {"B", "C", "h", "w"}});
    return embeddings->info().shape;
}

void check_decoder_outputs(const Outputs& outputs, std::int64_t k, const SegmenterSpec& spec) {
    const std::string method = "segmenter decode";
    (void)expect_output(outputs, method,
                        {"masks", "float32", {k, spec.mask_size, spec.mask_size}, {"K", "M", "M"}});
    (void)expect_output(outputs, method, {"scores", "float32", {k}, {"K"}});
}

}  // namespace zopp::nn
