// SPDX-License-Identifier: MIT
// Whole-file reads and atomic writes. A write goes to a temporary file in the destination's
// folder, is flushed to disk, then renamed over the destination: a reader (or a resumed run)
// sees either the old file or the complete new one, never a truncated one.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace zopp::io {

/// Writes bytes to path atomically, creating parent folders. Throws std::runtime_error (with the
/// path and the system's reason) if the disk refuses.
void write_file_atomic(const std::filesystem::path& path, std::span<const std::uint8_t> bytes);
void write_text_atomic(const std::filesystem::path& path, std::string_view text);

/// While one is alive (in any thread of the process), write_file_atomic leaves out its per-file
/// fsync. The file still goes to a temporary sibling renamed into place, so a killed process
/// never leaves a partial file; only a crash of the machine before flush() can lose what was
/// written. flush() makes every write on the folder's file system durable at once (syncfs).
/// The pipeline runner holds one around each stage and flushes it before run.json records the
/// stage done: one sync per stage instead of one per file (a 200-frame run writes 2,400 files;
/// an fsync costs 3-12 ms of wall time each on the project's VM, docs/benchmarks.md).
class DeferredSync {
  public:
    explicit DeferredSync(std::filesystem::path folder);
    DeferredSync(const DeferredSync&) = delete;
    DeferredSync& operator=(const DeferredSync&) = delete;
    ~DeferredSync();  ///< ends the deferral; does not flush (an unfinished stage is not trusted)
    /// Syncs the file system that holds the folder. Throws std::runtime_error (with the folder
    /// and the system's reason) if it cannot.
    void flush() const;

  private:
    std::filesystem::path folder_;
};

/// Whether a DeferredSync is alive (write_file_atomic skips its fsync).
[[nodiscard]] bool sync_deferred();

/// The size of a file in bytes. Throws InputError if it is missing or not a regular file.
[[nodiscard]] std::size_t file_size_bytes(const std::filesystem::path& path);

/// Reads a whole file of size_bytes bytes into destination (no intermediate buffer: large
/// record files go straight into their typed vector). Throws InputError if the file is missing,
/// unreadable, or not of that size.
void read_file_into(const std::filesystem::path& path,
                    std::size_t size_bytes,
                    std::uint8_t* destination);

/// Reads a whole file. Throws InputError if it is missing or unreadable.
[[nodiscard]] std::vector<std::uint8_t> read_file_bytes(const std::filesystem::path& path);
[[nodiscard]] std::string read_file_text(const std::filesystem::path& path);

}  // namespace zopp::io
