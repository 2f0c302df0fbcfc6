// SPDX-License-Identifier: MIT
#include "concatenate.hpp"

#include <algorithm>

#include "zopp/io/boxes_io.hpp"
#include "zopp/io/sequence_io.hpp"

namespace zopp::test {
namespace {

namespace fs = std::filesystem;

// Tracks of several sources, frames shifted after the earlier sources', ids after their largest.
void append_tracks(const fs::path& file,
                   std::size_t frames,
                   std::size_t frame_offset,
                   std::vector<core::Track>& joined) {
    std::uint32_t id_offset = 0;
    for (const core::Track& t : joined)
        id_offset = std::max(id_offset, t.id);
    for (core::Track t : io::read_boxes(file, frames)) {
        t.id += id_offset;
        for (core::TrackBox& b : t.boxes)
            b.frame += frame_offset;
        joined.push_back(t);
    }
}

// Copies folder/NNNNNN.ext (one file per frame) renumbered by offset.
void copy_frame_files(const fs::path& from,
                      const fs::path& to,
                      std::size_t frames,
                      std::size_t offset,
                      const char* extension) {
    if (!fs::exists(from)) return;
    fs::create_directories(to);
    for (std::size_t f = 0; f < frames; ++f)
        fs::copy_file(from / (io::frame_stem(f) + extension),
                      to / (io::frame_stem(f + offset) + extension));
}

}  // namespace

void concatenate_sequences(const std::vector<fs::path>& sequences,
                           const std::vector<fs::path>& runs,
                           const fs::path& joined_sequence,
                           const fs::path& joined_run) {
    core::SequenceInfo info;
    std::vector<core::FramePose> poses;
    std::vector<core::Track> gt_tracks, pred_tracks;
    std::size_t offset = 0;
    for (std::size_t s = 0; s < sequences.size(); ++s) {
        const io::SequenceReader reader(sequences[s]);
        const std::size_t n = reader.frame_count();
        if (s == 0) info = reader.info();
        const double shift =
            poses.empty() ? 0.0
                          : poses.back().timestamp_s + 0.1 - reader.poses().front().timestamp_s;
        for (core::FramePose pose : reader.poses()) {
            pose.index += offset;
            pose.timestamp_s += shift;
            poses.push_back(pose);
        }
        for (std::size_t f = 0; f < n; ++f) {
            fs::create_directories(io::frame_folder(joined_sequence, f + offset));
            fs::copy(io::frame_folder(sequences[s], f),
                     io::frame_folder(joined_sequence, f + offset), fs::copy_options::recursive);
        }
        const fs::path gt = sequences[s] / "gt";
        append_tracks(gt / "boxes.json", n, offset, gt_tracks);
        append_tracks(runs[s] / "boxes.json", n, offset, pred_tracks);
        copy_frame_files(gt / "points", joined_sequence / "gt" / "points", n, offset, ".bin");
        copy_frame_files(gt / "occupancy", joined_sequence / "gt" / "occupancy", n, offset, ".npz");
        copy_frame_files(runs[s] / "points", joined_run / "points", n, offset, ".bin");
        copy_frame_files(runs[s] / "occupancy", joined_run / "occupancy", n, offset, ".npz");
        offset += n;
    }
    info.frame_count = offset;
    info.name = "joined";
    io::write_sequence_info(joined_sequence, info);
    io::write_poses(joined_sequence, poses);
    io::write_boxes(joined_sequence / "gt" / "boxes.json", gt_tracks);
    io::write_boxes(joined_run / "boxes.json", pred_tracks);
}

}  // namespace zopp::test
