// Reads a run profile: TOML file over the embedded defaults, then --set overrides, then validation.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "scenes/run_profile.hpp"

namespace dem2d {

// Every problem found, one per line, each naming the key, the file and the line.
class ProfileError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// What a profile is read for: a new run refuses keys that were retired (naming what replaced them);
// the profile of a finished run, read back to analyse it, ignores them.
enum class ProfileReading { NewRun, FinishedRun };

// overrides are "section.key=value" strings (value in TOML syntax; a bare string is accepted).
RunProfile loadProfile(const std::string& path, const std::vector<std::string>& overrides = {},
                       ProfileReading reading = ProfileReading::NewRun);

// Same, from text (sourceName is used in messages).
RunProfile loadProfileFromString(const std::string& text, const std::string& sourceName,
                                 const std::vector<std::string>& overrides = {},
                                 ProfileReading reading = ProfileReading::NewRun);

}  // namespace dem2d
