// SPDX-License-Identifier: MIT
#include "zopp/io/image_io.hpp"

#include <array>
#include <cstring>
#include <fstream>
#include <istream>
#include <stdexcept>
#include <streambuf>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <zlib.h>

#include "zopp/io/atomic_file.hpp"
#include "zopp/io/error.hpp"
#include "zopp/io/jpeg_decode.hpp"

namespace zopp::io {
namespace {

// libjpeg decodes a truncated JPEG into a partly grey image with only a warning, so a JPEG must
// end with its end-of-image marker (FF D9; some encoders pad a few bytes after it).
bool jpeg_is_complete(const std::vector<std::uint8_t>& bytes) {
    const std::size_t search_from = bytes.size() > 32 ? bytes.size() - 32 : 0;
    for (std::size_t i = bytes.size(); i-- > search_from + 1;) {
        if (bytes[i - 1] == 0xFF && bytes[i] == 0xD9) return true;
    }
    return false;
}

std::uint32_t big_endian32(const std::uint8_t* p) {
    return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
           std::uint32_t{p[3]};
}

// libpng, inside OpenCV, prints its errors on stderr: a second line beside zopp's one. A PNG is
// walked chunk by chunk first (length, type, data, CRC), so that a truncated or corrupted file
// is one clear error and libpng only sees files whose chunks are whole.
void check_png_chunks(const std::filesystem::path& path, const std::vector<std::uint8_t>& bytes) {
    static constexpr std::uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
    if (bytes.size() < 8 || std::memcmp(bytes.data(), kSignature, 8) != 0) return;
    std::size_t at = 8;
    while (true) {
        if (bytes.size() - at < 12) throw InputError(path, "truncated PNG (no IEND chunk)");
        const std::uint32_t length = big_endian32(bytes.data() + at);
        if (length > bytes.size() - at - 12) {
            throw InputError(path, "truncated PNG (a chunk runs past the end of the file)");
        }
        const std::uint8_t* type = bytes.data() + at + 4;
        const auto crc = static_cast<std::uint32_t>(crc32(0L, type, length + 4U));
        if (crc != big_endian32(type + 4 + length)) {
            throw InputError(path,
                             "corrupt PNG (chunk CRC mismatch at byte " + std::to_string(at) + ")");
        }
        if (std::memcmp(type, "IEND", 4) == 0) return;
        at += 12 + length;
    }
}

bool is_jpeg(const std::vector<std::uint8_t>& bytes) {
    return bytes.size() >= 3 && bytes[0] == 0xFF && bytes[1] == 0xD8 && bytes[2] == 0xFF;
}

// The size from a PNG IHDR or a JPEG start-of-frame, reading `in` from its first byte.
ImageSize parse_image_size(const std::filesystem::path& path, std::istream& in) {
    const auto byte = [&in, &path]() {
        const int c = in.get();
        if (c == std::char_traits<char>::eof()) throw InputError(path, "truncated image header");
        return static_cast<std::uint32_t>(c);
    };
    const auto big_endian = [&byte](int bytes) {
        std::uint32_t v = 0;
        for (int i = 0; i < bytes; ++i)
            v = (v << 8) | byte();
        return v;
    };
    const std::uint32_t first = byte();
    const std::uint32_t second = byte();
    if (first == 0x89 && second == 'P') {
        // PNG: 8-byte signature, then the IHDR chunk (length, "IHDR", width, height; big-endian).
        std::array<char, 14> rest{};
        if (!in.read(rest.data(), rest.size()) ||
            std::memcmp(rest.data(), "NG\r\n\x1a\n", 6) != 0 ||
            std::memcmp(rest.data() + 10, "IHDR", 4) != 0) {
            throw InputError(path, "not a PNG file (bad signature or no IHDR chunk)");
        }
        const std::uint32_t width = big_endian(4);
        const std::uint32_t height = big_endian(4);
        if (width == 0 || height == 0 || width > 1U << 30 || height > 1U << 30) {
            throw InputError(path, "PNG header: bad size");
        }
        return {static_cast<int>(width), static_cast<int>(height)};
    }
    if (first != 0xFF || second != 0xD8) throw InputError(path, "neither a PNG nor a JPEG file");
    // JPEG: walk the marker segments up to the first start-of-frame (SOF0..SOF15 except DHT C4,
    // JPG C8 and DAC CC), whose payload is precision, height, width.
    while (true) {
        std::uint32_t marker = byte();
        if (marker != 0xFF) throw InputError(path, "JPEG header: expected a marker");
        while (marker == 0xFF)
            marker = byte();  // fill bytes
        if (marker == 0xD8 || marker == 0x01 || (marker >= 0xD0 && marker <= 0xD7)) continue;
        if (marker == 0xD9 || marker == 0xDA) {
            throw InputError(path, "JPEG header: no start-of-frame before the image data");
        }
        const std::uint32_t length = big_endian(2);
        if (length < 2) throw InputError(path, "JPEG header: bad segment length");
        if (marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 &&
            marker != 0xCC) {
            byte();  // sample precision
            const std::uint32_t height = big_endian(2);
            const std::uint32_t width = big_endian(2);
            if (width == 0 || height == 0) throw InputError(path, "JPEG header: bad size");
            return {static_cast<int>(width), static_cast<int>(height)};
        }
        in.seekg(static_cast<std::streamoff>(length - 2), std::ios::cur);
        if (!in) throw InputError(path, "truncated JPEG header");
    }
}

// A read-only std::streambuf over bytes in memory (the header parse of a file already read).
class MemoryBuffer : public std::streambuf {
  public:
    explicit MemoryBuffer(std::span<const std::uint8_t> bytes) {
        // NOLINTNEXTLINE: std::streambuf takes char*, and only reads through it here.
        char* begin = const_cast<char*>(reinterpret_cast<const char*>(bytes.data()));
        setg(begin, begin, begin + bytes.size());
    }
};

void check_declared_size(const std::filesystem::path& path,
                         const std::vector<std::uint8_t>& bytes) {
    MemoryBuffer buffer(bytes);
    std::istream in(&buffer);
    ImageSize size;
    try {
        size = parse_image_size(path, in);
    } catch (const InputError&) {
        return;  // no readable header: the decoder's own error says what is wrong
    }
    const auto pixels =
        static_cast<std::uint64_t>(size.width_px) * static_cast<std::uint64_t>(size.height_px);
    if (pixels > kMaxImagePixels) {
        throw InputError(path, "image header declares " + std::to_string(size.width_px) + "x" +
                                   std::to_string(size.height_px) + " pixels, more than the " +
                                   std::to_string(kMaxImagePixels) + " zopp accepts");
    }
}

// An image file's bytes, checked before any decoder sees them (empty, truncated, oversized).
std::vector<std::uint8_t> checked_bytes(const std::filesystem::path& path) {
    std::vector<std::uint8_t> bytes = read_file_bytes(path);
    if (bytes.empty()) throw InputError(path, "empty image file");
    if (is_jpeg(bytes) && !jpeg_is_complete(bytes)) {
        throw InputError(path, "truncated JPEG (no end-of-image marker)");
    }
    check_png_chunks(path, bytes);
    check_declared_size(path, bytes);
    return bytes;
}

cv::Mat decode(const std::filesystem::path& path,
               const std::vector<std::uint8_t>& bytes,
               int flags) {
    cv::Mat image;
    try {
        image = cv::imdecode(cv::_InputArray(bytes.data(), static_cast<int>(bytes.size())), flags);
    } catch (const cv::Exception&) {
        image.release();
    }
    if (image.empty()) throw InputError(path, "cannot decode image (truncated or not a JPEG/PNG)");
    return image;
}

cv::Mat decode(const std::filesystem::path& path, int flags) {
    return decode(path, checked_bytes(path), flags);
}

void write_encoded(const std::filesystem::path& path,
                   const cv::Mat& image,
                   const std::vector<int>& params) {
    std::string extension = path.extension().string();
    std::vector<std::uint8_t> bytes;
    if (!cv::imencode(extension, image, bytes, params)) {
        throw std::runtime_error(path.string() + ": cannot encode image as " + extension);
    }
    write_file_atomic(path, bytes);
}

cv::Mat to_bgr_mat(const core::Image8& image) {
    if (image.channels != 1 && image.channels != 3) {
        throw std::invalid_argument("Image8 must have 1 or 3 channels");
    }
    if (image.pixels.size() != static_cast<std::size_t>(image.width_px) *
                                   static_cast<std::size_t>(image.height_px) *
                                   static_cast<std::size_t>(image.channels)) {
        throw std::invalid_argument("Image8 pixel buffer does not match its size");
    }
    const cv::Mat view(image.height_px, image.width_px, image.channels == 3 ? CV_8UC3 : CV_8UC1,
                       const_cast<std::uint8_t*>(image.pixels.data()));
    cv::Mat out;
    if (image.channels == 3) {
        cv::cvtColor(view, out, cv::COLOR_RGB2BGR);
    } else {
        out = view;
    }
    return out;
}

}  // namespace

ImageSize read_image_size(const std::filesystem::path& path) {
    (void)file_size_bytes(path);  // "file not found", as every reader says it
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path, "cannot open the image");
    return parse_image_size(path, in);
}

ImageSize read_image_size(const std::filesystem::path& path, std::span<const std::uint8_t> bytes) {
    MemoryBuffer buffer(bytes);
    std::istream in(&buffer);
    return parse_image_size(path, in);
}

core::Image8 read_image8(const std::filesystem::path& path, bool grey) {
    core::Image8 image;
    read_image8(path, image, grey);
    return image;
}

void read_image8(const std::filesystem::path& path, core::Image8& image, bool grey) {
    const std::vector<std::uint8_t> bytes = checked_bytes(path);
    // JPEGs (camera images) through libjpeg-turbo straight into image's storage; the rest, and
    // any JPEG it refuses, through OpenCV.
    if (is_jpeg(bytes) && decode_jpeg_into(bytes, grey, image)) return;
    // EXIF orientation is ignored: the calibration describes the sensor's pixel grid, and the
    // header size (read_image_size, the precheck) must be the decoded size.
    cv::Mat decoded =
        decode(path, bytes,
               (grey ? cv::IMREAD_GRAYSCALE : cv::IMREAD_COLOR) | cv::IMREAD_IGNORE_ORIENTATION);
    if (!grey) cv::cvtColor(decoded, decoded, cv::COLOR_BGR2RGB);
    image.width_px = decoded.cols;
    image.height_px = decoded.rows;
    image.channels = grey ? 1 : 3;
    const std::size_t row_bytes = static_cast<std::size_t>(decoded.cols * image.channels);
    image.pixels.resize(row_bytes * static_cast<std::size_t>(decoded.rows));
    for (int r = 0; r < decoded.rows; ++r) {
        std::memcpy(image.pixels.data() + static_cast<std::size_t>(r) * row_bytes, decoded.ptr(r),
                    row_bytes);
    }
}

void write_image8(const std::filesystem::path& path, const core::Image8& image, int jpeg_quality) {
    write_encoded(path, to_bgr_mat(image), {cv::IMWRITE_JPEG_QUALITY, jpeg_quality});
}

std::vector<std::uint8_t> encode_png8(const core::Image8& image) {
    std::vector<std::uint8_t> bytes;
    if (!cv::imencode(".png", to_bgr_mat(image), bytes)) {
        throw std::runtime_error("cannot encode image as PNG");
    }
    return bytes;
}

std::vector<std::uint8_t> encode_jpeg8(const core::Image8& image, int quality) {
    std::vector<std::uint8_t> bytes;
    if (!cv::imencode(".jpg", to_bgr_mat(image), bytes, {cv::IMWRITE_JPEG_QUALITY, quality})) {
        throw std::runtime_error("cannot encode image as JPEG");
    }
    return bytes;
}

Image16 read_png16(const std::filesystem::path& path) {
    const cv::Mat decoded = decode(path, cv::IMREAD_UNCHANGED);
    if (decoded.type() != CV_16UC1) {
        throw InputError(path, "expected a 16-bit single-channel PNG (pixel = track id)");
    }
    Image16 image;
    image.width_px = decoded.cols;
    image.height_px = decoded.rows;
    image.pixels.resize(static_cast<std::size_t>(decoded.cols) *
                        static_cast<std::size_t>(decoded.rows));
    for (int r = 0; r < decoded.rows; ++r) {
        std::memcpy(image.pixels.data() + static_cast<std::size_t>(r * decoded.cols),
                    decoded.ptr(r), static_cast<std::size_t>(decoded.cols) * 2);
    }
    return image;
}

void write_png16(const std::filesystem::path& path, const Image16& image) {
    if (image.pixels.size() !=
        static_cast<std::size_t>(image.width_px) * static_cast<std::size_t>(image.height_px)) {
        throw std::invalid_argument("Image16 pixel buffer does not match its size");
    }
    const cv::Mat view(image.height_px, image.width_px, CV_16UC1,
                       const_cast<std::uint16_t*>(image.pixels.data()));
    write_encoded(path, view, {});
}

}  // namespace zopp::io
