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
    std::error_code error;
    std::filesystem::create_directories(path.parent_path(), error);
    const auto fail = [&](const char* what) {
        throw std::runtime_error(path.string() + ": " + what + ": " + std::strerror(errno));
    };
    const std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "wb"),
                                                               &std::fclose);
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
