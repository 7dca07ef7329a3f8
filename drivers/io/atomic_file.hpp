// Writes files atomically (temporary name, synced to the disk, then rename, the directory synced):
// a crashed process or a stopped machine leaves the old file or the new one, whole, and once this
// returns the new one is on the disk.
#pragma once

#include <string>

namespace dem2d {

// Throws std::runtime_error naming the path on failure.
void writeFileAtomically(const std::string& path, const std::string& content);

}  // namespace dem2d
