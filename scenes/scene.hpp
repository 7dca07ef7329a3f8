// What a scene is to a run: how its grains, box and stages are set up (generated from the
// profile and seed, or from a saved state by the scene's documented rule), what acts between
// steps, what it carries to the next run and what it adds to the run's summary.
#pragma once

#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "core/random.hpp"
#include "engine/operations.hpp"
#include "engine/simulation.hpp"
#include "io/checkpoint_file.hpp"
#include "measurements.hpp"
#include "packing_preparation.hpp"
#include "run_profile.hpp"
#include "starting_state.hpp"

namespace dem2d {

// What a scene is, fixed when it is made: its name, the rule of a start from a saved state (one
// line, printed when a run starts from one) and the observable whose two halves must agree for the
// run to count as steady.
struct SceneTraits {
    std::string_view name, stateRule, steadyObservable;
};

// Whether the scene reached the state it was asked for (walls at their geometry and not drifting,
// the pressure at its target, the set points held), one check per criterion: a run whose checks do
// not all pass is not steady, whatever its observables do.
struct SettleCheck {
    std::string name;
    bool ok = true;
    std::string detail;  // the measured value against the criterion
};

// The scene's judgement of a measurement: the strain accumulated so far in the region that matters
// (the box, the bulk's middle, the band; for measure.min_strain, reduced) and its settle checks.
struct SceneVerdict {
    double regionStrain = 0;
    std::vector<SettleCheck> settleChecks;
};

// Numbers the scene reports while it runs: the strain rate the progress meter shows (1/t0; 0 if
// none) and the columns of timeseries.csv only some scenes have (NaN where the scene has none).
struct SceneReadings {
    double strainRate = 0;
    double bulkPressureSetpoint = std::numeric_limits<double>::quiet_NaN();  // (P_w)
    double lineForce = std::numeric_limits<double>::quiet_NaN();             // (P_w d)
};

// A scene: its start (generate and prepare, or from a state, then begin), its operations around
// the step, its samples, its judgement and summary of the measurement, and its own saved state.
class Scene {
public:
    Scene(const RunProfile& profile, SceneTraits traits);
    virtual ~Scene() = default;
    Scene(const Scene&) = delete;
    Scene& operator=(const Scene&) = delete;

    std::string_view name() const { return traits_.name; }
    std::string_view stateRule() const { return traits_.stateRule; }
    std::string_view steadyObservable() const { return traits_.steadyObservable; }
    // The slab profiles' mu_c (Y = tau / (mu_c P)); the shear cell's calibration value.
    double muC() const { return profile_.shearCell.muC; }

    // Generated start: grains, box and stages from the profile and the seed, not yet prepared.
    virtual std::unique_ptr<Simulation> generate(Random& random) = 0;
    // Preparation of a generated start (periodic scenes: compression to the pressure);
    // progress(fraction) is called now and then. None by default.
    virtual std::optional<PreparationReport> prepare(Simulation& sim, const std::function<void(double)>& progress);
    // Start from a saved state by the scene's rule (stateRule: what is kept, what the scene sets);
    // throws SceneStateError where the state does not fit the scene.
    virtual std::unique_ptr<Simulation> fromState(StartingState state) = 0;
    // After generate + prepare or fromState, before the run's first step (LE imposes its shear).
    virtual void begin(Simulation&) {}

    // The scene's operations around the step (engine/operations.hpp): its controllers and servos,
    // each with its place and trigger, added to the run's list; they read the run's phases. None by
    // default.
    virtual void addOperations(Operations&, Simulation&, RunPhases) {}

    // One sample of the scene's observables into m.series (every sample_interval steps).
    virtual void sample(const Simulation& sim, Measurements& m) const = 0;
    virtual SceneReadings readings(const Simulation&) const { return {}; }
    virtual SceneVerdict verdict(const Simulation& sim, const Measurements& m) const = 0;

    // The scene's own exact state in a checkpoint, and back.
    virtual void save(FieldWriter&) const {}
    virtual void load(FieldReader&, Simulation&) {}
    // What the scene carries to a run that starts from this one's state (configuration files
    // and checkpoints hold it).
    virtual SceneState carriedState() const { return {}; }

    // The scene's entries in summary.toml from the measurement.
    virtual void summarize(const Simulation& sim, const Measurements& m, toml::table& summary) const = 0;

protected:
    // The simulation of a store and box under the profile's contact law and numerics, with the
    // state's contact springs restored.
    std::unique_ptr<Simulation> simulate(ParticleStore store, const PeriodicBox& box,
                                         std::vector<ContactRecord> history = {}) const;

    RunProfile profile_;
    ContactParams contact_;
    StepSettings step_;

private:
    SceneTraits traits_;
};

// The scene of profile.scene.type.
std::unique_ptr<Scene> makeScene(const RunProfile& profile);

// The step settings (time step, skin, kernel, guards) a profile asks for.
StepSettings stepSettingsOf(const RunProfile& profile, const ContactParams& contact);

}  // namespace dem2d
