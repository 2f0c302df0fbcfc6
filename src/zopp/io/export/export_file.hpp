// SPDX-License-Identifier: MIT
// File writes inside an export's staging folder (export.cpp). The folder is what makes an export
// atomic: it is renamed onto DIR only once every file is written, and removed if anything fails.
// So its files are written directly, with no temporary file and no fsync each: at a few
// thousand files per 200-frame export, per-file fsync made a 200-frame `--to all` take 55 s instead
// of a few (docs/exports.md); the export is as durable as `cp`'s output.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace zopp::io::exports {

/// Writes bytes to path (parent folders created). Throws std::runtime_error naming the path and
/// the system's reason.
void write_export_file(const std::filesystem::path& path, std::span<const std::uint8_t> bytes);
void write_export_text(const std::filesystem::path& path, std::string_view text);
/// io::dump_json's canonical text.
void write_export_json(const std::filesystem::path& path, const nlohmann::json& document);

/// A vector of plain records (little-endian machines only, as every zopp binary format).
template <typename T>
void write_export_records(const std::filesystem::path& path, const std::vector<T>& records) {
    write_export_file(path, std::span(reinterpret_cast<const std::uint8_t*>(records.data()),
                                      records.size() * sizeof(T)));
}

}  // namespace zopp::io::exports
