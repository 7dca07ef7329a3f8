// One-line progress on stderr for long runs (steps, simulated time, steps/s, ETA); silent when not a terminal.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace dem2d {

class ProgressMeter {
public:
    // enabled: false for --quiet; output also stays off when stderr is not a terminal.
    ProgressMeter(std::string label, std::uint64_t totalSteps, double dt, bool enabled);
    ~ProgressMeter();

    // Shows the accumulated strain too (strain rate in 1/t0; 0 hides it).
    void setStrainRate(double rate) { strainRate_ = rate; }
    // A run of adaptive length moves its end.
    void setTotal(std::uint64_t totalSteps) { total_ = totalSteps; }
    void update(std::uint64_t stepsDone);
    void finish();

private:
    std::string label_;
    std::uint64_t total_;
    double dt_;
    double strainRate_ = 0;
    bool active_;
    bool finished_ = false;
    std::chrono::steady_clock::time_point start_, lastPrint_;
};

}  // namespace dem2d
