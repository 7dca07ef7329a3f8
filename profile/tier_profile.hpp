// Speed/accuracy tiers (profiles/tiers/*.toml): the numerics of a run -- steps per collision,
// stiffness, precision, skin, sampling -- chosen from the measured trade (docs/speed_accuracy.md),
// laid over any scene profile: profile < tier < --set.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace dem2d {

// The tier's keys as "section.key=value" overrides. Throws ProfileError for a file that cannot
// be read or parsed, or that sets a key a tier may not set (scene, walls, measurement windows,
// outputs: a tier changes how accurately a run is computed, never what is run).
std::vector<std::string> tierOverrides(const std::filesystem::path& tierFile);

// The tier's [budget]: the largest difference of each named observable (a summary's name, e.g. mu,
// packing_fraction) from the reference tier that the tier promises (docs/speed_accuracy.md); empty
// when the file has none.
std::map<std::string, double> tierBudget(const std::filesystem::path& tierFile);

}  // namespace dem2d
