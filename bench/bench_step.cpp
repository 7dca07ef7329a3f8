// Full-step benchmark of the kernels on a dense periodic packing: BM_step/<kernel>/<N>, ns per particle-step.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <xsimd/xsimd.hpp>

#include "core/random.hpp"
#include "kernels/kernel_table.hpp"
#include "periodic_packing.hpp"
#include "profile_loader.hpp"
#include "version.hpp"

using namespace dem2d;

namespace {

// Dense packings by size and friction, prepared once with the kernel's own
// friction (a frictional packing is not jammed without friction): a base packing
// of up to 2000 grains compressed to P = 1, tiled periodically for larger sizes.
class PackingCache {
public:
    struct Packing {
        ParticleStore store;
        PeriodicBox box;
    };

    const Packing& get(std::size_t n, Friction friction) {
        auto it = packings_.find({n, friction});
        if (it != packings_.end()) return it->second;
        const std::size_t baseSize = n % 2000 == 0 ? 2000 : n;
        const Packing& base = basePacking(baseSize, friction);
        const int tiles = static_cast<int>(std::lround(std::sqrt(static_cast<double>(n / baseSize))));
        if (static_cast<std::size_t>(tiles * tiles) * baseSize != n)
            throw std::invalid_argument("benchmark size must be k^2 * 2000 or at most 2000");
        Packing tiled{ParticleStore{}, base.box};
        tiled.store = tilePeriodically(base.store, tiled.box, tiles, tiles);
        return packings_.emplace(std::pair{n, friction}, std::move(tiled)).first->second;
    }

private:
    const Packing& basePacking(std::size_t n, Friction friction) {
        auto it = packings_.find({n, friction});
        if (it != packings_.end()) return it->second;
        RunProfile profile = loadProfileFromString("", "bench");
        if (friction == Friction::Off) profile.contact.friction = 0;
        profile.scene.grains = static_cast<std::int64_t>(n);
        // box at initial packing fraction 0.4
        const double side = std::sqrt(static_cast<double>(n) * 0.7959 / 0.4);
        PeriodicBox box{side, side, true};
        Random random(profile.numerics.seed);
        ParticleStore store = insertRandomGrains(profile.scene, box, random);
        const ContactParams contact = deriveContactParams(profile.contact, profile.scene.grainMass);
        StepSettings step;
        step.dt = timeStep(contact, profile.numerics.stepsPerCollision);
        step.skin = profile.numerics.skin;
        Simulation sim(std::move(store), box, contact, step);
        PreparationSettings fast = profile.preparation;
        fast.maxStrainRate = 0.05;
        fast.maxTime = 60;
        compressToPressure(sim, 1.0, fast);
        return packings_.emplace(std::pair{n, friction}, Packing{sim.store(), sim.box()}).first->second;
    }

    std::map<std::pair<std::size_t, Friction>, Packing> packings_;
};

PackingCache& cache() {
    static PackingCache c;
    return c;
}

void stepBenchmark(benchmark::State& state, const ContactKernel* kernel, std::size_t n) {
    const auto& packing = cache().get(n, kernel->friction);
    ParticleStore store = packing.store;
    // agitate the packing gently (kinetic energy well below the elastic energy of
    // the contacts, so it stays jammed) so that grains move and the list is rebuilt now and then
    Random random(7);
    for (std::size_t k = 0; k < store.size(); ++k) {
        store.vx[k] = 2e-3 * random.uniform(-1, 1);
        store.vz[k] = 2e-3 * random.uniform(-1, 1);
    }
    const RunProfile profile = loadProfileFromString("", "bench");
    ContactSettings settings = profile.contact;
    if (kernel->friction == Friction::Off) settings.friction = 0;
    const ContactParams contact = deriveContactParams(settings, 1.0);
    StepSettings step;
    step.dt = timeStep(contact, profile.numerics.stepsPerCollision);
    step.skin = profile.numerics.skin;
    step.backend = kernel->backend;
    step.guards = profile.guards;
    step.guardInterval = profile.guardInterval;
    Simulation sim(std::move(store), packing.box, contact, step);
    const std::size_t rebuildsBefore = sim.neighborList().rebuildCount();
    for (auto _ : state) sim.step();
    const double steps = static_cast<double>(state.iterations());
    // inverted rate of (particle-steps / 1e9): seconds per 1e9 particle-steps = ns per particle-step
    state.counters["ns_per_particle_step"] = benchmark::Counter(static_cast<double>(n) * steps * 1e-9,
                                                                benchmark::Counter::kIsRate |
                                                                    benchmark::Counter::kInvert);
    state.counters["contacts_per_grain"] = static_cast<double>(sim.forces().contacts) / static_cast<double>(n);
    state.counters["rebuilds_per_1000_steps"] =
        1000.0 * static_cast<double>(sim.neighborList().rebuildCount() - rebuildsBefore) / steps;
}

std::vector<std::size_t> parseSizes(int& argc, char** argv) {
    std::vector<std::size_t> sizes{2000, 32000};
    for (int i = 1; i < argc; ++i) {
        if (std::strncmp(argv[i], "--sizes=", 8) != 0) continue;
        sizes.clear();
        std::stringstream list(argv[i] + 8);
        std::string item;
        while (std::getline(list, item, ',')) sizes.push_back(std::stoul(item));
        for (int j = i; j + 1 < argc; ++j) argv[j] = argv[j + 1];
        --argc;
        break;
    }
    return sizes;
}

}  // namespace

int main(int argc, char** argv) {
    const std::vector<std::size_t> sizes = parseSizes(argc, argv);
    for (const auto& kernel : contactKernels())
        for (const std::size_t n : sizes)
            benchmark::RegisterBenchmark(fmt::format("BM_step/{}/{}", kernel.name, n).c_str(),
                                         [k = &kernel, n](benchmark::State& s) { stepBenchmark(s, k, n); })
                ->UseRealTime()
                ->Unit(benchmark::kMicrosecond);
    benchmark::AddCustomContext("dem2d_version", c_version);
    benchmark::AddCustomContext("git_hash", c_gitHash);
    benchmark::AddCustomContext("simd_best_architecture", xsimd::available_architectures().best > 0 ? "detected" : "none");
    const char* threads = std::getenv("OMP_NUM_THREADS");
    benchmark::AddCustomContext("omp_num_threads", threads ? threads : "unset");
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
