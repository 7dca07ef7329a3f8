// The step's stage table and its one runner, the stage bodies, and the contact forces block by
// block: with thread_team.cpp, the one place in dem2d that touches OpenMP.
#include "step_stages.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <functional>
#include <iterator>

#include <omp.h>

#include "block_order.hpp"
#include "work_chunks.hpp"

namespace dem2d {

// The step, declared once. Order is execution order; reads and writes are the whole truth of what
// a stage touches (tests/test_stage_access.cpp poisons the rest and checks nothing changed).
struct StepStageTable {
    static constexpr StepStage c_rows[] = {
        // the walls first: their grains' velocities are set before the grains drift
        {"walls_first_kick", c_forces, c_velocities | c_walls, &Simulation::stageWallsFirstKick, &StageTimes::kickDrift},
        // kick, drift, clear the forces and test for a rebuild, chunk by chunk while it is in cache
        {"kick_drift", c_walls, c_velocities | c_positions | c_forces, &Simulation::stageKickDrift, &StageTimes::kickDrift},
        {"advance_walls_box", 0, c_walls | c_positions, &Simulation::stageAdvanceWallsAndBox, &StageTimes::kickDrift},
        {"rebuild", 0, c_positions | c_pairs, &Simulation::stageRebuild, &StageTimes::rebuild},
        // the law's dashpot and the springs' increments read the grains' velocities and spins
        {"contacts", c_positions | c_velocities, c_pairs | c_forces, &Simulation::stageContacts, &StageTimes::contacts},
        {"walls_bodies", c_positions, c_forces | c_walls, &Simulation::stageWallsAndBodies, &StageTimes::wallsBodies},
        {"final_kick", c_forces, c_velocities, &Simulation::stageFinalKick, &StageTimes::kick},
        {"walls_last_kick", c_forces, c_velocities | c_walls, &Simulation::stageWallsLastKick, &StageTimes::kick},
    };
};

std::span<const StepStage> stepStages() { return StepStageTable::c_rows; }

namespace {

constexpr std::size_t c_stageCount = std::size(StepStageTable::c_rows);

// Pieces 0 .. count - 1 of a stage: over the thread team, or in order here. The pieces are the same
// either way, so the results do not depend on the path. One piece runs in place: handing it to
// another thread shares nothing.
template <class Body>
void forEachPiece(ThreadTeam* team, std::size_t pieces, Body&& body) {
    if (pieces < 2 || team == nullptr) {
        for (std::size_t k = 0; k < pieces; ++k) body(k);
        return;
    }
    team->forEach(pieces, PieceBody(body));
}

template <class Body>
void forEachGrainChunk(const StepContext& step, std::size_t grains, Body&& body) {
    forEachPiece(step.team, chunks(grains, c_grainChunk), body);
}

GrainRange chunkRange(std::size_t k, std::size_t grains) {
    return {k * c_grainChunk, std::min(grains, (k + 1) * c_grainChunk)};
}

// team_ for as long as a ThreadTeam leads: it leads this simulation's steps and no others
struct LeadingTeam {
    ThreadTeam*& slot;
    LeadingTeam(ThreadTeam*& s, ThreadTeam& team) : slot(s) { slot = &team; }
    ~LeadingTeam() { slot = nullptr; }
    LeadingTeam(const LeadingTeam&) = delete;
    LeadingTeam& operator=(const LeadingTeam&) = delete;
};

}  // namespace

int Simulation::threads() { return omp_get_max_threads(); }

void Simulation::withThreadTeam(const std::function<void()>& body) {
    // inside a region: its threads are not ours to lead, and the steps run in order
    if (!parallelStep() || omp_in_parallel() || team_ != nullptr) return body();
    ThreadTeam team;
    const LeadingTeam leading(team_, team);
    team.lead(body);
}

StepContext Simulation::stepContext() {
    StepContext step;
    step.after = boxAfterStep();
    movedChunks_.assign(chunks(store_.size(), c_grainChunk), 0);  // kept: no allocation per step
    step.moved = movedChunks_;
    step.team = parallelStep() ? team_ : nullptr;
    return step;
}

void Simulation::runStages() {
    StepContext step = stepContext();
    if (!timing_) {
        for (const StepStage& stage : StepStageTable::c_rows) (this->*stage.body)(step);
        return;
    }
    std::array<double, c_stageCount> seconds{};
    for (std::size_t s = 0; s < c_stageCount; ++s) {
        const auto start = std::chrono::steady_clock::now();
        (this->*StepStageTable::c_rows[s].body)(step);
        seconds[s] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }
    for (std::size_t s = 0; s < c_stageCount; ++s) stageTimes_.*(StepStageTable::c_rows[s].slot) += seconds[s];
}

void Simulation::stageWallsFirstKick(StepContext&) { kickWalls(); }

void Simulation::stageKickDrift(StepContext& step) {
    const std::size_t n = store_.size();
    forEachGrainChunk(step, n, [&](std::size_t k) {
        const GrainRange r = chunkRange(k, n);
        kickAndDriftGrains(r);
        // in order, once a chunk moved too far the later ones need not be tested
        const bool known = !step.parallel() && k > 0 && step.moved[k - 1];
        step.moved[k] = known || neighbors_.movedTooFar(store_, step.after, r.begin, r.end) ? 1 : 0;
    });
}

void Simulation::stageAdvanceWallsAndBox(StepContext& step) {
    if (walls_) {
        walls_->bottom.z += settings_.dt * walls_->bottom.vz;
        walls_->top.z += settings_.dt * walls_->top.vz;
    }
    box_ = step.after;
}

void Simulation::stageRebuild(StepContext& step) {
    if (std::find(step.moved.begin(), step.moved.end(), 1) == step.moved.end()) return;
    // the list's pieces (cell search, colour segments, history) as the stages' other pieces run
    neighbors_.rebuild(store_, box_, [&](std::size_t count, const std::function<void(std::size_t)>& body) {
        forEachPiece(step.team, count, body);
    });
}

void Simulation::stageContacts(StepContext& step) {
    diagnostics_.clear();  // the forces were cleared by the kick and drift
    contactForcesByColour(settings_.dt, step.team);
}

void Simulation::stageWallsAndBodies(StepContext&) { bodyAndWallForces(); }

void Simulation::stageFinalKick(StepContext& step) {
    forEachGrainChunk(step, store_.size(), [&](std::size_t k) { finalKickChunk(k); });
    mergeKineticZZ();
}

void Simulation::stageWallsLastKick(StepContext&) { kickWalls(); }

// Contact forces block by block; inside a block its colour segments run in order. On the team the
// blocks are one ordered loop (block_order.hpp); otherwise in order, phase by phase. Diagnostics
// are kept per block and merged in block order, so nothing depends on the thread count.
void Simulation::contactForcesByColour(double springDt, ThreadTeam* team) {
    PairList& pairs = neighbors_.pairs();
    if (!kernel_->colourParallel()) {
        kernel_->compute(contact_, store_, pairs, box_, springDt, {0, pairs.size()}, diagnostics_);
        return;
    }
    chunkDiagnostics_.assign(pairs.blocks(), ForceDiagnostics{});
    auto block = [&](std::size_t b) {
        for (std::size_t seg = pairs.blockSegmentStart[b]; seg < pairs.blockSegmentStart[b + 1]; ++seg)
            kernel_->compute(contact_, store_, pairs, box_, springDt, {pairs.colourStart[seg], pairs.colourStart[seg + 1]},
                             chunkDiagnostics_[b]);
    };
    const auto members = team != nullptr ? static_cast<std::size_t>(team->members()) : 1;
    if (members > 1 && pairs.blocks() > 1 && chunks(store_.size(), c_grainChunk) >= members) {
        // the team: every block as soon as the blocks before it that share its grains are done.
        // Not with fewer grain chunks than members: a member would own no grains, and every block
        // it took would move its grains' forces to another core and back (2000 grains: 1.4x slower)
        team->forEachInOrder(pairs.blocks(), PieceBody(block), blockOrder(*team).pieces());
    } else {
        for (std::size_t b = 0; b < pairs.blocks(); ++b) block(b);
    }
    for (const auto& part : chunkDiagnostics_) mergeDiagnostics(diagnostics_, part);
}

// The contact stage's block order for the team leading the steps, rebuilt with the list. Member m
// takes first the blocks whose first grain lies in the grain chunks it kicks and drifts (a
// contiguous share of the chunks, as the team splits a loop), so that a grain's forces are
// written on the core that reads them next. Only the order of claims depends on the shares.
const BlockOrder& Simulation::blockOrder(const ThreadTeam& team) {
    const PairList& pairs = neighbors_.pairs();
    const auto members = static_cast<std::size_t>(team.members());
    const bool stale = blockOrder_.builtForRebuild != neighbors_.rebuildCount() ||
                       blockOrder_.predecessorStart.size() != pairs.blocks() + 1;
    if (stale) {
        findBlockPredecessors(blockOrder_, pairs, store_.size());
        blockOrder_.builtForRebuild = neighbors_.rebuildCount();
    }
    if (stale || blockOrder_.shareStart.size() != members + 1) {
        const std::size_t grainChunks = chunks(store_.size(), c_grainChunk);
        std::vector<std::size_t> firstGrain(members + 1, store_.size());
        for (std::size_t m = 0; m < members; ++m)
            firstGrain[m] = std::min(store_.size(), ThreadTeam::shareBegin(grainChunks, m, members) * c_grainChunk);
        shareBlocks(blockOrder_, pairs, firstGrain);
    }
    return blockOrder_;
}

}  // namespace dem2d
