// One run of a profile from scene building to outputs: phases (preparation, transient with
// controllers, measurement), periodic outputs, checkpoints, and resumption from a checkpoint.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "analysis/slab_profiles.hpp"
#include "run_profile.hpp"
#include "shear_cell_scene.hpp"
#include "simulation.hpp"

namespace dem2d {

class RunSession {
public:
    // Builds the profile's scene in `directory` and prepares it (compression for
    // periodic scenes); writes profile.toml.
    static RunSession start(const RunProfile& profile, const std::filesystem::path& directory, bool quiet);

    // Continues the run saved in directory/checkpoint.dem2d under directory/profile.toml.
    // Throws CheckpointError (nothing written) if the checkpoint is damaged.
    static RunSession resume(const std::filesystem::path& directory, bool quiet);

    // Runs to the end of the measurement (or until a guard trips, or SIGINT/SIGTERM),
    // writes the outputs; returns the exit code (0 done, 3 unstable, 128 + signal).
    // stopAfterStep: stop (with a checkpoint, as on a signal) once this step is done; 0 = never.
    int run(std::uint64_t stopAfterStep = 0);

    const Simulation& simulation() const { return *sim_; }

private:
    RunSession() = default;
    void afterStep();
    void sample();
    void writeCheckpoint() const;
    void loadCheckpoint();
    void writeOutputs(const std::string& status) const;
    std::string thermoRow() const;
    std::string summary(const std::string& status) const;
    double wallShearStress() const;
    double wallNormalStress() const;
    double zOrigin() const;

    RunProfile profile_;
    std::filesystem::path dir_;
    bool quiet_ = false;
    std::unique_ptr<Simulation> sim_;
    bool shearCell_ = false, leesEdwards_ = false;
    YieldController controller_;
    BodyForceBands bands_;
    std::uint64_t transientEnd_ = 0, measureEnd_ = 0;
    std::optional<SlabProfiles> profiles_;
    std::string timeseries_;
    // per-sample scalars during measurement, for block errors
    std::vector<double> sampledWallNormal_, sampledWallShear_, sampledGap_;
    std::vector<double> sampledPressure_, sampledShear_, sampledPacking_;
    double wallSeconds_ = 0;  // compute time spent so far, all sessions (s)
    std::uint64_t stepsThisSession_ = 0;
    double sessionSeconds_ = 0;
    std::string preparationFailure_;  // a guard tripped while preparing
};

}  // namespace dem2d
