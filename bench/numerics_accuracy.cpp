// What the time step costs in accuracy where an exact answer is known, for the speed/accuracy
// study (docs/speed_accuracy.md):
//   restitution: the e a head-on binary collision actually obtains against the configured e,
//                over many phases of the step (the contact opens and closes between steps, so
//                the error is a sawtooth in that phase; mean and worst over the phases);
//   elastic gas: the relative energy error of a dense elastic frictionless gas (e = 1, f = 0),
//                its largest excursion and its drift (linear fit of E(t)) per collision.
// Prints CSV; `--out DIR` also writes restitution.csv and elastic_gas.csv there.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "core/contact_params.hpp"
#include "core/observables.hpp"
#include "core/random.hpp"
#include "engine/simulation.hpp"
#include "profile/profile_loader.hpp"
#include "scenes/packing_preparation.hpp"

using namespace dem2d;

namespace {

// The defaults' contact law (profiles/defaults.toml) with the restitution, friction and stiffness asked.
ContactSettings contactLaw(double restitution, double friction, double kn) {
    ContactSettings c = loadProfileFromString("", "numerics_accuracy").contact;
    c.kn = kn;
    c.restitution = restitution;
    c.friction = friction;
    return c;
}

StepSettings stepsFor(const ContactParams& params, double stepsPerCollision) {
    StepSettings s;
    s.dt = timeStep(params, stepsPerCollision);
    s.guards = GuardLimits{0.5, 1e9};
    s.guardInterval = 1;
    return s;
}

// Two unit grains (d = 1, m = 1) approaching head-on at relative speed 1, the first contact
// `phase` of a step after the start; returns the obtained restitution.
double binaryRestitution(const ContactSettings& law, double stepsPerCollision, double phase) {
    const ContactParams params = deriveContactParams(law, 1.0);
    const StepSettings settings = stepsFor(params, stepsPerCollision);
    const double approach = 1.0;  // relative speed (d / t0)
    ParticleStore store;
    GrainState a, b;
    a.x = 10;
    a.z = b.z = 10;
    b.x = 10 + 1.0 + approach * settings.dt * (2 + phase);
    a.vx = 0.5 * approach;
    b.vx = -0.5 * approach;
    store.add(a);
    store.add(b);
    Simulation sim(std::move(store), PeriodicBox{40, 40, true}, params, settings);
    bool touched = false;
    for (int k = 0; k < 10000000; ++k) {
        sim.step();
        if (sim.forces().contacts > 0) touched = true;
        else if (touched) break;
    }
    const ParticleStore& s = sim.store();
    const double after = s.vx[s.indexOfId(1)] - s.vx[s.indexOfId(0)];
    return after / approach;
}

// Random sequential insertion (the packing scenes' own), then random velocities of order 1 d/t0.
ParticleStore elasticGas(std::size_t n, const PeriodicBox& box, std::uint64_t seed) {
    PackingSceneSettings scene;
    scene.grains = static_cast<std::int64_t>(n);
    scene.lx = box.lx;
    scene.lz = box.lz;
    scene.diameterMin = 0.8;
    scene.diameterMax = 1.2;
    scene.grainMass = 1.0;
    Random random(seed);
    PeriodicBox inserted = box;  // a gas far below jamming: the insertion never stretches it
    ParticleStore store = insertRandomGrains(scene, inserted, random);
    for (std::size_t k = 0; k < store.size(); ++k) {
        store.vx[k] = random.uniform(-1, 1);
        store.vz[k] = random.uniform(-1, 1);
    }
    return store;
}

struct GasResult {
    double worst = 0;               // largest |E / E0 - 1| at the samples
    double driftPerCollision = 0;   // slope of E / E0 - 1 per binary collision (linear fit)
    double collisions = 0;          // contacts that opened during the run (approximate: new contacts counted)
};

// 150 grains at packing fraction ~0.45, speeds ~1 (the paper's dense-flow velocity scale),
// for `duration` t0, energy sampled every t_c / 4.
GasResult elasticGasEnergy(double stepsPerCollision, double kn, double duration) {
    const ContactParams params = deriveContactParams(contactLaw(1.0, 0.0, kn), 1.0);
    const PeriodicBox box{16, 16, true};
    Simulation sim(elasticGas(150, box, 7), box, params, stepsFor(params, stepsPerCollision));
    auto energy = [&] {
        return kineticEnergy(sim.store()) + elasticEnergy(sim.store(), sim.neighborList().pairs(), sim.box(), sim.contact());
    };
    const double e0 = energy();
    const auto sampleSteps = static_cast<std::uint64_t>(std::max(1.0, stepsPerCollision / 4));
    const auto samples = static_cast<std::size_t>(duration / (sim.dt() * static_cast<double>(sampleSteps)));
    GasResult r;
    double st = 0, se = 0, stt = 0, ste = 0, contactSteps = 0;
    for (std::size_t k = 0; k < samples; ++k) {
        for (std::uint64_t s = 0; s < sampleSteps; ++s) {
            sim.step();
            contactSteps += static_cast<double>(sim.forces().contacts);
        }
        const double err = energy() / e0 - 1, t = sim.time();
        r.worst = std::max(r.worst, std::abs(err));
        st += t, se += err, stt += t * t, ste += t * err;
    }
    const double n = static_cast<double>(samples);
    const double slope = (ste - st * se / n) / (stt - st * st / n);  // per t0
    // each collision keeps a contact for about n_c steps
    r.collisions = contactSteps / stepsPerCollision;
    r.driftPerCollision = slope * sim.time() / std::max(1.0, r.collisions);
    return r;
}

}  // namespace

int main(int argc, char** argv) {
    std::string out;
    for (int k = 1; k < argc; ++k) {
        const std::string a = argv[k];
        if (a == "--out" && k + 1 < argc) out = argv[++k];
        else {
            std::fprintf(stderr, "usage: numerics_accuracy [--out DIR]\n");
            return 2;
        }
    }
    const std::vector<double> stepsPerCollision = {10, 15, 20, 30, 50, 100, 200};
    std::string restitution = "restitution_target,n_c,phases,restitution_mean,restitution_worst,error_mean,error_worst\n";
    for (double e : {0.5, 0.9, 1.0}) {
        for (double nc : stepsPerCollision) {
            constexpr int phases = 32;
            double sum = 0, worst = e;
            for (int p = 0; p < phases; ++p) {
                const double obtained = binaryRestitution(contactLaw(e, 0.0, 1e4), nc, (p + 0.5) / phases);
                sum += obtained;
                if (std::abs(obtained - e) >= std::abs(worst - e)) worst = obtained;
            }
            const double mean = sum / phases;
            restitution += fmt::format("{},{},{},{:.8f},{:.8f},{:.3e},{:.3e}\n", e, nc, phases, mean, worst, mean - e,
                                       worst - e);
        }
    }
    std::string gas = "n_c,kn_Pw,duration_t0,collisions,energy_error_worst,energy_drift_per_collision\n";
    for (double kn : {1e3, 1e4, 1e5})
        for (double nc : stepsPerCollision) {
            const GasResult r = elasticGasEnergy(nc, kn, 50.0);
            gas += fmt::format("{},{},{},{:.0f},{:.3e},{:.3e}\n", nc, kn, 50.0, r.collisions, r.worst, r.driftPerCollision);
        }
    std::fputs(("# restitution obtained in a head-on binary collision (reduced)\n" + restitution).c_str(), stdout);
    std::fputs(("# elastic frictionless gas, 150 grains, phi ~ 0.45, speeds ~ 1 d/t0: relative energy error\n" + gas).c_str(),
               stdout);
    if (!out.empty()) {
        std::filesystem::create_directories(out);
        std::ofstream(std::filesystem::path(out) / "restitution.csv") << restitution;
        std::ofstream(std::filesystem::path(out) / "elastic_gas.csv") << gas;
    }
    return 0;
}
