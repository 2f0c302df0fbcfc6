// SPDX-License-Identifier: MIT
#include "zopp/io/export/export_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>

#include "zopp/io/json_fields.hpp"

namespace zopp::io::exports {

void write_export_file(const std::filesystem::path& path, std::span<const std::uint8_t> bytes) {
    const auto fail = [&](const char* what) {
        throw std::runtime_error(path.string() + ": " + what + ": " + std::strerror(errno));
    };
    // The folder is made only when the file cannot be created for want of it: most files go into
    // a folder made for an earlier one, and create_directories' stat calls for each of a
    // 200-frame export's 3000 files cost 0.6 s of system time (strace -c).
    std::FILE* opened = std::fopen(path.c_str(), "wb");
    if (!opened && errno == ENOENT) {
        std::error_code error;
        std::filesystem::create_directories(path.parent_path(), error);
        opened = std::fopen(path.c_str(), "wb");
    }
    const std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(opened, &std::fclose);
    if (!file) fail("cannot create");
    if (!bytes.empty() && std::fwrite(bytes.data(), 1, bytes.size(), file.get()) != bytes.size()) {
        fail("cannot write");
    }
    if (std::fflush(file.get()) != 0) fail("cannot write");
}

void write_export_text(const std::filesystem::path& path, std::string_view text) {
    write_export_file(path,
                      std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()));
}

void write_export_json(const std::filesystem::path& path, const nlohmann::json& document) {
    write_export_text(path, dump_json(document));
}

}  // namespace zopp::io::exports
