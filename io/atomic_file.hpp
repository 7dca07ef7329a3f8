// Writes files atomically (temporary name, synced to the disk, then rename, the directory synced):
// a crashed process or a stopped machine leaves the old file or the new one, whole, and once this
// returns the new one is on the disk.
#pragma once

#include <string>

namespace dem2d {

// Throws IoError (io_error.hpp) naming the path and the system's reason on failure; the file it
// would replace is then as it was.
void writeFileAtomically(const std::string& path, const std::string& content);

}  // namespace dem2d
