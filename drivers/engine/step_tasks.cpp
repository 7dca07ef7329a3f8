// The step as an OpenMP task graph, and the contact forces phase by phase: the one place in
// dem2d that creates OpenMP tasks.
#include <algorithm>
#include <exception>
#include <vector>

#include <omp.h>

#include "simulation.hpp"
#include "work_chunks.hpp"

namespace dem2d {

int Simulation::threads() { return omp_get_max_threads(); }

// Contact forces phase by phase: the blocks of a phase share no grain and run as a
// taskloop (its implicit taskgroup is the barrier before the next phase); inside a
// block its colour segments run in order. Diagnostics are kept per block and merged
// in block order, so nothing depends on the thread count. Creates no tasks but the
// taskloop, which the pipeline's task owns.
void Simulation::contactForcesByColour(double springDt) {
    PairList& pairs = neighbors_.pairs();
    if (!kernel_->colourParallel()) {
        kernel_->compute(contact_, store_, pairs, box_, springDt, {0, pairs.size()}, diagnostics_);
        return;
    }
    chunkDiagnostics_.assign(pairs.blocks(), ForceDiagnostics{});
    for (std::size_t k = 0; k < pairs.phases(); ++k) {
        const auto first = static_cast<long>(pairs.phaseBlockStart[k]);
        const auto last = static_cast<long>(pairs.phaseBlockStart[k + 1]);
#pragma omp taskloop default(shared) grainsize(1) if (threads() > 1)
        for (long b = first; b < last; ++b) {
            const auto block = static_cast<std::size_t>(b);
            for (std::size_t seg = pairs.blockSegmentStart[block]; seg < pairs.blockSegmentStart[block + 1]; ++seg)
                kernel_->compute(contact_, store_, pairs, box_, springDt,
                                 {pairs.colourStart[seg], pairs.colourStart[seg + 1]}, chunkDiagnostics_[block]);
        }
    }
    for (const auto& part : chunkDiagnostics_) mergeDiagnostics(diagnostics_, part);
}

// The step as an OpenMP task graph. The depend clauses name what each stage
// reads and writes: velocities (v, omega), positions (x, z and the box),
// pairs (list, order, springs), forces (f, torque), walls (the rigid bodies).
void Simulation::stepTasks() {
    // dependence tokens: only their addresses matter (GCC 12 calls them unused)
    [[maybe_unused]] char velocities = 0, positions = 0, pairs = 0, forces = 0, walls = 0;
    const std::size_t n = store_.size();
    const auto grainChunks = static_cast<long>(chunks(n, c_grainChunk));
    const double dt = settings_.dt;
    auto kickChunks = [&] {
#pragma omp taskloop default(shared) grainsize(1)
        for (long k = 0; k < grainChunks; ++k) finalKickChunk(static_cast<std::size_t>(k));
        mergeKineticZZ();
    };
    std::vector<char> moved(static_cast<std::size_t>(grainChunks), 0);
    const PeriodicBox after = boxAfterStep();  // the rebuild test measures against it
    std::exception_ptr failure;
#pragma omp parallel default(shared)
#pragma omp single
    {
        // the walls first: their grains' velocities are set before the grains drift
#pragma omp task depend(in: forces) depend(inout: velocities, walls)
        kickWalls();
#pragma omp task depend(in: walls) depend(inout: velocities, positions, forces)
        {  // kick, drift, clear the forces, rebuild test
#pragma omp taskloop default(shared) grainsize(1)
            for (long k = 0; k < grainChunks; ++k) {
                const GrainRange r{static_cast<std::size_t>(k) * c_grainChunk,
                                   std::min(n, static_cast<std::size_t>(k + 1) * c_grainChunk)};
                kickAndDriftGrains(r);
                moved[static_cast<std::size_t>(k)] = neighbors_.movedTooFar(store_, after, r.begin, r.end) ? 1 : 0;
            }
        }
#pragma omp task depend(inout: walls, positions)
        {
            if (walls_) {
                walls_->bottom.z += dt * walls_->bottom.vz;
                walls_->top.z += dt * walls_->top.vz;
            }
            box_ = after;
        }
#pragma omp task depend(inout: positions, pairs)
        {
            // an exception may not leave an OpenMP task: kept, and rethrown after the region
            try {
                if (std::find(moved.begin(), moved.end(), 1) != moved.end()) neighbors_.rebuild(store_, box_);
            } catch (...) {
                failure = std::current_exception();
            }
        }
#pragma omp task depend(in: positions) depend(inout: pairs, forces)
        {
            diagnostics_.clear();  // the forces were cleared by the kick and drift
            contactForcesByColour(dt);
        }
#pragma omp task depend(in: positions) depend(inout: forces, walls)
        bodyAndWallForces();
#pragma omp task depend(in: forces) depend(inout: velocities)
        kickChunks();
#pragma omp task depend(in: forces) depend(inout: velocities, walls)
        kickWalls();
    }
    if (failure) std::rethrow_exception(failure);
}

}  // namespace dem2d
