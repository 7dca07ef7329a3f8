// What each stage of the step touches against what the stage table declares (engine/step_stages.cpp):
// a stage may change only what it declares it writes, and it may read only what it declares it
// reads or writes. Each stage runs, mid-step, on two copies of one state; in one, a datum the stage
// does not declare is poisoned (NaN, and separately a shifted value); everything else must come out
// of the stage bit for bit the same as from the clean copy. The data are compared by grain id, so
// that a rebuild's re-sorting of the store is not taken for a write of velocities or forces.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "core/random.hpp"
#include "engine/operations.hpp"
#include "io/checkpoint_file.hpp"
#include "io/simulation_checkpoint.hpp"
#include "engine/simulation.hpp"
#include "engine/step_stages.hpp"
#include "profile/profile_loader.hpp"
#include "scenes/scene.hpp"
#include "test_profiles.hpp"

namespace dem2d {

// The stages one at a time, and the data they touch (a friend of Simulation).
struct StepStageProbe {
    static StepContext begin(Simulation& s) { return s.stepContext(); }
    static void run(Simulation& s, const StepStage& stage, StepContext& step) { (s.*stage.body)(step); }
    static ParticleStore& store(Simulation& s) { return s.store_; }
    static PeriodicBox& box(Simulation& s) { return s.box_; }
    static PairList& pairs(Simulation& s) { return s.neighbors_.pairs(); }
    static std::optional<WallPair>& walls(Simulation& s) { return s.walls_; }
    static ForceDiagnostics& diagnostics(Simulation& s) { return s.diagnostics_; }
    static std::vector<char>& moved(Simulation& s) { return s.movedChunks_; }
};

}  // namespace dem2d

using namespace dem2d;
using Probe = StepStageProbe;

namespace {

// steps into the micro-rheometer's run: its grains have settled onto the walls and touch
constexpr std::uint64_t c_steps = 20000;

constexpr StepData c_data[] = {c_velocities, c_positions, c_pairs, c_forces, c_walls};

const char* nameOf(StepData d) {
    switch (d) {
        case c_velocities: return "velocities";
        case c_positions: return "positions";
        case c_pairs: return "pairs";
        case c_forces: return "forces";
        case c_walls: return "walls";
    }
    return "?";
}

void appendBytes(std::string& out, const void* p, std::size_t n) { out.append(static_cast<const char*>(p), n); }
void appendDouble(std::string& out, double v) { appendBytes(out, &v, sizeof v); }

// One datum of a simulation as bytes, grains by id.
std::string snapshot(Simulation& sim, StepData d) {
    std::string out;
    ParticleStore& s = Probe::store(sim);
    auto perGrain = [&](auto read) {
        for (std::uint32_t id = 0; id < s.size(); ++id) appendDouble(out, read(s.indexOfId(id)));
    };
    switch (d) {
        case c_velocities:
            perGrain([&](std::size_t k) { return s.vx[k]; });
            perGrain([&](std::size_t k) { return s.vz[k]; });
            perGrain([&](std::size_t k) { return s.spinOf(k); });
            break;
        case c_positions: {
            perGrain([&](std::size_t k) { return s.x[k]; });
            perGrain([&](std::size_t k) { return s.z[k]; });
            const PeriodicBox& b = Probe::box(sim);
            for (double v : {b.lx, b.lz, b.shearOffset, b.shearVelocity, b.shearDisplacement}) appendDouble(out, v);
            const std::vector<char>& moved = Probe::moved(sim);
            appendBytes(out, moved.data(), moved.size());
            appendBytes(out, s.id.data(), s.size() * sizeof(s.id[0]));  // the store's order (a rebuild sorts it)
            break;
        }
        case c_pairs: {
            const PairList& list = Probe::pairs(sim);  // the listed pairs by ids, in list order
            for (std::size_t p = 0; p < list.size(); ++p)
                for (const std::int64_t k : {list.i[p], list.j[p]}) appendBytes(out, &s.id[static_cast<std::size_t>(k)], sizeof(s.id[0]));
            for (const ContactRecord& r : sim.neighborList().history(s)) {
                appendBytes(out, &r.idLow, sizeof r.idLow);
                appendBytes(out, &r.idHigh, sizeof r.idHigh);
                appendDouble(out, r.xi);
            }
            break;
        }
        case c_forces: {
            perGrain([&](std::size_t k) { return s.fx[k]; });
            perGrain([&](std::size_t k) { return s.fz[k]; });
            perGrain([&](std::size_t k) { return s.torqueOf(k); });
            const ForceDiagnostics& g = Probe::diagnostics(sim);
            for (double v : {g.maxOverlapFraction, g.virialXX, g.virialZZ, g.virialXZ, g.virialZX}) appendDouble(out, v);
            appendBytes(out, &g.contacts, sizeof g.contacts);
            break;
        }
        case c_walls:
            if (const auto& w = Probe::walls(sim))
                for (const RigidWall* wall : {&w->bottom, &w->top})
                    for (double v : {wall->z, wall->vx, wall->vz, wall->contactFx, wall->contactFz}) appendDouble(out, v);
            break;
    }
    return out;
}

// Every floating-point value of one datum replaced by poison(value).
template <class Poison>
void poisonDatum(Simulation& sim, StepData d, Poison poison) {
    ParticleStore& s = Probe::store(sim);
    auto all = [&](auto& field) {  // the live grains only: the padding stays as the kernels expect it
        for (std::size_t k = 0; k < s.size(); ++k) field[k] = poison(field[k]);
    };
    switch (d) {
        case c_velocities:
            all(s.vx), all(s.vz);
            if (s.hasRotation()) all(s.omega);
            break;
        case c_positions: {
            all(s.x), all(s.z);
            PeriodicBox& b = Probe::box(sim);
            for (double* v : {&b.lx, &b.lz, &b.shearOffset, &b.shearVelocity, &b.shearDisplacement}) *v = poison(*v);
            break;
        }
        case c_pairs:
            for (double& xi : Probe::pairs(sim).xi) xi = poison(xi);
            break;
        case c_forces: {
            all(s.fx), all(s.fz);
            if (s.hasRotation()) all(s.torque);
            ForceDiagnostics& g = Probe::diagnostics(sim);
            for (double* v : {&g.maxOverlapFraction, &g.virialXX, &g.virialZZ, &g.virialXZ, &g.virialZX}) *v = poison(*v);
            break;
        }
        case c_walls:
            if (auto& w = Probe::walls(sim))
                for (RigidWall* wall : {&w->bottom, &w->top})
                    for (double* v : {&wall->z, &wall->vx, &wall->vz, &wall->contactFx, &wall->contactFz}) *v = poison(*v);
            break;
    }
}

// A scene's state some steps into its run (its operations acting, as in a transient), saved as a
// checkpoint is, so that every copy of it restores the same bits.
struct SavedState {
    RunProfile profile;
    std::vector<char> payload;
};

SavedState running(const char* profileText, std::uint64_t steps) {
    SavedState saved{loadProfileFromString(profileText, "stage-access"), {}};
    std::unique_ptr<Scene> scene = makeScene(saved.profile);
    Random random(saved.profile.numerics.seed);
    std::unique_ptr<Simulation> sim = scene->generate(random);
    scene->prepare(*sim, {});
    scene->begin(*sim);
    Operations ops;
    const std::uint64_t endless = std::numeric_limits<std::uint64_t>::max();
    scene->addOperations(ops, *sim, RunPhases{&endless, &endless});
    for (std::uint64_t k = 0; k < steps; ++k) ops.step(*sim);
    REQUIRE(sim->forces().contacts > 10);  // a state with contacts: the contact stage has something to read
    FieldWriter w;
    writeSimulationFields(w, *sim);
    scene->save(w);
    saved.payload = w.bytes();
    return saved;
}

// The saved state restored, a step begun and its stages before `stage` run.
struct MidStep {
    std::unique_ptr<Scene> scene;
    std::unique_ptr<Simulation> sim;
    StepContext step;
};

MidStep midStep(const SavedState& saved, std::size_t stage, bool forceRebuild) {
    const ContactParams contact = deriveContactParams(saved.profile.contact, saved.profile.scene.grainMass);
    FieldReader r(saved.payload, "stage-access");
    MidStep m;
    m.scene = makeScene(saved.profile);
    m.sim = std::make_unique<Simulation>(readSimulationFields(r, contact, stepSettingsOf(saved.profile, contact)));
    m.scene->load(r, *m.sim);
    m.step = Probe::begin(*m.sim);
    for (std::size_t k = 0; k < stage; ++k) Probe::run(*m.sim, stepStages()[k], m.step);
    if (forceRebuild) std::fill(m.step.moved.begin(), m.step.moved.end(), 1);
    return m;
}

// Runs every stage of a scene's step on a clean and on poisoned copies; what it finds undeclared.
std::vector<std::string> undeclaredAccess(const SavedState& saved, bool forceRebuild, std::vector<std::string>& writesSeen) {
    std::vector<std::string> found;
    const auto stages = stepStages();
    for (std::size_t s = 0; s < stages.size(); ++s) {
        const StepStage& stage = stages[s];
        MidStep clean = midStep(saved, s, forceRebuild);
        std::vector<std::string> before;
        for (StepData d : c_data) before.push_back(snapshot(*clean.sim, d));
        Probe::run(*clean.sim, stage, clean.step);
        for (std::size_t k = 0; k < std::size(c_data); ++k) {
            const bool changed = snapshot(*clean.sim, c_data[k]) != before[k];
            if (changed && !(stage.writes & c_data[k]))
                found.push_back(std::string(stage.name) + " writes undeclared " + nameOf(c_data[k]));
            if (changed) writesSeen.push_back(std::string(stage.name) + ":" + nameOf(c_data[k]));
        }
        for (StepData poisoned : c_data) {
            if ((stage.reads | stage.writes) & poisoned) continue;
            for (int variant = 0; variant < 2; ++variant) {
                MidStep dirty = midStep(saved, s, forceRebuild);
                if (variant == 0) poisonDatum(*dirty.sim, poisoned, [](double) { return std::numeric_limits<double>::quiet_NaN(); });
                else poisonDatum(*dirty.sim, poisoned, [](double v) { return 1.5 * v + 0.25; });
                Probe::run(*dirty.sim, stage, dirty.step);
                for (StepData d : c_data)
                    if (d != poisoned && snapshot(*dirty.sim, d) != snapshot(*clean.sim, d))
                        found.push_back(std::string(stage.name) + " reads undeclared " + nameOf(poisoned) + " (its " +
                                        nameOf(d) + " moved, poisoned with " + (variant == 0 ? "NaN" : "a shift") + ")");
            }
        }
    }
    return found;
}

bool seen(const std::vector<std::string>& writes, const std::string& what) {
    return std::find(writes.begin(), writes.end(), what) != writes.end();
}

}  // namespace

TEST_SUITE("unit") {
    TEST_CASE("every stage touches only what the stage table declares: micro-rheometer (walls and body forces)") {
        std::vector<std::string> writes;
        const SavedState saved = running(test::profiles::threadedMicrorheometer, c_steps);
        std::vector<std::string> found = undeclaredAccess(saved, false, writes);
        const std::vector<std::string> rebuilt = undeclaredAccess(saved, true, writes);
        found.insert(found.end(), rebuilt.begin(), rebuilt.end());
        for (const std::string& f : found) MESSAGE(f);
        CHECK(found.empty());
        // the probe sees writes at all: each stage's main datum changed (else the check is blind)
        for (const char* w : {"walls_first_kick:velocities", "kick_drift:positions", "kick_drift:velocities",
                              "advance_walls_box:walls", "rebuild:pairs", "contacts:forces", "contacts:pairs",
                              "walls_bodies:forces", "walls_bodies:walls", "final_kick:velocities", "walls_last_kick:walls"}) {
            const std::string write = w;
            CAPTURE(write);
            CHECK(seen(writes, write));
        }
    }

    TEST_CASE("every stage touches only what the stage table declares: Lees-Edwards box (a sheared box)") {
        std::vector<std::string> writes;
        std::vector<std::string> found = undeclaredAccess(running(test::profiles::threadedShearBox, 200), true, writes);
        for (const std::string& f : found) MESSAGE(f);
        CHECK(found.empty());
        CHECK(seen(writes, "advance_walls_box:positions"));  // the images' offset
        CHECK(seen(writes, "rebuild:pairs"));
    }

    TEST_CASE("the probe finds an undeclared read: a stage table without the contacts' velocities fails") {
        // what the table said before the contacts stage declared its read of the velocities: the
        // poisoning must catch it, or the checks above could pass by seeing nothing
        const SavedState saved = running(test::profiles::threadedMicrorheometer, c_steps);
        MidStep clean = midStep(saved, 4, false);
        MidStep dirty = midStep(saved, 4, false);
        REQUIRE(std::string(stepStages()[4].name) == "contacts");
        poisonDatum(*dirty.sim, c_velocities, [](double v) { return 1.5 * v + 0.25; });
        Probe::run(*clean.sim, stepStages()[4], clean.step);
        Probe::run(*dirty.sim, stepStages()[4], dirty.step);
        CHECK(snapshot(*dirty.sim, c_forces) != snapshot(*clean.sim, c_forces));
    }
}
