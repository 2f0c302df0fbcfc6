// SPDX-License-Identifier: MIT
// zopp models check FILE...: loads model files through the libtorch plugin, checks each against
// its contract (docs/vision.md), times one forward pass on this machine and prints what it found.
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include <fmt/core.h>
#include <tbb/global_control.h>

#include "cli_errors.hpp"
#include "commands.hpp"
#include "zopp/nn/loader.hpp"
#include "zopp/nn/models.hpp"

namespace zopp::cli {
namespace {

struct ModelsArguments {
    std::vector<std::filesystem::path> files;
    std::string device = "cpu";
};

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start) {
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// A test image: mid grey with a saturated square in the middle (something to find).
nn::HostTensor test_image(std::int64_t size) {
    nn::HostTensor t{{1, 3, size, size},
                     std::vector<float>(static_cast<std::size_t>(3 * size * size), 0.5F)};
    for (std::int64_t y = size / 3; y < 2 * size / 3; ++y)
        for (std::int64_t x = size / 3; x < 2 * size / 3; ++x) {
            t.values[static_cast<std::size_t>(y * size + x)] = 0.9F;
            t.values[static_cast<std::size_t>(size * size + y * size + x)] = 0.1F;
            t.values[static_cast<std::size_t>(2 * size * size + y * size + x)] = 0.1F;
        }
    return t;
}

std::string check_detector(nn::Runtime& runtime,
                           const std::filesystem::path& file,
                           const std::string& device) {
    const nn::DetectorModel model(runtime, file, device);
    const nn::DetectorSpec& spec = model.spec();
    const auto start = Clock::now();
    const std::vector<nn::RawDetections> raw = model.detect(test_image(spec.input_size));
    const double ms = ms_since(start);
    std::string prompts;
    for (std::size_t i = 0; i < spec.prompts.size() && i < 6; ++i)
        prompts += (i ? ", " : "") + spec.prompts[i];
    if (spec.prompts.size() > 6) prompts += ", ...";
    std::size_t found = 0;
    for (const float s : raw[0].scores)
        found += s >= 0.25F ? 1 : 0;
    return fmt::format(
        "{} (input [1, 3, {}, {}], {} prompt(s): {}); forward {:.1f} ms: {} boxes, "
        "{} scoring >= 0.25 on the test image",
        nn::kDetectorContract, spec.input_size, spec.input_size, spec.prompts.size(), prompts, ms,
        raw[0].scores.size(), found);
}

std::string check_segmenter(nn::Runtime& runtime,
                            const std::filesystem::path& file,
                            const std::string& device) {
    const nn::SegmenterModel model(runtime, file, device);
    const nn::SegmenterSpec& spec = model.spec();
    auto start = Clock::now();
    const std::vector<nn::ImageEmbedding> embeddings = model.encode(test_image(spec.input_size));
    const double encode_ms = ms_since(start);
    const auto s = static_cast<float>(spec.input_size);
    const auto m = static_cast<std::size_t>(spec.mask_size);
    start = Clock::now();
    const nn::DecodedMasks masks = model.decode(embeddings[0], {s / 3, s / 3, 2 * s / 3, 2 * s / 3},
                                                std::vector<float>(m * m, 0.0F), {0.0F});
    const double decode_ms = ms_since(start);
    std::size_t inside = 0;
    for (const float v : masks.logits)
        inside += v > 0 ? 1 : 0;
    const std::vector<std::int64_t>& e = embeddings[0].shape;
    return fmt::format(
        "{} (input [1, 3, {}, {}], embeddings [{}, {}, {}], masks {}x{}); encode "
        "{:.1f} ms, decode one box {:.1f} ms: the test square's mask covers {:.0f}% "
        "of its box",
        nn::kSegmenterContract, spec.input_size, spec.input_size, e[0], e[1], e[2], m, m, encode_ms,
        decode_ms, 100.0 * static_cast<double>(inside) / (static_cast<double>(m * m) / 9.0));
}

int run_models_check(const ModelsArguments& args) {
    nn::Runtime* runtime = nullptr;
    try {
        runtime = &nn::torch_runtime();
    } catch (const std::runtime_error& error) {
        fmt::print(stderr, "zopp: error: {}\n", error.what());
        return kExitBadInput;
    }
    const int threads = static_cast<int>(
        tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
    runtime->set_threads(threads);
    fmt::print("{}, {} thread(s), device {}\n", runtime->description(), threads, args.device);
    int status = kExitOk;
    for (const std::filesystem::path& file : args.files) {
        try {
            const std::unique_ptr<nn::Module> module = nn::load_module(*runtime, file, args.device);
            const std::string contract = module->string_attribute("contract").value_or("");
            std::string found;
            if (contract == nn::kSegmenterContract) {
                found = check_segmenter(*runtime, file, args.device);
            } else if (contract == nn::kDetectorContract) {
                found = check_detector(*runtime, file, args.device);
            } else {
                throw nn::ModelError(file, contract.empty()
                                               ? "no 'contract' attribute: not a zopp model "
                                                 "(export it with tools/export/)"
                                               : "unknown contract \"" + contract + "\"");
            }
            fmt::print("{}: ok, {}\n", file.string(), found);
        } catch (const nn::ModelError& error) {
            fmt::print(stderr, "zopp: error: {}\n", error.what());
            status = kExitBadInput;
        }
    }
    return status;
}

}  // namespace

CommandRunner add_models_command(CLI::App& app) {
    CLI::App* command = app.add_subcommand("models", "Check model files for vision.backend=torch");
    command->require_subcommand(1);
    CLI::App* check = command->add_subcommand(
        "check", "Load model files, check their contracts and time one forward pass");
    check->footer(
        "Each FILE is a TorchScript file made by tools/export/ (docs/vision.md): a detector\n"
        "(zopp-detector/1) or a segmenter (zopp-segmenter/1). zopp loads it through the libtorch\n"
        "plugin, checks its attributes and outputs against the contract (a mismatch names the\n"
        "tensor and how it differs), times one forward pass on a test image with --threads\n"
        "threads, and prints what it found. Exit status 1 if any file fails.\n\n"
        "Example: zopp models check models/gdino_swint.pt models/mobile_sam.pt --threads 4");
    auto args = std::make_shared<ModelsArguments>();
    check->add_option("FILE", args->files, "model files")->required()->check(CLI::ExistingFile);
    check->add_option("--device", args->device, "cpu or cuda")
        ->check(CLI::IsMember({"cpu", "cuda"}));
    return [args] { return run_models_check(*args); };
}

}  // namespace zopp::cli
