// SPDX-License-Identifier: MIT
// fuzz_seeds OUT: writes a seed corpus per harness into OUT/<harness>/ from zopp's own writers
// (the test sequence, npy/npz, images and masks, TFRecord framing, synthetic Waymo frames) and
// hand-written minimal files of the other tools' formats (PCD, PLY, KITTI, rig). scripts/fuzz.sh
// adds the real samples of ../shared/data beside these.
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#if ZOPP_FUZZ_SEEDS_B
#include "support/test_sequence.hpp"
#include "waymo_test_util.hpp"
#include "zopp/io/mask_tracks_io.hpp"
#include "zopp/io/sequence_io.hpp"
#endif
#include "zopp/io/atomic_file.hpp"
#include "zopp/io/image_io.hpp"
#include "zopp/io/npz.hpp"
#include "zopp/io/samtrack_io.hpp"
#include "zopp/io/waymo/tfrecord.hpp"

namespace {

using zopp::io::read_file_bytes;
using Bytes = std::vector<std::uint8_t>;
#if ZOPP_FUZZ_SEEDS_B
namespace wire = zopp::waymo_wire;
#endif

std::filesystem::path g_out;

void seed(const std::string& harness, const std::string& name, const Bytes& bytes) {
    zopp::io::write_file_atomic(g_out / harness / name, bytes);
}
void seed(const std::string& harness, const std::string& name, const std::string& text) {
    seed(harness, name, Bytes(text.begin(), text.end()));
}
Bytes prefixed(std::uint8_t first, Bytes rest) {
    rest.insert(rest.begin(), first);
    return rest;
}
template <typename T>
void append(Bytes& out, T value) {
    const auto* raw = reinterpret_cast<const std::uint8_t*>(&value);
    out.insert(out.end(), raw, raw + sizeof(T));
}

#if ZOPP_FUZZ_SEEDS_B
// A frame with a TOP laser (4x4 range image, per-pixel poses), a labelled box and a pose.
wire::Frame small_frame(std::int64_t micros) {
    wire::Frame frame;
    frame.mutable_context()->set_name("seed_segment");
    frame.set_timestamp_micros(micros);
    const double identity[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    zopp::test::set_matrix(frame.mutable_pose(), identity);
    zopp::test::add_laser_calibration(frame.mutable_context(), 1, 0.0, 1.0, 0.0, 2.0,
                                      {-0.2, -0.1, 0.0, 0.1}, 0.0, 0.0);
    zopp::test::add_laser_calibration(frame.mutable_context(), 2, 0.0, 3.0, 0.0, 0.5, {}, -0.3,
                                      0.3);
    wire::Laser* top = frame.add_lasers();
    top->set_laser(1);
    std::vector<float> ri(4 * 4 * 4, -1.0F);
    ri[0] = 10.0F;
    ri[1] = 0.5F;
    ri[20] = 5.0F;
    top->mutable_ri_return1()->set_range_image_compressed(
        zopp::test::compressed_tensor(4, 4, 4, ri));
    top->mutable_ri_return1()->set_range_image_pose_compressed(
        zopp::test::compressed_tensor(4, 4, 6, std::vector<float>(96, 0.0F)));
    wire::Label* label = frame.add_laser_labels();
    label->set_id("car-1");
    label->set_type(1);
    wire::Box* box = label->mutable_box();
    box->set_center_x(10);
    box->set_center_y(2);
    box->set_center_z(1);
    box->set_length(4.5);
    box->set_width(1.9);
    box->set_height(1.6);
    box->set_heading(0.3);
    return frame;
}

Bytes serialised(const wire::Frame& frame) {
    const std::string bytes = frame.SerializeAsString();
    return Bytes(bytes.begin(), bytes.end());
}

void waymo_seeds() {
    const Bytes a = serialised(small_frame(1'000'000));
    const Bytes b = serialised(small_frame(1'100'000));
    seed("fuzz_waymo_frame", "small_frame", a);
    Bytes records;
    zopp::io::waymo::append_tfrecord(records, a);
    zopp::io::waymo::append_tfrecord(records, b);
    seed("fuzz_tfrecord", "two_frames", records);
    Bytes empty_record;
    zopp::io::waymo::append_tfrecord(empty_record, {});
    seed("fuzz_tfrecord", "empty_record", empty_record);
}
#endif

// LZF with literal runs only (control byte n - 1, then n <= 32 bytes): a valid stream.
Bytes lzf_literals(const Bytes& data) {
    Bytes out;
    for (std::size_t at = 0; at < data.size(); at += 32) {
        const std::size_t n = std::min<std::size_t>(32, data.size() - at);
        out.push_back(static_cast<std::uint8_t>(n - 1));
        out.insert(out.end(), data.begin() + static_cast<std::ptrdiff_t>(at),
                   data.begin() + static_cast<std::ptrdiff_t>(at + n));
    }
    return out;
}

void point_file_seeds() {
    const std::string header =
        "VERSION 0.7\nFIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\n"
        "WIDTH 3\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\n";
    seed("fuzz_pcd", "ascii.pcd", header + "DATA ascii\n1 2 3 4\nnan nan nan 0\n5 6 7 8\n");
    const float xyzi[3][4] = {{1, 2, 3, 4}, {5, 6, 7, 8}, {-1, -2, -3, 0.5F}};
    Bytes binary(header.begin(), header.end());
    const std::string data_binary = "DATA binary\n";
    binary.insert(binary.end(), data_binary.begin(), data_binary.end());
    Bytes by_field;
    for (const auto& point : xyzi)
        for (const float v : point)
            append(binary, v);
    for (int field = 0; field < 4; ++field)
        for (const auto& point : xyzi)
            append(by_field, point[field]);
    seed("fuzz_pcd", "binary.pcd", binary);
    Bytes compressed(header.begin(), header.end());
    const std::string data_compressed = "DATA binary_compressed\n";
    compressed.insert(compressed.end(), data_compressed.begin(), data_compressed.end());
    const Bytes lzf = lzf_literals(by_field);
    append(compressed, static_cast<std::uint32_t>(lzf.size()));
    append(compressed, static_cast<std::uint32_t>(by_field.size()));
    compressed.insert(compressed.end(), lzf.begin(), lzf.end());
    seed("fuzz_pcd", "binary_compressed.pcd", compressed);

    const std::string ply_header =
        "element vertex 2\nproperty float x\nproperty float y\nproperty float z\n"
        "property uchar intensity\nelement face 0\nproperty list uchar int vertex_indices\n"
        "end_header\n";
    seed("fuzz_ply", "ascii.ply",
         "ply\nformat ascii 1.0\ncomment seed\n" + ply_header + "1 2 3 40\n4 5 6 50\n");
    for (const char* format : {"binary_little_endian", "binary_big_endian"}) {
        const std::string text = "ply\nformat " + std::string(format) + " 1.0\n" + ply_header;
        Bytes ply(text.begin(), text.end());
        for (int i = 0; i < 2; ++i) {
            for (int k = 0; k < 3; ++k) {
                float v = static_cast<float>(i * 3 + k + 1);
                Bytes raw;
                append(raw, v);
                if (format[7] == 'b') std::reverse(raw.begin(), raw.end());
                ply.insert(ply.end(), raw.begin(), raw.end());
            }
            ply.push_back(static_cast<std::uint8_t>(40 + i));
        }
        seed("fuzz_ply", std::string(format) + ".ply", ply);
    }
    Bytes bin;
    for (const auto& point : xyzi)
        for (const float v : point)
            append(bin, v);
    seed("fuzz_kitti_bin", "three_points.bin", bin);
}

void kitti_seeds() {
    const std::string p = " 721.5 0 609.6 44.9 0 721.5 172.9 0.2 0 0 1 0.003\n";
    seed("fuzz_kitti_calib", "object.txt",
         "P0:" + p + "P1:" + p + "P2:" + p + "P3:" + p +
             "R0_rect: 0.9999 0.0098 -0.0074 -0.0099 0.9999 -0.0043 0.0074 0.0044 1\n"
             "Tr_velo_to_cam: 0.0075 -0.9999 -0.0006 -0.0040 0.0148 0.0007 -0.9999 -0.0763 "
             "0.9999 0.0075 0.0148 -0.2718\n"
             "Tr_imu_to_velo: 1 0 0 -0.81 0 1 0 0.32 0 0 1 -0.80\n");
    seed("fuzz_kitti_calib", "tracking.txt",
         "P0" + p + "P2" + p +
             "R_rect 0.9999 0.0098 -0.0074 -0.0099 0.9999 -0.0043 0.0074 0.0044 1\n"
             "Tr_velo_cam 0.0075 -0.9999 -0.0006 -0.0040 0.0148 0.0007 -0.9999 -0.0763 "
             "0.9999 0.0075 0.0148 -0.2718\n"
             "Tr_imu_velo 1 0 0 -0.81 0 1 0 0.32 0 0 1 -0.80\n");
    seed("fuzz_kitti_label", "000000.txt",
         "Car 0.00 0 -1.58 587.01 173.33 614.12 200.12 1.65 1.67 3.64 -0.65 1.71 46.70 -1.59\n"
         "Pedestrian 0.00 1 0.21 423.17 173.67 433.17 224.03 1.60 0.48 0.83 -4.14 1.57 28.98 "
         "0.07\nDontCare -1 -1 -10 503.89 169.71 590.61 190.13 -1 -1 -1 -1000 -1000 -1000 -10\n");
}

void array_seeds() {
    const std::vector<float> values = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};
    const auto f4 = zopp::io::NpyArray::from<float>({3, 4}, values);
    const std::vector<std::uint8_t> small = {1, 2, 3};
    const auto u1 = zopp::io::NpyArray::from<std::uint8_t>({3}, small);
    seed("fuzz_npy", "f4_3x4.npy", zopp::io::encode_npy(f4));
    seed("fuzz_npy", "u1_3.npy", zopp::io::encode_npy(u1));
    const zopp::io::NpzEntries entries = {{"semantics", u1}, {"points", f4}};
    seed("fuzz_npz", "deflated.npz", zopp::io::encode_npz(entries, 6));
    seed("fuzz_npz", "stored.npz", zopp::io::encode_npz(entries, 0));
}

void image_seeds() {
    const std::filesystem::path folder = g_out / "tmp-images";
    // A gradient camera image as PNG and JPEG, a 16-bit mask, a SAM-Track palette mask.
    zopp::core::Image8 image{16, 12, 3, {}};
    for (int v = 0; v < 12; ++v)
        for (int u = 0; u < 16; ++u)
            image.pixels.insert(image.pixels.end(), {static_cast<std::uint8_t>(u * 16),
                                                     static_cast<std::uint8_t>(v * 20), 90});
    seed("fuzz_image", "camera.png", prefixed(0, zopp::io::encode_png8(image)));
    zopp::io::write_image8(folder / "camera.jpg", image, 90);
    seed("fuzz_image", "camera.jpg", prefixed(1, read_file_bytes(folder / "camera.jpg")));
    zopp::core::Image16 ids{8, 6, std::vector<std::uint16_t>(48, 0)};
    ids.pixels[9] = 3;
    ids.pixels[10] = 300;
    zopp::io::write_png16(folder / "mask16.png", ids);
    seed("fuzz_image", "mask16.png", prefixed(0, read_file_bytes(folder / "mask16.png")));
    ids.pixels[10] = 7;
    zopp::io::write_samtrack_mask(folder / "00000.png", ids);
    seed("fuzz_samtrack_png", "00000.png", read_file_bytes(folder / "00000.png"));
    seed("fuzz_samtrack_objects", "objects.json",
         R"({"1": "car", "3": {"prompt": "the red truck", "score": 0.9, "embedding": [0.1, 0.2]},
 "7": {"prompt": "person"}})");
    Bytes records;
    zopp::io::waymo::append_tfrecord(records, Bytes(40, 7));
    zopp::io::waymo::append_tfrecord(records, {});
    seed("fuzz_tfrecord", "two_records", records);
    std::filesystem::remove_all(folder);
}

#if ZOPP_FUZZ_SEEDS_B
void sequence_seeds() {
    const std::filesystem::path folder = g_out / "tmp-sequence";
    zopp::test::write_test_sequence(folder, 3);
    zopp::test::write_test_ground_truth(folder, 3);
    const zopp::core::SequenceInfo info = zopp::test::test_sequence_info(3);
    seed("fuzz_sequence_json", "sequence.json", read_file_bytes(folder / "sequence.json"));
    seed("fuzz_poses_json", "poses.json", read_file_bytes(folder / "poses.json"));
    seed("fuzz_boxes_json", "boxes.json", read_file_bytes(folder / "gt" / "boxes.json"));
    zopp::core::MaskTrackTable table;
    table.cameras.resize(info.cameras.size());
    table.cameras[0].push_back({1, zopp::core::ClassId::kCar, "car", 0.9, 7, {0.5F, -0.5F}});
    table.cameras[0].push_back({4, zopp::core::ClassId::kPedestrian, "person", 0.6, 0, {}});
    zopp::io::write_mask_tracks(folder / "tracks.json", info, table);
    seed("fuzz_tracks_json", "tracks.json", read_file_bytes(folder / "tracks.json"));
    std::filesystem::remove_all(folder);
}
#endif

void rig_seeds() {
    seed("fuzz_rig_json", "rig.json", R"({"format": "zopp-rig/1", "name": "van",
 "frame_rate_hz": 10,
 "lidars": [{"name": "top", "T_vehicle_lidar": [[1,0,0,0],[0,1,0,0],[0,0,1,1.8],[0,0,0,1]]}],
 "cameras": [{"name": "cam", "width": 8, "height": 6, "K": [5, 5, 4, 3],
   "distortion": {"model": "radtan", "coefficients": [-0.1, 0.01, 0, 0, 0]},
   "T_vehicle_camera": [[0,0,1,2],[-1,0,0,0],[0,-1,0,1.5],[0,0,0,1]]}]})");
    seed("fuzz_poses_csv", "poses.csv",
         "frame,timestamp_s,x,y,z,qw,qx,qy,qz\nb,100.1,10,20,0.5,0.7071068,0,0,0.7071068\n"
         "a,100.0,0,0,0,1,0,0,0\n");
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: fuzz_seeds OUT\n");
        return 2;
    }
    g_out = argv[1];
    point_file_seeds();
    kitti_seeds();
    array_seeds();
    image_seeds();
    rig_seeds();
#if ZOPP_FUZZ_SEEDS_B
    waymo_seeds();
    sequence_seeds();
#endif
    return 0;
}
