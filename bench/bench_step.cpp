// Benchmarks, registered at run time from the kernel table:
//   BM_step/<kernel>/<N>/threads:<t>  full step of a dense sheared packing (Lees-Edwards, I ~ 0.1)
//   BM_step_cell/<kernel>/threads:<t> full step of the paper's shear cell (walls, body forces, ~2000 grains),
//                                     from the walls closing in on the inserted grains (not yet sheared)
//   BM_step_campaign/<kernel>/threads:<t> the step a campaign point pays: the micro-rheometer in its
//                                     sheared steady state (a committed decisive-campaign state, n_c = 20),
//                                     walls, body forces and the yield controller; no profile samples
//   BM_pairs/<kernel>/<N>             the contact kernel alone over the whole pair list
//   BM_rebuild/<N>                    neighbour-list rebuild (Morton sort, cell search, colouring, history)
//   BM_rebuild/<N>/threads:<t>        the same with its pieces over a thread team of t (t > 1), as
//                                     the engine's rebuild stage runs them
//   BM_rebuild_live/<N>[/threads:<t>] the same with every touching pair carrying a spring, as in a run
//                                     with friction (BM_rebuild's packing has none: no history to carry)
//   BM_stages/<scene>                 one thread, the fastest kernel: each stage of the step per scene
//                                     (what a scene pays for the physics it uses)
// Counters: ns_per_particle_step, contacts_per_s, bytes_per_grain.
#include <cmath>
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <cstring>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>
#include <omp.h>
#include <xsimd/xsimd.hpp>

#include "engine/thread_team.hpp"
#include "packing_cache.hpp"
#include "profile/profile_loader.hpp"
#include "scenes/scene.hpp"
#include "scenes/shear_cell_scene.hpp"
#include "scenes/starting_state.hpp"
#include "engine/thread_team.hpp"
#include "version.hpp"

using namespace dem2d;

namespace {

// Memory held per grain by the store and the neighbour list (capacity, bytes).
double bytesPerGrain(const Simulation& sim) {
    const ParticleStore& s = sim.store();
    const PairList& p = sim.neighborList().pairs();
    const double doubleArrays = s.hasRotation() ? 11 : 8;  // x z vx vz fx fz radius 1/m (+ omega torque 1/I)
    const double store = static_cast<double>(s.x.capacity()) * doubleArrays * sizeof(double) +
                         static_cast<double>(s.id.capacity()) * (sizeof(std::uint32_t) * 2 + sizeof(GrainKind));
    const double list = static_cast<double>(p.i.capacity() + p.j.capacity()) * sizeof(std::int64_t) +
                        static_cast<double>(p.xi.capacity() + p.sumRadii.capacity()) * sizeof(double) +
                        2.0 * static_cast<double>(s.size()) * sizeof(double);  // reference positions
    return (store + list) / static_cast<double>(s.size());
}

void setCounters(benchmark::State& state, const Simulation& sim, double particlesPerIteration) {
    const double iterations = static_cast<double>(state.iterations());
    // inverted rate of particle-steps / 1e9: seconds per 1e9 particle-steps = ns per particle-step
    state.counters["ns_per_particle_step"] = benchmark::Counter(
        particlesPerIteration * iterations * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
    state.counters["contacts_per_s"] = benchmark::Counter(static_cast<double>(sim.forces().contacts) * iterations,
                                                          benchmark::Counter::kIsRate);
    state.counters["bytes_per_grain"] = bytesPerGrain(sim);
    state.counters["contacts_per_grain"] =
        static_cast<double>(sim.forces().contacts) / static_cast<double>(sim.store().size());
    // listed pairs per grain: with contacts_per_grain, the kernel's loads per grain (docs/history/performance.md, the floor)
    state.counters["pairs_per_grain"] =
        static_cast<double>(sim.neighborList().pairs().i.size()) / static_cast<double>(sim.store().size());
    // the contact stage's units of parallel work: the pair blocks, in colour phases whose blocks share
    // no grain; two_thread_balance = the blocks over twice the rounds two threads need, phase by phase
    // (1: every phase splits evenly; blocks of one size assumed), the ceiling on that stage's speed-up
    const PairList& pairs = sim.neighborList().pairs();
    double rounds = 0;
    for (std::size_t k = 0; k < pairs.phases(); ++k)
        rounds += std::ceil(0.5 * static_cast<double>(pairs.phaseBlockStart[k + 1] - pairs.phaseBlockStart[k]));
    state.counters["pair_blocks"] = static_cast<double>(pairs.blocks());
    state.counters["colour_phases"] = static_cast<double>(pairs.phases());
    state.counters["two_thread_balance"] = rounds > 0 ? static_cast<double>(pairs.blocks()) / (2 * rounds) : 0.0;
}

StepSettings stepFor(const ContactKernel& kernel, const ContactParams& contact) {
    StepSettings step = bench::benchStep(contact);
    step.kernelName = std::string(kernel.name);
    step.parallelMinGrains = 0;  // measure the thread team at every size
    return step;
}

// A dense packing sheared at I = 0.1 (gammadot = 0.0886 / t0) with affine velocities.
void setStageCounters(benchmark::State& state, const Simulation& sim);

void stepBenchmark(benchmark::State& state, const ContactKernel* kernel, std::size_t n, int threads, bool stages = false) {
    omp_set_num_threads(threads);
    const bench::Packing& packing = bench::packings().get(n, kernel->friction);
    const ContactParams contact = deriveContactParams(bench::benchContact(kernel->friction, kernel->law), 1.0);
    ParticleStore store = packing.store;
    const double gammadot = 0.0886;
    for (std::size_t k = 0; k < store.size(); ++k) store.vx[k] = gammadot * (store.z[k] - 0.5 * packing.box.lz);
    Simulation sim(std::move(store), packing.box, contact, stepFor(*kernel, contact));
    sim.setShearRate(gammadot);
    sim.run(std::max<std::size_t>(10, 400000 / n));  // past the start-up (fewer steps for large N)
    sim.setStageTiming(stages);
    // the steps in one thread team, as the drivers take them (no fork and join per step)
    sim.withThreadTeam([&] {
        for (auto _ : state) sim.step();
    });
    if (stages) setStageCounters(state, sim);
    else setCounters(state, sim, static_cast<double>(n));
    state.counters["threads"] = threads;
}

// The paper's cell: shear_cell defaults (L_x = 36, about 2000 grains), after a short run-in.
void cellBenchmark(benchmark::State& state, const ContactKernel* kernel, int threads) {
    omp_set_num_threads(threads);
    static const std::pair<GeneratedShearCell, RunProfile> prepared = [] {
        RunProfile profile = loadProfileFromString("[scene]\ntype = \"shear_cell\"\n", "bench");
        Random random(profile.numerics.seed);
        return std::pair{buildShearCell(profile, random), profile};
    }();
    const auto& [scene, profile] = prepared;
    ContactSettings settings = profile.contact;
    if (kernel->law == ContactLaw::Hertz) settings = bench::benchContact(kernel->friction, ContactLaw::Hertz);
    const ContactParams contact = deriveContactParams(settings, 1.0);
    if ((kernel->friction == Friction::Coulomb) != (contact.friction > 0)) {
        state.SkipWithError("friction axis does not match the cell");
        return;
    }
    GeneratedShearCell cell = scene;
    Simulation sim(std::move(cell.store), cell.box, contact, stepFor(*kernel, contact));
    sim.attachWalls(cell.walls);
    sim.setBodyForces(cell.bands);
    sim.run(20000);  // the walls close in on the grains
    sim.withThreadTeam([&] {
        for (auto _ : state) sim.step();
    });
    setCounters(state, sim, static_cast<double>(sim.store().size()));
    state.counters["threads"] = threads;
}

// A campaign point's step: the decisive campaign's (Y_b, Y_m) = (0.9, 0.9) seed-1 point after its
// 20 300 t0 (its point.toml in docs/results, its final state in bench/states: the campaign's compact
// copy drops a final.config once no point starts from it), continued as `dem2d run` continues it --
// the scene's hooks around each step (the yield controller acting), without the profile samples.
// The cell benchmark above starts before any shear; this is the state the campaigns pay for.
void campaignBenchmark(benchmark::State& state, const ContactKernel* kernel, int threads) {
    omp_set_num_threads(threads);
    const std::string source = DEM2D_SOURCE_DIR;
    const std::string point = source + "/docs/results/campaigns/decisive/Yb_Ym_s12/yield_bulk0.9_yield_band0.9_seed1/";
    const std::string savedState = source + "/bench/states/decisive_0.9_0.9_seed1.config";
    std::unique_ptr<Scene> scene;
    std::unique_ptr<Simulation> sim;
    try {
        // more than one thread: the parallel path at this size too (the profile's parallel_min_grains
        // keeps a 2000-grain run on one thread; one piece per stage there, so two threads gain nothing)
        std::vector<std::string> overrides = {"numerics.kernel=" + std::string(kernel->name)};
        if (threads > 1) overrides.push_back("numerics.parallel_min_grains=0");
        const RunProfile profile = loadProfile(point + "point.toml", overrides);
        scene = makeScene(profile);
        sim = scene->fromState(readStartingState(savedState));
    } catch (const std::exception& e) {
        state.SkipWithError(e.what());
        return;
    }
    scene->begin(*sim);
    // the scene's operations as a run's measurement has them (the transient over: step 0 ended it)
    static constexpr std::uint64_t c_transientOver = 0, c_noEnd = std::numeric_limits<std::uint64_t>::max();
    Operations ops;
    scene->addOperations(ops, *sim, RunPhases{&c_transientOver, &c_noEnd});
    auto step = [&] { ops.step(*sim); };
    for (int k = 0; k < 2000; ++k) step();  // past the first rebuilds of the read state
    sim->withThreadTeam([&] {
        for (auto _ : state) step();
    });
    setCounters(state, *sim, static_cast<double>(sim->store().size()));
    state.counters["threads"] = threads;
}

// The stages of the step (Simulation's stage timing, either path) for a scene-like simulation.
void setStageCounters(benchmark::State& state, const Simulation& sim) {
    const StageTimes& t = sim.stageTimes();
    const double particleSteps = static_cast<double>(t.steps) * static_cast<double>(sim.store().size());
    auto ns = [&](double seconds) { return seconds * 1e9 / particleSteps; };
    state.counters["ns_kick_drift"] = ns(t.kickDrift);
    state.counters["ns_rebuild"] = ns(t.rebuild);
    state.counters["ns_contacts"] = ns(t.contacts);
    state.counters["ns_walls_bodies"] = ns(t.wallsBodies);
    state.counters["ns_kick"] = ns(t.kick);
    state.counters["ns_guards"] = ns(t.guards);
    state.counters["ns_per_particle_step"] = ns(t.kickDrift + t.rebuild + t.contacts + t.wallsBodies + t.kick + t.guards);
    state.counters["bytes_per_grain"] = bytesPerGrain(sim);
}

// Scenes as the engine sees them: which stages each attaches.
enum class StageScene { PackingAtRest, LeesEdwardsFrictionless, LeesEdwards, ShearCell };

void stagesBenchmark(benchmark::State& state, StageScene scene) {
    omp_set_num_threads(1);
    std::unique_ptr<Simulation> sim;
    if (scene == StageScene::ShearCell) {
        RunProfile profile = loadProfileFromString("[scene]\ntype = \"shear_cell\"\n", "bench");
        Random random(profile.numerics.seed);
        GeneratedShearCell cell = buildShearCell(profile, random);
        const ContactParams contact = deriveContactParams(profile.contact, 1.0);
        StepSettings step = bench::benchStep(contact);
        step.backend = Backend::Simd;
        sim = std::make_unique<Simulation>(std::move(cell.store), cell.box, contact, step);
        sim->attachWalls(cell.walls);
        sim->setBodyForces(cell.bands);
        sim->run(20000);  // the walls close in on the grains
    } else {
        const Friction friction = scene == StageScene::LeesEdwardsFrictionless ? Friction::Off : Friction::Coulomb;
        const bench::Packing& packing = bench::packings().get(2000, friction);
        const ContactParams contact = deriveContactParams(bench::benchContact(friction), 1.0);
        ParticleStore store = packing.store;
        const double gammadot = scene == StageScene::PackingAtRest ? 0.0 : 0.0886;
        for (std::size_t k = 0; k < store.size(); ++k) store.vx[k] = gammadot * (store.z[k] - 0.5 * packing.box.lz);
        StepSettings step = bench::benchStep(contact);
        step.backend = Backend::Simd;
        sim = std::make_unique<Simulation>(std::move(store), packing.box, contact, step);
        if (gammadot > 0) sim->setShearRate(gammadot);
        sim->run(200);
    }
    sim->setStageTiming(true);
    for (auto _ : state) sim->step();
    setStageCounters(state, *sim);
}

// The fixed cost of a step on the parallel path: 16 grains far apart (no pair, nearly no work), the
// parallel path at every size (parallel_min_grains = 0), the steps in one thread team as the
// drivers take them; one thread takes the sequential path. The difference of the two is the
// per-step parallel overhead (issue 23: <= 10 us is the target).
void overheadBenchmark(benchmark::State& state, int threads) {
    omp_set_num_threads(threads);
    RunProfile profile = loadProfileFromString("", "bench");
    profile.scene.grains = 16;
    PeriodicBox box{40, 40, true};
    Random random(profile.numerics.seed);
    ParticleStore store = insertRandomGrains(profile.scene, box, random);
    const ContactParams contact = deriveContactParams(bench::benchContact(Friction::Coulomb), 1.0);
    StepSettings step = bench::benchStep(contact);
    step.backend = Backend::Simd;
    step.parallelMinGrains = 0;
    Simulation sim(std::move(store), box, contact, step);
    sim.run(100);
    sim.withThreadTeam([&] {
        for (auto _ : state) sim.step();
    });
    state.counters["threads"] = threads;
    state.counters["us_per_step"] =
        benchmark::Counter(static_cast<double>(state.iterations()) * 1e-6, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// The hand-off of one loop of the step's thread team (engine/thread_team.hpp): a loop of two
// empty pieces, one per member's share, the leader's loops back to back as a step's are. With
// spinning (the team's default) and with none (every member's wait a sleep, as under
// OMP_WAIT_POLICY=passive for the runtime's own waits). A step on the parallel path hands off 3
// loops (kick and drift, contacts, final kick), plus the rebuild's pieces on a rebuild.
void teamLoopBenchmark(benchmark::State& state, int threads, bool spin) {
    omp_set_num_threads(threads);
    ThreadTeam team(spin ? ThreadTeam::c_defaultSpin : std::chrono::nanoseconds(0));
    std::size_t ran = 0;
    auto piece = [&](std::size_t k) { benchmark::DoNotOptimize(k); };
    team.lead([&] {
        for (auto _ : state) {
            team.forEach(2, PieceBody(piece));
            ++ran;
        }
    });
    state.counters["threads"] = threads;
    state.counters["members_seen"] = team.membersSeen();
    benchmark::DoNotOptimize(ran);
}

void pairsBenchmark(benchmark::State& state, const ContactKernel* kernel, std::size_t n) {
    omp_set_num_threads(1);
    const bench::Packing& packing = bench::packings().get(n, kernel->friction);
    const ContactParams contact = deriveContactParams(bench::benchContact(kernel->friction, kernel->law), 1.0);
    Simulation sim(packing.store, packing.box, contact, stepFor(*kernel, contact));
    ParticleStore store = sim.store();
    PairList pairs = sim.neighborList().pairs();
    ForceDiagnostics diag;
    for (auto _ : state) {
        diag.clear();
        for (std::size_t c = 0; c < pairs.colours(); ++c)
            kernel->compute(contact, store, pairs, sim.box(), sim.dt(), {pairs.colourStart[c], pairs.colourStart[c + 1]},
                            diag);
        benchmark::DoNotOptimize(store.fx.data());
    }
    state.counters["pairs_per_s"] =
        benchmark::Counter(static_cast<double>(pairs.size()) * static_cast<double>(state.iterations()),
                           benchmark::Counter::kIsRate);
    state.counters["contacts_per_s"] = benchmark::Counter(
        static_cast<double>(diag.contacts) * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void rebuildBenchmark(benchmark::State& state, std::size_t n, int threads, bool springs) {
    const bench::Packing& packing = bench::packings().get(n, Friction::Coulomb);
    ParticleStore store = packing.store;
    NeighborList list(0.3);
    list.rebuild(store, packing.box);
    if (springs) {
        // a spring on every touching pair: the grains do not move, so each rebuild carries them all over
        PairList& pairs = list.pairs();
        for (std::size_t p = 0; p < pairs.size(); ++p) {
            const auto a = static_cast<std::size_t>(pairs.i[p]), b = static_cast<std::size_t>(pairs.j[p]);
            double dx = store.x[a] - store.x[b], dz = store.z[a] - store.z[b];
            packing.box.minimumImage(dx, dz);
            if (dx * dx + dz * dz < pairs.sumRadii[p] * pairs.sumRadii[p]) pairs.xi[p] = 1e-4;
        }
    }
    if (threads == 1) {
        for (auto _ : state) list.rebuild(store, packing.box);
    } else {
        // one team for all iterations; its pieces over the team's members, as in Simulation::stageRebuild
        ThreadTeam team;
        const ForEachPiece onTeam = [&team](std::size_t count, const std::function<void(std::size_t)>& body) {
            team.forEach(count, PieceBody(body));
        };
        omp_set_num_threads(threads);
        team.lead([&] {
            for (auto _ : state) list.rebuild(store, packing.box, onTeam);
        });
    }
    state.counters["ns_per_grain"] = benchmark::Counter(static_cast<double>(n) * static_cast<double>(state.iterations()) * 1e-9,
                                                        benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
    state.counters["threads"] = threads;
}

std::vector<std::size_t> parseList(int& argc, char** argv, const char* flag, std::vector<std::size_t> fallback) {
    const std::size_t length = std::strlen(flag);
    for (int i = 1; i < argc; ++i) {
        if (std::strncmp(argv[i], flag, length) != 0) continue;
        fallback.clear();
        std::stringstream list(argv[i] + length);
        std::string item;
        while (std::getline(list, item, ',')) fallback.push_back(std::stoul(item));
        for (int j = i; j + 1 < argc; ++j) argv[j] = argv[j + 1];
        --argc;
        break;
    }
    return fallback;
}

// Removes a flag of ours from argv (so that Google Benchmark does not see it); whether it was there.
// The CPU's model name (/proc/cpuinfo), so that a dashboard never mixes two machines silently.
std::string cpuModel() {
    std::ifstream in("/proc/cpuinfo");
    std::string line;
    while (std::getline(in, line))
        if (line.rfind("model name", 0) == 0) {
            const auto colon = line.find(':');
            if (colon != std::string::npos) return line.substr(line.find_first_not_of(' ', colon + 1));
        }
    return "unknown";
}

// Each benchmark also reports the fastest and slowest repetition (the noise a dashboard shows).
benchmark::internal::Benchmark* withSpread(benchmark::internal::Benchmark* b) {
    auto lowest = [](const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); };
    auto highest = [](const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); };
    return b->UseRealTime()->Unit(benchmark::kMicrosecond)->ComputeStatistics("min", lowest)->ComputeStatistics("max", highest);
}

bool takeFlag(int& argc, char** argv, std::string_view flag) {
    for (int a = 1; a < argc; ++a)
        if (argv[a] == flag) {
            for (int b = a; b + 1 < argc; ++b) argv[b] = argv[b + 1];
            --argc;
            return true;
        }
    return false;
}

}  // namespace

int main(int argc, char** argv) {
    // --sizes=2000,32000,... and --threads=1,2 choose the grid; --no-cell skips the shear cell;
    // --all-precisions benchmarks mixed and float at every size
    const std::vector<std::size_t> sizes = parseList(argc, argv, "--sizes=", {2000, 32000, 512000, 2048000});
    const std::vector<std::size_t> threads = parseList(argc, argv, "--threads=", {1, 2});
    const bool allPrecisions = takeFlag(argc, argv, "--all-precisions");
    const bool withCell = !takeFlag(argc, argv, "--no-cell");
    for (const auto& kernel : contactKernels()) {
        if (!runsHere(kernel)) continue;
        for (const std::size_t n : sizes) {
            // mixed and float only where their speed question is answered (they are not
            // faster, docs/history/performance.md): up to 32k grains, unless --all-precisions
            if (kernel.precision != Precision::Double && n > 32000 && !allPrecisions) continue;
            for (const std::size_t t : threads) {
                if (t > 1 && !kernel.colourParallel()) continue;  // the reference is sequential
                withSpread(benchmark::RegisterBenchmark(fmt::format("BM_step/{}/{}/threads:{}", kernel.name, n, t).c_str(),
                                             [k = &kernel, n, t](benchmark::State& s) {
                                                 stepBenchmark(s, k, n, static_cast<int>(t));
                                             }));
            }
            withSpread(benchmark::RegisterBenchmark(fmt::format("BM_pairs/{}/{}", kernel.name, n).c_str(),
                                                    [k = &kernel, n](benchmark::State& s) { pairsBenchmark(s, k, n); }));
        }
        // where a thread count's time goes, stage by stage (the stage table's timers, either path):
        // the headline kernel only
        if (kernel.friction == Friction::Coulomb && kernel.law == ContactLaw::Hooke && kernel.colourParallel() &&
            kernel.precision == Precision::Double)
            for (const std::size_t n : sizes)
                for (const std::size_t t : threads)
                    withSpread(benchmark::RegisterBenchmark(
                        fmt::format("BM_step_stages/{}/{}/threads:{}", kernel.name, n, t).c_str(),
                        [k = &kernel, n, t](benchmark::State& s) { stepBenchmark(s, k, n, static_cast<int>(t), true); }));
        if (kernel.friction == Friction::Coulomb && withCell)
            for (const std::size_t t : threads) {
                if (t > 1 && !kernel.colourParallel()) continue;
                withSpread(benchmark::RegisterBenchmark(fmt::format("BM_step_cell/{}/threads:{}", kernel.name, t).c_str(),
                                                        [k = &kernel, t](benchmark::State& s) {
                                                            cellBenchmark(s, k, static_cast<int>(t));
                                                        }));
                if (kernel.law == ContactLaw::Hooke && kernel.precision == Precision::Double)  // the state's profile is double
                    withSpread(benchmark::RegisterBenchmark(
                        fmt::format("BM_step_campaign/{}/threads:{}", kernel.name, t).c_str(),
                        [k = &kernel, t](benchmark::State& s) { campaignBenchmark(s, k, static_cast<int>(t)); }));
            }
    }
    for (const std::size_t t : threads)
        withSpread(benchmark::RegisterBenchmark(fmt::format("BM_step_overhead/threads:{}", t).c_str(),
                                                [t](benchmark::State& s) { overheadBenchmark(s, static_cast<int>(t)); }));
    for (const std::size_t t : threads)
        for (const bool spin : {true, false})
            if (t > 1)
                withSpread(benchmark::RegisterBenchmark(fmt::format("BM_team_loop/{}/threads:{}", spin ? "spin" : "sleep", t).c_str(),
                                                        [t, spin](benchmark::State& s) { teamLoopBenchmark(s, static_cast<int>(t), spin); }));
    for (const std::size_t n : sizes)
        for (const std::size_t t : threads) {
            // the one-thread name stays BM_rebuild/<N>: the dashboard's history is under it
            for (const bool springs : {false, true}) {
                const std::string base = springs ? fmt::format("BM_rebuild_live/{}", n) : fmt::format("BM_rebuild/{}", n);
                const std::string name = t == 1 ? base : fmt::format("{}/threads:{}", base, t);
                withSpread(benchmark::RegisterBenchmark(name.c_str(), [n, t, springs](benchmark::State& s) {
                    rebuildBenchmark(s, n, static_cast<int>(t), springs);
                }));
            }
        }

    for (const auto& [name, scene] : {std::pair{"packing_at_rest", StageScene::PackingAtRest},
                                      std::pair{"lees_edwards_frictionless", StageScene::LeesEdwardsFrictionless},
                                      std::pair{"lees_edwards", StageScene::LeesEdwards},
                                      std::pair{"shear_cell", StageScene::ShearCell}})
        withSpread(benchmark::RegisterBenchmark(fmt::format("BM_stages/{}", name).c_str(),
                                                [scene = scene](benchmark::State& s) { stagesBenchmark(s, scene); }));

    const auto available = xsimd::available_architectures();
    benchmark::AddCustomContext("dem2d_version", c_version);
    benchmark::AddCustomContext("git_hash", c_gitHash);
    benchmark::AddCustomContext("simd_architectures", fmt::format("avx2={} avx512f={}", available.avx2 != 0,
                                                                  available.avx512f != 0));
    benchmark::AddCustomContext("omp_max_threads", std::to_string(omp_get_max_threads()));
    // what makes two runs comparable: the machine and the build
    benchmark::AddCustomContext("cpu_model", cpuModel());
    benchmark::AddCustomContext("compiler", DEM2D_COMPILER);
    benchmark::AddCustomContext("compile_flags", DEM2D_COMPILE_FLAGS);
    benchmark::AddCustomContext("build_type", DEM2D_BUILD_TYPE);
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
