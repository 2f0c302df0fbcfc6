// SPDX-License-Identifier: MIT
#include "zopp/batch/process.hpp"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <spawn.h>
#include <stdexcept>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace zopp::batch {
namespace {

std::vector<char*> c_argv(const std::vector<std::string>& argv) {
    std::vector<char*> pointers;
    for (const std::string& arg : argv)
        pointers.push_back(const_cast<char*>(arg.c_str()));
    pointers.push_back(nullptr);
    return pointers;
}

std::string read_all(int fd) {
    std::string text;
    char buffer[4096];
    for (;;) {
        const ssize_t n = read(fd, buffer, sizeof(buffer));
        if (n > 0) {
            text.append(buffer, static_cast<std::size_t>(n));
        } else if (n == 0 || errno != EINTR) {
            break;
        }
    }
    return text;
}

ChildExit decode(int status) {
    ChildExit exit;
    if (WIFEXITED(status)) exit.exit_status = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) exit.signal = WTERMSIG(status);
    return exit;
}

}  // namespace

int spawn_logged(const std::vector<std::string>& argv, const std::filesystem::path& log) {
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    pid_t pid = 0;
    std::vector<char*> args = c_argv(argv);
    const int error = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (error != 0)
        throw std::runtime_error("cannot start " + argv[0] + ": " + std::strerror(error));
    return pid;
}

std::optional<ChildExit> poll_child(int pid) {
    int status = 0;
    const pid_t done = waitpid(pid, &status, WNOHANG);
    if (done == 0) return std::nullopt;
    if (done < 0) return ChildExit{};  // not our child any more: treat as ended
    return decode(status);
}

CommandResult run_command(const std::vector<std::string>& argv) {
    CommandResult result;
    int out_pipe[2], err_pipe[2];
    if (pipe2(out_pipe, O_CLOEXEC) != 0) return result;
    if (pipe2(err_pipe, O_CLOEXEC) != 0) {
        close(out_pipe[0]), close(out_pipe[1]);
        return result;
    }
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_adddup2(&actions, out_pipe[1], 1);
    posix_spawn_file_actions_adddup2(&actions, err_pipe[1], 2);
    pid_t pid = 0;
    std::vector<char*> args = c_argv(argv);
    const int error = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    close(out_pipe[1]), close(err_pipe[1]);
    if (error != 0) {
        close(out_pipe[0]), close(err_pipe[0]);
        result.err = "cannot start " + argv[0] + ": " + std::strerror(error);
        return result;
    }
    // The commands zopp runs print a few lines: reading stdout then stderr cannot fill a pipe.
    result.out = read_all(out_pipe[0]);
    result.err = read_all(err_pipe[0]);
    close(out_pipe[0]), close(err_pipe[0]);
    int status = 0;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    result.exit_status = decode(status).exit_status;
    return result;
}

std::string last_line(const std::filesystem::path& file) {
    std::ifstream in(file);
    std::string line, last;
    while (std::getline(in, line)) {
        // A progress bar redraws with \r: its last state is what counts.
        const std::size_t cr = line.find_last_of('\r', line.size() >= 2 ? line.size() - 2 : 0);
        if (cr != std::string::npos && cr + 1 < line.size()) line = line.substr(cr + 1);
        while (!line.empty() && (line.back() == '\r' || line.back() == ' '))
            line.pop_back();
        if (!line.empty()) last = line;
    }
    return last.size() > 400 ? last.substr(0, 400) : last;
}

std::filesystem::path self_executable() {
    return std::filesystem::read_symlink("/proc/self/exe");
}

bool lock_is_held(const std::filesystem::path& lock_file) {
    const int fd = open(lock_file.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) return false;
    const bool held = flock(fd, LOCK_EX | LOCK_NB) != 0 && errno == EWOULDBLOCK;
    close(fd);  // releases the lock if we took it
    return held;
}

bool take_lock(const std::filesystem::path& lock_file) {
    std::filesystem::create_directories(lock_file.parent_path());
    // Kept open (not O_CLOEXEC-closed) until exit: the kernel drops the lock with the process.
    const int fd = open(lock_file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) throw std::runtime_error(lock_file.string() + ": " + std::strerror(errno));
    if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
        close(fd);
        return false;
    }
    return true;
}

}  // namespace zopp::batch
