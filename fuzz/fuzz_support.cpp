// SPDX-License-Identifier: MIT
#include "fuzz_support.hpp"

#include <cstdio>
#include <fstream>
#include <unistd.h>

namespace zopp::fuzz {
namespace {

std::filesystem::path make_scratch() {
    const std::filesystem::path shm = "/dev/shm";
    const std::filesystem::path root =
        std::filesystem::is_directory(shm) ? shm : std::filesystem::temp_directory_path();
    const std::filesystem::path folder = root / ("zopp-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(folder);
    std::atexit([] {
        std::error_code ignored;
        std::filesystem::remove_all(scratch(), ignored);
    });
    return folder;
}

}  // namespace

const std::filesystem::path& scratch() {
    static const std::filesystem::path folder = make_scratch();
    return folder;
}

std::filesystem::path fresh_folder(const std::string& name) {
    const std::filesystem::path folder = scratch() / name;
    std::filesystem::remove_all(folder);
    std::filesystem::create_directories(folder);
    return folder;
}

void write_input(const std::filesystem::path& path, std::span<const std::uint8_t> bytes) {
    std::filesystem::create_directories(path.parent_path());
    std::filesystem::remove(path);
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
    if (!out) {
        std::fprintf(stderr, "fuzz: cannot write %s\n", path.c_str());
        std::abort();
    }
}

std::filesystem::path shared_sample(const std::string& relative) {
    const std::filesystem::path folder = std::filesystem::path(ZOPP_SHARED_DATA) / relative;
    if (!std::filesystem::exists(folder)) {
        std::fprintf(stderr, "fuzz: the sample %s is absent; this harness needs it\n",
                     folder.c_str());
        std::exit(1);
    }
    return folder;
}

void link_tree(const std::filesystem::path& source,
               const std::filesystem::path& target,
               int depth) {
    std::filesystem::create_directories(target);
    for (const auto& entry : std::filesystem::directory_iterator(source)) {
        const std::filesystem::path to = target / entry.path().filename();
        if (depth > 0 && entry.is_directory()) {
            link_tree(entry.path(), to, depth - 1);
        } else if (!std::filesystem::exists(to)) {
            std::filesystem::create_symlink(entry.path(), to);
        }
    }
}

}  // namespace zopp::fuzz
