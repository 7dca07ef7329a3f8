// The dem2d command-line program: run a profile, resume, analyse runs, print a resolved profile, list kernels.
#include <cstdio>
#include <iostream>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "analyze_command.hpp"
#include "campaign/campaign_plan.hpp"
#include "campaign/sweep_command.hpp"
#include "io/checkpoint_file.hpp"
#include "scenes/starting_state.hpp"
#include "kernels/kernel_choice.hpp"
#include "kernels/kernel_table.hpp"
#include "profile_loader.hpp"
#include "run_command.hpp"
#include "tier_profile.hpp"
#include "verify_command.hpp"
#include "version.hpp"

int main(int argc, char** argv) {
    CLI::App app{"dem2d: discrete-element simulation of dense 2D granular flows"};
    app.set_version_flag("--version", std::string(dem2d::c_version) + " (" + dem2d::c_gitHash + ")");
    app.require_subcommand(1);

    dem2d::RunOptions run;
    auto* runCommand = app.add_subcommand("run", "Run a profile and write its run directory");
    runCommand->add_option("profile", run.profilePath, "TOML run profile")->required()->check(CLI::ExistingFile);
    runCommand->add_option("--set", run.overrides, "Override a profile value: section.key=value (repeatable)");
    runCommand->add_option("--tier", run.tierPath,
                           "Speed/accuracy tier laid over the profile, under --set: profiles/tiers/{fast,default,reference}.toml "
                           "(docs/speed_accuracy.md)")
        ->check(CLI::ExistingFile);
    runCommand->add_option("--out", run.outDirectory, "Run directory (default: the profile's output.directory)");
    runCommand->add_flag("--quiet,-q", run.quiet, "No progress line on stderr");
    runCommand->add_option("--stop-after-step", run.stopAfterStep,
                           "Pause after this step: write a checkpoint and the outputs, exit 0");
    std::string kernelFlag, precisionFlag;
    runCommand->add_option("--kernel", kernelFlag,
                           "Contact kernel: reference, simd or a variant from `dem2d kernels` (= --set numerics.kernel=...)");
    runCommand->add_option("--precision", precisionFlag,
                           "Precision of the SIMD contact law: double, mixed, float (= --set numerics.precision=...)");

    std::string resumeDirectory;
    bool resumeQuiet = false;
    std::uint64_t resumeStop = 0;
    auto* resumeCommand = app.add_subcommand("resume", "Continue an interrupted run from its checkpoint");
    resumeCommand->add_option("directory", resumeDirectory, "Run directory holding checkpoint.dem2d")
        ->required()
        ->check(CLI::ExistingDirectory);
    resumeCommand->add_flag("--quiet,-q", resumeQuiet, "No progress line on stderr");
    resumeCommand->add_option("--stop-after-step", resumeStop, "Pause again after this step");

    std::string profilePath;
    std::vector<std::string> overrides;
    auto* profileCommand = app.add_subcommand("profile", "Print a profile with every default filled in");
    profileCommand->add_option("profile", profilePath, "TOML run profile")->required()->check(CLI::ExistingFile);
    profileCommand->add_option("--set", overrides, "Override a profile value: section.key=value (repeatable)");
    std::string profileTier;
    profileCommand->add_option("--tier", profileTier, "Speed/accuracy tier laid over the profile, under --set")
        ->check(CLI::ExistingFile);

    auto* kernelsCommand = app.add_subcommand("kernels", "List the contact-force kernel variants built in");

    dem2d::SweepOptions sweep;
    auto* sweepCommand = app.add_subcommand(
        "sweep", "Run a campaign (profiles/campaigns/*.toml): points N at a time, resumable; or emit it for GNU "
                 "parallel / Slurm, or report a campaign directory");
    sweepCommand->add_option("campaign", sweep.campaignFile, "TOML campaign file")->check(CLI::ExistingFile);
    sweepCommand->add_option("--out", sweep.outDirectory, "Campaign directory (default: runs/<campaign name>)");
    sweepCommand->add_option("--jobs,-j", sweep.jobs, "Points at a time (default: one per core)");
    sweepCommand->add_option("--threads", sweep.threadsPerJob, "OpenMP threads of each point (default 1)");
    sweepCommand->add_option("--set", sweep.overrides, "Override a value of every point: section.key=value (repeatable)");
    sweepCommand->add_flag("--dry-run", sweep.dryRun, "Print the points and tasks; run nothing");
    sweepCommand->add_option("--emit", sweep.emit, "Write a job file instead of running: parallel (GNU parallel) or slurm");
    sweepCommand->add_option("--task", sweep.task, "Run only this task (a chain of points), as an emitted job does");
    sweepCommand->add_option("--status", sweep.statusDirectory, "Report the points of this campaign directory")
        ->check(CLI::ExistingDirectory);
    sweepCommand->add_flag("--quiet,-q", sweep.quiet, "Print nothing but errors");

    dem2d::VerifyOptions verify;
    auto* verifyCommand = app.add_subcommand(
        "verify", "Check a profile's run against the scalar reference, other thread counts and a resumption "
                  "(exit 4 if a bitwise check fails)");
    verifyCommand->add_option("profile", verify.profilePath, "TOML run profile")->required()->check(CLI::ExistingFile);
    verifyCommand->add_option("--set", verify.overrides, "Override a profile value: section.key=value (repeatable)");
    verifyCommand->add_option("--tier", verify.tierPath, "Tier laid under --set; its [budget] bounds the observables")
        ->check(CLI::ExistingFile);
    verifyCommand->add_option("--steps", verify.steps,
                              "Steps to compare (default: 40 collision times, longer until 3 list rebuilds)");
    verifyCommand->add_option("--threads", verify.threads, "Threads of the threaded run (default: max(2, cores))");
    verifyCommand->add_option("--out", verify.outDirectory, "Directory for verify.toml (default: <output.directory>-verify)");
    verifyCommand->add_option("--write-golden", verify.writeGolden, "Write a fingerprint of the run to this file");
    verifyCommand->add_option("--against", verify.against, "Compare the run with a fingerprint written elsewhere")
        ->check(CLI::ExistingFile);
    verifyCommand->add_option("--golden-interval", verify.goldenInterval, "Steps between fingerprints (default: steps / 20)");
    verifyCommand->add_flag("--quiet,-q", verify.quiet, "Print nothing but the verdict's errors");

    dem2d::AnalyzeOptions analyze;
    double muC = 0, mu2 = 0, i0 = 0, nu = 0;
    auto* analyzeCommand = app.add_subcommand(
        "analyze", "Fit mu(I), phi(I), ell(Y), nu and compare shear cells with the non-local model (writes CSV, TOML, PNG)");
    analyzeCommand->add_option("runs", analyze.runDirectories, "Run directories (Lees-Edwards and shear-cell runs)")
        ->required()
        ->check(CLI::ExistingDirectory);
    analyzeCommand->add_option("--out", analyze.outDirectory,
                               "Directory for the calibration (default: <parent of the first run>/analysis)");
    analyzeCommand->add_option("--calibration", analyze.calibrationFile,
                               "calibration.toml of an earlier analyze, used where these runs fit nothing")
        ->check(CLI::ExistingFile);
    auto* muCOption = analyzeCommand->add_option("--mu-c", muC, "mu_c of mu(I), overriding any fit (reduced)");
    auto* mu2Option = analyzeCommand->add_option("--mu-2", mu2, "mu_2 of mu(I), overriding any fit (reduced)");
    auto* i0Option = analyzeCommand->add_option("--i0", i0, "I_0 of mu(I), overriding any fit (reduced)");
    auto* nuOption = analyzeCommand->add_option("--nu", nu, "nu of chi(kappa) = nu kappa, overriding any fit (reduced)");
    analyzeCommand->add_option("--wall-boundary", analyze.wallBoundary,
                               "Non-local model at the walls: local (I = I_local(Y), default), measured (the DEM's I), "
                               "no-flux (dI/dz = 0)");
    analyzeCommand->add_flag("--no-plots", [&](std::int64_t) { analyze.plots = false; }, "Write no PNG");
    analyzeCommand->add_flag("--quiet,-q", analyze.quiet, "Print nothing on success");

    CLI11_PARSE(app, argc, argv);
    try {
        if (*runCommand) {
            // the flags are shorthands for overrides, applied after the --set ones
            if (!kernelFlag.empty()) run.overrides.push_back("numerics.kernel=" + kernelFlag);
            if (!precisionFlag.empty()) run.overrides.push_back("numerics.precision=" + precisionFlag);
            return dem2d::runProfile(run);
        }
        if (*resumeCommand) return dem2d::resumeRun(resumeDirectory, resumeQuiet, resumeStop);
        if (*verifyCommand) return dem2d::verifyProfile(verify);
        if (*sweepCommand) {
            if (sweep.campaignFile.empty() && sweep.statusDirectory.empty())
                throw std::invalid_argument("sweep: give a campaign file (or --status DIR)");
            return dem2d::sweepCampaign(sweep);
        }
        if (*profileCommand) {
            std::vector<std::string> all;
            if (!profileTier.empty()) all = dem2d::tierOverrides(profileTier);
            all.insert(all.end(), overrides.begin(), overrides.end());
            std::cout << dem2d::loadProfile(profilePath, all).resolvedToml;
            return 0;
        }
        if (*analyzeCommand) {
            if (*muCOption) analyze.muC = muC;
            if (*mu2Option) analyze.mu2 = mu2;
            if (*i0Option) analyze.i0 = i0;
            if (*nuOption) analyze.nu = nu;
            return dem2d::analyzeRuns(analyze);
        }
        if (*kernelsCommand) {
            for (const auto& k : dem2d::contactKernels())
                fmt::print("{:36} precision={:6} runs here: {}\n", k.name, dem2d::precisionName(k.precision),
                           dem2d::runsHere(k) ? "yes" : "no");
            fmt::print("\nkernel = \"simd\" picks the fastest variant on this CPU, measured at start-up (ns per listed "
                       "pair, one sweep of a synthetic 8192-grain packing, best of 15):\n");
            for (const auto friction : {dem2d::Friction::Coulomb, dem2d::Friction::Off})
                for (const auto precision : {dem2d::Precision::Double, dem2d::Precision::Mixed, dem2d::Precision::Float}) {
                    const auto timings = dem2d::timeSimdKernels(friction, precision);
                    const auto& chosen = dem2d::fastestSimdKernel(friction, precision);
                    std::string line;
                    for (const auto& t : timings) line += fmt::format("  {} {:.2f}", t.kernel->name, t.nsPerPair);
                    fmt::print("{:5} {:6}{}  -> {}\n", friction == dem2d::Friction::Coulomb ? "f > 0" : "f = 0",
                               dem2d::precisionName(precision), line, chosen.name);
                }
            return 0;
        }
    } catch (const dem2d::CheckpointError& e) {
        fmt::print(stderr, "dem2d: refusing the checkpoint: {}\n(nothing was overwritten)\n", e.what());
        return 1;
    } catch (const dem2d::CampaignError& e) {
        fmt::print(stderr, "dem2d: invalid campaign:\n{}\n", e.what());
        return 1;
    } catch (const dem2d::SceneStateError& e) {
        fmt::print(stderr, "dem2d: refusing the starting state: {}\n(nothing was written)\n", e.what());
        return 1;
    } catch (const dem2d::ProfileError& e) {
        fmt::print(stderr, "dem2d: invalid profile:\n{}\n", e.what());
        return 1;
    } catch (const std::exception& e) {
        fmt::print(stderr, "dem2d: {}\n", e.what());
        return 1;
    }
    return 0;
}
