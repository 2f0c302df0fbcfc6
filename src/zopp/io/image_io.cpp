// SPDX-License-Identifier: MIT
#include "zopp/io/image_io.hpp"

#include <cstring>
#include <stdexcept>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "zopp/io/atomic_file.hpp"
#include "zopp/io/error.hpp"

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

bool is_jpeg(const std::vector<std::uint8_t>& bytes) {
    return bytes.size() >= 3 && bytes[0] == 0xFF && bytes[1] == 0xD8 && bytes[2] == 0xFF;
}

cv::Mat decode(const std::filesystem::path& path, int flags) {
    const std::vector<std::uint8_t> bytes = read_file_bytes(path);
    if (bytes.empty()) throw InputError(path, "empty image file");
    if (is_jpeg(bytes) && !jpeg_is_complete(bytes)) {
        throw InputError(path, "truncated JPEG (no end-of-image marker)");
    }
    cv::Mat image;
    try {
        image = cv::imdecode(cv::_InputArray(bytes.data(), static_cast<int>(bytes.size())), flags);
    } catch (const cv::Exception&) {
        image.release();
    }
    if (image.empty()) throw InputError(path, "cannot decode image (truncated or not a JPEG/PNG)");
    return image;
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

core::Image8 read_image8(const std::filesystem::path& path, bool grey) {
    cv::Mat decoded = decode(path, grey ? cv::IMREAD_GRAYSCALE : cv::IMREAD_COLOR);
    if (!grey) cv::cvtColor(decoded, decoded, cv::COLOR_BGR2RGB);
    core::Image8 image;
    image.width_px = decoded.cols;
    image.height_px = decoded.rows;
    image.channels = grey ? 1 : 3;
    const std::size_t row_bytes = static_cast<std::size_t>(decoded.cols * image.channels);
    image.pixels.resize(row_bytes * static_cast<std::size_t>(decoded.rows));
    for (int r = 0; r < decoded.rows; ++r) {
        std::memcpy(image.pixels.data() + static_cast<std::size_t>(r) * row_bytes, decoded.ptr(r),
                    row_bytes);
    }
    return image;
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
