// `dem2d sweep`: runs a campaign's points N at a time (one single-thread dem2d process per core by
// default), continues chains from their predecessors' final states, checkpoints everything on
// SIGINT/SIGTERM, resumes from whatever the directory holds, writes campaign.csv; or writes the
// same plan for GNU parallel or a Slurm job array, or reports a directory's state.
#pragma once

#include <string>

#include "campaign_lock.hpp"
#include <vector>

namespace dem2d {

struct SweepOptions {
    std::string campaignFile;
    std::string outDirectory;         // default runs/<campaign name>
    int jobs = 0;                     // concurrent points; 0 = one per core
    int threadsPerJob = 1;            // OMP_NUM_THREADS of each point's process
    std::vector<std::string> overrides;
    bool dryRun = false;              // print the points and tasks, run nothing
    std::string emit;                 // "parallel" or "slurm": write the job file, run nothing
    long task = -1;                   // run this task only (what an emitted job runs)
    std::string statusDirectory;      // report this campaign directory's state, run nothing
    bool quiet = false;
};

// Exit codes (exit_codes.hpp): 0 every point done, 1 bad input, 4 some points failed or are blocked
// behind a failed one, 6 the campaign directory cannot be written, 7 another sweep holds it (throws
// SweepBusyError), 128 + signal when interrupted (every running point checkpointed).
// Never deletes: a point it redoes (damaged, or its checkpoint refused with exit 5) is moved aside
// into .dem2d-superseded/, and only when its directory carries this campaign's mark.
int sweepCampaign(const SweepOptions& options);

}  // namespace dem2d
