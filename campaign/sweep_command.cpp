// The sweep driver: campaign plans run as child dem2d processes, a progress view, resumption,
// campaign.csv, and job files for GNU parallel and Slurm.
#include "sweep_command.hpp"

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <map>
#include <optional>
#include <thread>

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include "campaign_lock.hpp"
#include "campaign_plan.hpp"
#include "campaign_progress.hpp"
#include "campaign_table.hpp"
#include "core/contact_params.hpp"
#include "io/exit_codes.hpp"
#include "io/atomic_file.hpp"
#include "io/io_error.hpp"
#include "io/toml_output.hpp"
#include "point_state.hpp"
#include "profile/profile_budget.hpp"
#include "version.hpp"

namespace dem2d {

namespace fs = std::filesystem;

namespace {

volatile std::sig_atomic_t g_sweepSignal = 0;
extern "C" void onSweepSignal(int signal) { g_sweepSignal = signal; }

std::string selfExecutable() {
    char buffer[4096];
    const ssize_t n = ::readlink("/proc/self/exe", buffer, sizeof(buffer) - 1);
    if (n <= 0) throw std::runtime_error("sweep: cannot find the dem2d executable (/proc/self/exe)");
    return std::string(buffer, static_cast<std::size_t>(n));
}

// The dem2d program the points run with: DEM2D_EXECUTABLE if set (tests run the sweep from
// another binary), else this one.
std::string dem2dExecutable() {
    if (const char* e = std::getenv("DEM2D_EXECUTABLE"); e && *e) return e;
    return selfExecutable();
}

// An exit code's name (exit_codes.hpp), or the signal that ended the point.
std::string codeName(int code) {
    for (const ExitCodeDoc& d : c_exitCodes)
        if (exitCode(d.code) == code) return std::string(d.name);
    if (code > 128) return fmt::format("signal {}", code - 128);
    return "unknown";
}

// plan.toml: what a campaign directory holds, so that it is never mixed with another campaign.
void writePlanFile(const CampaignPlan& plan, const fs::path& out) {
    toml::table t;
    t.insert("name", plan.name);
    t.insert("fingerprint", plan.fingerprint);
    t.insert("source", fs::absolute(plan.source).lexically_normal().string());
    t.insert("dem2d_version", std::string(c_version));
    t.insert("points", static_cast<std::int64_t>(plan.points.size()));
    t.insert("tasks", static_cast<std::int64_t>(plan.tasks.size()));
    // which point starts from which one's final state (what a compact copy must keep to resume):
    // [point, the point it starts from] pairs
    toml::array starts;
    for (const CampaignPoint& p : plan.points)
        if (!p.previous.empty()) starts.push_back(toml::array{p.path(), p.previous});
    if (!starts.empty()) t.insert("starts_from", std::move(starts));
    writeFileAtomically((out / "plan.toml").string(),
                        formatToml(t, "dem2d campaign plan: this directory holds this campaign only"));
}

void checkDirectoryHolds(const CampaignPlan& plan, const fs::path& out) {
    const fs::path file = out / "plan.toml";
    if (!fs::exists(file)) {
        // empty but for the locks of a sweep starting beside this one (emitted jobs start together)
        bool empty = true;
        if (fs::exists(out))
            for (const fs::directory_entry& e : fs::directory_iterator(out))
                empty = empty && e.path().filename().string().starts_with(".dem2d-sweep.");
        if (!empty)
            throw std::runtime_error(out.string() + " exists and is not a campaign directory (no plan.toml): "
                                     "choose another --out");
        return;
    }
    const toml::table t = toml::parse_file(file.string());
    const std::string fingerprint = t["fingerprint"].value_or(std::string());
    if (fingerprint != plan.fingerprint)
        throw std::runtime_error(fmt::format("{} holds another campaign ('{}', plan {}; this is '{}', plan {}): "
                                             "nothing was changed; choose another --out",
                                             out.string(), t["name"].value_or(std::string("?")), fingerprint, plan.name,
                                             plan.fingerprint));
}

struct Child {
    pid_t pid = -1;
    std::size_t task = 0, position = 0;  // the point: plan.tasks[task].points[position]
    bool resuming = false;
};

class Sweep {
public:
    Sweep(CampaignPlan plan, const fs::path& out, SweepOptions options)
        : plan_(std::move(plan)), out_(fs::absolute(out)), options_(std::move(options)), exe_(dem2dExecutable()) {}

    int runTasks(const std::vector<std::size_t>& tasks, int jobs) {
        std::vector<std::size_t> queue(tasks.rbegin(), tasks.rend());  // back = next
        std::vector<Child> running;
        auto previousInt = std::signal(SIGINT, onSweepSignal);
        auto previousTerm = std::signal(SIGTERM, onSweepSignal);
        g_sweepSignal = 0;
        auto lastView = std::chrono::steady_clock::now();
        while ((!queue.empty() || !running.empty())) {
            if (g_sweepSignal != 0) break;
            while (static_cast<int>(running.size()) < jobs && !queue.empty()) {
                const std::size_t task = queue.back();
                queue.pop_back();
                Child c;
                c.task = task;
                if (startNext(c)) running.push_back(c);
            }
            // reap finished children, and start their tasks' next points
            for (std::size_t k = 0; k < running.size();) {
                int status = 0;
                const pid_t done = ::waitpid(running[k].pid, &status, WNOHANG);
                if (done == running[k].pid) {
                    Child c = running[k];
                    running.erase(running.begin() + static_cast<std::ptrdiff_t>(k));
                    const Outcome outcome = finished(c, status);
                    writeTable();  // the tables follow the campaign point by point
                    if (outcome == Outcome::Relaunched) {
                        running.push_back(c);
                    } else if (outcome == Outcome::Next) {
                        ++c.position;
                        if (startNext(c)) running.push_back(c);
                    }
                    continue;
                }
                ++k;
            }
            if (std::chrono::steady_clock::now() - lastView > std::chrono::seconds(2)) {
                view(running, queue.size());
                lastView = std::chrono::steady_clock::now();
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(100));
        }
        const int signal = g_sweepSignal;
        if (signal != 0) {
            // every running point checkpoints and writes its outputs (dem2d's own SIGTERM handling)
            for (const Child& c : running) ::kill(c.pid, SIGTERM);
            for (const Child& c : running) {
                int status = 0;
                ::waitpid(c.pid, &status, 0);
            }
            fmt::print(stderr, "sweep: interrupted by signal {}: {} running point(s) checkpointed; the same command "
                               "resumes\n", signal, running.size());
        }
        std::signal(SIGINT, previousInt);
        std::signal(SIGTERM, previousTerm);
        writeTable();
        return signal != 0 ? signalExitCode(signal) : failures_ > 0 ? exitCode(ExitCode::CheckFailed) : 0;
    }

    void writeTable() const {
        writeFileAtomically((out_ / "campaign.csv").string(), campaignTable(plan_, out_));
        writeFileAtomically((out_ / "ensembles.csv").string(), ensembleTable(plan_, out_));
    }

    int failures() const { return failures_; }

private:
    const CampaignPoint& pointOf(const Child& c) const { return plan_.points[plan_.tasks[c.task].points[c.position]]; }

    // Starts the first point of c's task (from c.position) that is not done; false when none is left.
    bool startNext(Child& c) {
        const CampaignTask& task = plan_.tasks[c.task];
        for (; c.position < task.points.size(); ++c.position) {
            const CampaignPoint& p = plan_.points[task.points[c.position]];
            const fs::path dir = pointDirectory(p);
            const PointState state = inspectPoint(dir);
            if (state.status == PointStatus::Done) continue;
            if (state.status == PointStatus::Failed) {
                report(p, "failed earlier (" + state.detail + "); the rest of its chain is blocked");
                failures_ += static_cast<int>(task.points.size() - c.position);
                return false;
            }
            if (state.status != PointStatus::Pending && !ownPoint(p)) {
                report(p, fmt::format("{} ({}), but not written by this campaign (no {}/.dem2d-point.toml of its "
                                      "plan): left as it is; move it away to let the sweep run the point; the rest of "
                                      "its chain is blocked",
                                      statusName(state.status), state.detail, p.path()));
                failures_ += static_cast<int>(task.points.size() - c.position);
                return false;
            }
            if (state.status == PointStatus::Damaged)
                report(p, fmt::format("damaged ({}): moved aside to {}; redone from the start", state.detail,
                                      supersedePoint(out_, p.path()).string()));
            c.resuming = state.status == PointStatus::Checkpointed;
            c.pid = launch(p, c.resuming);
            return true;
        }
        return false;
    }

    // The point's directory, checked to lie inside the campaign directory (its names were checked
    // when the plan was read: this is the last guard before anything is written or moved).
    fs::path pointDirectory(const CampaignPoint& p) const {
        const fs::path dir = (out_ / p.path()).lexically_normal();
        const fs::path rel = dir.lexically_relative(out_.lexically_normal());
        if (rel.empty() || rel.is_absolute() || *rel.begin() == "..")
            throw std::logic_error("sweep: point " + p.path() + " lies outside " + out_.string());
        return dir;
    }

    bool ownPoint(const CampaignPoint& p) const {
        return markedAsPoint(pointDirectory(p), plan_.fingerprint, p.path(), p.profile.resolvedToml);
    }

    pid_t launch(const CampaignPoint& p, bool resume) const {
        const fs::path dir = pointDirectory(p);
        std::error_code ec;
        fs::create_directories(dir, ec);
        if (ec) throw IoError::of(dir.string(), "create the point's directory", ec.value());
        writePointMark(dir, plan_.fingerprint, p.path());
        if (!resume) writeFileAtomically((dir / "point.toml").string(), p.profile.resolvedToml);
        const pid_t sweep = ::getpid();
        std::vector<std::string> args{exe_};
        if (resume) args.insert(args.end(), {"resume", p.path(), "--quiet"});
        else args.insert(args.end(), {"run", p.path() + "/point.toml", "--out", p.path(), "--quiet"});
        const std::string log = (dir / "run.log").string();
        std::fflush(stdout);
        std::fflush(stderr);
        const pid_t pid = ::fork();
        if (pid < 0) throw std::runtime_error("sweep: fork failed");
        if (pid == 0) {
            // the child: its output in the point's run.log, in the campaign directory (the plan's
            // paths are relative to it), one thread by default
            const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
            if (fd < 0) ::_exit(125);
            ::dup2(fd, 1);
            ::dup2(fd, 2);
            ::close(fd);
            // the point dies with its sweep, whatever kills the sweep (kill -9 included): SIGTERM, on
            // which it checkpoints; a sweep already gone before this line is caught by getppid
            ::prctl(PR_SET_PDEATHSIG, SIGTERM);
            if (::getppid() != sweep) ::_exit(125);
            if (::chdir(out_.c_str()) != 0) ::_exit(126);
            ::setenv("OMP_NUM_THREADS", std::to_string(options_.threadsPerJob).c_str(), 1);
            ::signal(SIGINT, SIG_IGN);  // the driver forwards SIGTERM: one checkpoint per point, not two signals
            std::vector<char*> argv;
            for (auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
            argv.push_back(nullptr);
            ::execv(exe_.c_str(), argv.data());
            ::_exit(127);
        }
        return pid;
    }

    enum class Outcome { Next, Relaunched, Stop };

    // Reads the finished child's result: go on with the task's next point, or the point was
    // started again (c.pid is the new process), or the task stops here.
    Outcome finished(Child& c, int status) {
        const CampaignPoint& p = pointOf(c);
        const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        if (code == 0) {
            const PointState s = inspectPoint(out_ / p.path());
            if (s.status == PointStatus::Done) {
                ++done_;
                const toml::table& t = s.summary;
                report(p, fmt::format("done in {:.0f} s ({} ns/particle-step{})", t["wall_time_s"].value_or(0.0),
                                      t["ns_per_particle_step"].value_or(0.0),
                                      t["adaptive"]["met"].value_or(true) ? "" : ", adaptive target NOT met"));
                return Outcome::Next;
            }
        }
        if (code == exitCode(ExitCode::InvalidCheckpoint) && c.resuming) {
            // the program says the checkpoint itself is invalid (damaged, or from another layout): the
            // directory, checkpoint and all, is moved aside, and the point redone
            report(p, fmt::format("its checkpoint was refused (exit {}, see run.log): the directory moved aside to {}; "
                                  "redone from the start",
                                  code, supersedePoint(out_, p.path()).string()));
            c.resuming = false;
            c.pid = launch(p, false);
            return Outcome::Relaunched;
        }
        ++failures_;
        const CampaignTask& task = plan_.tasks[c.task];
        report(p, fmt::format("FAILED (exit {}: {}, see {}/run.log){}{}; {} later point(s) of its chain blocked", code,
                              codeName(code), p.path(), unsettledCause(p),
                              c.resuming ? "; its checkpoint is kept: the same command resumes it" : "",
                              task.points.size() - c.position - 1));
        failures_ += static_cast<int>(task.points.size() - c.position - 1);
        return Outcome::Stop;
    }

    // A point refused at its start may be refused because the state it starts from never settled
    // (its walls had not closed, say): then that is the cause to name.
    std::string unsettledCause(const CampaignPoint& p) const {
        if (p.previous.empty()) return "";
        try {
            const PointState s = inspectPoint(out_ / p.previous);
            const auto why = s.summary["steady_state_failed"].value<std::string>();
            if (s.status == PointStatus::Done && why)
                return fmt::format(" -- the state it starts from, {}, did not settle: {}", p.previous, *why);
        } catch (const std::exception&) {
        }
        return "";
    }

    void report(const CampaignPoint& p, const std::string& what) const {
        if (!options_.quiet) fmt::print("sweep: {}: {}\n", p.path(), what);
        std::fflush(stdout);
    }

    // One line for the whole campaign: points done, running, queued, and an ETA from the measured
    // ns/particle-step (progress.toml of the running points, summaries of the finished ones).
    void view(const std::vector<Child>& running, std::size_t queuedTasks) const {
        if (options_.quiet || ::isatty(STDERR_FILENO) != 1) return;
        std::vector<std::size_t> points;
        for (const Child& c : running) points.push_back(plan_.tasks[c.task].points[c.position]);
        const RemainingWork work = remainingWork(plan_, out_, points);
        const int jobs = std::max(1, static_cast<int>(running.size()));
        fmt::print(stderr, "\r[sweep {}] done {} / {}, running {}, tasks queued {}, failed {}; ETA {}   ", plan_.name,
                   done_, plan_.points.size(), running.size(), queuedTasks, failures_,
                   work.measured > 0 ? fmt::format("{:.0f} min", work.etaSeconds(jobs) / 60) : std::string("(measuring)"));
    }

    CampaignPlan plan_;
    fs::path out_;
    SweepOptions options_;
    std::string exe_;
    int done_ = 0, failures_ = 0;
};

std::string shellQuoted(const std::string& s) {
    std::string out = "'";
    for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
}

// The command an emitted job runs for one task: the same sweep, restricted to it.
std::string taskCommand(const SweepOptions& o, const fs::path& out, const std::string& task) {
    std::string cmd = shellQuoted(selfExecutable()) + " sweep " + shellQuoted(fs::absolute(o.campaignFile).string()) +
                      " --out " + shellQuoted(fs::absolute(out).string()) + " --task " + task + " --quiet";
    for (const auto& s : o.overrides) cmd += " --set " + shellQuoted(s);
    return cmd;
}

// What the whole campaign asks of the machine, from each point's budget (profile_budget.hpp).
std::string campaignCost(const CampaignPlan& plan) {
    double coreHours = 0, largest = 0, steps = 0;
    std::string largestPoint;
    for (const CampaignPoint& p : plan.points) {
        const ProfileBudget b = estimateBudget(p.profile);
        coreHours += b.coreHours();
        steps += b.totalSteps();
        if (b.memoryBytes() > largest) largest = b.memoryBytes(), largestPoint = p.path();
    }
    return fmt::format("cost estimate: ~{:.3g} core-h in all ({:.3g} steps) at {:.0f} ns/particle-step; the largest point "
                       "({}) needs ~{:.3g} MiB (points started from a state count their grains once read)",
                       coreHours, steps, c_nominalNsPerParticleStep, largestPoint, largest / (1024.0 * 1024.0));
}

// "42 s", "17 min", "3.2 h"
std::string readableDuration(double seconds) {
    if (seconds < 60) return fmt::format("{:.0f} s", seconds);
    if (seconds < 3600) return fmt::format("{:.0f} min", seconds / 60);
    return fmt::format("{:.1f} h", seconds / 3600);
}

void printStatus(const fs::path& dir) {
    if (!fs::exists(dir / "plan.toml")) throw std::runtime_error(dir.string() + ": no plan.toml (not a campaign directory)");
    const toml::table t = toml::parse_file((dir / "plan.toml").string());
    const std::string source = t["source"].value_or(std::string());
    if (!fs::exists(source)) throw std::runtime_error(dir.string() + "/plan.toml: its campaign file " + source + " is gone");
    const CampaignPlan plan = loadCampaign(source);
    std::map<std::string, int> counts;
    for (const CampaignPoint& p : plan.points) {
        PointState s;
        try {
            s = inspectPoint(dir / p.path());
        } catch (const std::exception& e) {
            ++counts["foreign"];
            fmt::print("{:50} {:13} {}\n", p.path(), "foreign", e.what());
            continue;
        }
        const std::optional<RunProgress> progress = readProgress(dir / p.path());
        if (s.status != PointStatus::Done && s.status != PointStatus::Failed && progress &&
            runsNow(*progress, dir / p.path())) {
            // a point whose run is alive now: neither damaged nor waiting for a resume
            ++counts["running"];
            fmt::print("{:50} {:13} {:.0f} % (step {:.0f} of {:.0f}), ~{} left at {:.3g} ns/particle-step\n",
                       p.path(), "running", 100 * progress->fraction(), progress->step, progress->endStep,
                       readableDuration(progress->remainingSeconds()), progress->nsPerParticleStep);
            continue;
        }
        const bool locked = fs::exists(dir / p.path() / "run.log") && s.status == PointStatus::Checkpointed;
        ++counts[statusName(s.status)];
        fmt::print("{:50} {:13} {}\n", p.path(), statusName(s.status),
                   s.status == PointStatus::Done ? fmt::format("{:.0f} s", s.summary["wall_time_s"].value_or(0.0))
                                                 : s.detail + (locked ? " (resumable)" : ""));
    }
    std::string line;
    for (const auto& [name, n] : counts) line += fmt::format("{} {}  ", n, name);
    fmt::print("{}: {} points: {}\n", plan.name, plan.points.size(), line);
    const RemainingWork work = remainingWork(plan, dir);
    if (work.measured > 0 && work.grainSteps > 0) {
        const int jobs = std::max(1, work.running);
        fmt::print("remaining: ~{:.3g} core-h at the measured {:.3g} ns/particle-step (mean of {} finished or running "
                   "points); ~{} at {} point(s) at a time{}\n",
                   work.grainSteps * work.nsPerParticleStep() * 1e-9 / 3600, work.nsPerParticleStep(), work.measured,
                   readableDuration(work.etaSeconds(jobs)), jobs, work.running > 0 ? " (those running now)" : "");
    }
}

}  // namespace

int sweepCampaign(const SweepOptions& options) {
    if (!options.statusDirectory.empty()) {
        printStatus(options.statusDirectory);
        return 0;
    }
    const CampaignPlan plan = loadCampaign(options.campaignFile, options.overrides);
    const fs::path out = options.outDirectory.empty() ? fs::path("runs") / plan.name : fs::path(options.outDirectory);
    const std::string cost = campaignCost(plan);
    if (options.dryRun) {
        fmt::print("campaign {} ({}): {} points in {} tasks; plan {}\n{}\n", plan.name, plan.source.string(),
                   plan.points.size(), plan.tasks.size(), plan.fingerprint, cost);
        for (std::size_t t = 0; t < plan.tasks.size(); ++t)
            for (std::size_t k : plan.tasks[t].points) {
                const CampaignPoint& p = plan.points[k];
                std::string params;
                for (const auto& [key, v] : p.parameters) params += key + "=" + v + " ";
                fmt::print("  task {:3}  {:45} {}seed={}{}\n", t, p.path(), params, p.seed,
                           p.previous.empty() ? "" : "  (from " + p.previous + ")");
            }
        return 0;
    }
    checkDirectoryHolds(plan, out);
    std::error_code ec;
    fs::create_directories(out, ec);
    if (ec) throw IoError::of(out.string(), "create the campaign directory", ec.value());
    // emitting a job file runs nothing: no lock; running points takes it before anything is written
    std::optional<CampaignLock> lock;
    if (options.emit.empty()) lock.emplace(out, options.task);
    writePlanFile(plan, out);
    if (options.emit == "parallel") {
        // GNU parallel starts the lines in order: the costliest tasks first, as a sweep does
        std::vector<std::size_t> all(plan.tasks.size());
        for (std::size_t t = 0; t < all.size(); ++t) all[t] = t;
        std::string jobs;
        for (const std::size_t t : costliestFirst(plan, out, all)) jobs += taskCommand(options, out, std::to_string(t)) + "\n";
        writeFileAtomically((out / "jobs.parallel").string(), jobs);
        fmt::print("wrote {}: {} jobs; run them with `parallel -j N < {}`, then `dem2d sweep {} --out {}` (or "
                   "`--status {}`) collects campaign.csv\n",
                   (out / "jobs.parallel").string(), plan.tasks.size(), (out / "jobs.parallel").string(),
                   options.campaignFile, out.string(), out.string());
        return 0;
    }
    if (options.emit == "slurm") {
        const std::string script = fmt::format(
            "#!/bin/bash\n# dem2d campaign {}: one Slurm array task per dem2d task (a chain of points); resumable\n"
            "#SBATCH --job-name=dem2d-{}\n#SBATCH --array=0-{}\n#SBATCH --ntasks=1\n#SBATCH --cpus-per-task={}\n"
            "#SBATCH --output={}/slurm-%A_%a.log\nexec {}\n",
            plan.name, plan.name, plan.tasks.size() - 1, options.threadsPerJob, fs::absolute(out).string(),
            taskCommand(options, out, "\"$SLURM_ARRAY_TASK_ID\""));
        writeFileAtomically((out / "sweep.slurm").string(), script);
        fs::permissions(out / "sweep.slurm", fs::perms::owner_exec, fs::perm_options::add);
        fmt::print("wrote {}: {} array tasks; submit it with `sbatch {}`\n", (out / "sweep.slurm").string(),
                   plan.tasks.size(), (out / "sweep.slurm").string());
        return 0;
    }
    if (!options.emit.empty()) throw std::runtime_error("sweep: --emit must be 'parallel' or 'slurm'");
    Sweep sweep(plan, out, options);
    std::vector<std::size_t> tasks;
    if (options.task >= 0) {
        if (static_cast<std::size_t>(options.task) >= plan.tasks.size())
            throw std::runtime_error(fmt::format("sweep: --task {}: the campaign has tasks 0 to {}", options.task,
                                                 plan.tasks.size() - 1));
        tasks.push_back(static_cast<std::size_t>(options.task));
    } else {
        for (std::size_t t = 0; t < plan.tasks.size(); ++t) tasks.push_back(t);
    }
    const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    const int jobs = options.task >= 0 ? 1 : options.jobs > 0 ? options.jobs : std::max(1, cores / options.threadsPerJob);
    if (!options.quiet)
        fmt::print("sweep {}: {} points in {} tasks, {} at a time ({} thread{} each), into {}\n{}\n", plan.name,
                   plan.points.size(), tasks.size(), jobs, options.threadsPerJob, options.threadsPerJob > 1 ? "s" : "",
                   out.string(), cost);
    const int code = sweep.runTasks(costliestFirst(plan, out, tasks), jobs);
    if (!options.quiet) {
        fmt::print("\nsweep {}: campaign.csv written ({} failed or blocked point(s))\n", plan.name, sweep.failures());
    }
    return code;
}

}  // namespace dem2d
