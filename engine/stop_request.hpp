// A request to stop, made by a signal (SIGINT, SIGTERM) and read by every long loop: the run's step
// loop stops at the end of a step and checkpoints; the loops that come before a checkpoint exists
// (insertion, compression) throw StopRequested. A second signal while a stop is pending ends the
// process at once, whatever it is doing (its files are written atomically: the last checkpoint stays).
#pragma once

#include <csignal>
#include <stdexcept>
#include <string>

namespace dem2d {

class StopRequested : public std::runtime_error {
public:
    explicit StopRequested(int signal)
        : std::runtime_error("interrupted by signal " + std::to_string(signal)), signal_(signal) {}
    int signal() const { return signal_; }

private:
    int signal_;
};

// Installs the handler for SIGINT and SIGTERM (the previous ones come back with the guard's end)
// and clears any pending request.
class StopSignals {
public:
    StopSignals();
    ~StopSignals();
    StopSignals(const StopSignals&) = delete;
    StopSignals& operator=(const StopSignals&) = delete;

private:
    void (*previousInt_)(int);
    void (*previousTerm_)(int);
};

// The signal that asked to stop, 0 when none did.
int stopSignal();

// Throws StopRequested when a stop was asked for: what a long loop calls now and then.
void throwIfStopRequested();

}  // namespace dem2d
