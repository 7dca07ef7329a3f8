// A run profile resolved from TOML: scene, contact law, numerics, guards and output.
#pragma once

#include <cstdint>
#include <string>

#include "core/contact_params.hpp"
#include "core/stability_guard.hpp"

namespace dem2d {

struct PackingSceneSettings {
    std::string type;
    std::int64_t grains = 0;
    double lx = 0, lz = 0;
    double diameterMin = 0, diameterMax = 0;
    double grainMass = 0;
    double pressure = 0;
    std::string initialConfiguration;
};

struct PreparationSettings {
    double maxStrainRate = 0;
    double pressureTolerance = 0;
    double kineticEnergyPerGrain = 0;
    double maxTime = 0;
};

struct NumericsSettings {
    double stepsPerCollision = 0;  // n_c
    double skin = 0;
    std::string kernel;
    std::uint64_t seed = 0;
};

struct OutputSettings {
    std::string directory;
    std::int64_t thermoInterval = 0;
};

struct RunProfile {
    PackingSceneSettings scene;
    PreparationSettings preparation;
    ContactSettings contact;
    NumericsSettings numerics;
    double runDuration = 0;
    GuardLimits guards;
    std::int64_t guardInterval = 0;
    OutputSettings output;

    std::string resolvedToml;  // the whole profile, every default filled in
    std::string source;        // the file it was read from
};

}  // namespace dem2d
