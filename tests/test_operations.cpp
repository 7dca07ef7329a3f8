// The one loop (engine/operations.hpp): triggers fire on the steps they say, a window's end read
// when asked (an adaptive measurement moves it), operations act in the order added, before ones
// with the step about to be taken and after ones with the step just done.
#include <doctest/doctest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "engine/operations.hpp"
#include "scene_fixtures.hpp"

using namespace dem2d;

namespace {

std::vector<std::uint64_t> firing(const Trigger& t, std::uint64_t last) {
    std::vector<std::uint64_t> steps;
    for (std::uint64_t s = 1; s <= last; ++s)
        if (t.fires(s)) steps.push_back(s);
    return steps;
}

}  // namespace

TEST_SUITE("unit") {
    TEST_CASE("triggers: every N steps -- every N inside a window whose end moves -- at one step") {
        CHECK(firing(Trigger::every(3), 10) == std::vector<std::uint64_t>{3, 6, 9});
        CHECK(firing(Trigger::everyStep(), 3) == std::vector<std::uint64_t>{1, 2, 3});
        std::uint64_t from = 4, until = 10;
        const Trigger window = Trigger::inWindow(3, &from, &until);
        // counted from the window's start, its start excluded and its end included
        CHECK(firing(window, 20) == std::vector<std::uint64_t>{7, 10});
        until = 16;  // the measurement grew by a block: the same trigger follows it
        CHECK(firing(window, 20) == std::vector<std::uint64_t>{7, 10, 13, 16});
        std::uint64_t end = 5;
        CHECK(firing(Trigger::at(&end), 20) == std::vector<std::uint64_t>{5});
        CHECK(firing(Trigger::every(0), 2) == std::vector<std::uint64_t>{1, 2});  // a period of 0 is 1, not a division by 0
    }

    TEST_CASE("operations act around the step in the order added -- each with its step") {
        const ContactParams params = deriveContactParams(test::paperContact(0.9, 0.4), 1.0);
        const PeriodicBox box{10, 10, true};
        Simulation sim(test::randomGas(20, box, 3), box, params, test::stepSettings(params, 50));
        std::vector<std::string> log;
        auto note = [&](const char* what) {
            return [&log, &sim, what](std::uint64_t step) {
                log.push_back(std::string(what) + " " + std::to_string(step) + " at " + std::to_string(sim.steps()));
            };
        };
        Operations ops;
        ops.add({"after-a", StepPoint::After, Trigger::everyStep(), note("after-a")});
        ops.add({"before", StepPoint::Before, Trigger::every(2), note("before")});
        ops.add({"after-b", StepPoint::After, Trigger::every(2), note("after-b")});
        for (int k = 0; k < 2; ++k) ops.step(sim);
        // step 1: no before (1 is odd); after-a with step 1 once the simulation has taken it.
        // step 2: before with step 2 while the simulation is still at 1; then after-a, after-b.
        CHECK(log == std::vector<std::string>{"after-a 1 at 1", "before 2 at 1", "after-a 2 at 2", "after-b 2 at 2"});
        CHECK(ops.list().size() == 3);
    }
}
