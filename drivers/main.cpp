// The dem2d command-line program: run a profile, resume, analyse runs, print a resolved profile, list kernels.
#include <cstdio>
#include <filesystem>
#include <iostream>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "analyze_command.hpp"
#include "campaign/campaign_plan.hpp"
#include "campaign/sweep_command.hpp"
#include "engine/stop_request.hpp"
#include "io/exit_codes.hpp"
#include "io/io_error.hpp"
#include "io/checkpoint_file.hpp"
#include "scenes/sampled_observables.hpp"
#include "scenes/starting_state.hpp"
#include "kernels/kernel_choice.hpp"
#include "kernels/kernel_table.hpp"
#include "profile/profile_loader.hpp"
#include "profile/profile_schema.hpp"
#include "run_command.hpp"
#include "profile/tier_profile.hpp"
#include "verify_command.hpp"
#include "version.hpp"

namespace {

// Each command's options, declared where its subcommand is.
struct Commands {
    dem2d::RunOptions run;
    std::string kernelFlag, precisionFlag;
    std::string resumeDirectory;
    bool resumeQuiet = false;
    std::uint64_t resumeStop = 0;
    std::string profilePath, profileTier;
    std::vector<std::string> profileOverrides;
    bool profileKeys = false, profileDefaults = false, profileMarkdown = false, profileObservables = false;
    dem2d::SweepOptions sweep;
    dem2d::VerifyOptions verify;
    dem2d::AnalyzeOptions analyze;
    double muC = 0, mu2 = 0, i0 = 0, nu = 0;
    CLI::App *runCommand = nullptr, *resumeCommand = nullptr, *profileCommand = nullptr, *kernelsCommand = nullptr,
             *sweepCommand = nullptr, *verifyCommand = nullptr, *analyzeCommand = nullptr, *exitCodesCommand = nullptr;
    CLI::Option *muCOption = nullptr, *mu2Option = nullptr, *i0Option = nullptr, *nuOption = nullptr;
};

void addRunAndResume(CLI::App& app, Commands& c) {
    c.runCommand = app.add_subcommand("run", "Run a profile and write its run directory");
    c.runCommand->add_option("profile", c.run.profilePath, "TOML run profile")->required()->check(CLI::ExistingFile);
    c.runCommand->add_option("--set", c.run.overrides, "Override a profile value: section.key=value (repeatable)");
    c.runCommand
        ->add_option("--tier", c.run.tierPath,
                     "Speed/accuracy tier laid over the profile, under --set: profiles/tiers/{fast,default,reference}.toml "
                     "(docs/speed_accuracy.md)")
        ->check(CLI::ExistingFile);
    c.runCommand->add_option("--out", c.run.outDirectory, "Run directory (default: the profile's output.directory)");
    c.runCommand->add_flag("--quiet,-q", c.run.quiet, "No progress line on stderr");
    c.runCommand->add_option("--stop-after-step", c.run.stopAfterStep,
                             "Pause after this step: write a checkpoint and the outputs, exit 0");
    c.runCommand->add_option("--kernel", c.kernelFlag,
                             "Contact kernel: reference, simd or a variant from `dem2d kernels` (= --set numerics.kernel=...)");
    c.runCommand->add_option("--precision", c.precisionFlag,
                             "Precision of the SIMD contact law: double, mixed, float (= --set numerics.precision=...)");
    c.resumeCommand = app.add_subcommand("resume", "Continue an interrupted run from its checkpoint");
    c.resumeCommand->add_option("directory", c.resumeDirectory, "Run directory holding checkpoint.dem2d")
        ->required()
        ->check(CLI::ExistingDirectory);
    c.resumeCommand->add_flag("--quiet,-q", c.resumeQuiet, "No progress line on stderr");
    c.resumeCommand->add_option("--stop-after-step", c.resumeStop, "Pause again after this step");
}

void addProfileAndKernels(CLI::App& app, Commands& c) {
    c.profileCommand = app.add_subcommand(
        "profile", "Print a profile with every default filled in; or every key a profile may set (--keys, --defaults)");
    c.profileCommand->add_option("profile", c.profilePath, "TOML run profile")->check(CLI::ExistingFile);
    c.profileCommand->add_flag("--keys", c.profileKeys, "Print every key: type, default, range, unit, what it does");
    c.profileCommand->add_flag("--observables", c.profileObservables,
                               "Print every per-sample observable (what measure.target_observable may name): unit, "
                               "scenes, what it is");
    c.profileCommand->add_flag("--markdown", c.profileMarkdown, "With --keys or --observables: as Markdown tables");
    c.profileCommand->add_flag("--defaults", c.profileDefaults,
                               "Print profiles/defaults.toml as the schema generates it (the committed file must match)");
    c.profileCommand->add_option("--set", c.profileOverrides, "Override a profile value: section.key=value (repeatable)");
    c.profileCommand->add_option("--tier", c.profileTier, "Speed/accuracy tier laid over the profile, under --set")
        ->check(CLI::ExistingFile);
    c.kernelsCommand = app.add_subcommand("kernels", "List the contact-force kernel variants built in");
    c.exitCodesCommand = app.add_subcommand("exit-codes", "List the exit codes and what each means");
}

void addSweep(CLI::App& app, Commands& c) {
    dem2d::SweepOptions& s = c.sweep;
    c.sweepCommand = app.add_subcommand(
        "sweep", "Run a campaign (profiles/campaigns/*.toml): points N at a time, resumable; or emit it for GNU "
                 "parallel / Slurm, or report a campaign directory");
    CLI::App* sweep = c.sweepCommand;
    sweep->add_option("campaign", s.campaignFile, "TOML campaign file")->check(CLI::ExistingFile);
    sweep->add_option("--out", s.outDirectory, "Campaign directory (default: runs/<campaign name>)");
    sweep->add_option("--jobs,-j", s.jobs, "Points at a time (default: one per core)");
    sweep->add_option("--threads", s.threadsPerJob, "OpenMP threads of each point (default 1)");
    sweep->add_option("--set", s.overrides, "Override a value of every point: section.key=value (repeatable)");
    sweep->add_flag("--dry-run", s.dryRun, "Print the points and tasks; run nothing");
    sweep->add_option("--emit", s.emit, "Write a job file instead of running: parallel (GNU parallel) or slurm");
    sweep->add_option("--task", s.task, "Run only this task (a chain of points), as an emitted job does");
    sweep->add_option("--status", s.statusDirectory, "Report the points of this campaign directory")
        ->check(CLI::ExistingDirectory);
    sweep->add_flag("--quiet,-q", s.quiet, "Print nothing but errors");
}

void addVerify(CLI::App& app, Commands& c) {
    dem2d::VerifyOptions& v = c.verify;
    c.verifyCommand = app.add_subcommand(
        "verify", "Check a profile's run against the scalar reference, other thread counts and a resumption "
                  "(exit 4 if a bitwise check fails)");
    CLI::App* verify = c.verifyCommand;
    verify->add_option("profile", v.profilePath, "TOML run profile")->required()->check(CLI::ExistingFile);
    verify->add_option("--set", v.overrides, "Override a profile value: section.key=value (repeatable)");
    verify->add_option("--tier", v.tierPath, "Tier laid under --set; its [budget] bounds the observables")
        ->check(CLI::ExistingFile);
    verify->add_option("--steps", v.steps, "Steps to compare (default: 40 collision times, longer until 3 list rebuilds)");
    verify->add_option("--threads", v.threads, "Threads of the threaded run (default: max(2, cores))");
    verify->add_option("--out", v.outDirectory, "Directory for verify.toml (default: <output.directory>-verify)");
    verify->add_option("--write-golden", v.writeGolden, "Write a fingerprint of the run to this file");
    verify->add_option("--against", v.against, "Compare the run with a fingerprint written elsewhere")
        ->check(CLI::ExistingFile);
    verify->add_option("--golden-interval", v.goldenInterval, "Steps between fingerprints (default: steps / 20)");
    verify->add_flag("--quiet,-q", v.quiet, "Print nothing but the verdict's errors");
}

void addAnalyze(CLI::App& app, Commands& c) {
    dem2d::AnalyzeOptions& a = c.analyze;
    c.analyzeCommand = app.add_subcommand(
        "analyze", "Fit mu(I), phi(I), ell(Y), nu and compare shear cells with the non-local model (writes CSV, TOML, PNG)");
    CLI::App* analyze = c.analyzeCommand;
    analyze->add_option("runs", a.runDirectories, "Run directories (Lees-Edwards and shear-cell runs)")
        ->required()
        ->check(CLI::ExistingDirectory);
    analyze->add_option("--out", a.outDirectory, "Directory for the calibration (default: <parent of the first run>/analysis)");
    analyze->add_option("--calibration", a.calibrationFile, "calibration.toml of an earlier analyze, used where these runs fit nothing")
        ->check(CLI::ExistingFile);
    c.muCOption = analyze->add_option("--mu-c", c.muC, "mu_c of mu(I), overriding any fit (reduced)");
    c.mu2Option = analyze->add_option("--mu-2", c.mu2, "mu_2 of mu(I), overriding any fit (reduced)");
    c.i0Option = analyze->add_option("--i0", c.i0, "I_0 of mu(I), overriding any fit (reduced)");
    c.nuOption = analyze->add_option("--nu", c.nu, "nu of chi(kappa) = nu kappa, overriding any fit (reduced)");
    analyze->add_option("--wall-boundary", a.wallBoundary,
                        "Non-local model at the walls: local (I = I_local(Y), default), measured (the DEM's I), "
                        "no-flux (dI/dz = 0)");
    analyze->add_flag("--no-plots", [&a](std::int64_t) { a.plots = false; }, "Write no PNG");
    analyze->add_flag("--quiet,-q", a.quiet, "Print nothing on success");
    analyze->add_flag("--include-unsteady", a.includeUnsteady,
                      "Use runs whose summary says steady_state = false (left out by default); they are named in "
                      "calibration.toml and the report");
}

int listKernels() {
    for (const auto& k : dem2d::contactKernels())
        fmt::print("{:36} precision={:6} runs here: {}\n", k.name, dem2d::precisionName(k.precision),
                   dem2d::runsHere(k) ? "yes" : "no");
    fmt::print("\nkernel = \"simd\" picks the fastest variant on this CPU, measured at start-up (ns per listed "
               "pair, one sweep of a synthetic 8192-grain packing, best of 15):\n");
    for (const auto law : {dem2d::ContactLaw::Hooke, dem2d::ContactLaw::Hertz})
        for (const auto friction : {dem2d::Friction::Coulomb, dem2d::Friction::Off})
            for (const auto precision : {dem2d::Precision::Double, dem2d::Precision::Mixed, dem2d::Precision::Float}) {
                const auto timings = dem2d::timeSimdKernels(law, friction, precision);
                const auto& chosen = dem2d::fastestSimdKernel(law, friction, precision);
                std::string line;
                for (const auto& t : timings) line += fmt::format("  {} {:.2f}", t.kernel->name, t.nsPerPair);
                fmt::print("{:5} {:5} {:6}{}  -> {}\n", law == dem2d::ContactLaw::Hertz ? "hertz" : "hooke",
                           friction == dem2d::Friction::Coulomb ? "f > 0" : "f = 0", dem2d::precisionName(precision),
                           line, chosen.name);
            }
    return 0;
}

int dispatch(Commands& c) {
    if (*c.runCommand) {
        // the flags are shorthands for overrides, applied after the --set ones
        if (!c.kernelFlag.empty()) c.run.overrides.push_back("numerics.kernel=" + c.kernelFlag);
        if (!c.precisionFlag.empty()) c.run.overrides.push_back("numerics.precision=" + c.precisionFlag);
        return dem2d::runProfile(c.run);
    }
    if (*c.resumeCommand) return dem2d::resumeRun(c.resumeDirectory, c.resumeQuiet, c.resumeStop);
    if (*c.verifyCommand) return dem2d::verifyProfile(c.verify);
    if (*c.sweepCommand) {
        if (c.sweep.campaignFile.empty() && c.sweep.statusDirectory.empty())
            throw std::invalid_argument("sweep: give a campaign file (or --status DIR)");
        return dem2d::sweepCampaign(c.sweep);
    }
    if (*c.profileCommand) {
        if (c.profileKeys) return std::cout << (c.profileMarkdown ? dem2d::schemaMarkdown() : dem2d::schemaTable()), 0;
        if (c.profileObservables) return std::cout << dem2d::sampledObservablesTable(c.profileMarkdown), 0;
        if (c.profileDefaults) return std::cout << dem2d::defaultsToml(), 0;
        if (c.profilePath.empty()) throw std::invalid_argument("profile: give a profile (or --keys, --defaults)");
        std::vector<std::string> all;
        if (!c.profileTier.empty()) all = dem2d::tierOverrides(c.profileTier);
        all.insert(all.end(), c.profileOverrides.begin(), c.profileOverrides.end());
        std::cout << dem2d::loadProfile(c.profilePath, all).resolvedToml;
        return 0;
    }
    if (*c.analyzeCommand) {
        if (*c.muCOption) c.analyze.muC = c.muC;
        if (*c.mu2Option) c.analyze.mu2 = c.mu2;
        if (*c.i0Option) c.analyze.i0 = c.i0;
        if (*c.nuOption) c.analyze.nu = c.nu;
        return dem2d::analyzeRuns(c.analyze);
    }
    if (*c.kernelsCommand) return listKernels();
    if (*c.exitCodesCommand) {
        for (const dem2d::ExitCodeDoc& d : dem2d::c_exitCodes)
            fmt::print("{:3}  {:18} {}\n", dem2d::exitCode(d.code), d.name, d.meaning);
        fmt::print("{:3}  {:18} {}\n", "128+N", "signal N", "stopped by SIGINT (130) or SIGTERM (143); a checkpoint was written "
                                                        "if the run had begun stepping (a second signal stops at once)");
        return 0;
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"dem2d: discrete-element simulation of dense 2D granular flows"};
    app.set_version_flag("--version", std::string(dem2d::c_version) + " (" + dem2d::c_gitHash + ")");
    app.require_subcommand(1);
    Commands commands;
    addRunAndResume(app, commands);
    addProfileAndKernels(app, commands);
    addSweep(app, commands);
    addVerify(app, commands);
    addAnalyze(app, commands);
    using dem2d::ExitCode;
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        // CLI11 prints the message (or the help, or the version: its code 0); any parse failure is
        // our one "bad command line" code, not CLI11's own (105 for a missing directory, ...)
        return app.exit(e) == 0 ? 0 : dem2d::exitCode(ExitCode::BadCommandLine);
    }
    // exit codes (exit_codes.hpp): each failure says which and why
    auto fail = [](ExitCode code, const std::string& message) {
        fmt::print(stderr, "{}\n(exit {}: {})\n", message, dem2d::exitCode(code),
                   dem2d::c_exitCodes[static_cast<std::size_t>(dem2d::exitCode(code))].name);
        return dem2d::exitCode(code);
    };
    try {
        return dispatch(commands);
    } catch (const dem2d::StopRequested& e) {
        fmt::print(stderr, "dem2d: {} before the run had a checkpoint (while generating or preparing its packing): "
                           "nothing to resume; the same command starts it again\n", e.what());
        return dem2d::signalExitCode(e.signal());
    } catch (const dem2d::CheckpointError& e) {
        return fail(ExitCode::InvalidCheckpoint, fmt::format("dem2d: refusing the checkpoint: {}\n(nothing was overwritten)", e.what()));
    } catch (const dem2d::IoError& e) {
        return fail(ExitCode::IoFailure, fmt::format("dem2d: {}", e.what()));
    } catch (const std::filesystem::filesystem_error& e) {
        return fail(ExitCode::IoFailure, fmt::format("dem2d: {}", e.what()));
    } catch (const dem2d::SweepBusyError& e) {
        return fail(ExitCode::Busy, fmt::format("dem2d: {}", e.what()));
    } catch (const dem2d::CampaignError& e) {
        return fail(ExitCode::BadInput, fmt::format("dem2d: invalid campaign:\n{}", e.what()));
    } catch (const dem2d::SceneStateError& e) {
        return fail(ExitCode::BadInput, fmt::format("dem2d: refusing the starting state: {}\n(nothing was written)", e.what()));
    } catch (const dem2d::ProfileError& e) {
        return fail(ExitCode::BadInput, fmt::format("dem2d: invalid profile:\n{}", e.what()));
    } catch (const std::bad_alloc&) {
        return fail(ExitCode::BadInput, "dem2d: out of memory (the profile needs more than this machine has; limits.max_memory_gib "
                                        "should have refused it: please report the profile)");
    } catch (const std::exception& e) {
        return fail(ExitCode::BadInput, fmt::format("dem2d: {}", e.what()));
    }
}
