// The run command: profile -> scene -> preparation -> run -> outputs, each file written atomically.
#include "run_command.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <fmt/format.h>
#include <unistd.h>

#include "atomic_file.hpp"
#include "configuration_file.hpp"
#include "core/observables.hpp"
#include "periodic_packing.hpp"
#include "profile_loader.hpp"
#include "progress_meter.hpp"
#include "simulation.hpp"
#include "version.hpp"

namespace dem2d {

namespace {

std::string hostName() {
    char name[256] = {};
    return ::gethostname(name, sizeof(name) - 1) == 0 ? std::string(name) : std::string("unknown");
}

std::string thermoRow(const Simulation& sim) {
    const double n = static_cast<double>(sim.store().size());
    return fmt::format("{},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{},{}\n", sim.steps(), sim.time(),
                       kineticEnergy(sim.store()) / n,
                       elasticEnergy(sim.store(), sim.neighborList().pairs(), sim.box(), sim.contact()) / n,
                       sim.pressure(), packingFraction(sim.store(), sim.box()), sim.forces().contacts,
                       sim.neighborList().rebuildCount());
}

}  // namespace

int runProfile(const RunOptions& options) {
    const RunProfile profile = loadProfile(options.profilePath, options.overrides);
    const std::filesystem::path dir(options.outDirectory.empty() ? profile.output.directory : options.outDirectory);
    std::filesystem::create_directories(dir);
    writeFileAtomically((dir / "profile.toml").string(), profile.resolvedToml);

    const ContactParams contact = deriveContactParams(profile.contact, profile.scene.grainMass);
    StepSettings step;
    step.dt = timeStep(contact, profile.numerics.stepsPerCollision);
    step.skin = profile.numerics.skin;
    step.backend = backendByName(profile.numerics.kernel);
    step.guards = profile.guards;
    step.guardInterval = profile.guardInterval;

    PeriodicBox box{profile.scene.lx, profile.scene.lz, true};
    ParticleStore store;
    std::vector<ContactRecord> history;
    const bool generate = profile.scene.initialConfiguration.empty();
    if (generate) {
        Random random(profile.numerics.seed);
        store = insertRandomGrains(profile.scene, box, random);
    } else {
        Configuration c = readConfiguration(profile.scene.initialConfiguration);
        box = c.box;
        store = std::move(c.store);
        history = std::move(c.contacts);
    }

    fmt::print("dem2d {} ({}): {} grains, kernel {}, dt = {:.4g} t0 (t_c = {:.4g} t0, n_c = {})\n", c_version,
               c_gitHash, store.size(), profile.numerics.kernel, step.dt, contact.collisionTime,
               profile.numerics.stepsPerCollision);
    std::fflush(stdout);

    const auto wallStart = std::chrono::steady_clock::now();
    std::unique_ptr<Simulation> sim;
    std::string thermo = "step,time_t0,kinetic_energy_per_grain_Pwd2,elastic_energy_per_grain_Pwd2,pressure_Pw,"
                         "packing_fraction,contacts,neighbour_rebuilds\n";
    std::string status = "completed";
    int exitCode = 0;
    std::uint64_t runSteps = 0;
    try {
        NeighborList seeding(step.skin);
        if (!history.empty()) {
            // restore contact history before the first force evaluation
            store.clearForces();
        }
        sim = std::make_unique<Simulation>(std::move(store), box, contact, step);
        if (!history.empty()) {
            sim->neighborList().seedHistory(std::move(history));
            sim->refreshForces();
        }
        if (generate) {
            ProgressMeter meter("prepare", 100, 1, !options.quiet);
            const PreparationReport prep = compressToPressure(
                *sim, profile.scene.pressure, profile.preparation,
                [&](double fraction) { meter.update(static_cast<std::uint64_t>(fraction * 100)); });
            meter.finish();
            fmt::print("preparation: {} after {:.4g} t0 ({} steps): P = {:.4f} P_w, phi = {:.4f}, "
                       "kinetic energy per grain = {:.3g} P_w d^2\n",
                       prep.converged ? "relaxed" : "NOT relaxed (preparation.max_time reached)", prep.time,
                       prep.steps, prep.pressure, prep.packingFraction, prep.kineticEnergyPerGrain);
            writeConfiguration((dir / "packing.config").string(), sim->store(), sim->box(),
                               sim->neighborList().history(sim->store()));
        }

        runSteps = static_cast<std::uint64_t>(std::llround(profile.runDuration / step.dt));
        ProgressMeter meter("run", runSteps, step.dt, !options.quiet);
        thermo += thermoRow(*sim);
        for (std::uint64_t k = 1; k <= runSteps; ++k) {
            sim->step();
            if (k % static_cast<std::uint64_t>(profile.output.thermoInterval) == 0) thermo += thermoRow(*sim);
            meter.update(k);
        }
    } catch (const InstabilityError& e) {
        status = std::string("stopped: ") + e.what();
        fmt::print(stderr, "dem2d: {}\n", e.what());
        exitCode = 3;
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wallStart).count();

    if (sim) {
        writeConfiguration((dir / (exitCode == 0 ? "final.config" : "crash.config")).string(), sim->store(),
                           sim->box(), sim->neighborList().history(sim->store()));
        writeFileAtomically((dir / "thermo.csv").string(), thermo);
        const double particleSteps = static_cast<double>(sim->store().size()) * static_cast<double>(sim->steps());
        writeFileAtomically(
            (dir / "summary.toml").string(),
            fmt::format("# dem2d run summary (reduced units: d, m, P_w, t0)\n"
                        "version = \"{}\"\ngit = \"{}\"\nhost = \"{}\"\nprofile = \"{}\"\nseed = {}\n"
                        "status = \"{}\"\ngrains = {}\nsteps = {}\nrun_steps = {}\ndt_t0 = {}\n"
                        "wall_time_s = {:.3f}\nns_per_particle_step = {:.2f}\npressure_Pw = {:.6g}\n"
                        "packing_fraction = {:.6g}\ncontacts = {}\n",
                        c_version, c_gitHash, hostName(), profile.source, profile.numerics.seed, status,
                        sim->store().size(), sim->steps(), runSteps, step.dt, wall,
                        particleSteps > 0 ? wall * 1e9 / particleSteps : 0.0, sim->pressure(),
                        packingFraction(sim->store(), sim->box()), sim->forces().contacts));
        fmt::print("{}: {} steps in {:.2f} s ({:.1f} ns/particle-step); outputs in {}\n", status, sim->steps(), wall,
                   particleSteps > 0 ? wall * 1e9 / particleSteps : 0.0, dir.string());
    }
    return exitCode;
}

}  // namespace dem2d
