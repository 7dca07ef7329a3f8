// The engine: grain store, box, neighbour list and the step pipeline (kick, drift, rebuild
// when needed, contact forces, walls, body forces, kick, guards), its stages declared once in a
// table run in order, on one thread or (the parallel path) over a ThreadTeam
// (step_stages.cpp and thread_team.cpp: the one place that touches OpenMP). A scene attaches only
// the stages it uses; an absent stage costs nothing. Knows no scene, no file and no profile.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/contact_params.hpp"
#include "core/force_diagnostics.hpp"
#include "core/neighbor_list.hpp"
#include "core/particle_store.hpp"
#include "core/periodic_box.hpp"
#include "core/stability_guard.hpp"
#include "core/velocity_verlet.hpp"
#include "kernels/body_forces.hpp"
#include "kernels/kernel_table.hpp"
#include "kernels/rigid_walls.hpp"
#include "block_order.hpp"
#include "body_force_bands.hpp"
#include "stress_tensor.hpp"
#include "wall_pair.hpp"

namespace dem2d {

struct StepSettings {
    double dt = 0;                   // (reduced, t0)
    double skin = 0.3;               // (reduced, d)
    Backend backend = Backend::Reference;
    std::string kernelName;          // a variant by name (kernel table); empty: the backend's best
    const ContactKernel* kernel = nullptr;  // a kernel given directly (wins over both; tests' planted variants)
    Precision precision = Precision::Double;  // of the backend's best (ignored with kernelName)
    // Below this many grains the step runs sequentially even with several threads:
    // the thread team's fixed cost per step outweighs the gain on small systems.
    std::size_t parallelMinGrains = 8000;
    GuardLimits guards{0.1, 1e3};
    std::int64_t guardInterval = 50;  // steps between guard checks
};

// The largest overlap delta / (R_i + R_j) seen at any step of an interval, and its pair.
struct OverlapPeak {
    double fraction = 0;
    std::uint32_t idI = 0, idJ = 0;
};

// Wall time spent in each stage of the step, when timing is on (seconds, measured by the thread
// that runs the stage table: they add up to the step).
struct StageTimes {
    double kickDrift = 0;    // first half kick, drift, rebuild test
    double rebuild = 0;      // neighbour-list rebuilds
    double contacts = 0;     // contact forces (the kernel)
    double wallsBodies = 0;  // wall sums and body-force bands
    double kick = 0;         // second half kick (grains and walls)
    double guards = 0;       // overlap peak and the guard checks
    std::uint64_t steps = 0;
};

struct StepContext;  // one step's shared state (step_stages.hpp)
struct StepStage;    // a row of the stage table (step_stages.hpp)
class ThreadTeam;    // the in-order parallel path's threads (thread_team.hpp)

class Simulation {
public:
    // Everything beyond the grain store that the next step depends on, for checkpoints.
    struct SavedState {
        NeighborList::State list;
        ForceDiagnostics diagnostics;
        std::uint64_t steps = 0;
        std::optional<WallPair> walls;
    };
    // Rebuilds a simulation exactly as saved (no re-sort, no force evaluation), so
    // that it continues bitwise as the original would have.
    static Simulation restored(ParticleStore store, const PeriodicBox& box, const ContactParams& contact,
                               const StepSettings& settings, SavedState state);

    // Builds the neighbour list and the initial forces; `history` restores the tangential springs
    // of a saved state (by stable ids). The initial forces leave the springs as they are.
    Simulation(ParticleStore store, const PeriodicBox& box, const ContactParams& contact, const StepSettings& settings,
               std::vector<ContactRecord> history = {});

    // One velocity-Verlet step. Throws InstabilityError when a guard trips. On the thread team
    // inside withThreadTeam (or run); outside one, in order on this thread (the same bits).
    void step();
    // steps steps; on the parallel path inside one OpenMP region (no fork and join per step)
    void run(std::uint64_t steps);
    // Calls body once, on this thread; on the parallel path inside one OpenMP region whose other
    // threads serve the steps taken in body (a ThreadTeam), so that a driver's step loop pays no
    // fork and join per step. Exceptions thrown by body are rethrown here, unchanged. Inside
    // another OpenMP region, or in body for another simulation, the steps run in order.
    void withThreadTeam(const std::function<void()>& body);
    // whether a step takes the thread team (more than one thread, a colour-parallel kernel and at
    // least parallel_min_grains grains)
    bool parallelStep() const;

    // Stages a scene may attach.
    void attachWalls(const WallPair& walls);
    void setBodyForces(const BodyForceBands& bands);
    // Lees-Edwards shear rate (the box must be periodic in z); 0 stops the images.
    void setShearRate(double gammadot);

    // Scales the box and every position by (sx, sz) (affine compression or dilation).
    void deformAffinely(double sx, double sz);

    ParticleStore& store() { return store_; }
    const ParticleStore& store() const { return store_; }
    const PeriodicBox& box() const { return box_; }
    PeriodicBox& box() { return box_; }
    NeighborList& neighborList() { return neighbors_; }
    const NeighborList& neighborList() const { return neighbors_; }
    const ContactParams& contact() const { return contact_; }
    const ContactKernel& kernel() const { return *kernel_; }
    const ForceDiagnostics& forces() const { return diagnostics_; }
    // Largest overlap over every step since the last resetOverlapPeak() (not checkpointed: a
    // resumed run starts a new interval). The guard keeps its own interval, so that an overlap
    // between two guard checks is not missed.
    const OverlapPeak& overlapPeak() const { return samplePeak_; }
    void resetOverlapPeak() { samplePeak_ = {}; }
    const std::optional<WallPair>& walls() const { return walls_; }
    std::optional<WallPair>& walls() { return walls_; }
    const std::optional<BodyForceBands>& bodyForces() const { return bands_; }
    // Grains loaded by each band at the last step: bottom layer, top layer, lower line, upper line.
    const std::size_t* bandCounts() const { return bandCounts_; }
    // The bands as applied at the last step (same order); each grain of band k got total / count.
    const ForceBand* lastBands() const { return lastBands_; }
    double shearRate() const { return box_.lz > 0 && box_.periodicZ ? box_.shearVelocity / box_.lz : 0; }
    double dt() const { return settings_.dt; }
    double time() const { return static_cast<double>(steps_) * settings_.dt; }
    std::uint64_t steps() const { return steps_; }

    StressTensor stress() const;
    // sigma_zz at the end of the last step without a pass over the grains: the contact virial of the
    // force evaluation plus the kinetic part summed by the step's last half kick (chunk by chunk,
    // merged in chunk order: the same bits for every thread count). Needs trackStressZZ(true), which
    // costs the kick a multiply-add per grain; equals stress().zz up to the order of the sum.
    void trackStressZZ(bool on);
    double stressZZ() const;
    // P = -trace(sigma)/2 from the last force evaluation (reduced, P_w).
    double pressure() const { return stress().pressure(); }

    // Recomputes the list and forces from the current state (after the state was changed from
    // outside). The springs are not advanced: the forces are those of the state as it is.
    void refreshForces();

    // Times each stage of the step, on either path (two clock reads per stage: off by default).
    // For the benchmarks' stage breakdown.
    void setStageTiming(bool on) { timing_ = on; }
    const StageTimes& stageTimes() const { return stageTimes_; }

    // Threads the step pipeline uses (OpenMP); 1 runs the sequential path.
    static int threads();

private:
    struct RestoreTag {};
    friend struct StepStageTable;  // the stage table (step_stages.cpp) names the stage bodies
    friend struct StepStageProbe;  // tests/test_stage_access.cpp runs the stages one at a time
    // Runs the stage table once, in order: on this thread, or each stage's loops spread over the
    // thread team that leads the steps.
    void runStages();
    // A step's shared state before its first stage (the rebuild flags cleared, the team if any).
    StepContext stepContext();
    // The stage bodies, one row each of the table (step_stages.cpp).
    void stageWallsFirstKick(StepContext& step);
    void stageKickDrift(StepContext& step);
    void stageAdvanceWallsAndBox(StepContext& step);
    void stageRebuild(StepContext& step);
    void stageContacts(StepContext& step);
    void stageWallsAndBodies(StepContext& step);
    void stageFinalKick(StepContext& step);
    void stageWallsLastKick(StepContext& step);
    // springDt advances the tangential springs: dt in a step, 0 to evaluate a given state
    // on `team` (none: in order on this thread)
    void contactForcesByColour(double springDt, ThreadTeam* team);
    const BlockOrder& blockOrder(const ThreadTeam& team);  // the contact blocks' order for the team, rebuilt with the list
    void bodyAndWallForces();
    void kickAndDriftGrains(GrainRange range);  // the step's first half kick and drift, one pass
    void kickGrains(GrainRange range);  // half kick with or without spins, as the scene needs
    // the step's last half kick of chunk k; with trackStressZZ, its m v_z^2 goes to kineticZZChunks_[k]
    void finalKickChunk(std::size_t k);
    void mergeKineticZZ();
    void kickWalls();
    Simulation(RestoreTag, ParticleStore store, const PeriodicBox& box, const ContactParams& contact,
               const StepSettings& settings);
    // Forces from scratch (cleared first); evaluateForces expects them cleared (the step's fused
    // kick and drift does it).
    void computeForces(double springDt);
    void evaluateForces(double springDt);
    // The box at the end of this step: Lees-Edwards images advanced by one dt.
    PeriodicBox boxAfterStep() const;

    ParticleStore store_;
    PeriodicBox box_;
    ContactParams contact_;
    StepSettings settings_;
    const ContactKernel* kernel_;
    Rotation rotation_;
    NeighborList neighbors_;
    ForceDiagnostics diagnostics_;
    std::optional<WallPair> walls_;
    std::optional<BodyForceBands> bands_;
    std::size_t bandCounts_[4] = {0, 0, 0, 0};
    ForceBand lastBands_[4] = {};
    std::vector<ForceDiagnostics> chunkDiagnostics_;
    BlockOrder blockOrder_;
    std::vector<char> movedChunks_;  // the step's rebuild test per grain chunk (StepContext::moved)
    bool trackStressZZ_ = false;
    std::vector<double> kineticZZChunks_;
    double kineticZZ_ = 0;  // sum of m v_z^2 at the end of the last step (with trackStressZZ_)
    OverlapPeak guardPeak_, samplePeak_;
    bool timing_ = false;
    StageTimes stageTimes_;
    ThreadTeam* team_ = nullptr;  // the team leading this simulation's steps, while one does
    std::uint64_t steps_ = 0;
};

}  // namespace dem2d
