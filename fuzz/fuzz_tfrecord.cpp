// SPDX-License-Identifier: MIT
// TFRecord framing: split_tfrecords (a whole file in memory) and TfRecordReader (streamed), which
// must agree: the same records, or both an InputError.
#include <cstdlib>
#include <vector>

#include "fuzz_support.hpp"
#include "zopp/io/waymo/tfrecord.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace zopp;
    const std::span<const std::uint8_t> bytes(data, size);
    const std::filesystem::path file = fuzz::scratch() / "segment.tfrecord";
    fuzz::write_input(file, bytes);
    std::size_t split_count = 0;
    bool split_ok = false;
    fuzz::expect_input_error([&] {
        split_count = io::waymo::split_tfrecords(file, bytes).size();
        split_ok = true;
    });
    std::size_t streamed = 0;
    bool stream_ok = false;
    fuzz::expect_input_error([&] {
        io::waymo::TfRecordReader reader(file);
        std::vector<std::uint8_t> record;
        while (reader.next(record))
            ++streamed;
        stream_ok = true;
    });
    if (split_ok != stream_ok || (split_ok && split_count != streamed)) std::abort();
    return 0;
}
