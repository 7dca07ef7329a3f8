// Atomic file writes through a temporary file in the same directory, on the disk before they are renamed.
#include "atomic_file.hpp"

#include <filesystem>
#include <system_error>

#include <fcntl.h>
#include <unistd.h>

#include "io_error.hpp"

namespace dem2d {

namespace {

// Waits until the kernel has the file (or directory) on the disk: without it a rename can reach the
// disk before the data it names, and a machine stopped in between keeps an older or an empty file.
void syncToDisk(const std::string& path, int flags) {
    const int fd = ::open(path.c_str(), flags);
    if (fd < 0) return;  // not fatal: the write itself succeeded
    ::fsync(fd);
    ::close(fd);
}

// Writes all of content to fd, or returns the errno of the first failure (0 on success).
int writeAll(int fd, const std::string& content) {
    std::size_t done = 0;
    while (done < content.size()) {
        const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) return n < 0 ? errno : ENOSPC;
        done += static_cast<std::size_t>(n);
    }
    return ::fsync(fd) == 0 ? 0 : errno;
}

}  // namespace

void writeFileAtomically(const std::string& path, const std::string& content) {
    const std::filesystem::path target(path);
    if (target.has_parent_path()) {
        std::error_code ec;
        std::filesystem::create_directories(target.parent_path(), ec);
        if (ec) throw IoError::of(target.parent_path().string(), "create the directory", ec.value());
    }
    const std::string temporary = path + ".tmp." + std::to_string(::getpid());
    const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) throw IoError::of(path, "write (temporary " + temporary + ")");
    const int error = writeAll(fd, content);
    if (::close(fd) != 0 && error == 0) {
        const int closeError = errno;
        ::unlink(temporary.c_str());
        throw IoError::of(path, "write", closeError);
    }
    if (error != 0) {
        ::unlink(temporary.c_str());  // the temporary only: the file it would replace is kept
        throw IoError::of(path, "write", error);
    }
    if (::rename(temporary.c_str(), path.c_str()) != 0) {
        const int renameError = errno;
        ::unlink(temporary.c_str());
        throw IoError::of(path, "rename " + temporary + " to it", renameError);
    }
    syncToDisk(target.has_parent_path() ? target.parent_path().string() : ".", O_RDONLY | O_DIRECTORY);
}

}  // namespace dem2d
