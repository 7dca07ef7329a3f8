// TOML outputs (summary.toml, analysis.toml, calibration.toml): strings and booleans written by
// toml++ (escaped), numbers as the shortest text that reads back to the same double, so that
// parameters stay exact and measured values show the digits they were rounded to.
#pragma once

#include <string>
#include <string_view>

#include <toml++/toml.h>

namespace dem2d {

// The table as TOML text after a comment header (each line of `header` prefixed by "# "): its
// plain keys first, then one [section] per sub-table. Keys must be bare (letters, digits, _ -).
std::string formatToml(const toml::table& table, std::string_view header);

// One value as formatToml writes it (a float as its shortest round-trip text, kept a float).
std::string formatTomlValue(const toml::node& node);

// v rounded to `digits` significant digits: how a summary shows a measured value.
double significant(double v, int digits);

// key = mean (6 significant digits) and key_err = error (3), the form of every measured value.
void insertMeasured(toml::table& table, const std::string& key, double mean, double error);

}  // namespace dem2d
