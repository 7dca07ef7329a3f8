// The Lees-Edwards height servo: the box height follows sigma_zz toward the imposed normal stress.
#pragma once

#include <cstdint>

namespace dem2d {

// Why it looks like this (issue 21, docs/speed_accuracy.md): the servo it replaces read sigma_zz
// every 10 steps and held its rate in between; that sampled the contact network's vibration at a
// fixed phase and biased mu by up to 20 % where 10 steps were half a contact period or one. This
// one reads sigma_zz at every step, from the step's own sums (no pass over the grains), and answers
// it at once: nothing is held, so nothing aliases. It is not averaged over contact times: a servo
// whose input is averaged over a window W must respond more slowly than ~4 W to stay stable, and
// measured that way (W = 1 to 10 t_c) the packing's pressure wandered by 28 to 110 % at I = 0.01
// and mu rose by ~2 %; the ensemble mu(I) is defined in is the one at constant pressure.
//
// The rate is proportional to the relative pressure error, with a response time responseTime for
// a packing as stiff as k_n (an affine strain of a disk packing loads it by at most ~0.9 k_n, so the
// real response is that or slower), never shorter than c_minimumResponseSteps steps (the loop's gain
// per step then stays below 1: no overshoot whatever the time step), and capped at maxRate.
struct HeightServoSettings {
    double targetPressure = 1;  // P (reduced, P_w)
    double knOverP = 1e4;       // k_n / P: the stiffness scale of the packing (reduced)
    double responseTime = 1;    // (t0)
    double maxRate = 1;         // largest |strain rate| (1/t0)
    double dt = 1e-3;           // the time step (t0)
};

class HeightServo {
public:
    static constexpr double c_minimumResponseSteps = 2;

    HeightServo() = default;
    explicit HeightServo(const HeightServoSettings& settings) : settings_(settings) {}

    // One step: from sigma_zz (tension positive, reduced P_w) the strain rate of the height for the
    // next step (1/t0, > 0 expands).
    double update(double sigmaZZ);
    double responseTime() const;
    // steps whose rate was at the cap, and all steps, since construction or the last restore
    std::uint64_t saturatedSteps() const { return saturated_; }
    std::uint64_t steps() const { return steps_; }

private:
    HeightServoSettings settings_;
    std::uint64_t saturated_ = 0, steps_ = 0;
};

}  // namespace dem2d
