// The lock a sweep holds on its campaign directory while it runs, so that two sweeps never run the
// same points: a whole sweep holds it exclusively; an emitted job (`--task N`, GNU parallel and Slurm
// run many at once) holds it shared and its own task's lock exclusively. flock(2) locks: the kernel
// drops them when the holder dies, even by kill -9, so a lock never outlives its sweep.
#pragma once

#include <filesystem>
#include <stdexcept>

namespace dem2d {

// Another sweep holds the directory (exit code Busy); the message names its pid.
class SweepBusyError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

class CampaignLock {
public:
    // task < 0: the whole campaign. Throws SweepBusyError naming the holder(s), IoError when the lock
    // file cannot be made.
    CampaignLock(const std::filesystem::path& campaignDirectory, long task);
    ~CampaignLock();
    CampaignLock(const CampaignLock&) = delete;
    CampaignLock& operator=(const CampaignLock&) = delete;

private:
    int campaignFd_ = -1, taskFd_ = -1;
};

}  // namespace dem2d
