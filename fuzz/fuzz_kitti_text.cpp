// SPDX-License-Identifier: MIT
// KITTI text (ZOPP_FUZZ_KITTI_CALIB 1: a calibration file, both layouts' keys; 0: label lines,
// the 15 object fields of each).
#include <sstream>

#include "fuzz_support.hpp"
#include "zopp/io/atomic_file.hpp"
#include "zopp/io/kitti/kitti_format.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace zopp;
    const std::filesystem::path file = fuzz::scratch() / "000000.txt";
    fuzz::write_input(file, {data, size});
#if ZOPP_FUZZ_KITTI_CALIB
    fuzz::expect_input_error([&] {
        const io::kitti::CalibFile calib(file);
        (void)io::kitti::read_camera_calibration(calib, "R0_rect", "Tr_velo_to_cam");
    });
    fuzz::expect_input_error([&] {
        const io::kitti::CalibFile calib(file);
        (void)io::kitti::read_camera_calibration(calib, "R_rect", "Tr_velo_cam");
        (void)calib.rigid("Tr_imu_velo");
    });
#else
    fuzz::expect_input_error([&] {
        std::istringstream text(io::read_file_text(file));
        std::string line;
        std::size_t number = 0;
        while (std::getline(text, line)) {
            std::istringstream fields(line);
            (void)io::kitti::read_object_fields(fields, file, ++number, core::SE3());
        }
    });
#endif
    return 0;
}
