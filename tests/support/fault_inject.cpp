// SPDX-License-Identifier: MIT
// An LD_PRELOAD library for the bad-environment tests (tests/apps/bad_input_catalogue_test.cpp):
// it makes the file system under a path prefix behave as full or read-only, which no test can
// arrange for real without root-only mounts (and as root, permission bits do not stop writes).
//   ZOPP_FAULT_FULL=PREFIX       write() to a file under PREFIX fails with ENOSPC
//   ZOPP_FAULT_READ_ONLY=PREFIX  mkdir() and open() for writing under PREFIX fail with EROFS
// Everything else goes to the real libc functions.
#include <cerrno>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <dlfcn.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace {

bool under(const char* variable, const char* path) {
    const char* prefix = std::getenv(variable);
    return prefix != nullptr && path != nullptr &&
           std::strncmp(path, prefix, std::strlen(prefix)) == 0;
}

bool fd_under(const char* variable, int fd) {
    if (fd <= 2 || std::getenv(variable) == nullptr) return false;
    char link[64];
    std::snprintf(link, sizeof(link), "/proc/self/fd/%d", fd);
    char target[4096];
    const ssize_t n = ::readlink(link, target, sizeof(target) - 1);
    if (n <= 0) return false;
    target[n] = '\0';
    return under(variable, target);
}

template <typename F>
F real(const char* name) {
    return reinterpret_cast<F>(::dlsym(RTLD_NEXT, name));
}

int open_checked(const char* name, const char* path, int flags, mode_t mode) {
    if ((flags & (O_WRONLY | O_RDWR | O_CREAT)) != 0 && under("ZOPP_FAULT_READ_ONLY", path)) {
        errno = EROFS;
        return -1;
    }
    using Open = int (*)(const char*, int, ...);
    static const Open real_open = real<Open>(name);
    return real_open(path, flags, mode);
}

}  // namespace

extern "C" {

ssize_t write(int fd, const void* buffer, size_t count) {
    using Write = ssize_t (*)(int, const void*, size_t);
    static const Write real_write = real<Write>("write");
    if (fd_under("ZOPP_FAULT_FULL", fd)) {
        errno = ENOSPC;
        return -1;
    }
    return real_write(fd, buffer, count);
}

int mkdir(const char* path, mode_t mode) {
    using Mkdir = int (*)(const char*, mode_t);
    static const Mkdir real_mkdir = real<Mkdir>("mkdir");
    if (under("ZOPP_FAULT_READ_ONLY", path)) {
        errno = EROFS;
        return -1;
    }
    return real_mkdir(path, mode);
}

int open(const char* path, int flags, ...) {
    mode_t mode = 0;
    if ((flags & O_CREAT) != 0) {
        va_list args;
        va_start(args, flags);
        mode = static_cast<mode_t>(va_arg(args, int));
        va_end(args);
    }
    return open_checked("open", path, flags, mode);
}

int open64(const char* path, int flags, ...) {
    mode_t mode = 0;
    if ((flags & O_CREAT) != 0) {
        va_list args;
        va_start(args, flags);
        mode = static_cast<mode_t>(va_arg(args, int));
        va_end(args);
    }
    return open_checked("open64", path, flags, mode);
}

}  // extern "C"
