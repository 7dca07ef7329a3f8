// The stop request: one flag, set by the handler, read by the loops.
#include "stop_request.hpp"

#include <unistd.h>

namespace dem2d {

namespace {

volatile std::sig_atomic_t g_stopSignal = 0;

extern "C" void onStopSignal(int signal) {
    if (g_stopSignal != 0) ::_exit(128 + signal);  // asked twice: at once (async-signal-safe)
    g_stopSignal = signal;
}

}  // namespace

StopSignals::StopSignals() {
    g_stopSignal = 0;
    previousInt_ = std::signal(SIGINT, onStopSignal);
    // a process started with SIGINT ignored (a sweep's point: the sweep forwards one SIGTERM, and a
    // Ctrl-C to the whole group must not count as a second signal) keeps ignoring it
    if (previousInt_ == SIG_IGN) std::signal(SIGINT, SIG_IGN);
    previousTerm_ = std::signal(SIGTERM, onStopSignal);
}

StopSignals::~StopSignals() {
    std::signal(SIGINT, previousInt_);
    std::signal(SIGTERM, previousTerm_);
    g_stopSignal = 0;  // the request was this guard's: whatever runs after it starts afresh
}

int stopSignal() { return g_stopSignal; }

void throwIfStopRequested() {
    if (const int signal = g_stopSignal; signal != 0) throw StopRequested(signal);
}

}  // namespace dem2d
