// SPDX-License-Identifier: MIT
// The bad-input catalogue (docs/errors.md), one test per case, on the real binary: each case
// builds a small valid input, breaks one thing, runs zopp, and checks the contract: exit status
// 1, exactly one stderr line "zopp: error: FILE: problem" (the documented line, with the test's
// folder for {D}), nothing on stdout, and no partial output (no file under the output folder,
// so no stage marked done in a run.json). A last test checks that docs/errors.md lists every
// case with its exact line, so the catalogue cannot drift from what zopp prints.
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/temp_dir.hpp"
#include "support/test_sequence.hpp"
#include "zopp/io/atomic_file.hpp"
#include "zopp/io/image_io.hpp"
#include "zopp/io/sequence_io.hpp"
#include "zopp/io/waymo/crc32c.hpp"
#include "zopp/io/waymo/tfrecord.hpp"

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;
using Bytes = std::vector<std::uint8_t>;

struct Case {
    Case(const char* name_,
         std::function<void(const fs::path&)> setup_,
         std::string arguments_,
         std::string line_,
         std::string environment_ = "",
         const char* kept_ = nullptr)
        : name(name_),
          setup(std::move(setup_)),
          arguments(std::move(arguments_)),
          line(std::move(line_)),
          environment(std::move(environment_)),
          kept(kept_) {}
    const char* name;                            ///< the test's name (BadInput/Catalogue.<name>)
    std::function<void(const fs::path&)> setup;  ///< makes the input in the test folder
    std::string arguments;                       ///< zopp's arguments ({D}: the folder)
    std::string line;  ///< the error line after "zopp: error: "; empty: the one in docs/errors.md
    std::string environment;  ///< VAR=value prefix (fault injection)
    const char* kept;         ///< a file under out/ that was there before
};

std::string expand(std::string text, const fs::path& dir) {
    for (std::size_t at = text.find("{D}"); at != std::string::npos; at = text.find("{D}"))
        text.replace(at, 3, dir.string());
    return text;
}

// ---- inputs -----------------------------------------------------------------------------

void sequence(const fs::path& dir) {
    zopp::test::write_test_sequence(dir / "seq", 3);
}

void edit_json(const fs::path& path, const std::function<void(Json&)>& edit) {
    Json document = Json::parse(zopp::io::read_file_text(path));
    edit(document);
    zopp::io::write_text_atomic(path, document.dump(1));
}

// A value JSON cannot hold (inf, NaN): written as a marker string, then replaced in the text.
void put_raw(const fs::path& path, const std::string& raw) {
    std::string text = zopp::io::read_file_text(path);
    const std::string marker = "\"@RAW@\"";
    text.replace(text.find(marker), marker.size(), raw);
    zopp::io::write_text_atomic(path, text);
}

std::function<void(const fs::path&)> sequence_json(const std::function<void(Json&)>& edit) {
    return [edit](const fs::path& dir) {
        sequence(dir);
        edit_json(dir / "seq" / "sequence.json", edit);
    };
}
std::function<void(const fs::path&)> poses_json(const std::function<void(Json&)>& edit) {
    return [edit](const fs::path& dir) {
        sequence(dir);
        edit_json(dir / "seq" / "poses.json", edit);
    };
}
std::function<void(const fs::path&)> sequence_with(
    const std::function<void(const fs::path&)>& change) {
    return [change](const fs::path& dir) {
        sequence(dir);
        change(dir / "seq");
    };
}

Bytes floats(const std::vector<float>& values) {
    const auto* raw = reinterpret_cast<const std::uint8_t*>(values.data());
    return Bytes(raw, raw + values.size() * sizeof(float));
}

void write_bytes(const fs::path& path, const Bytes& bytes) {
    zopp::io::write_file_atomic(path, bytes);
}

void truncate_by(const fs::path& path, std::size_t bytes) {
    Bytes data = zopp::io::read_file_bytes(path);
    data.resize(data.size() - bytes);
    write_bytes(path, data);
}

// The generic importer's input: rig.json (LiDAR "top", camera "cam" 8x6), poses.csv with frames
// a and b, frames/<f>/top.bin and cam.png.
const char* const kRig = R"({"format": "zopp-rig/1", "name": "van",
 "lidars": [{"name": "top", "T_vehicle_lidar": [[1,0,0,0],[0,1,0,0],[0,0,1,1.8],[0,0,0,1]]}],
 "cameras": [{"name": "cam", "width": 8, "height": 6, "K": [5, 5, 4, 3], "distortion": {"model": "none"},
   "T_vehicle_camera": [[0,0,1,2],[-1,0,0,0],[0,-1,0,1.5],[0,0,0,1]]}]})";
const char* const kPosesCsv =
    "frame,timestamp_s,x,y,z,qw,qx,qy,qz\na,100.0,0,0,0,1,0,0,0\nb,100.1,1,0,0,1,0,0,0\n";

void rig(const fs::path& dir) {
    const fs::path in = dir / "rig";
    zopp::io::write_text_atomic(in / "rig.json", kRig);
    zopp::io::write_text_atomic(in / "poses.csv", kPosesCsv);
    const zopp::core::Image8 image{8, 6, 3, Bytes(8 * 6 * 3, 90)};
    for (const char* frame : {"a", "b"}) {
        write_bytes(in / "frames" / frame / "top.bin", floats({1, 2, 3, 4, 5, 6, 7, 8}));
        zopp::io::write_image8(in / "frames" / frame / "cam.png", image);
    }
}
std::function<void(const fs::path&)> rig_with(const std::function<void(const fs::path&)>& change) {
    return [change](const fs::path& dir) {
        rig(dir);
        change(dir / "rig");
    };
}
std::function<void(const fs::path&)> rig_text(const std::string& file, const std::string& text) {
    return rig_with(
        [file, text](const fs::path& in) { zopp::io::write_text_atomic(in / file, text); });
}
std::string rig_replace(const std::string& from, const std::string& to) {
    std::string text = kRig;
    text.replace(text.find(from), from.size(), to);
    return text;
}
const std::string kPcdHeader =
    "VERSION 0.7\nFIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\n"
    "WIDTH 2\nHEIGHT 1\nPOINTS 2\n";
const std::string kPlyHeader =
    "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty float x\n"
    "property float y\nproperty float z\nend_header\n";

// A TFRecord segment: one record of payload, or a raw header claiming `length` bytes.
std::function<void(const fs::path&)> segment(const std::function<Bytes()>& make) {
    return [make](const fs::path& dir) { write_bytes(dir / "segment.tfrecord", make()); };
}
Bytes record(const Bytes& payload) {
    Bytes out;
    zopp::io::waymo::append_tfrecord(out, payload);
    return out;
}
Bytes declared_length(std::uint64_t length) {
    Bytes out(8);
    std::memcpy(out.data(), &length, 8);
    const std::uint32_t crc = zopp::io::waymo::masked_crc32c({out.data(), 8});
    out.resize(12);
    std::memcpy(out.data() + 8, &crc, 4);
    out.insert(out.end(), {1, 2, 3, 4, 5, 6, 7, 8});
    return out;
}

void config(const fs::path& dir, const std::string& text) {
    sequence(dir);
    zopp::io::write_text_atomic(dir / "config.yaml", text);
}

const std::string kRun = "run {D}/seq --out {D}/out";
const std::string kInfo = "info {D}/seq";
const std::string kGeneric = "convert --from generic {D}/rig --out {D}/out";
const std::string kWaymo = "convert --from waymo {D}/segment.tfrecord --out {D}/out";

// ---- the catalogue --------------------------------------------------------------------------

const std::vector<Case>& catalogue() {
    static const std::vector<Case> cases = {
        // sequence.json
        {"SequenceJsonMissing",
         sequence_with([](const fs::path& s) { fs::remove(s / "sequence.json"); }), kRun,
         "{D}/seq/sequence.json: file not found"},
        {"SequenceJsonTruncated",
         sequence_with([](const fs::path& s) { truncate_by(s / "sequence.json", 40); }), kRun, ""},
        {"SequenceJsonWrongFormat", sequence_json([](Json& j) { j["format"] = "zopp-sequence/9"; }),
         kRun, ""},
        {"SequenceWithZeroFrames", sequence_json([](Json& j) { j["frame_count"] = 0; }), kRun, ""},
        {"CalibrationInfinite",
         [](const fs::path& dir) {
             sequence(dir);
             edit_json(dir / "seq" / "sequence.json",
                       [](Json& j) { j["cameras"][0]["K"][0] = "@RAW@"; });
             put_raw(dir / "seq" / "sequence.json", "1e999");
         },
         kRun, ""},
        {"CalibrationNaN",
         [](const fs::path& dir) {
             sequence(dir);
             edit_json(dir / "seq" / "sequence.json",
                       [](Json& j) { j["cameras"][0]["K"][0] = "@RAW@"; });
             put_raw(dir / "seq" / "sequence.json", "NaN");
         },
         kRun, ""},
        {"NonRigidExtrinsic",
         sequence_json([](Json& j) { j["lidars"][0]["T_vehicle_lidar"][0][0] = 1.1; }), kRun, ""},
        {"DuplicateCameraNames", sequence_json([](Json& j) { j["cameras"][1]["name"] = "FRONT"; }),
         kRun, ""},
        {"CameraNameIsAPath", sequence_json([](Json& j) { j["cameras"][1]["name"] = "../evil"; }),
         kRun, ""},
        {"PrincipalPointOutsideTheImage",
         sequence_json([](Json& j) { j["cameras"][0]["K"][2] = 640.0; }), kRun, ""},
        // poses.json
        {"PosesJsonMissing", sequence_with([](const fs::path& s) { fs::remove(s / "poses.json"); }),
         kRun, "{D}/seq/poses.json: file not found"},
        {"PosesFewerThanFrames", poses_json([](Json& j) { j["frames"].erase(2); }), kRun, ""},
        {"TimestampsGoBackwards", poses_json([](Json& j) { j["frames"][2]["timestamp"] = 999.0; }),
         kRun, ""},
        {"PoseInfinite",
         [](const fs::path& dir) {
             sequence(dir);
             edit_json(dir / "seq" / "poses.json",
                       [](Json& j) { j["frames"][1]["T_world_vehicle"][0][3] = "@RAW@"; });
             put_raw(dir / "seq" / "poses.json", "-1e999");
         },
         kRun, ""},
        {"PoseNonRigid", poses_json([](Json& j) { j["frames"][1]["T_world_vehicle"][0][1] = 0.5; }),
         kRun, ""},
        // frame files (found by the precheck of zopp run, before the first stage)
        {"LidarFileMissing",
         sequence_with([](const fs::path& s) { fs::remove(zopp::io::lidar_file(s, 2, "TOP")); }),
         kRun, "{D}/seq/frames/000002/lidar_TOP.bin: file not found"},
        {"LidarFileTruncated", sequence_with([](const fs::path& s) {
             truncate_by(zopp::io::lidar_file(s, 1, "TOP"), 3);
         }),
         kRun, ""},
        {"EmptyCloud", sequence_with([](const fs::path& s) {
             write_bytes(zopp::io::lidar_file(s, 0, "TOP"), {});
         }),
         kRun, ""},
        {"PointNaN", sequence_with([](const fs::path& s) {
             write_bytes(zopp::io::lidar_file(s, 1, "TOP"), floats({1, 2, std::nanf(""), 0}));
         }),
         kInfo, ""},
        {"PointInfinite", sequence_with([](const fs::path& s) {
             write_bytes(zopp::io::lidar_file(s, 1, "TOP"),
                         floats({1, 2, 3, 0, 1, std::numeric_limits<float>::infinity(), 0, 0}));
         }),
         kInfo, ""},
        {"CameraImageMissing", sequence_with([](const fs::path& s) {
             fs::remove(zopp::io::frame_folder(s, 1) / "FRONT.png");
         }),
         kRun, ""},
        {"CameraImageWrongSize", sequence_with([](const fs::path& s) {
             zopp::io::write_image8(zopp::io::frame_folder(s, 2) / "FRONT_LEFT.png",
                                    {32, 24, 3, Bytes(32 * 24 * 3, 7)});
         }),
         kRun, ""},
        {"CameraImageNotAnImage", sequence_with([](const fs::path& s) {
             zopp::io::write_text_atomic(zopp::io::frame_folder(s, 0) / "FRONT.png", "not a png");
         }),
         kRun, ""},
        {"CameraImageTruncated", sequence_with([](const fs::path& s) {
             truncate_by(zopp::io::frame_folder(s, 0) / "FRONT.png", 20);
         }),
         kInfo, ""},
        {"CameraImageDeclaresHugeSize", sequence_with([](const fs::path& s) {
             const fs::path png = zopp::io::frame_folder(s, 0) / "FRONT.png";
             Bytes bytes = zopp::io::read_file_bytes(png);
             bytes[16] = 0x00;
             bytes[17] = 0x01;
             bytes[18] = 0x86;
             bytes[19] = 0xA0;  // 100000
             bytes[20] = 0x00;
             bytes[21] = 0x01;
             bytes[22] = 0x86;
             bytes[23] = 0xA0;
             write_bytes(png, bytes);
         }),
         kInfo, ""},
        // configuration
        {"UnknownSettingInSet", sequence, kRun + " --set lift.no_such_key=1", ""},
        {"UnknownSettingInFile",
         [](const fs::path& dir) { config(dir, "lift:\n  no_such_key: 1\n"); },
         kRun + " --config {D}/config.yaml", ""},
        {"UnknownSection", [](const fs::path& dir) { config(dir, "liftt: {}\n"); },
         kRun + " --config {D}/config.yaml", ""},
        {"DuplicateKeyInFile",
         [](const fs::path& dir) { config(dir, "lift: {}\nboxes: {}\nlift: {}\n"); },
         kRun + " --config {D}/config.yaml", ""},
        {"SettingOfTheWrongType", sequence, kRun + " --set associate.appearance_weight=fast", ""},
        {"ConfigNotYaml", [](const fs::path& dir) { config(dir, "lift: [1, 2\n"); },
         kRun + " --config {D}/config.yaml", ""},
        {"ConfigAliasBomb",
         [](const fs::path& dir) {
             std::string text = "a: &a [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\n";
             for (char c = 'b'; c <= 'j'; ++c) {
                 text += std::string(1, c) + ": &" + c + " [";
                 for (int i = 0; i < 10; ++i)
                     text += std::string(i ? ", " : "") + "*" + static_cast<char>(c - 1);
                 text += "]\n";
             }
             config(dir, text);
         },
         kRun + " --config {D}/config.yaml", ""},
        // the output folder and the disk
        {"OutputFolderIsAFile",
         [](const fs::path& dir) {
             sequence(dir);
             zopp::io::write_text_atomic(dir / "out", "mine");
         },
         kRun, ""},
        {"OutputFolderReadOnly", sequence, kRun, "", "ZOPP_FAULT_READ_ONLY={D}/out"},
        {"DiskFullDuringRun", sequence, kRun, "", "ZOPP_FAULT_FULL={D}/out"},
        {"DiskFullDuringConvert", rig, kGeneric, "", "ZOPP_FAULT_FULL={D}"},
        {"ConvertIntoANonEmptyFolder",
         [](const fs::path& dir) {
             rig(dir);
             zopp::io::write_text_atomic(dir / "out" / "keep.txt", "mine");
         },
         kGeneric, "", "", "keep.txt"},
        // Waymo TFRecord framing
        {"TfRecordTruncated", segment([] {
             Bytes r = record(Bytes(100, 7));
             r.resize(60);
             return r;
         }),
         kWaymo, ""},
        {"TfRecordHeaderTruncated", segment([] {
             return Bytes{1, 2, 3, 4, 5};
         }),
         kWaymo, ""},
        {"TfRecordLengthCrcMismatch", segment([] {
             Bytes r = record(Bytes(100, 7));
             r[9] ^= 0x40;
             return r;
         }),
         kWaymo, ""},
        {"TfRecordDataCrcMismatch", segment([] {
             Bytes r = record(Bytes(100, 7));
             r[50] ^= 0x01;
             return r;
         }),
         kWaymo, ""},
        {"TfRecordDeclares2GB", segment([] { return declared_length(std::uint64_t{1} << 31); }),
         kWaymo, ""},
        {"TfRecordDeclares2Pow60", segment([] { return declared_length(std::uint64_t{1} << 60); }),
         kWaymo, ""},
        {"TfRecordNotAFrame", segment([] { return record(Bytes(64, 0xFF)); }), kWaymo, ""},
        {"TfRecordEmptyFile", segment([] { return Bytes{}; }), kWaymo, ""},
        // the generic importer: rig.json, poses.csv, point files
        {"RigNonRigidExtrinsic", rig_text("rig.json", rig_replace("[0,0,1,1.8]", "[0,0,2,1.8]")),
         kGeneric, ""},
        {"RigInfiniteCalibration",
         rig_text("rig.json", rig_replace("[5, 5, 4, 3]", "[5, 1e999, 4, 3]")), kGeneric, ""},
        {"RigUnknownFormat", rig_text("rig.json", rig_replace("zopp-rig/1", "zopp-rig/2")),
         kGeneric, ""},
        // a sensor name becomes a file name (frames/N/<name>.png): "../" must not leave the output
        {"RigCameraNameIsAPath",
         rig_text("rig.json", rig_replace("\"name\": \"cam\"", "\"name\": \"../cam\"")), kGeneric,
         ""},
        {"PosesCsvNaN",
         rig_text("poses.csv",
                  "frame,timestamp_s,x,y,z,qw,qx,qy,qz\na,100.0,0,nan,0,1,0,0,0\n"
                  "b,100.1,1,0,0,1,0,0,0\n"),
         kGeneric, ""},
        {"PosesCsvRepeatedTimestamp",
         rig_text("poses.csv",
                  "frame,timestamp_s,x,y,z,qw,qx,qy,qz\na,100.0,0,0,0,1,0,0,0\n"
                  "b,100.0,1,0,0,1,0,0,0\n"),
         kGeneric, ""},
        {"PosesCsvNoRows", rig_text("poses.csv", "frame,timestamp_s,x,y,z,qw,qx,qy,qz\n"), kGeneric,
         ""},
        {"PosesCsvNotUnitQuaternion",
         rig_text("poses.csv",
                  "frame,timestamp_s,x,y,z,qw,qx,qy,qz\na,100.0,0,0,0,2,0,0,0\n"
                  "b,100.1,1,0,0,1,0,0,0\n"),
         kGeneric, ""},
        {"CameraMissingInOneFrame",
         rig_with([](const fs::path& in) { fs::remove(in / "frames" / "b" / "cam.png"); }),
         kGeneric, ""},
        {"FrameFolderWithoutPose",
         rig_with([](const fs::path& in) { fs::create_directories(in / "frames" / "c"); }),
         kGeneric, ""},
        {"GenericCameraImageWrongSize", rig_with([](const fs::path& in) {
             zopp::io::write_image8(in / "frames" / "a" / "cam.png", {4, 3, 3, Bytes(36, 1)});
         }),
         kGeneric, ""},
        {"BinPointFileTruncated", rig_with([](const fs::path& in) {
             write_bytes(in / "frames" / "a" / "top.bin", floats({1, 2, 3, 4, 5}));
         }),
         kGeneric, ""},
        {"PointFileAllNaN", rig_with([](const fs::path& in) {
             fs::remove(in / "frames" / "a" / "top.bin");
             zopp::io::write_text_atomic(in / "frames" / "a" / "top.pcd",
                                         kPcdHeader + "DATA ascii\nnan nan nan 0\nnan 0 0 0\n");
         }),
         kGeneric, ""},
        {"PcdWrongMagic", rig_with([](const fs::path& in) {
             fs::remove(in / "frames" / "a" / "top.bin");
             zopp::io::write_text_atomic(in / "frames" / "a" / "top.pcd", "PLY\n" + kPcdHeader);
         }),
         kGeneric, ""},
        {"PcdTruncated", rig_with([](const fs::path& in) {
             fs::remove(in / "frames" / "a" / "top.bin");
             zopp::io::write_text_atomic(in / "frames" / "a" / "top.pcd",
                                         kPcdHeader + "DATA binary\n0123456789");
         }),
         kGeneric, ""},
        {"PcdDeclares2Pow60Points", rig_with([](const fs::path& in) {
             fs::remove(in / "frames" / "a" / "top.bin");
             std::string header = kPcdHeader;
             header.replace(header.find("POINTS 2"), 8, "POINTS 1152921504606846976");
             header.replace(header.find("WIDTH 2"), 7, "WIDTH 1152921504606846976");
             zopp::io::write_text_atomic(in / "frames" / "a" / "top.pcd",
                                         header + "DATA binary_compressed\n\x10\0\0\0\x10\0\0\0");
         }),
         kGeneric, ""},
        {"PlyWrongMagic", rig_with([](const fs::path& in) {
             fs::remove(in / "frames" / "a" / "top.bin");
             zopp::io::write_text_atomic(in / "frames" / "a" / "top.ply",
                                         "plx\n" + kPlyHeader.substr(4));
         }),
         kGeneric, ""},
        {"PlyTruncated", rig_with([](const fs::path& in) {
             fs::remove(in / "frames" / "a" / "top.bin");
             zopp::io::write_text_atomic(in / "frames" / "a" / "top.ply", kPlyHeader + "01234567");
         }),
         kGeneric, ""},
    };
    return cases;
}

// ---- the checks -----------------------------------------------------------------------------

struct Outcome {
    int status = -1;
    std::string out;
    std::string err;
};

Outcome run(const zopp::test::TempDir& dir,
            const std::string& environment,
            const std::string& arguments) {
    const fs::path out = dir / "stdout.txt";
    const fs::path err = dir / "stderr.txt";
    std::string env = environment;
    if (!env.empty()) env = "LD_PRELOAD=" + std::string(ZOPP_FAULT_INJECT) + " " + env + " ";
    const std::string command = env + ZOPP_EXE + " " + arguments + " >" + out.string() + " 2>" +
                                err.string() + " </dev/null";
    const int status = std::system(command.c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, zopp::io::read_file_text(out),
            zopp::io::read_file_text(err)};
}

std::vector<std::string> files_under(const fs::path& folder) {
    std::vector<std::string> files;
    if (!fs::is_directory(folder)) return files;
    for (const auto& entry : fs::recursive_directory_iterator(folder)) {
        if (!entry.is_directory()) files.push_back(fs::relative(entry.path(), folder).string());
    }
    return files;
}

std::string resolve(std::string text);

// The catalogue's rows in docs/errors.md: case name -> the documented line. The page is the
// expectation: what it shows is what zopp must print, so the two cannot drift apart.
const std::map<std::string, std::string>& documented_lines() {
    static const std::map<std::string, std::string> lines = [] {
        std::map<std::string, std::string> found;
        std::istringstream doc(
            zopp::io::read_file_text(fs::path(ZOPP_SOURCE_DIR) / "docs" / "errors.md"));
        const std::string marker = "`BadInput/Catalogue.";
        for (std::string row; std::getline(doc, row);) {
            const std::size_t at = row.find(marker);
            if (at == std::string::npos || !row.ends_with("` |")) continue;
            const std::size_t name_end = row.find('`', at + marker.size());
            const std::size_t line_start = row.rfind(" | `") + 4;
            found[row.substr(at + marker.size(), name_end - at - marker.size())] =
                row.substr(line_start, row.size() - 3 - line_start);
        }
        return found;
    }();
    return lines;
}

std::string expected_line(const Case& c) {
    const auto it = documented_lines().find(c.name);
    return resolve(it != documented_lines().end() ? it->second : c.line);
}

class Catalogue : public ::testing::TestWithParam<Case> {};

TEST_P(Catalogue, OneLineExitOneNoOutput) {
    const Case& c = GetParam();
    zopp::test::TempDir dir;
    c.setup(dir.path());
    std::set<std::string> before;
    for (const auto& entry : fs::directory_iterator(dir.path()))
        before.insert(entry.path().filename().string());
    const Outcome result =
        run(dir, expand(c.environment, dir.path()), expand(resolve(c.arguments), dir.path()));
    if (const char* table = std::getenv("ZOPP_CATALOGUE_MD")) {
        // Writes the catalogue's rows as zopp prints them (how docs/errors.md is kept current).
        std::string line = result.err.substr(0, result.err.find('\n'));
        if (line.starts_with("zopp: error: ")) line = line.substr(13);
        line = std::regex_replace(line, std::regex("converting-[0-9]+-"), "converting-{PID}-");
        for (std::size_t at = line.find(dir.path().string()); at != std::string::npos;
             at = line.find(dir.path().string()))
            line.replace(at, dir.path().string().size(), "{D}");
        std::ofstream(table, std::ios::app)
            << "| `BadInput/Catalogue." << c.name << "` | `"
            << (c.environment.empty() ? "" : c.environment + " ") << "zopp " << resolve(c.arguments)
            << "` | " << result.status << " | `" << line << "` |\n";
    }
    EXPECT_EQ(result.status, 1) << result.err;
    // The staging folder of zopp convert carries the process id: shown as {PID}.
    const std::string err =
        std::regex_replace(result.err, std::regex("converting-[0-9]+-"), "converting-{PID}-");
    EXPECT_EQ(err, "zopp: error: " + expand(expected_line(c), dir.path()) + "\n");
    EXPECT_EQ(result.out, "");
    std::vector<std::string> left = files_under(dir / "out");
    if (c.kept != nullptr) std::erase(left, std::string(c.kept));
    EXPECT_TRUE(left.empty()) << "partial output: " << left.front();
    // No temporary (or other) file beside out/ either: only what setup made and the logs.
    for (const auto& entry : fs::directory_iterator(dir.path())) {
        const std::string name = entry.path().filename().string();
        if (name == "stdout.txt" || name == "stderr.txt" || (name == "out" && left.empty()))
            continue;
        EXPECT_TRUE(before.count(name)) << "left behind: " << name;
    }
}

INSTANTIATE_TEST_SUITE_P(BadInput,
                         Catalogue,
                         ::testing::ValuesIn(catalogue()),
                         [](const auto& param_info) { return std::string(param_info.param.name); });

// docs/errors.md lists every case by test name with its line, and at least 40 of them.
TEST(BadInputCatalogue, DocumentedInErrorsMd) {
    for (const Case& c : catalogue()) {
        EXPECT_TRUE(documented_lines().count(c.name)) << c.name << " is not in docs/errors.md";
        if (!c.line.empty()) {
            EXPECT_EQ(expected_line(c), resolve(c.line)) << c.name;
        }
    }
    EXPECT_EQ(documented_lines().size(), catalogue().size());
    EXPECT_GE(catalogue().size(), 40U);
}

// A float setting of zopp run's defaults, for the wrong-type case (found, not hard-coded, so
// the case survives a renamed setting).
std::string resolve(std::string text) {
    const std::string marker = "@FLOAT_KEY@";
    const std::size_t at = text.find(marker);
    if (at == std::string::npos) return text;
    static const std::string key = [] {
        zopp::test::TempDir dir;
        const Outcome printed = run(dir, "", "run --print-config");
        for (const auto& [section, keys] : Json::parse(printed.out).items()) {
            for (const auto& [name, value] : keys.items()) {
                if (value.is_number_float()) return section + "." + name;
            }
        }
        return std::string("no.float_setting");
    }();
    return text.replace(at, marker.size(), key);
}

}  // namespace
