// SPDX-License-Identifier: MIT
#include "zopp/io/samtrack_io.hpp"

#include <algorithm>
#include <charconv>
#include <cstring>
#include <png.h>
#include <set>

#include "zopp/io/atomic_file.hpp"
#include "zopp/io/error.hpp"
#include "zopp/io/image_io.hpp"
#include "zopp/io/json_fields.hpp"

namespace zopp::io {
namespace {

// libpng reads from memory (the file is read whole first, so a missing file is our error).
struct MemoryReader {
    const std::vector<std::uint8_t>* bytes;
    std::size_t offset = 0;
};

void read_callback(png_structp png, png_bytep out, png_size_t length) {
    auto* reader = static_cast<MemoryReader*>(png_get_io_ptr(png));
    if (reader->offset + length > reader->bytes->size()) png_error(png, "truncated PNG");
    std::memcpy(out, reader->bytes->data() + reader->offset, length);
    reader->offset += length;
}

void write_callback(png_structp png, png_bytep data, png_size_t length) {
    auto* out = static_cast<std::vector<std::uint8_t>*>(png_get_io_ptr(png));
    out->insert(out->end(), data, data + length);
}

void flush_callback(png_structp) {}

// libpng reports errors through longjmp; its message is kept here for the InputError.
void error_callback(png_structp png, png_const_charp message) {
    auto* text = static_cast<std::string*>(png_get_error_ptr(png));
    *text = message;
    png_longjmp(png, 1);
}
void warning_callback(png_structp, png_const_charp) {}

}  // namespace

std::filesystem::path samtrack_frame_path(const std::filesystem::path& dir,
                                          std::string_view camera,
                                          std::size_t frame) {
    char name[32];
    std::snprintf(name, sizeof(name), "%05zu.png", frame);
    return dir / std::string(camera) / name;
}

std::filesystem::path samtrack_objects_path(const std::filesystem::path& dir,
                                            std::string_view camera) {
    return dir / std::string(camera) / "objects.json";
}

core::Image16 read_samtrack_mask(const std::filesystem::path& path) {
    if (!std::filesystem::exists(path)) throw InputError(path, "missing SAM-Track mask");
    const std::vector<std::uint8_t> bytes = read_file_bytes(path);
    if (bytes.size() < 8 || png_sig_cmp(bytes.data(), 0, 8) != 0) {
        throw InputError(path, "not a PNG (SAM-Track writes one palette PNG per frame)");
    }
    std::string message;
    png_structp png =
        png_create_read_struct(PNG_LIBPNG_VER_STRING, &message, error_callback, warning_callback);
    png_infop info = png ? png_create_info_struct(png) : nullptr;
    if (!png || !info) {
        png_destroy_read_struct(&png, &info, nullptr);
        throw InputError(path, "cannot start the PNG decoder");
    }
    MemoryReader reader{&bytes, 0};
    core::Image16 image;
    std::string problem;
    std::vector<std::uint8_t> rows;
    std::vector<png_bytep> pointers;
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_read_struct(&png, &info, nullptr);
        throw InputError(path, "cannot decode PNG: " + message);
    }
    png_set_read_fn(png, &reader, read_callback);
    png_read_info(png, info);
    const png_uint_32 width = png_get_image_width(png, info);
    const png_uint_32 height = png_get_image_height(png, info);
    const int color_type = png_get_color_type(png, info);
    const int bit_depth = png_get_bit_depth(png, info);
    if (static_cast<std::uint64_t>(width) * height > kMaxImagePixels) {
        // libpng accepts up to 10^6 x 10^6: the header is checked before the rows are allocated.
        problem = "PNG header declares " + std::to_string(width) + "x" + std::to_string(height) +
                  " pixels, more than the " + std::to_string(kMaxImagePixels) + " zopp accepts";
    } else if ((color_type != PNG_COLOR_TYPE_PALETTE && color_type != PNG_COLOR_TYPE_GRAY) ||
               bit_depth > 8) {
        problem = "expected an 8-bit palette or grey PNG (pixel = object id), got colour type " +
                  std::to_string(color_type) + " with " + std::to_string(bit_depth) + " bits";
    } else {
        if (bit_depth < 8) png_set_packing(png);  // indices, not expanded colours
        png_read_update_info(png, info);
        rows.resize(static_cast<std::size_t>(width) * height);
        pointers.resize(height);
        for (png_uint_32 y = 0; y < height; ++y)
            pointers[y] = rows.data() + static_cast<std::size_t>(y) * width;
        png_read_image(png, pointers.data());
        png_read_end(png, nullptr);
    }
    png_destroy_read_struct(&png, &info, nullptr);
    if (!problem.empty()) throw InputError(path, problem);
    image.width_px = static_cast<int>(width);
    image.height_px = static_cast<int>(height);
    image.pixels.assign(rows.begin(), rows.end());
    return image;
}

void write_samtrack_mask(const std::filesystem::path& path, const core::Image16& ids) {
    std::vector<std::uint8_t> bytes;
    std::string message;
    png_structp png =
        png_create_write_struct(PNG_LIBPNG_VER_STRING, &message, error_callback, warning_callback);
    png_infop info = png ? png_create_info_struct(png) : nullptr;
    if (!png || !info) {
        png_destroy_write_struct(&png, &info);
        throw InputError(path, "cannot start the PNG encoder");
    }
    std::vector<std::uint8_t> rows(ids.pixels.size());
    for (std::size_t i = 0; i < rows.size(); ++i) {
        if (ids.pixels[i] > 255) {
            png_destroy_write_struct(&png, &info);
            throw InputError(
                path, "SAM-Track masks hold ids up to 255, got " + std::to_string(ids.pixels[i]));
        }
        rows[i] = static_cast<std::uint8_t>(ids.pixels[i]);
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        throw InputError(path, "cannot encode PNG: " + message);
    }
    png_set_write_fn(png, &bytes, write_callback, flush_callback);
    png_set_IHDR(png, info, static_cast<png_uint_32>(ids.width_px),
                 static_cast<png_uint_32>(ids.height_px), 8, PNG_COLOR_TYPE_PALETTE,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    // A fixed pseudo-random palette, as SAM-Track's (id 0 black).
    std::vector<png_color> palette(256);
    for (std::size_t i = 0; i < 256; ++i) {
        const auto v = static_cast<std::uint32_t>(i * 2654435761U);
        palette[i] = i == 0
                         ? png_color{0, 0, 0}
                         : png_color{static_cast<png_byte>(v >> 24), static_cast<png_byte>(v >> 16),
                                     static_cast<png_byte>(v >> 8)};
    }
    png_set_PLTE(png, info, palette.data(), 256);
    png_write_info(png, info);
    for (int y = 0; y < ids.height_px; ++y) {
        png_write_row(png, rows.data() + static_cast<std::size_t>(y) *
                                             static_cast<std::size_t>(ids.width_px));
    }
    png_write_end(png, nullptr);
    png_destroy_write_struct(&png, &info);
    std::filesystem::create_directories(path.parent_path());
    write_file_atomic(path, bytes);
}

std::vector<SamTrackObject> read_samtrack_objects(const std::filesystem::path& path) {
    if (!std::filesystem::exists(path)) {
        throw InputError(path,
                         "missing: SAM-Track stores no class per id, so zopp needs this "
                         "JSON mapping each id to its prompt ({\"1\": \"car\", ...})");
    }
    const Json document = load_json_file(path, "");
    if (!document.is_object()) throw InputError(path, "expected an object {\"id\": prompt, ...}");
    const JsonField root = root_field(path, document);
    std::vector<SamTrackObject> objects;
    std::set<std::uint16_t> seen;
    for (const auto& [key, value] : document.items()) {
        unsigned id = 0;
        const auto [end, error] = std::from_chars(key.data(), key.data() + key.size(), id);
        if (error != std::errc() || end != key.data() + key.size() || id == 0 || id > 255) {
            root[key].fail("keys are object ids 1..255");
        }
        SamTrackObject object;
        object.id = static_cast<std::uint16_t>(id);
        if (value.is_string()) {
            object.prompt = value.get<std::string>();
        } else {
            const JsonField field = root[key];
            object.prompt = field["prompt"].string();
            if (const auto score = field.optional("score")) {
                object.score = score->number();
                if (object.score < 0.0 || object.score > 1.0)
                    score->fail("expected a score in [0, 1]");
            }
            if (const auto embedding = field.optional("embedding")) {
                const std::vector<double> v = embedding->numbers(embedding->array_size());
                object.embedding.assign(v.begin(), v.end());
            }
        }
        if (!seen.insert(object.id).second) root[key].fail("id listed twice");
        objects.push_back(std::move(object));
    }
    std::sort(objects.begin(), objects.end(),
              [](const SamTrackObject& a, const SamTrackObject& b) { return a.id < b.id; });
    return objects;
}

}  // namespace zopp::io
