// SPDX-License-Identifier: MIT
#include "zopp/nn/models.hpp"

#include <algorithm>

namespace zopp::nn {
namespace {

// A call's failure as a ModelError: contract violations as they are; TorchScript errors with a
// hint where the module holds device-specific code (exported on a GPU).
template <typename Call>
auto guarded(const std::filesystem::path& path, const std::string& device, const Call& call) {
    try {
        return call();
    } catch (const ContractError& error) {
        throw ModelError(path, error.what());
    } catch (const std::runtime_error& error) {
        const std::string message = error.what();
        if (device == "cpu" && message.find("CUDA") != std::string::npos) {
            throw ModelError(path, "the module needs CUDA but runs on the CPU (" + message +
                                       "): export it again on a CPU, or run it with "
                                       "vision.device=cuda on a CUDA build of libtorch");
        }
        throw ModelError(path, message);
    }
}

void check_devices(const Module& module,
                   const std::filesystem::path& path,
                   const std::string& device) {
    for (const std::string& d : module.devices()) {
        if (d.rfind(device, 0) != 0) {
            throw ModelError(path,
                             "the module holds tensors on " + d + " after loading for " + device);
        }
    }
}

}  // namespace

std::unique_ptr<Module> load_module(Runtime& runtime,
                                    const std::filesystem::path& path,
                                    const std::string& device) {
    if (device != "cpu" && device != "cuda") {
        throw ModelError(path, "vision.device: unknown device '" + device + "' (cpu, cuda)");
    }
    if (device == "cuda" && !runtime.cuda_available()) {
        throw ModelError(path, "vision.device=cuda, but " + runtime.description() +
                                   " has no usable CUDA device: build zopp against a CUDA "
                                   "libtorch (Torch_DIR=...; docs/vision.md) or use "
                                   "vision.device=cpu");
    }
    if (!std::filesystem::is_regular_file(path)) throw ModelError(path, "missing model file");
    std::unique_ptr<Module> module =
        guarded(path, device, [&] { return runtime.load(path, device); });
    check_devices(*module, path, device);
    return module;
}

DetectorModel::DetectorModel(Runtime& runtime,
                             std::filesystem::path path,
                             const std::string& device)
    : path_(std::move(path)), device_(device), module_(load_module(runtime, path_, device)) {
    spec_ = guarded(path_, device_, [&] { return check_detector_module(*module_); });
}

std::vector<RawDetections> DetectorModel::detect(const HostTensor& batch) const {
    return guarded(path_, device_, [&] {
        const Outputs outputs = module_->run("forward", {batch});
        const std::int64_t b = batch.shape.at(0);
        const auto n = static_cast<std::size_t>(check_detector_outputs(outputs, b, spec_));
        const std::vector<float> boxes = outputs.tensors.at("boxes")->floats();
        const std::vector<float> scores = outputs.tensors.at("scores")->floats();
        const std::vector<std::int64_t> labels = outputs.tensors.at("labels")->ints();
        const auto label_scores_it = outputs.tensors.find("label_scores");
        const std::vector<float> label_scores =
            label_scores_it != outputs.tensors.end() ? label_scores_it->second->floats() : scores;
        std::vector<RawDetections> images(static_cast<std::size_t>(b));
        for (std::size_t i = 0; i < images.size(); ++i) {
            const auto at = [&](auto& v, std::size_t width) {
                return std::vector(v.begin() + static_cast<std::ptrdiff_t>(i * n * width),
                                   v.begin() + static_cast<std::ptrdiff_t>((i + 1) * n * width));
            };
            images[i] = {at(boxes, 4), at(scores, 1), at(label_scores, 1), at(labels, 1)};
        }
        return images;
    });
}

SegmenterModel::SegmenterModel(Runtime& runtime,
                               std::filesystem::path path,
                               const std::string& device)
    : path_(std::move(path)), device_(device), module_(load_module(runtime, path_, device)) {
    spec_ = guarded(path_, device_, [&] { return check_segmenter_module(*module_); });
}

std::vector<ImageEmbedding> SegmenterModel::encode(const HostTensor& batch) const {
    return guarded(path_, device_, [&] {
        const Outputs outputs = module_->run("encode", {batch});
        const std::vector<std::int64_t> shape = check_encoder_outputs(outputs, batch.shape.at(0));
        const ValuePtr all = outputs.tensors.at("embeddings");
        std::vector<ImageEmbedding> images;
        for (std::int64_t i = 0; i < shape[0]; ++i) {
            ImageEmbedding e;
            e.value = all->slice(i);
            e.shape = {shape[1], shape[2], shape[3]};
            e.host = e.value->floats();
            images.push_back(std::move(e));
        }
        return images;
    });
}

DecodedMasks SegmenterModel::decode(const ImageEmbedding& embedding,
                                    const std::vector<float>& boxes_xyxy,
                                    const std::vector<float>& mask_input,
                                    const std::vector<float>& has_mask) const {
    return guarded(path_, device_, [&] {
        const auto k = static_cast<std::int64_t>(boxes_xyxy.size() / 4);
        const std::int64_t m = spec_.mask_size;
        const Outputs outputs =
            module_->run("decode", {embedding.value, HostTensor{{k, 4}, boxes_xyxy},
                                    HostTensor{{k, m, m}, mask_input}, HostTensor{{k}, has_mask}});
        check_decoder_outputs(outputs, k, spec_);
        return DecodedMasks{k, outputs.tensors.at("masks")->floats(),
                            outputs.tensors.at("scores")->floats()};
    });
}

}  // namespace zopp::nn
