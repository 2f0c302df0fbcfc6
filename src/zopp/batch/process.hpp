// SPDX-License-Identifier: MIT
// Child processes for the executors: a job in the background with its output in a log file, and
// a command whose output is read (sbatch, squeue, scontrol). argv is passed as is, never through
// a shell.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace zopp::batch {

/// Starts argv[0] (searched on PATH) with stdin from /dev/null and stdout and stderr appended
/// to log. Returns its pid. Throws std::runtime_error if it cannot be started.
[[nodiscard]] int spawn_logged(const std::vector<std::string>& argv,
                               const std::filesystem::path& log);

/// How a child ended: exit status, or the signal that killed it.
struct ChildExit {
    int exit_status = -1;  ///< -1 when killed by a signal
    int signal = 0;
};

/// A finished child, without waiting; nullopt while it runs.
[[nodiscard]] std::optional<ChildExit> poll_child(int pid);

struct CommandResult {
    int exit_status = -1;  ///< -1 when it could not start or was killed
    std::string out;       ///< stdout
    std::string err;       ///< stderr
};

/// Runs argv to completion and returns its output.
[[nodiscard]] CommandResult run_command(const std::vector<std::string>& argv);

/// The last non-empty line of a text file (a job's log), at most 400 characters; empty if none.
[[nodiscard]] std::string last_line(const std::filesystem::path& file);

/// This process's executable (/proc/self/exe), to start jobs with the same zopp.
[[nodiscard]] std::filesystem::path self_executable();

/// True if another process holds the job lock file (flock), false if it is free or absent.
[[nodiscard]] bool lock_is_held(const std::filesystem::path& lock_file);

/// Takes the lock file exclusively for this process's life (released when it exits, even by
/// kill -9). Returns false if another process holds it.
[[nodiscard]] bool take_lock(const std::filesystem::path& lock_file);

}  // namespace zopp::batch
