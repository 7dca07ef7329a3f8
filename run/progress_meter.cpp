// Terminal progress meter, refreshed at most a few times per second.
#include "progress_meter.hpp"

#include <cstdio>

#include <fmt/format.h>
#include <unistd.h>

namespace dem2d {

ProgressMeter::ProgressMeter(std::string label, std::uint64_t totalSteps, double dt, bool enabled)
    : label_(std::move(label)), total_(totalSteps), dt_(dt), active_(enabled && ::isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()), lastPrint_(start_) {}

ProgressMeter::~ProgressMeter() { finish(); }

void ProgressMeter::update(std::uint64_t done) {
    if (!active_) return;
    const auto now = std::chrono::steady_clock::now();
    if (now - lastPrint_ < std::chrono::milliseconds(250)) return;
    lastPrint_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double rate = elapsed > 0 ? static_cast<double>(done) / elapsed : 0;
    const double eta = rate > 0 && total_ > done ? static_cast<double>(total_ - done) / rate : 0;
    const double time = static_cast<double>(done) * dt_;
    const std::string strain = strainRate_ > 0 ? fmt::format("  strain {:.3g}", strainRate_ * time) : "";
    std::fputs(fmt::format("\r[{}] step {}/{}  t = {:.3f} t0{}  {:.0f} steps/s  ETA {:.0f} s   ", label_, done, total_,
                           time, strain, rate, eta).c_str(), stderr);
}

void ProgressMeter::finish() {
    if (!active_ || finished_) return;
    finished_ = true;
    std::fputs("\n", stderr);
}

}  // namespace dem2d
