// SPDX-License-Identifier: MIT
#include "zopp/io/pointcloud/lzf.hpp"

#include <cstring>
#include <string>

#include "zopp/io/error.hpp"

namespace zopp::io::pointcloud {

std::vector<std::uint8_t> lzf_decompress(const std::filesystem::path& path,
                                         const std::uint8_t* input,
                                         std::size_t input_size,
                                         std::size_t output_size) {
    // A stream of runs, each led by a control byte c: c < 32 is a literal run of c + 1 bytes;
    // otherwise a back reference of length (c >> 5) + 2 (a length field of 7 continues in the
    // next byte) at distance ((c & 31) << 8 | next byte) + 1 behind the output so far.
    // A run makes at most 264 bytes from 3 (a long back reference): a larger declared size is
    // refused before it is allocated.
    constexpr std::size_t kMaxExpansion = 88;
    if (output_size / kMaxExpansion > input_size) {
        throw InputError(path, "binary_compressed data: " + std::to_string(input_size) +
                                   " bytes cannot decode to the " + std::to_string(output_size) +
                                   " the header says");
    }
    std::vector<std::uint8_t> out(output_size);
    std::size_t in = 0;
    std::size_t op = 0;
    const auto corrupt = [&path]() {
        return InputError(path, "binary_compressed data is corrupt (bad LZF stream)");
    };
    while (in < input_size) {
        const std::size_t control = input[in++];
        if (control < 32) {
            const std::size_t length = control + 1;
            if (input_size - in < length || output_size - op < length) throw corrupt();
            std::memcpy(out.data() + op, input + in, length);
            in += length;
            op += length;
            continue;
        }
        std::size_t length = control >> 5;
        if (length == 7) {
            if (in == input_size) throw corrupt();
            length += input[in++];
        }
        if (in == input_size) throw corrupt();
        const std::size_t distance = ((control & 31U) << 8) + input[in++] + 1;
        length += 2;
        if (distance > op || output_size - op < length) throw corrupt();
        // Byte by byte: the reference may overlap what it writes (a repeated pattern).
        for (std::size_t k = 0; k < length; ++k, ++op)
            out[op] = out[op - distance];
    }
    if (op != output_size) {
        throw InputError(path, "binary_compressed data decodes to " + std::to_string(op) +
                                   " bytes, the header says " + std::to_string(output_size));
    }
    return out;
}

}  // namespace zopp::io::pointcloud
