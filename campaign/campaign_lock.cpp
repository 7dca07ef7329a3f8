// Campaign directory locks: flock(2) on .dem2d-sweep.lock (and .dem2d-sweep.task-N.lock), each
// holding its holder's pid for the refusal's message.
#include "campaign_lock.hpp"

#include <string>
#include <vector>

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <unistd.h>

#include "io/io_error.hpp"

namespace dem2d {

namespace fs = std::filesystem;

namespace {

constexpr const char* c_lockName = ".dem2d-sweep.lock";

int openLockFile(const fs::path& path) {
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) throw IoError::of(path.string(), "open the sweep's lock file");
    return fd;
}

// The pid its holder wrote, or "an unknown pid".
std::string holderOf(int fd) {
    char text[64] = {};
    const ssize_t n = ::pread(fd, text, sizeof(text) - 1, 0);
    std::string s = n > 0 ? std::string(text, static_cast<std::size_t>(n)) : std::string();
    while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
    return s.empty() ? "an unknown pid" : "pid " + s;
}

void recordHolder(int fd) {
    const std::string pid = std::to_string(::getpid()) + "\n";
    if (::ftruncate(fd, 0) == 0) (void)!::pwrite(fd, pid.data(), pid.size(), 0);
}

// The pids of the emitted jobs (--task sweeps) that hold their task's lock now.
std::vector<std::string> runningTaskHolders(const fs::path& dir) {
    std::vector<std::string> holders;
    std::error_code ec;
    for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
        const std::string name = e.path().filename().string();
        if (!name.starts_with(".dem2d-sweep.task-")) continue;
        const int fd = ::open(e.path().c_str(), O_RDONLY | O_CLOEXEC);
        if (fd < 0) continue;
        if (::flock(fd, LOCK_SH | LOCK_NB) != 0) holders.push_back(holderOf(fd));
        ::close(fd);
    }
    return holders;
}

}  // namespace

CampaignLock::CampaignLock(const fs::path& dir, long task) {
    campaignFd_ = openLockFile(dir / c_lockName);
    const bool whole = task < 0;
    if (::flock(campaignFd_, (whole ? LOCK_EX : LOCK_SH) | LOCK_NB) != 0) {
        const std::string holder = holderOf(campaignFd_);
        std::vector<std::string> tasks = runningTaskHolders(dir);
        ::close(campaignFd_);
        if (whole && !tasks.empty())
            throw SweepBusyError(fmt::format("{}: {} emitted job(s) of this campaign are running ({}); a whole sweep "
                                             "waits until they end",
                                             dir.string(), tasks.size(), fmt::join(tasks, ", ")));
        throw SweepBusyError(fmt::format("{}: another sweep ({}) is running this campaign; it was not disturbed "
                                         "(wait for it, or stop it with SIGTERM: its points checkpoint)",
                                         dir.string(), holder));
    }
    if (whole) {
        recordHolder(campaignFd_);
        return;
    }
    const fs::path taskLock = dir / fmt::format(".dem2d-sweep.task-{}.lock", task);
    taskFd_ = openLockFile(taskLock);
    if (::flock(taskFd_, LOCK_EX | LOCK_NB) != 0) {
        const std::string holder = holderOf(taskFd_);
        ::close(taskFd_);
        ::close(campaignFd_);
        throw SweepBusyError(fmt::format("{}: task {} is already running ({}); it was not disturbed", dir.string(),
                                         task, holder));
    }
    recordHolder(taskFd_);
}

CampaignLock::~CampaignLock() {
    if (taskFd_ >= 0) ::close(taskFd_);
    if (campaignFd_ >= 0) ::close(campaignFd_);
}

}  // namespace dem2d
