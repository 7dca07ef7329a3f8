// The paper's shear cell (Fig. 1a): two rough walls of glued grains, pressure-controlled along z,
// grains between them, boundary layers whose body forces raise the bulk pressure to P_b, and the
// yield controller that sets P_b from the measured wall shear stress.
#pragma once

#include "core/particle_store.hpp"
#include "core/periodic_box.hpp"
#include "core/random.hpp"
#include "run_profile.hpp"
#include "scene.hpp"
#include "yield_controller.hpp"

namespace dem2d {

// A freshly generated cell, before it runs.
struct GeneratedShearCell {
    ParticleStore store;
    PeriodicBox box;
    WallPair walls;
    BodyForceBands bands;
    std::size_t freeGrains = 0;
};

// Walls: rows of grains of the scene's size distribution spanning shear_cell.lx,
// the bottom at z = 0, the top above a random insertion at insert_fraction of
// N = fill_fraction * L_x * gap / <grain area> grains (gap = 2 Delta + 2 (H_b + H_m)).
// Each wall is loaded by P_w L_x toward the grains and driven along x.
GeneratedShearCell buildShearCell(const RunProfile& profile, Random& random);

// The free grains a generated cell holds (fill_fraction of the gap), and its wall grains (two rows),
// as numbers that may be beyond any size the cell could have (the budget refuses those first).
double shearCellFreeGrains(const RunProfile& profile);
double shearCellWallGrains(const RunProfile& profile);

// Writes key (mean over the blocks with its standard error) and key_slope_per_t0 (the trend across
// the blocks, with its error) of a per-block estimator into a summary.
void insertBlockMeasure(toml::table& out, const std::string& key, const std::vector<double>& perBlock, double blockTime);

class ShearCellScene : public Scene {
public:
    static constexpr SceneTraits c_traits{
        "shear_cell",
        "kept: free grains (positions, velocities, spins), contact springs, the walls' grains, heights and z "
        "velocities, the averaged wall shear stress; set: walls' drive, mass, damping and load, the bands",
        sampled::c_wallShearStress.name};
    explicit ShearCellScene(const RunProfile& profile, SceneTraits traits = c_traits);
    std::unique_ptr<Simulation> generate(Random& random) override;
    // Keeps the free grains (positions, velocities, spins), the contact springs, the walls' grains,
    // heights and z velocities, and the carried average wall shear stress (the controller starts
    // from it); sets the walls' drive, mass, damping and load, and the bands, from the profile.
    // Refuses a state without two walls, of another L_x, or whose gap differs from the profile's
    // 2 Delta + 2 (H_b + H_m) by more than 10 % (a freshly inserted cell is ~8 % dilated).
    std::unique_ptr<Simulation> fromState(StartingState state) override;
    // The yield controller after every step (acting in the transient, or through the measurement with
    // measurement_controller_time), then the bands' forces set for the next step.
    void addOperations(Operations& ops, Simulation& sim, RunPhases phases) override;
    // the walls' relative speed over the gap, the controller's bulk pressure set point, the lines' force
    SceneReadings readings(const Simulation& sim) const override;
    // wall_normal_stress_Pw, wall_shear_stress_Pw, gap_d, and the shear rate of the middle of the
    // bulk (gammadot_mid_per_t0: least-squares slope of u_x(z) over the grains within
    // (H_b + H_m) / 2 of mid-gap; the micro-rheometer adds its band's)
    void sample(const Simulation& sim, Measurements& m) const override;
    void save(FieldWriter& w) const override;
    void load(FieldReader& r, Simulation& sim) override;
    SceneState carriedState() const override;
    void summarize(const Simulation& sim, const Measurements& m, toml::table& summary) const override;
    // The region's strain (regionObservable's rate times the measured time) and the settle checks: the
    // gap within 10 % of 2 Delta + 2 (H_b + H_m) (what a chained point accepts) and not drifting by
    // more than 1 % over the measurement, the wall normal stress at P_w, Y_b and Y_m within
    // measure.set_point_tolerance of their targets
    SceneVerdict verdict(const Simulation& sim, const Measurements& m) const override;

    const BodyForceBands& bands() const { return bands_; }
    const YieldController& controller() const { return controller_; }

    // The carried-state name of the controller's averaged wall shear stress.
    static constexpr const char* c_carriedShearStress = "shear_cell.wall_shear_stress_average_Pw";

protected:
    // The micro-rheometer's band: lines of grains at mid-gap +- H_m.
    virtual bool hasBand() const { return false; }
    // The observable of regionStrain: the bulk's middle here, the band in the micro-rheometer.
    virtual const SampledObservable& regionObservable() const { return sampled::c_gammadotMid; }
    // Entries of the band (micro-rheometer) from the measured profiles and the time-resolved ones
    // (blocks of blockTime t0).
    virtual void summarizeBand(const std::vector<double>& /*z*/, const ProfileColumn& /*Y*/,
                               const ProfileColumn& /*gammadot*/, const SlabProfiles::BlockValues& /*blocks*/,
                               double /*blockTime*/, toml::table&) const {}

    // Y_b (the bulk outside the band's lines, 1 d inside its edges) and Y_m (inside the lines) from the
    // averaged profiles; NaN before the profiles have two blocks
    struct MeasuredYields {
        MeanError bulk, band;
    };
    MeasuredYields measuredYields(const Measurements& m) const;

private:
    void attachStages(Simulation& sim, const WallPair& walls, const SceneState& carried);

    BodyForceBands bands_;
    YieldController controller_;
};

}  // namespace dem2d
