// A failure of the file system (a full disk, a missing permission, a read error), told apart from
// bad input: the run's data were fine, the machine refused them. The message names the path, what
// was being done and the system's reason (strerror).
#pragma once

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>

namespace dem2d {

class IoError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;

    // "PATH: cannot WHAT: <strerror(error)>"; error defaults to the current errno.
    static IoError of(const std::string& path, const std::string& what, int error = errno) {
        return IoError(path + ": cannot " + what + ": " + std::strerror(error));
    }
};

}  // namespace dem2d
