// SPDX-License-Identifier: MIT
// SAM-Track's objects.json (id -> prompt, or {prompt, score, embedding}).
#include "fuzz_support.hpp"
#include "zopp/io/samtrack_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace zopp;
    const std::filesystem::path file = fuzz::scratch() / "objects.json";
    fuzz::write_input(file, {data, size});
    fuzz::expect_input_error([&] { (void)io::read_samtrack_objects(file); });
    return 0;
}
