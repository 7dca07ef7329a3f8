// `dem2d run` and `dem2d resume`: a profile's run from scene to outputs, or the continuation of
// an interrupted run from its checkpoint.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace dem2d {

struct RunOptions {
    std::string profilePath;
    std::string tierPath;                // a tier profile (profiles/tiers/*.toml) laid under the overrides; "" = none
    std::vector<std::string> overrides;  // "section.key=value"
    std::string outDirectory;            // empty: the profile's output.directory
    bool quiet = false;
    std::uint64_t stopAfterStep = 0;     // pause (checkpoint and exit 0) after this step; 0 = run to the end
};

// Returns the process exit code: 0 done (or paused), 3 stopped by an instability
// guard, 128 + signal when interrupted. Throws ProfileError or std::runtime_error on bad input.
int runProfile(const RunOptions& options);

// Continues directory's run from directory/checkpoint.dem2d. Throws CheckpointError
// (and writes nothing) on a damaged, truncated or foreign checkpoint.
int resumeRun(const std::string& directory, bool quiet, std::uint64_t stopAfterStep = 0);

}  // namespace dem2d
