// Writes files atomically (temporary name, then rename) so that a crash never leaves half a file.
#pragma once

#include <string>

namespace dem2d {

// Throws std::runtime_error naming the path on failure.
void writeFileAtomically(const std::string& path, const std::string& content);

}  // namespace dem2d
