// The step's stages, declared once: what each reads and writes, its body and its timer slot. One
// runner (Simulation::runStages, step_stages.cpp) executes the table in order (on the parallel path
// each stage's loops of pieces spread over a ThreadTeam), or as an OpenMP task graph whose
// dependences are built from the same reads and writes, its loops as taskloops
// (StepSettings::stageTaskGraph).
#pragma once

#include <cstdint>
#include <exception>
#include <span>
#include <string_view>

#include "core/periodic_box.hpp"
#include "simulation.hpp"
#include "thread_team.hpp"

namespace dem2d {

// The data a stage touches: each is one dependence token of the task graph.
enum StepData : std::uint8_t {
    c_velocities = 1 << 0,  // v, omega of the grains
    c_positions = 1 << 1,   // x, z, the box (and the store's order: a rebuild sorts it)
    c_pairs = 1 << 2,       // the pair list, its colouring and the tangential springs
    c_forces = 1 << 3,      // f, torque and the step's diagnostics
    c_walls = 1 << 4,       // the rigid walls (their velocity, position and summed force)
};
inline constexpr int c_stepDataCount = 5;

// How a stage's pieces run: over the thread team, as a taskloop, or (neither) in place.
struct PieceRunner {
    ThreadTeam* team = nullptr;
    bool taskloop = false;
};

// One step's shared state, handed to every stage.
struct StepContext {
    PeriodicBox after;        // the box at the end of the step (the rebuild test measures against it)
    std::span<char> moved;    // per grain chunk: a grain of it moved far enough to need a rebuild
    PieceRunner pieces;       // how a stage's pieces run; neither: the sequential path
    bool parallel() const { return pieces.team != nullptr || pieces.taskloop; }
    std::exception_ptr failure;  // an exception may not leave an OpenMP task: kept, rethrown after
};

struct StepStage {
    std::string_view name;
    std::uint8_t reads, writes;             // StepData bits
    void (Simulation::*body)(StepContext&);
    double StageTimes::*slot;               // where its wall time goes when timing is on
};

}  // namespace dem2d
