// The valid range of every number a profile may set, read from the comments of
// profiles/defaults.toml (each number's comment starts with its range in interval notation), so
// that the documented range and the enforced one are the same text.
#pragma once

#include <map>
#include <string>
#include <string_view>

namespace dem2d {

struct KeyRange {
    double lo = 0, hi = 0;  // bounds; +-inf where unbounded
    bool loClosed = false, hiClosed = false;
    std::string text;  // as written, e.g. "(0, 1]"

    bool contains(double v) const {
        return (loClosed ? v >= lo : v > lo) && (hiClosed ? v <= hi : v < hi);
    }
};

// "section.key" -> range, for every key line of a defaults text whose comment starts with an
// interval. Throws std::invalid_argument on a malformed interval (a build-time text: a bug).
std::map<std::string, KeyRange> parseKeyRanges(std::string_view defaultsText);

// The ranges of the embedded profiles/defaults.toml (parsed once).
const std::map<std::string, KeyRange>& profileKeyRanges();

}  // namespace dem2d
