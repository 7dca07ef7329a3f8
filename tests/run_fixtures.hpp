// Runs the dem2d run command on small profiles in a scratch directory and reads its outputs back.
#pragma once

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <doctest/doctest.h>
#include <toml++/toml.h>
#include <unistd.h>

#include "run_command.hpp"

namespace dem2d::test {

inline std::filesystem::path scratchDir(const std::string& name) {
    return std::filesystem::temp_directory_path() / ("dem2d-test-" + std::to_string(::getpid())) / name;
}

inline std::string readText(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

// Runs profile text (with overrides) into scratchDir(name)/run; returns the exit code.
inline int runText(const std::string& name, const std::string& profileText, std::vector<std::string> overrides = {},
                   std::uint64_t stopAfterStep = 0) {
    const auto dir = scratchDir(name);
    std::filesystem::create_directories(dir);
    std::ofstream(dir / "profile-in.toml") << profileText;
    RunOptions options;
    options.profilePath = (dir / "profile-in.toml").string();
    options.overrides = std::move(overrides);
    options.outDirectory = (dir / "run").string();
    options.quiet = true;
    options.stopAfterStep = stopAfterStep;
    return runProfile(options);
}

inline toml::table readSummary(const std::string& name) {
    return toml::parse_file((scratchDir(name) / "run" / "summary.toml").string());
}

// profiles.csv as columns by name.
inline std::map<std::string, std::vector<double>> readProfiles(const std::string& name) {
    std::ifstream in(scratchDir(name) / "run" / "profiles.csv");
    std::string line;
    std::vector<std::string> names;
    std::map<std::string, std::vector<double>> columns;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#') continue;
        std::stringstream row(line);
        std::string cell;
        if (names.empty()) {
            while (std::getline(row, cell, ',')) names.push_back(cell);
            continue;
        }
        for (std::size_t c = 0; std::getline(row, cell, ','); ++c) columns[names.at(c)].push_back(std::stod(cell));
    }
    return columns;
}

}  // namespace dem2d::test
