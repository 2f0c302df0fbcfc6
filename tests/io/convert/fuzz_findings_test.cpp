// SPDX-License-Identifier: MIT
// Regression tests for what the fuzz harnesses of the dataset converters found (fuzz/,
// docs/reliability.md "Findings"): each builds the smallest input of that converter, breaks the
// one thing the finding was about, and requires one InputError naming the file, where before the
// reader crashed, overflowed or allocated without limit. A valid control input converts, so the
// error is about the broken field and not the fixture.
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/temp_dir.hpp"
#include "zopp/io/atomic_file.hpp"
#include "zopp/io/av2/av2_convert.hpp"
#include "zopp/io/error.hpp"

namespace zopp {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// The smallest Argoverse 2 log convert_av2 takes: one sweep (one point of each LiDAR), the two
// LiDARs' extrinsics, one ego pose at the sweep's time, one cuboid.
constexpr std::int64_t kSweepNs = 315966265259836000;

void write_av2_log(const fs::path& log, const std::string& pose_timestamp) {
    const fs::path derived = log / "derived";
    std::vector<std::uint8_t> sweep;
    for (const std::uint8_t laser : {std::uint8_t{3}, std::uint8_t{40}}) {
        const float xyz[3] = {5.0F, 1.0F, 0.5F};
        std::uint8_t record[20] = {};
        std::memcpy(record, xyz, sizeof(xyz));
        record[12] = 7;      // intensity
        record[13] = laser;  // 0..31 up_lidar, 32..63 down_lidar
        sweep.insert(sweep.end(), record, record + sizeof(record));
    }
    io::write_file_atomic(derived / "sensors" / "lidar" / (std::to_string(kSweepNs) + ".bin"),
                          sweep);
    io::write_text_atomic(derived / "calibration" / "egovehicle_SE3_sensor.csv",
                          "sensor_name,qw,qx,qy,qz,tx_m,ty_m,tz_m\n"
                          "up_lidar,1,0,0,0,1.3,0,1.9\ndown_lidar,1,0,0,0,1.3,0,1.6\n");
    io::write_text_atomic(
        derived / "city_SE3_egovehicle.csv",
        "timestamp_ns,qw,qx,qy,qz,tx_m,ty_m,tz_m\n" + pose_timestamp + ",1,0,0,0,10,20,0\n");
    io::write_text_atomic(derived / "annotations.csv",
                          "timestamp_ns,track_uuid,category,length_m,width_m,height_m,qw,qx,qy,"
                          "qz,tx_m,ty_m,tz_m,num_interior_pts\n" +
                              std::to_string(kSweepNs) +
                              ",t1,REGULAR_VEHICLE,4.5,1.9,1.6,1,0,0,0,5,1,0.5,2\n");
}

std::string av2_error(const std::string& pose_timestamp) {
    test::TempDir dir;
    write_av2_log(dir / "log", pose_timestamp);
    try {
        io::av2::convert_av2(dir / "log", dir / "out");
    } catch (const io::InputError& error) {
        EXPECT_THAT(error.file().string(), HasSubstr("city_SE3_egovehicle.csv"));
        return error.what();
    }
    return "no error";
}

// A pose timestamp far from the sweep's: `llabs(pose_ns - sweep_ns)` overflowed int64 (undefined
// behaviour; UBSan aborted), and a 20-digit one saturated strtoll silently at the int64 limit.
TEST(FuzzFindings, Av2PoseTimestampsThatOverflowAreErrors) {
    EXPECT_EQ(av2_error(std::to_string(kSweepNs)), "no error");  // the control converts
    EXPECT_THAT(av2_error("-9223372036854775807"), HasSubstr("timestamp_ns must not be negative"));
    EXPECT_THAT(av2_error("-99999999999999999999"), HasSubstr("out of the int64 range"));
    EXPECT_THAT(av2_error("99999999999999999999"), HasSubstr("out of the int64 range"));
}

}  // namespace
}  // namespace zopp
