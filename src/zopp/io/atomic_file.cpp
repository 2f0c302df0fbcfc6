// SPDX-License-Identifier: MIT
#include "zopp/io/atomic_file.hpp"

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <stdexcept>
#include <string>
#include <sys/stat.h>
#include <system_error>
#include <unistd.h>
#include <utility>

#include "zopp/io/error.hpp"

namespace zopp::io {
namespace {

std::string system_reason() {
    return std::strerror(errno);
}

// A name unique within this process and among processes: pid plus a counter.
std::filesystem::path temporary_sibling(const std::filesystem::path& path) {
    static std::atomic<unsigned long> counter{0};
    // Built by append, not by a chain of operator+ on temporaries: GCC 12 at -O3 reports a
    // false -Wrestrict on the chain (libstdc++ PR 105329).
    std::string name = ".";
    name.append(path.filename().string())
        .append(".tmp-")
        .append(std::to_string(::getpid()))
        .append("-")
        .append(std::to_string(counter++));
    return path.parent_path() / name;
}

class FileDescriptor {
  public:
    explicit FileDescriptor(int fd) : fd_(fd) {}
    FileDescriptor(const FileDescriptor&) = delete;
    FileDescriptor& operator=(const FileDescriptor&) = delete;
    ~FileDescriptor() {
        if (fd_ >= 0) ::close(fd_);
    }
    [[nodiscard]] int get() const { return fd_; }
    int release() { return std::exchange(fd_, -1); }

  private:
    int fd_;
};

std::atomic<int> g_deferred_syncs{0};

}  // namespace

DeferredSync::DeferredSync(std::filesystem::path folder) : folder_(std::move(folder)) {
    g_deferred_syncs.fetch_add(1, std::memory_order_acq_rel);
}

DeferredSync::~DeferredSync() {
    g_deferred_syncs.fetch_sub(1, std::memory_order_acq_rel);
}

void DeferredSync::flush() const {
    const FileDescriptor fd(::open(folder_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
    if (fd.get() < 0 || ::syncfs(fd.get()) != 0) {
        throw std::runtime_error(folder_.string() + ": cannot flush to disk: " + system_reason());
    }
}

bool sync_deferred() {
    return g_deferred_syncs.load(std::memory_order_acquire) > 0;
}

void write_file_atomic(const std::filesystem::path& path, std::span<const std::uint8_t> bytes) {
    if (path.has_parent_path()) {
        std::error_code error;
        std::filesystem::create_directories(path.parent_path(), error);
        if (error) {
            throw std::runtime_error(path.parent_path().string() +
                                     ": cannot create folder: " + error.message());
        }
    }
    const std::filesystem::path temporary = temporary_sibling(path);
    auto fail = [&](const std::string& what) {
        const std::string reason = system_reason();
        ::unlink(temporary.c_str());
        throw std::runtime_error(path.string() + ": " + what + ": " + reason);
    };
    FileDescriptor fd(::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644));
    if (fd.get() < 0) fail("cannot create temporary file");
    std::size_t written = 0;
    while (written < bytes.size()) {
        const ssize_t n = ::write(fd.get(), bytes.data() + written, bytes.size() - written);
        if (n < 0) {
            if (errno == EINTR) continue;
            fail("cannot write");
        }
        written += static_cast<std::size_t>(n);
    }
    if (!sync_deferred() && ::fsync(fd.get()) != 0) fail("cannot flush");
    if (::close(fd.release()) != 0) fail("cannot close");
    if (::rename(temporary.c_str(), path.c_str()) != 0) fail("cannot rename into place");
}

void write_text_atomic(const std::filesystem::path& path, std::string_view text) {
    write_file_atomic(path,
                      std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()));
}

std::vector<std::uint8_t> read_file_bytes(const std::filesystem::path& path) {
    FileDescriptor fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC));
    if (fd.get() < 0) {
        throw InputError(path,
                         errno == ENOENT ? "file not found" : "cannot open: " + system_reason());
    }
    struct stat info {};
    if (::fstat(fd.get(), &info) != 0) throw InputError(path, "cannot stat: " + system_reason());
    if (S_ISDIR(info.st_mode)) throw InputError(path, "is a folder, expected a file");
    // One allocation of the final size, then read until end of file (the size is a hint only).
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(info.st_size));
    std::size_t filled = 0;
    while (true) {
        if (filled == bytes.size()) bytes.resize(bytes.size() + (1 << 16));
        const ssize_t n = ::read(fd.get(), bytes.data() + filled, bytes.size() - filled);
        if (n < 0) {
            if (errno == EINTR) continue;
            throw InputError(path, "cannot read: " + system_reason());
        }
        if (n == 0) break;
        filled += static_cast<std::size_t>(n);
    }
    bytes.resize(filled);
    return bytes;
}

std::size_t file_size_bytes(const std::filesystem::path& path) {
    struct stat info {};
    if (::stat(path.c_str(), &info) != 0) {
        throw InputError(path,
                         errno == ENOENT ? "file not found" : "cannot stat: " + system_reason());
    }
    if (S_ISDIR(info.st_mode)) throw InputError(path, "is a folder, expected a file");
    return static_cast<std::size_t>(info.st_size);
}

void read_file_into(const std::filesystem::path& path,
                    std::size_t size_bytes,
                    std::uint8_t* destination) {
    FileDescriptor fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC));
    if (fd.get() < 0) {
        throw InputError(path,
                         errno == ENOENT ? "file not found" : "cannot open: " + system_reason());
    }
    std::size_t filled = 0;
    while (filled < size_bytes) {
        const ssize_t n = ::read(fd.get(), destination + filled, size_bytes - filled);
        if (n < 0) {
            if (errno == EINTR) continue;
            throw InputError(path, "cannot read: " + system_reason());
        }
        if (n == 0) throw InputError(path, "file shrank while being read");
        filled += static_cast<std::size_t>(n);
    }
}

std::string read_file_text(const std::filesystem::path& path) {
    const std::vector<std::uint8_t> bytes = read_file_bytes(path);
    return {bytes.begin(), bytes.end()};
}

}  // namespace zopp::io
