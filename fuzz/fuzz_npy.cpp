// SPDX-License-Identifier: MIT
// NumPy .npy (ZOPP_FUZZ_NPZ 0) and .npz (1) decoding, in memory and through the file readers.
// decode_* report bad bytes as std::invalid_argument (the callers add the file name); every array
// that decodes must hold exactly its shape's bytes.
#include <cstdlib>
#include <stdexcept>
#include <vector>

#include "fuzz_support.hpp"
#include "zopp/io/npy.hpp"
#include "zopp/io/npz.hpp"

namespace {

// An accepted array's shape must describe its data: the element count may not overflow (a
// wrapped product can match any data size) and each element takes at least one byte.
void check(const zopp::io::NpyArray& array) {
    std::size_t count = 1;
    for (const std::size_t dim : array.shape) {
        if (__builtin_mul_overflow(count, dim, &count)) std::abort();
    }
    if (array.data.size() < count) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace zopp;
    const std::span<const std::uint8_t> bytes(data, size);
    try {
#if ZOPP_FUZZ_NPZ
        for (const auto& [name, array] : io::decode_npz(bytes))
            check(array);
#else
        check(io::decode_npy(bytes));
        check(io::decode_npy(std::vector<std::uint8_t>(bytes.begin(), bytes.end())));
#endif
    } catch (const std::invalid_argument&) {
    }
#if ZOPP_FUZZ_NPZ
    const std::filesystem::path file = fuzz::scratch() / "arrays.npz";
    fuzz::write_input(file, bytes);
    fuzz::expect_input_error([&] { (void)io::read_npz(file); });
#endif
    return 0;
}
