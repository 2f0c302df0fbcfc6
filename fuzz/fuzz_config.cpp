// SPDX-License-Identifier: MIT
// Configuration: YAML/JSON config files (ZOPP_FUZZ_SET 0) laid over zopp run's defaults, and
// --set values (1: each input line is one "key=value"). The defaults are `zopp run
// --print-config` of the normal build (scripts/fuzz.sh writes them beside the corpora); a usage
// error of --set (no '=') is std::invalid_argument, as the CLI expects.
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "fuzz_support.hpp"
#include "zopp/io/atomic_file.hpp"
#include "zopp/pipeline/config.hpp"

namespace {

const zopp::pipeline::Json& defaults() {
    static const zopp::pipeline::Json tree = [] {
        const std::filesystem::path file = ZOPP_FUZZ_DATA "/run_defaults.json";
        if (!std::filesystem::exists(file)) {
            std::fprintf(stderr, "fuzz: %s is absent (scripts/fuzz.sh writes it)\n", file.c_str());
            std::exit(1);
        }
        return zopp::pipeline::load_config_file(file);
    }();
    return tree;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace zopp;
    const std::string text(reinterpret_cast<const char*>(data), size);
#if ZOPP_FUZZ_SET
    std::vector<std::string> overrides;
    std::istringstream lines(text);
    std::string line;
    while (std::getline(lines, line))
        overrides.push_back(line);
    try {
        fuzz::expect_input_error(
            [&] { (void)pipeline::resolve_config(defaults(), std::nullopt, overrides); });
    } catch (const std::invalid_argument&) {
    }
#else
    const std::filesystem::path file = fuzz::scratch() / "config.yaml";
    fuzz::write_input(file, {data, size});
    fuzz::expect_input_error([&] { (void)pipeline::resolve_config(defaults(), file, {}); });
#endif
    return 0;
}
