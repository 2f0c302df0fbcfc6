// SPDX-License-Identifier: MIT
// Argoverse 2's derived CSV tables (zopp reads no Feather: the sample's derived/ tables are what
// convert_av2 takes). The first byte picks the table the rest replaces: annotations.csv,
// city_SE3_egovehicle.csv or calibration/egovehicle_SE3_sensor.csv; the others are the real
// sample's (symlinked), and the two sweeps are thinned to every 50th point so that an input
// that parses costs milliseconds, not the labelling of 200k points.
#include <vector>

#include "fuzz_support.hpp"
#include "zopp/io/atomic_file.hpp"
#include "zopp/io/av2/av2_convert.hpp"

namespace {

constexpr std::size_t kRecordBytes = 20;

const std::filesystem::path& input() {
    static const std::filesystem::path folder = [] {
        const std::filesystem::path made = zopp::fuzz::fresh_folder("log");
        zopp::fuzz::link_tree(zopp::fuzz::shared_sample("argoverse2/sensor_val_7fab2350"), made, 4);
        for (const auto& entry :
             std::filesystem::directory_iterator(made / "derived" / "sensors" / "lidar")) {
            const std::vector<std::uint8_t> all =
                zopp::io::read_file_bytes(std::filesystem::read_symlink(entry.path()));
            std::vector<std::uint8_t> thin;
            for (std::size_t at = 0; at + kRecordBytes <= all.size(); at += 50 * kRecordBytes)
                thin.insert(thin.end(), all.begin() + static_cast<std::ptrdiff_t>(at),
                            all.begin() + static_cast<std::ptrdiff_t>(at + kRecordBytes));
            zopp::fuzz::write_input(entry.path(), thin);
        }
        return made;
    }();
    return folder;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace zopp;
    if (size == 0) return 0;
    static const char* const kTables[] = {"annotations.csv", "city_SE3_egovehicle.csv",
                                          "calibration/egovehicle_SE3_sensor.csv"};
    const std::filesystem::path derived = input() / "derived";
    const std::filesystem::path real = fuzz::shared_sample("argoverse2/sensor_val_7fab2350");
    for (const char* table : kTables) {  // restore the tables an earlier input replaced
        if (!std::filesystem::is_symlink(derived / table)) {
            std::filesystem::remove(derived / table);
            std::filesystem::create_symlink(real / "derived" / table, derived / table);
        }
    }
    fuzz::write_input(derived / kTables[data[0] % 3], {data + 1, size - 1});
    const std::filesystem::path out = fuzz::fresh_folder("out");
    fuzz::expect_input_error([&] { io::av2::convert_av2(input(), out); });
    return 0;
}
