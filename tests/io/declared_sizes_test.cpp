// SPDX-License-Identifier: MIT
// Declared sizes are checked before they are allocated or trusted (issue 20): a header that
// claims 2^60 of anything is one clear error, never an allocation, an overflow that wraps into a
// plausible size, or a loop over nothing. One test per finding of the review and the fuzzing
// (docs/reliability.md lists which found what); each builds the hostile bytes here.
#include <cstdint>
#include <cstring>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <zlib.h>

#include "support/temp_dir.hpp"
#include "zopp/io/atomic_file.hpp"
#include "zopp/io/error.hpp"
#include "zopp/io/image_io.hpp"
#include "zopp/io/npy.hpp"
#include "zopp/io/npz.hpp"
#include "zopp/io/pointcloud/pcd.hpp"
#include "zopp/io/pointcloud/ply.hpp"
#include "zopp/io/samtrack_io.hpp"
#include "zopp/io/waymo/crc32c.hpp"
#include "zopp/io/waymo/tfrecord.hpp"

namespace zopp {
namespace {

using ::testing::HasSubstr;
using Bytes = std::vector<std::uint8_t>;

std::string error_of(const std::function<void()>& body) {
    try {
        body();
    } catch (const std::exception& error) {
        return error.what();
    }
    return "no error";
}

Bytes text_bytes(const std::string& text) {
    return Bytes(text.begin(), text.end());
}

TEST(DeclaredSizes, PcdPointCountThatWrapsTheRecordSize) {
    // 2^60 points of 16 bytes is 2^64: wrapped to 0, it used to match an empty data block and
    // read past the file.
    test::TempDir dir;
    io::write_text_atomic(dir / "a.pcd",
                          "FIELDS x y z i\nSIZE 4 4 4 4\nTYPE F F F F\nWIDTH 1152921504606846976\n"
                          "HEIGHT 1\nDATA binary\n");
    EXPECT_THAT(error_of([&] { (void)io::pointcloud::read_pcd(dir / "a.pcd"); }),
                HasSubstr("POINTS x the point record overflows"));
}

TEST(DeclaredSizes, PcdWidthTimesHeightThatWraps) {
    test::TempDir dir;
    io::write_text_atomic(dir / "a.pcd",
                          "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 4294967296\n"
                          "HEIGHT 4294967296\nPOINTS 0\nDATA ascii\n");
    EXPECT_THAT(error_of([&] { (void)io::pointcloud::read_pcd(dir / "a.pcd"); }),
                HasSubstr("WIDTH x HEIGHT overflows"));
}

TEST(DeclaredSizes, PcdHugeAsciiPointCountIsTruncationNotAnAllocation) {
    // 10^12 points reserved up front was 16 TB; now the data ends at point 1 of them.
    test::TempDir dir;
    io::write_text_atomic(dir / "a.pcd",
                          "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1000000000000\n"
                          "POINTS 1000000000000\nDATA ascii\n1 2 3\n");
    EXPECT_THAT(error_of([&] { (void)io::pointcloud::read_pcd(dir / "a.pcd"); }),
                HasSubstr("truncated: the data ends at point 1 of 1000000000000"));
}

TEST(DeclaredSizes, LzfOutputBeyondWhatTheInputCanHold) {
    const Bytes input = {0, 7};  // one literal byte
    EXPECT_THAT(error_of([&] {
                    (void)io::pointcloud::lzf_decompress("x.pcd", input.data(), input.size(),
                                                         std::size_t{1} << 32);
                }),
                HasSubstr("cannot decode to the 4294967296"));
}

TEST(DeclaredSizes, PlyVertexCountBeyondTheFile) {
    test::TempDir dir;
    io::write_text_atomic(
        dir / "a.ply",
        "ply\nformat binary_little_endian 1.0\nelement vertex 1152921504606846976\n"
        "property float x\nproperty float y\nproperty float z\nend_header\n");
    EXPECT_THAT(error_of([&] { (void)io::pointcloud::read_ply(dir / "a.ply"); }),
                HasSubstr("truncated"));
}

TEST(DeclaredSizes, PlyEmptyElementWithAHugeCountEnds) {
    // An element without properties and 2^60 rows: no data, and no 2^60-step loop.
    test::TempDir dir;
    io::write_text_atomic(dir / "a.ply",
                          "ply\nformat ascii 1.0\nelement nothing 1152921504606846976\n"
                          "element vertex 1\nproperty float x\nproperty float y\n"
                          "property float z\nend_header\n1 2 3\n");
    EXPECT_EQ(io::pointcloud::read_ply(dir / "a.ply").cloud.size(), 1U);
}

TEST(DeclaredSizes, PlyListLongerThanTheData) {
    // A float list count of 1e300 does not fit a size_t (undefined behaviour before the check).
    test::TempDir dir;
    io::write_text_atomic(dir / "a.ply",
                          "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
                          "property float y\nproperty float z\nproperty list float uchar l\n"
                          "end_header\n1 2 3 1e300 4\n");
    EXPECT_THAT(error_of([&] { (void)io::pointcloud::read_ply(dir / "a.ply"); }),
                HasSubstr("runs past the data"));
}

TEST(DeclaredSizes, NpyShapeWhoseElementCountWraps) {
    // (2^62, 4) float32: 2^66 bytes wraps to 0 and matched an empty data block.
    const std::string header =
        "{'descr': '<f4', 'fortran_order': False, 'shape': (4611686018427387904, 4), }";
    std::string bytes = std::string("\x93NUMPY\x01\x00", 8);
    bytes += static_cast<char>(header.size());
    bytes += '\0';
    bytes += header;
    EXPECT_THAT(error_of([&] { (void)io::decode_npy(text_bytes(bytes)); }),
                HasSubstr("is too large"));
}

TEST(DeclaredSizes, NpyUnicodeItemsAreFourBytesEach) {
    // "<U2" holds 2 characters of 4 bytes: 8 bytes an element, as numpy stores them.
    const std::string header = "{'descr': '<U2', 'fortran_order': False, 'shape': (3,), }";
    std::string bytes = std::string("\x93NUMPY\x01\x00", 8);
    bytes += static_cast<char>(header.size());
    bytes += '\0';
    bytes += header + std::string(24, 'a');
    EXPECT_EQ(io::decode_npy(text_bytes(bytes)).data.size(), 24U);
}

TEST(DeclaredSizes, NpzMemberDeclaringFourGigabytes) {
    // A deflated member whose header says 4 GB: refused before the buffer is allocated.
    const std::vector<std::uint8_t> small = {1, 2, 3};
    Bytes zip = io::encode_npz({{"a", io::NpyArray::from<std::uint8_t>({3}, small)}}, 6);
    // Patch the central directory's uncompressed size (offset 24 in the central header).
    const std::size_t central = [&] {
        for (std::size_t i = 0; i + 4 <= zip.size(); ++i)
            if (zip[i] == 0x50 && zip[i + 1] == 0x4b && zip[i + 2] == 1 && zip[i + 3] == 2)
                return i;
        return std::size_t{0};
    }();
    ASSERT_GT(central, 0U);
    const std::uint32_t huge = 0xFFFFFFF0U;
    std::memcpy(zip.data() + central + 24, &huge, 4);
    EXPECT_THAT(error_of([&] { (void)io::decode_npz(zip); }),
                HasSubstr("a member declares 4294967280 bytes"));
}

// Sets a PNG's IHDR width and height (big-endian) and its chunk CRC, so that only the declared
// size is hostile: the decoder would believe it.
void set_png_size(Bytes& png, std::uint32_t width, std::uint32_t height) {
    for (const auto& [at, value] :
         {std::pair<std::size_t, std::uint32_t>{16, width}, {20, height}}) {
        for (int i = 0; i < 4; ++i)
            png[at + static_cast<std::size_t>(i)] =
                static_cast<std::uint8_t>(value >> (24 - 8 * i));
    }
    const auto crc = static_cast<std::uint32_t>(crc32(0L, png.data() + 12, 17));  // "IHDR" + 13
    for (int i = 0; i < 4; ++i)
        png[29 + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(crc >> (24 - 8 * i));
}

TEST(DeclaredSizes, ImageHeaderDeclaringAGigapixel) {
    // A valid PNG whose IHDR says 100000 x 100000: refused from the header, not decoded.
    test::TempDir dir;
    const core::Image8 image{4, 4, 3, Bytes(48, 9)};
    Bytes png = io::encode_png8(image);
    set_png_size(png, 100000, 100000);
    io::write_file_atomic(dir / "a.png", png);
    EXPECT_THAT(error_of([&] { (void)io::read_image8(dir / "a.png"); }),
                HasSubstr("image header declares 100000x100000 pixels"));
    EXPECT_EQ(io::read_image_size(dir / "a.png").width_px, 100000);  // the header alone
}

TEST(DeclaredSizes, SamTrackMaskDeclaringATerapixel) {
    // libpng accepts 10^6 x 10^6; the rows (10^12 bytes) were allocated from the header.
    test::TempDir dir;
    io::write_samtrack_mask(dir / "00000.png", {4, 4, std::vector<std::uint16_t>(16, 1)});
    Bytes png = io::read_file_bytes(dir / "00000.png");
    set_png_size(png, 1000000, 1000000);
    io::write_file_atomic(dir / "00000.png", png);
    EXPECT_THAT(error_of([&] { (void)io::read_samtrack_mask(dir / "00000.png"); }),
                HasSubstr("PNG header declares 1000000x1000000 pixels"));
}

TEST(DeclaredSizes, TfRecordClaiming2Pow60BytesIsAnError) {
    Bytes file(8);
    const std::uint64_t length = std::uint64_t{1} << 60;
    std::memcpy(file.data(), &length, 8);
    const std::uint32_t crc = io::waymo::masked_crc32c({file.data(), 8});
    file.resize(12);
    std::memcpy(file.data() + 8, &crc, 4);
    file.resize(64, 0);
    test::TempDir dir;
    io::write_file_atomic(dir / "a.tfrecord", file);
    EXPECT_THAT(error_of([&] { (void)io::waymo::split_tfrecords(dir / "a.tfrecord", file); }),
                HasSubstr("the record declares 1152921504606846976 data bytes, 52 bytes are left"));
    EXPECT_THAT(error_of([&] {
                    io::waymo::TfRecordReader reader(dir / "a.tfrecord");
                    Bytes record;
                    (void)reader.next(record);
                }),
                HasSubstr("the record declares 1152921504606846976 data bytes"));
}

}  // namespace
}  // namespace zopp
