// Measuring the SIMD variants on a synthetic packing, and the per-process choice.
#include "kernel_choice.hpp"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <limits>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string_view>
#include <tuple>

#include "core/neighbor_list.hpp"
#include "core/random.hpp"

namespace dem2d {

namespace {

// A dense, slightly disordered square lattice: diameters in [0.8, 1.2] d at spacing 1 d, so that
// about half the lateral neighbours touch and the diagonal ones are listed, not touching. After
// the list is built the grains move by up to 0.1 d (within half the skin): the touching set is
// no longer the one the list was ordered by, as in a running simulation between rebuilds.
struct SyntheticPacking {
    ParticleStore store;
    PeriodicBox box{128.0, 64.0, true};
    NeighborList list{0.3};
    ContactParams params;
};

SyntheticPacking makePacking(ContactLaw contactLaw, Friction friction) {
    SyntheticPacking p;
    Random random(2024);
    for (int row = 0; row < 64; ++row)
        for (int column = 0; column < 128; ++column) {
            GrainState g;
            g.x = column + 0.5 + random.uniform(-0.02, 0.02);
            g.z = row + 0.5 + random.uniform(-0.02, 0.02);
            g.radius = 0.5 * random.uniform(0.8, 1.2);
            g.vx = random.uniform(-0.1, 0.1);
            g.vz = random.uniform(-0.1, 0.1);
            g.omega = random.uniform(-0.1, 0.1);
            p.store.add(g);
        }
    p.list.rebuild(p.store, p.box);
    for (std::size_t k = 0; k < p.store.size(); ++k) {
        p.store.x[k] += random.uniform(-0.1, 0.1);
        p.store.z[k] += random.uniform(-0.1, 0.1);
    }
    ContactSettings law;
    law.law = contactLaw;
    law.kn = 1e4;
    law.ktOverKn = 0.5;
    law.restitution = 0.9;
    law.friction = friction == Friction::Coulomb ? 0.4 : 0.0;
    p.params = deriveContactParams(law, 1.0);
    return p;
}

// One sweep of the kernel over every segment of the list, as the step runs it (ns).
double sweep(const ContactKernel& k, SyntheticPacking& p, const std::vector<double>& springs) {
    PairList& pairs = p.list.pairs();
    std::copy(springs.begin(), springs.end(), pairs.xi.begin());
    p.store.clearForces();
    ForceDiagnostics diag;
    const auto start = std::chrono::steady_clock::now();
    for (std::size_t s = 0; s + 1 < pairs.colourStart.size(); ++s)
        k.compute(p.params, p.store, pairs, p.box, 1e-4, {pairs.colourStart[s], pairs.colourStart[s + 1]}, diag);
    return std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

std::vector<KernelTiming> timeSimdKernels(ContactLaw law, Friction friction, Precision precision) {
    std::vector<KernelTiming> timings;
    for (const ContactKernel& k : contactKernels())
        if (k.backend == Backend::Simd && k.law == law && k.friction == friction && k.precision == precision &&
            runsHere(k))
            timings.push_back({&k, std::numeric_limits<double>::infinity()});
    if (timings.empty()) return timings;
    SyntheticPacking packing = makePacking(law, friction);
    const std::vector<double> springs(packing.list.pairs().xi.begin(), packing.list.pairs().xi.end());
    const double pairs = static_cast<double>(packing.list.pairs().size());
    for (int round = 0; round < 15; ++round)
        for (KernelTiming& t : timings) t.nsPerPair = std::min(t.nsPerPair, sweep(*t.kernel, packing, springs) / pairs);
    return timings;
}

const ContactKernel& fastestSimdKernel(ContactLaw law, Friction friction, Precision precision) {
    static std::mutex mutex;
    static std::map<std::tuple<ContactLaw, Friction, Precision>, const ContactKernel*> chosen;
    const std::lock_guard<std::mutex> lock(mutex);
    const ContactKernel*& choice = chosen[{law, friction, precision}];
    if (!choice) {
        const char* timing = std::getenv("DEM2D_KERNEL_TIMING");
        if (timing && std::string_view(timing) == "off") {
            for (const ContactKernel& k : contactKernels())
                if (!choice && k.backend == Backend::Simd && k.law == law && k.friction == friction &&
                    k.precision == precision && runsHere(k))
                    choice = &k;
            if (!choice)
                throw std::invalid_argument("no SIMD kernel runs on this CPU (needs AVX2 or AVX-512): use kernel = \"reference\"");
            return *choice;
        }
        const std::vector<KernelTiming> timings = timeSimdKernels(law, friction, precision);
        if (timings.empty())
            throw std::invalid_argument("no SIMD kernel runs on this CPU (needs AVX2 or AVX-512): use kernel = \"reference\"");
        choice = std::min_element(timings.begin(), timings.end(), [](const KernelTiming& a, const KernelTiming& b) {
                     return a.nsPerPair < b.nsPerPair;
                 })->kernel;
    }
    return *choice;
}

}  // namespace dem2d
