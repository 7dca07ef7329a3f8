// What a profile asks of the machine, estimated before any work: the steps of each phase, the
// memory and the cost, each checked against the profile's [limits]. The loader refuses a profile
// outside them, naming the key that asks too much; a run from a saved state checks again once it
// knows the state's grain count, still before anything is written.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "scenes/run_profile.hpp"

namespace dem2d {

struct ProfileBudget {
    double dt = 0;                // t_c / n_c (reduced, t0)
    double grains = 0;            // 0 where they come from a state file not read yet
    double preparationSteps = 0;  // at most (preparation.max_time), periodic scenes that generate their packing
    double transientSteps = 0, measurementSteps = 0;  // the measurement's longest (an adaptive run's max_duration)
    double samples = 0, slabs = 0, blocks = 0;        // what the measurement keeps
    // memory by part (bytes): grains and their list, the insertion's grid, slab profiles, samples, time series
    double grainBytes = 0, gridBytes = 0, profileBytes = 0, sampleBytes = 0, seriesBytes = 0;

    double totalSteps() const { return preparationSteps + transientSteps + measurementSteps; }
    double memoryBytes() const { return grainBytes + gridBytes + profileBytes + sampleBytes + seriesBytes; }
    double coreHours() const;
    // "N steps (preparation <= a, transient b, measurement c), ~X MiB, ~Y core-h at 50 ns/particle-step"
    std::string summary() const;
};

// The nominal speed the cost estimate uses: the median ns_per_particle_step of the 307 runs committed
// under docs/results (14 to 405, median 52: campaigns two points at a time on a 2-core machine,
// sampling included).
inline constexpr double c_nominalNsPerParticleStep = 50;

// The estimate; grains > 0 replaces the profile's own count (a state's grains, once read).
ProfileBudget estimateBudget(const RunProfile& profile, double grains = 0);

struct BudgetProblem {
    std::string key;      // the profile key that asks too much
    std::string message;  // what, in numbers with units, and which limit
    bool warning = false; // a run that goes on but will not do what it is meant to (said, not refused)
};

// Every limit the estimate exceeds (empty when the profile fits), and the warnings.
std::vector<BudgetProblem> budgetProblems(const RunProfile& profile, const ProfileBudget& budget);

// The machine's physical memory (bytes), and the limit limits.max_memory_gib = 0 stands for.
double machineMemoryBytes();
double memoryLimitBytes(const LimitSettings& limits);

}  // namespace dem2d
