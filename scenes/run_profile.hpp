// A run profile resolved from TOML: scene, contact law, numerics, guards and output.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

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

enum class ShearDrive { Velocity, Stress };

struct ShearCellSettings {
    double lx = 0;
    double layerThickness = 0;  // Delta
    double hB = 0, hM = 0;      // H_b, H_m
    double lineWidth = 0;
    double fillFraction = 0, insertFraction = 0;
    ShearDrive drive = ShearDrive::Velocity;
    double wallSpeed = 0;       // V
    double shearStress = 0;     // stress drive
    double wallMass = 0;        // 0 = mass of the wall's grains
    double wallDamping = 0;
    double yieldBulk = 0, yieldBand = 0;  // targets Y_b, Y_m
    double muC = 0;
    double controllerTime = 0;
    double measurementControllerTime = 0;  // 0: frozen during the measurement
    bool hasBand() const { return hM > 0; }
    double gap() const { return 2 * layerThickness + 2 * (hB + hM); }  // between the wall surfaces
};

// What holds the Lees-Edwards box: the height servo at the imposed normal stress (the ensemble
// mu(I) and phi(I) are defined in), or a fixed height (fixed packing fraction: I and mu measured).
enum class LeesEdwardsControl { Pressure, Volume };

struct LeesEdwardsSettings {
    double inertialNumber = 0;
    LeesEdwardsControl control = LeesEdwardsControl::Pressure;
    double servoResponse = 0;  // response time of the height servo (contact times t_c)
    double servoMaxRate = 0;   // its largest strain rate (imposed shear rate)
};

struct MeasureSettings {
    double transient = 0, duration = 0;  // (reduced, t0)
    std::int64_t sampleInterval = 0;
    double slabWidth = 0;
    std::int64_t blocks = 0;
    // adaptive length (targetObservable empty: exactly `duration`)
    std::string targetObservable;
    double targetRelativeError = 0;
    double minStrain = 0;
    double maxDuration = 0;  // (reduced, t0)
    double setPointTolerance = 0;  // largest |Y - target| of a steady shear cell (reduced)
    bool adaptive() const { return !targetObservable.empty(); }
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
    std::string precision;  // of the SIMD contact law: double, mixed, float
    std::uint64_t seed = 0;
    std::int64_t parallelMinGrains = 0;
};

struct OutputSettings {
    std::string directory;
    std::int64_t thermoInterval = 0;
    std::int64_t snapshotInterval = 0;
    std::int64_t checkpointInterval = 0;
    bool lammpsData = true;
    bool plots = true;
};

// What a run may ask of the machine, checked before any work (profile/profile_budget.hpp).
struct LimitSettings {
    double maxSteps = 0;      // steps of any phase, and of all together
    double maxMemoryGib = 0;  // 0: 80 % of this machine's memory
    double maxCoreHours = 0;  // the cost estimate at the nominal speed
};

struct RunProfile {
    PackingSceneSettings scene;
    PreparationSettings preparation;
    ContactSettings contact;
    NumericsSettings numerics;
    ShearCellSettings shearCell;
    LeesEdwardsSettings leesEdwards;
    MeasureSettings measure;
    GuardLimits guards;
    std::int64_t guardInterval = 0;
    OutputSettings output;
    LimitSettings limits;

    std::string resolvedToml;  // the whole profile, every default filled in
    std::string source;        // the file it was read from
    std::vector<std::string> warnings;  // settings outside the stability map's stable region (stability_bounds)
    std::vector<std::string> notes;     // what the loader chose for the profile (a calibrated mu_c), printed by a run
};

}  // namespace dem2d
