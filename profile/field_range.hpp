// The valid range of a number a profile may set, written as an interval ("[" closed, "(" open, inf
// unbounded), as the profile schema declares it and the messages and profiles/defaults.toml show it.
#pragma once

#include <string>
#include <string_view>

namespace dem2d {

struct FieldRange {
    double lo = 0, hi = 0;  // bounds; +-inf where unbounded
    bool loClosed = false, hiClosed = false;
    std::string text;  // as written, e.g. "(0, 1]"

    bool contains(double v) const {
        return (loClosed ? v >= lo : v > lo) && (hiClosed ? v <= hi : v < hi);
    }
};

// "(lo, hi]" and the like. Throws std::invalid_argument on a malformed interval (a declaration in
// the code: a bug, caught by the schema's own test).
FieldRange parseFieldRange(std::string_view text);

}  // namespace dem2d
