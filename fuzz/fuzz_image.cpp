// SPDX-License-Identifier: MIT
// Image files (ZOPP_FUZZ_SAMTRACK 0: camera images and zopp's masks through OpenCV, the first
// byte choosing .png or .jpg; 1: SAM-Track palette PNGs through libpng). The header-only size
// read must agree with the decoder wherever both succeed.
#include <cstdlib>

#include "fuzz_support.hpp"
#include "zopp/io/image_io.hpp"
#include "zopp/io/samtrack_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace zopp;
#if ZOPP_FUZZ_SAMTRACK
    const std::filesystem::path file = fuzz::scratch() / "00000.png";
    fuzz::write_input(file, {data, size});
    fuzz::expect_input_error([&] { (void)io::read_samtrack_mask(file); });
#else
    if (size == 0) return 0;
    const std::filesystem::path file =
        fuzz::scratch() / ((data[0] & 1) != 0 ? "image.jpg" : "image.png");
    fuzz::write_input(file, {data + 1, size - 1});
    io::ImageSize header;
    bool header_ok = false;
    fuzz::expect_input_error([&] {
        header = io::read_image_size(file);
        header_ok = true;
    });
    fuzz::expect_input_error([&] {
        const core::Image8 image = io::read_image8(file, (data[0] & 2) != 0);
        // A decoded image whose header size was readable must have that size.
        if (header_ok && (image.width_px != header.width_px || image.height_px != header.height_px))
            std::abort();
    });
    fuzz::expect_input_error([&] { (void)io::read_png16(file); });
#endif
    return 0;
}
