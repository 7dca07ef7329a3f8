// The program's exit codes, declared once: main() maps each failure to one, the sweep reads its
// points' codes through them, `dem2d exit-codes` prints them.
#pragma once

#include <array>
#include <string_view>

namespace dem2d {

enum class ExitCode : int {
    Done = 0,               // the command did what it was asked
    BadInput = 1,           // a profile, campaign, state file or option value refused (nothing written)
    BadCommandLine = 2,     // the command line itself (CLI11)
    Unstable = 3,           // an instability guard stopped the run (crash.config holds the state at the stop)
    CheckFailed = 4,        // verify found a difference, or a sweep has failed or blocked points
    InvalidCheckpoint = 5,  // a checkpoint refused: damaged, crafted, or from another layout (the file is kept)
    IoFailure = 6,          // the file system refused a read or a write (full disk, permissions); data kept
    Busy = 7,               // another sweep holds the campaign directory
};

struct ExitCodeDoc {
    ExitCode code;
    std::string_view name, meaning;
};

inline constexpr std::array<ExitCodeDoc, 8> c_exitCodes{{
    {ExitCode::Done, "done", "the command did what it was asked"},
    {ExitCode::BadInput, "bad input", "a profile, campaign, state file or value was refused; nothing was written"},
    {ExitCode::BadCommandLine, "bad command line", "an unknown option or a missing argument"},
    {ExitCode::Unstable, "unstable", "an instability guard stopped the run; crash.config holds the state at the stop"},
    {ExitCode::CheckFailed, "check failed",
     "verify found a difference, or a sweep ended with failed or blocked points"},
    {ExitCode::InvalidCheckpoint, "invalid checkpoint",
     "a checkpoint was refused (damaged, crafted, another layout); the file is kept as it was"},
    {ExitCode::IoFailure, "I/O failure",
     "the file system refused a read or a write (the message gives the system's reason); what was on the disk is kept"},
    {ExitCode::Busy, "busy", "another sweep holds the campaign directory (its pid is named)"},
}};

constexpr int exitCode(ExitCode c) { return static_cast<int>(c); }

// 128 + the signal number: stopped by SIGINT (130) or SIGTERM (143) after writing a checkpoint.
constexpr int signalExitCode(int signal) { return 128 + signal; }

}  // namespace dem2d
