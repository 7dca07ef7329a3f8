// What acts around the step, declared as a list: each operation has a place (before or after the
// step), a trigger (every N steps, inside a window of steps, at one step) and an action. The run,
// its resumption, `dem2d verify`, the resume fuzz target and the benchmarks step through one loop
// (Operations::step) over the list they build; a scene adds its controllers and servos to it
// instead of overriding per-step hooks (HOOMD-blue's operations with triggers, LAMMPS's fixes with
// their setmask and nevery).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "simulation.hpp"

namespace dem2d {

// When an operation acts, as a function of the step just completed (after) or about to be taken
// (before), numbered from 1 as Simulation::steps() counts them. Window bounds are read when the
// trigger is asked, so that a phase that moves (an adaptive measurement's end) moves its operations.
class Trigger {
public:
    static Trigger everyStep() { return Trigger(Kind::Every, 1); }
    static Trigger every(std::uint64_t period) { return Trigger(Kind::Every, period); }
    // every `period` steps counted from *from, on the steps after *from up to *until
    static Trigger inWindow(std::uint64_t period, const std::uint64_t* from, const std::uint64_t* until) {
        Trigger t(Kind::Window, period);
        t.from_ = from, t.until_ = until;
        return t;
    }
    // on the step *step only
    static Trigger at(const std::uint64_t* step) {
        Trigger t(Kind::At, 1);
        t.from_ = step;
        return t;
    }

    bool fires(std::uint64_t step) const {
        switch (kind_) {
            case Kind::Every: return step % period_ == 0;
            case Kind::Window: return step > *from_ && step <= *until_ && (step - *from_) % period_ == 0;
            case Kind::At: return step == *from_;
        }
        return false;
    }

private:
    enum class Kind { Every, Window, At };
    Trigger(Kind kind, std::uint64_t period) : kind_(kind), period_(period > 0 ? period : 1) {}
    Kind kind_;
    std::uint64_t period_;
    const std::uint64_t* from_ = nullptr;
    const std::uint64_t* until_ = nullptr;
};

enum class StepPoint { Before, After };

struct Operation {
    std::string name;  // what it is, for the reader and the tests ("height_servo", "sample", ...)
    StepPoint at = StepPoint::After;
    Trigger trigger = Trigger::everyStep();
    std::function<void(std::uint64_t step)> act;  // the step it acts at (before: the one about to be taken)
};

// The run's phases as the operations read them: the last step of the transient and of the
// measurement (the run's own counters, which an adaptive measurement moves).
struct RunPhases {
    const std::uint64_t* transientEnd = nullptr;
    const std::uint64_t* measureEnd = nullptr;
};

class Operations {
public:
    void add(Operation op) { ops_.push_back(std::move(op)); }
    // In the order added, before and after ops each among themselves.
    const std::vector<Operation>& list() const { return ops_; }

    // The one loop's body: the operations due before the step, the step, those due after it.
    void step(Simulation& sim) {
        const std::uint64_t next = sim.steps() + 1;
        for (const Operation& op : ops_)
            if (op.at == StepPoint::Before && op.trigger.fires(next)) op.act(next);
        sim.step();
        const std::uint64_t done = sim.steps();
        for (const Operation& op : ops_)
            if (op.at == StepPoint::After && op.trigger.fires(done)) op.act(done);
    }

private:
    std::vector<Operation> ops_;
};

}  // namespace dem2d
