// Atomic file writes through a temporary file in the same directory, on the disk before they are renamed.
#include "atomic_file.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <fcntl.h>
#include <unistd.h>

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

}  // namespace

void writeFileAtomically(const std::string& path, const std::string& content) {
    const std::filesystem::path target(path);
    if (target.has_parent_path()) std::filesystem::create_directories(target.parent_path());
    const std::string temporary = path + ".tmp." + std::to_string(::getpid());
    {
        std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
        if (!out) throw std::runtime_error(path + ": cannot write (temporary " + temporary + ")");
        out << content;
        out.flush();
        if (!out) {
            std::remove(temporary.c_str());
            throw std::runtime_error(path + ": write failed");
        }
    }
    syncToDisk(temporary, O_RDONLY);
    std::filesystem::rename(temporary, target);
    syncToDisk(target.has_parent_path() ? target.parent_path().string() : ".", O_RDONLY | O_DIRECTORY);
}

}  // namespace dem2d
