// `dem2d run`: builds the scene of a profile, prepares it, runs it and writes the run directory.
#pragma once

#include <string>
#include <vector>

namespace dem2d {

struct RunOptions {
    std::string profilePath;
    std::vector<std::string> overrides;  // "section.key=value"
    std::string outDirectory;            // empty: the profile's output.directory
    bool quiet = false;
};

// Returns the process exit code: 0 done, 3 stopped by an instability guard.
// Throws ProfileError or std::runtime_error on bad input.
int runProfile(const RunOptions& options);

}  // namespace dem2d
