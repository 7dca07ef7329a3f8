// The step's stages, declared once: what each reads and writes, its body and its timer slot. One
// runner (Simulation::runStages, step_stages.cpp) executes the table in order: on one thread, or on
// the thread team that leads the steps, each stage's loops of pieces spread over its members and the
// contact blocks in the dependency order of the grains they share (block_order.hpp). What a stage
// reads and writes is checked by tests/test_stage_access.cpp, which poisons what it did not declare.
#pragma once

#include <cstdint>
#include <span>
#include <string_view>

#include "core/periodic_box.hpp"
#include "simulation.hpp"
#include "thread_team.hpp"

namespace dem2d {

// The data a stage touches.
enum StepData : std::uint8_t {
    c_velocities = 1 << 0,  // v, omega of the grains
    c_positions = 1 << 1,   // x, z, the box (and the store's order: a rebuild sorts it)
    c_pairs = 1 << 2,       // the pair list, its colouring and the tangential springs
    c_forces = 1 << 3,      // f, torque and the step's diagnostics
    c_walls = 1 << 4,       // the rigid walls (their velocity, position and summed force)
};
inline constexpr int c_stepDataCount = 5;

// One step's shared state, handed to every stage.
struct StepContext {
    PeriodicBox after;        // the box at the end of the step (the rebuild test measures against it)
    std::span<char> moved;    // per grain chunk: a grain of it moved far enough to need a rebuild
    ThreadTeam* team = nullptr;  // the team a stage's pieces spread over; none: in order, here
    bool parallel() const { return team != nullptr; }
};

struct StepStage {
    std::string_view name;
    std::uint8_t reads, writes;             // StepData bits; a write may read what it writes
    void (Simulation::*body)(StepContext&);
    double StageTimes::*slot;               // where its wall time goes when timing is on
};

// The table, in execution order (for the tests that check what each stage touches).
std::span<const StepStage> stepStages();

}  // namespace dem2d
