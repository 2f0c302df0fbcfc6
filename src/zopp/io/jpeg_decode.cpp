// SPDX-License-Identifier: MIT
#include "zopp/io/jpeg_decode.hpp"

#include <algorithm>
#include <array>
#include <csetjmp>
#include <cstddef>
#include <cstdio>  // jpeglib.h needs FILE and size_t declared first
#include <jpeglib.h>

namespace zopp::io {
namespace {

// libjpeg reports a fatal error by calling error_exit, which must not return: it jumps back to
// decode_jpeg_into's setjmp (no C++ frame with a destructor lies between: only libjpeg's).
struct ErrorManager {
    jpeg_error_mgr base{};
    std::jmp_buf jump{};
};

[[noreturn]] void on_error(j_common_ptr info) {
    // NOLINTNEXTLINE: libjpeg's C callback; base is ErrorManager's first member.
    std::longjmp(reinterpret_cast<ErrorManager*>(info->err)->jump, 1);
}

void on_message(j_common_ptr info, int level) {
    if (level < 0) ++info->err->num_warnings;  // counted, not printed
}

bool supported(const jpeg_decompress_struct& info) {
    return info.data_precision == 8 &&
           ((info.num_components == 1 && info.jpeg_color_space == JCS_GRAYSCALE) ||
            (info.num_components == 3 &&
             (info.jpeg_color_space == JCS_YCbCr || info.jpeg_color_space == JCS_RGB)));
}

}  // namespace

bool decode_jpeg_into(std::span<const std::uint8_t> bytes, bool grey, core::Image8& image) {
    jpeg_decompress_struct info{};
    ErrorManager errors;
    info.err = jpeg_std_error(&errors.base);
    errors.base.error_exit = on_error;
    errors.base.emit_message = on_message;
    if (setjmp(errors.jump)) {
        jpeg_destroy_decompress(&info);
        return false;
    }
    jpeg_create_decompress(&info);
    jpeg_mem_src(&info, bytes.data(), static_cast<unsigned long>(bytes.size()));
    if (jpeg_read_header(&info, TRUE) != JPEG_HEADER_OK || !supported(info)) {
        jpeg_destroy_decompress(&info);
        return false;
    }
    info.out_color_space = grey ? JCS_GRAYSCALE : JCS_EXT_RGB;
    jpeg_start_decompress(&info);
    image.width_px = static_cast<int>(info.output_width);
    image.height_px = static_cast<int>(info.output_height);
    image.channels = grey ? 1 : 3;
    const std::size_t row_bytes =
        static_cast<std::size_t>(info.output_width) * static_cast<std::size_t>(image.channels);
    image.pixels.resize(row_bytes * info.output_height);
    std::array<JSAMPROW, 16> rows{};
    while (info.output_scanline < info.output_height) {
        const JDIMENSION first = info.output_scanline;
        const JDIMENSION count = std::min<JDIMENSION>(16, info.output_height - first);
        for (JDIMENSION r = 0; r < count; ++r)
            rows[r] = image.pixels.data() + (first + r) * row_bytes;
        jpeg_read_scanlines(&info, rows.data(), count);
    }
    jpeg_finish_decompress(&info);
    jpeg_destroy_decompress(&info);
    return true;
}

}  // namespace zopp::io
