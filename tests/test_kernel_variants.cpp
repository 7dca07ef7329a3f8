// Every fast kernel against the scalar reference on the same states: dense frictional packings
// (sticking and sliding contacts), walls, Lees-Edwards images, lane tails, an exact-zero overlap.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>
#include <string>

#include "core/pair_colouring.hpp"
#include "kernels/contact_law.hpp"
#include "kernels/kernel_table.hpp"
#include "scenes/packing_preparation.hpp"
#include "scene_fixtures.hpp"
#include "profile/profile_loader.hpp"
#include "run_fixtures.hpp"
#include "scenes/shear_cell_scene.hpp"
#include "test_profiles.hpp"

using namespace dem2d;

namespace {

struct Fixture {
    std::string name;
    ParticleStore store;
    PeriodicBox box;
    NeighborList list{0.3};
    ContactSettings settings;  // what params were derived from
    ContactParams params;
    double dt = 0;
};

// The same state under the Hertz law (the springs as they are, the time step Hertz's t_c / 50).
Fixture asHertz(Fixture f) {
    f.name += ", Hertz";
    f.settings.law = ContactLaw::Hertz;
    f.params = deriveContactParams(f.settings, 1.0);
    f.dt = timeStep(f.params, 50);
    return f;
}

// A compressed frictional (or frictionless) packing, then agitated: stick and slip.
Fixture densePacking(double friction) {
    Fixture f;
    f.name = friction > 0 ? "dense frictional packing" : "dense frictionless packing";
    f.settings = test::paperContact(0.9, friction);
    f.params = deriveContactParams(f.settings, 1.0);
    const PeriodicBox box{14, 14, true};
    Simulation sim(test::randomGas(101, box, 9, 2.0), box, f.params, test::stepSettings(f.params, 50));
    PreparationSettings squeeze{0.2, 0.02, 1e-9, 40.0};
    compressToPressure(sim, 1.0, squeeze);
    // dense: a contact network spans the box (a frictionless packing at P = 1 has ~2 contacts per grain)
    REQUIRE(sim.forces().contacts >= sim.store().size());
    f.store = sim.store();
    f.box = sim.box();
    f.list = sim.neighborList();
    f.dt = sim.dt();
    return f;
}

// The small shear cell after a short run: contacts with wall grains (infinite mass).
Fixture shearCell() {
    Fixture f;
    f.name = "shear cell with walls";
    RunProfile profile = dem2d::loadProfileFromString("[scene]\ntype = \"shear_cell\"\n[shear_cell]\nlx = 12.0\n"
                                                      "layer_thickness = 3.0\nh_b = 4.0\n", "fixture");
    Random random(4);
    GeneratedShearCell cell = buildShearCell(profile, random);
    f.settings = profile.contact;
    f.params = deriveContactParams(f.settings, 1.0);
    Simulation sim(std::move(cell.store), cell.box, f.params, test::stepSettings(f.params, 50));
    sim.attachWalls(cell.walls);
    sim.run(45000);  // 20 t0: the walls close in on the grains
    REQUIRE(3 * sim.forces().contacts >= cell.freeGrains);  // a sheared cell: ~0.5-1 contact per grain
    f.store = sim.store();
    f.box = sim.box();
    f.list = sim.neighborList();
    f.dt = sim.dt();
    return f;
}

// A sheared Lees-Edwards box: pairs across the moving images.
Fixture leesEdwards() {
    Fixture f = densePacking(0.4);
    f.name = "Lees-Edwards images";
    f.box.shearVelocity = 0.8;
    f.box.shearOffset = 3.3;
    for (std::size_t k = 0; k < f.store.size(); ++k) f.store.vx[k] += 0.05 * (f.store.z[k] - 0.5 * f.box.lz);
    f.list.rebuild(f.store, f.box);
    return f;
}

// 7 grains (not a multiple of any lane count), one pair touching at exactly zero overlap.
Fixture smallCluster() {
    Fixture f;
    f.name = "7 grains, a zero-overlap pair";
    f.settings = test::paperContact(0.9, 0.4);
    f.params = deriveContactParams(f.settings, 1.0);
    f.box = PeriodicBox{20, 20, true};
    Random random(12);
    for (int k = 0; k < 7; ++k) {
        GrainState g;
        g.x = 5 + 0.9 * k;
        g.z = 5 + 0.3 * (k % 2);
        g.vx = random.uniform(-1, 1);
        g.vz = random.uniform(-1, 1);
        g.omega = random.uniform(-3, 3);
        f.store.add(g);
    }
    GrainState a, b;  // centres exactly one diameter apart
    a.x = 12;
    a.z = 12;
    b.x = 13;
    b.z = 12;
    f.store.add(a);
    f.store.add(b);
    f.list.rebuild(f.store, f.box);
    f.dt = timeStep(f.params, 50);
    return f;
}

// Runs a kernel over every colour of the list in chunks of chunkSize pairs.
void runKernel(const ContactKernel& k, Fixture& f, std::size_t chunkSize, ForceDiagnostics& diag) {
    f.store.clearForces();
    PairList& pairs = f.list.pairs();
    if (!k.colourParallel()) {
        k.compute(f.params, f.store, pairs, f.box, f.dt, {0, pairs.size()}, diag);
        return;
    }
    for (std::size_t c = 0; c < pairs.colours(); ++c)
        for (std::size_t a = pairs.colourStart[c]; a < pairs.colourStart[c + 1]; a += chunkSize)
            k.compute(f.params, f.store, pairs, f.box, f.dt, {a, std::min(pairs.colourStart[c + 1], a + chunkSize)}, diag);
}

// The largest contact force (normal and tangential) of the fixture's pairs: the scale of rounding
// errors. A grain's net force is not: near equilibrium it is a small residue of its contact forces.
double largestContactForce(const Fixture& f) {
    double largest = 1e-300;
    const PairList& pairs = f.list.pairs();
    for (std::size_t p = 0; p < pairs.size(); ++p) {
        double xi = pairs.xi[p];
        const auto pair = gatherPair(f.store, f.box, static_cast<std::uint32_t>(pairs.i[p]), static_cast<std::uint32_t>(pairs.j[p]));
        const bool coulomb = f.params.friction > 0;
        const PairForce<double> c =
            f.params.law == ContactLaw::Hertz
                ? (coulomb ? pairContact<ContactLaw::Hertz, Friction::Coulomb>(f.params, pair, xi, 0.0)
                           : pairContact<ContactLaw::Hertz, Friction::Off>(f.params, pair, xi, 0.0))
                : (coulomb ? pairContact<ContactLaw::Hooke, Friction::Coulomb>(f.params, pair, xi, 0.0)
                           : pairContact<ContactLaw::Hooke, Friction::Off>(f.params, pair, xi, 0.0));
        largest = std::max(largest, std::hypot(c.fx, c.fz));
    }
    return largest;
}

// The worst force or torque difference of a kernel from the reference over all grains, relative
// to the largest contact force (torques over the largest contact force times a radius, 0.6 d).
double worstRelativeDifference(const Fixture& got, const Fixture& expected) {
    const double scale = largestContactForce(expected);
    double worst = 0;
    for (std::size_t g = 0; g < got.store.size(); ++g)
        worst = std::max({worst, std::abs(got.store.fx[g] - expected.store.fx[g]) / scale,
                          std::abs(got.store.fz[g] - expected.store.fz[g]) / scale,
                          std::abs(got.store.torqueOf(g) - expected.store.torqueOf(g)) / (0.6 * scale)});
    return worst;
}

void compareWithReference(Fixture base) {
    const Friction friction = base.params.friction > 0 ? Friction::Coulomb : Friction::Off;
    const ContactKernel& reference = selectKernel(Backend::Reference, friction, Precision::Double, base.params.law);
    REQUIRE(reference.law == base.params.law);
    Fixture expected = base;
    ForceDiagnostics expectedDiag;
    runKernel(reference, expected, 0, expectedDiag);
    int variants = 0;
    for (const ContactKernel& k : contactKernels()) {
        if (k.backend != Backend::Simd || k.law != base.params.law || k.friction != friction ||
            k.precision != Precision::Double || !runsHere(k))
            continue;
        for (std::size_t chunk : {std::size_t{3}, std::size_t{2048}}) {  // lane tails, and whole colours
            Fixture got = base;
            ForceDiagnostics diag;
            runKernel(k, got, chunk, diag);
            // Double precision without FMA contraction: the lanes compute what the scalar code
            // computes, operation for operation, so forces, torques and springs must be the same
            // bits. Every spring is compared, including those the reference reset to 0.
            const double worst = worstRelativeDifference(got, expected);
            std::size_t forceDiffer = 0, springDiffer = 0;
            for (std::size_t g = 0; g < got.store.size(); ++g)
                forceDiffer += !(got.store.fx[g] == expected.store.fx[g] && got.store.fz[g] == expected.store.fz[g] &&
                                 got.store.torqueOf(g) == expected.store.torqueOf(g));
            for (std::size_t p = 0; p < got.list.pairs().size(); ++p)
                springDiffer += !(got.list.pairs().xi[p] == expected.list.pairs().xi[p]);
            CAPTURE(base.name);
            CAPTURE(k.name);
            CAPTURE(chunk);
            CAPTURE(worst);
            CHECK(forceDiffer == 0);
            CHECK(springDiffer == 0);
            CHECK(diag.contacts == expectedDiag.contacts);
            CHECK(diag.maxOverlapFraction == expectedDiag.maxOverlapFraction);
            // the virial is summed per lane, then across lanes: another order of the same terms,
            // so equal to a few roundings of the sum of magnitudes (1e-13 relative to the largest)
            const double scale = std::max({std::abs(expectedDiag.virialXX), std::abs(expectedDiag.virialZZ), 1e-300});
            for (const auto& [a, b] : {std::pair{diag.virialXX, expectedDiag.virialXX}, {diag.virialZZ, expectedDiag.virialZZ},
                                        {diag.virialXZ, expectedDiag.virialXZ}, {diag.virialZX, expectedDiag.virialZX}})
                CHECK(std::abs(a - b) <= 1e-13 * scale);
            MESSAGE(base.name << ", " << k.name << ", chunk " << chunk << ": bitwise equal forces and springs");
            ++variants;
        }
    }
    CHECK(variants >= 2);  // at least AVX2 runs on any machine this project supports
}

// Mixed and float variants against the reference, within bounds derived from float rounding
// (eps_f = 2^-24 relative per operation):
//  - mixed: the geometry is double, so only the force arithmetic rounds: a few tens of eps_f
//    of the largest contact force; bound 100 eps_f. The contact set is the double one, exactly.
//  - float: positions are rounded to float first, an error up to eps_f |x| per coordinate,
//    so the separation can be off by 2 eps_f max|x| and a normal force by dF/d(delta) times that
//    (k_n for Hooke; for Hertz at the largest overlap); bound 4 dF/d(delta) eps_f max|x| of the
//    largest contact force (and 100 eps_f, whichever is larger).
//    Contacts this close to touching may open or close: at most 1 % of them.
void compareReducedPrecision(Fixture base) {
    const Friction friction = base.params.friction > 0 ? Friction::Coulomb : Friction::Off;
    Fixture expected = base;
    ForceDiagnostics expectedDiag;
    runKernel(selectKernel(Backend::Reference, friction, Precision::Double, base.params.law), expected, 0, expectedDiag);
    const double epsF = std::ldexp(1.0, -24);
    double maxAbsPosition = 0;
    const double largestForce = largestContactForce(base);
    for (std::size_t g = 0; g < base.store.size(); ++g) {
        maxAbsPosition = std::max({maxAbsPosition, std::abs(base.store.x[g]), std::abs(base.store.z[g])});
    }
    // dF_n / d(delta) at the largest overlap: k_n for Hooke, 1.5 k_n sqrt(R_eff delta) for Hertz
    // (R_eff <= 0.3 d for diameters up to 1.2 d, delta <= the largest overlap fraction times 1.2 d)
    const double largestOverlap = expectedDiag.maxOverlapFraction * 1.2;
    const double stiffness = base.params.law == ContactLaw::Hertz ? 1.5 * base.params.kn * std::sqrt(0.3 * largestOverlap)
                                                                  : base.params.kn;
    int variants = 0;
    for (const ContactKernel& k : contactKernels()) {
        if (k.backend != Backend::Simd || k.law != base.params.law || k.friction != friction ||
            k.precision == Precision::Double || !runsHere(k))
            continue;
        // 11 pairs: whole batches and a (double) tail for 4 and 8 lanes; 2048: whole colours
        for (std::size_t chunk : {std::size_t{11}, std::size_t{2048}}) {
            Fixture got = base;
            ForceDiagnostics diag;
            runKernel(k, got, chunk, diag);
            const double worst = worstRelativeDifference(got, expected);
            const double bound = k.precision == Precision::Mixed
                                     ? 100 * epsF
                                     : std::max(100 * epsF, 4 * stiffness * epsF * maxAbsPosition / largestForce);
            CAPTURE(base.name);
            CAPTURE(k.name);
            CAPTURE(chunk);
            CAPTURE(bound);
            CHECK(worst <= bound);
            // the arithmetic really is reduced (a double kernel would give 0); a range with fewer
            // contacts than lanes runs the double tail only, so this holds for whole colours
            if (chunk > 11) CHECK(worst > 0);
            if (k.precision == Precision::Mixed) CHECK(diag.contacts == expectedDiag.contacts);
            else
                CHECK(std::abs(static_cast<double>(diag.contacts) - static_cast<double>(expectedDiag.contacts)) <=
                      0.01 * static_cast<double>(expectedDiag.contacts) + 1);
            MESSAGE(base.name << ", " << k.name << ", chunk " << chunk << ": worst relative difference " << worst
                              << " (bound " << bound << "), " << diag.contacts << " contacts");
            ++variants;
        }
    }
    CHECK(variants >= 4);  // mixed and float, AVX2 at least, two chunkings
}

}  // namespace

TEST_SUITE("variant") {
    TEST_CASE("mixed and float kernels stay within their rounding bounds on a dense frictional packing") {
        compareReducedPrecision(densePacking(0.4));
    }
    TEST_CASE("mixed and float kernels stay within their rounding bounds on a dense frictionless packing") {
        compareReducedPrecision(densePacking(0.0));
    }
    TEST_CASE("mixed and float kernels stay within their rounding bounds with walls") {
        compareReducedPrecision(shearCell());
    }
    TEST_CASE("mixed and float kernels stay within their rounding bounds across Lees-Edwards images") {
        compareReducedPrecision(leesEdwards());
    }

    TEST_CASE("SIMD kernels equal the reference on a dense frictional packing") { compareWithReference(densePacking(0.4)); }
    TEST_CASE("SIMD kernels equal the reference on a dense frictionless packing") { compareWithReference(densePacking(0.0)); }
    TEST_CASE("SIMD kernels equal the reference with walls") { compareWithReference(shearCell()); }
    TEST_CASE("SIMD kernels equal the reference across Lees-Edwards images") { compareWithReference(leesEdwards()); }
    TEST_CASE("SIMD kernels equal the reference on lane tails and a zero overlap") {
        compareWithReference(smallCluster());
    }

    // the Hertz law (issue 27): the same states, every SIMD variant bitwise or within its bounds
    TEST_CASE("Hertz SIMD kernels equal the Hertz reference on a dense frictional packing") {
        compareWithReference(asHertz(densePacking(0.4)));
    }
    TEST_CASE("Hertz SIMD kernels equal the Hertz reference on a dense frictionless packing") {
        compareWithReference(asHertz(densePacking(0.0)));
    }
    TEST_CASE("Hertz SIMD kernels equal the Hertz reference with walls") { compareWithReference(asHertz(shearCell())); }
    TEST_CASE("Hertz SIMD kernels equal the Hertz reference across Lees-Edwards images") {
        compareWithReference(asHertz(leesEdwards()));
    }
    TEST_CASE("Hertz SIMD kernels equal the Hertz reference on lane tails and a zero overlap") {
        compareWithReference(asHertz(smallCluster()));
    }
    TEST_CASE("mixed and float Hertz kernels stay within their rounding bounds on a dense frictional packing") {
        compareReducedPrecision(asHertz(densePacking(0.4)));
    }
    TEST_CASE("mixed and float Hertz kernels stay within their rounding bounds with walls") {
        compareReducedPrecision(asHertz(shearCell()));
    }

    TEST_CASE("the pair colouring never puts a grain twice in one colour and keeps every pair") {
        Fixture f = densePacking(0.4);
        const PairList& pairs = f.list.pairs();
        REQUIRE(pairs.colours() > 1);
        CHECK(pairs.colourStart.back() == pairs.size());
        for (std::size_t c = 0; c < pairs.colours(); ++c) {
            std::vector<char> seen(f.store.size(), 0);
            for (std::size_t p = pairs.colourStart[c]; p < pairs.colourStart[c + 1]; ++p) {
                CHECK(seen[static_cast<std::size_t>(pairs.i[p])]++ == 0);
                CHECK(seen[static_cast<std::size_t>(pairs.j[p])]++ == 0);
            }
        }
        // blocks of one phase share no grain (they run on different threads)
        const PeriodicBox bigBox{110, 110, true};
        ParticleStore many = test::randomGas(5000, bigBox, 5);
        NeighborList wide(1.5);  // a wide skin: many pairs, several blocks
        wide.rebuild(many, bigBox);
        const PairList& big = wide.pairs();
        REQUIRE(big.blocks() > 3);
        CHECK(big.phases() >= 2);
        CHECK(big.colourStart.back() == big.size());
        for (std::size_t k = 0; k < big.phases(); ++k) {
            std::vector<int> owner(many.size(), -1);
            for (std::size_t b = big.phaseBlockStart[k]; b < big.phaseBlockStart[k + 1]; ++b)
                for (std::size_t p = big.colourStart[big.blockSegmentStart[b]]; p < big.colourStart[big.blockSegmentStart[b + 1]]; ++p)
                    for (const auto g : {big.i[p], big.j[p]}) {
                        const auto gi = static_cast<std::size_t>(g);
                        CHECK((owner[gi] == -1 || owner[gi] == static_cast<int>(b)));
                        owner[gi] = static_cast<int>(b);
                    }
        }
        // deterministic: two builds from the same state give the same list and colours
        NeighborList first(0.3), second(0.3);
        ParticleStore a = f.store, b = f.store;
        first.rebuild(a, f.box);
        second.rebuild(b, f.box);
        CHECK(first.pairs().i == second.pairs().i);
        CHECK(first.pairs().j == second.pairs().j);
        CHECK(first.pairs().colourStart == second.pairs().colourStart);
    }

    TEST_CASE("the pair colouring in pieces equals a plain greedy colouring however the pieces run") {
        // the list of a wide-skin gas (many blocks, several phases) as input; xi marks each pair
        const PeriodicBox box{110, 110, true};
        ParticleStore gas = test::randomGas(5000, box, 5);
        NeighborList wide(3.0);
        wide.rebuild(gas, box);
        PairList input;
        input.i = wide.pairs().i;
        input.j = wide.pairs().j;
        for (std::size_t p = 0; p < input.size(); ++p) input.xi.push_back(static_cast<double>(p));
        const std::size_t n = input.size(), blocks = (n + c_blockPairs - 1) / c_blockPairs;
        REQUIRE(blocks > 8);  // more blocks than the colouring's pieces

        // expected: each pair the lowest colour free at its grains within its block, each block the
        // lowest phase free at its grains among earlier blocks, order (phase, block, colour, list)
        std::vector<int> colour(n), phase(blocks);
        std::vector<std::uint64_t> phasesOf(gas.size(), 0);
        for (std::size_t b = 0; b < blocks; ++b) {
            std::vector<std::uint64_t> coloursOf(gas.size(), 0);
            std::uint64_t conflicting = 0;
            for (std::size_t p = b * c_blockPairs; p < std::min(n, (b + 1) * c_blockPairs); ++p) {
                const auto i = static_cast<std::size_t>(input.i[p]), j = static_cast<std::size_t>(input.j[p]);
                int c = 0;
                while ((coloursOf[i] | coloursOf[j]) >> c & 1) ++c;
                colour[p] = c;
                coloursOf[i] |= std::uint64_t{1} << c;
                coloursOf[j] |= std::uint64_t{1} << c;
                conflicting |= phasesOf[i] | phasesOf[j];
            }
            int k = 0;
            while (conflicting >> k & 1) ++k;
            phase[b] = k;
            for (std::size_t p = b * c_blockPairs; p < std::min(n, (b + 1) * c_blockPairs); ++p)
                for (const auto g : {input.i[p], input.j[p]}) phasesOf[static_cast<std::size_t>(g)] |= std::uint64_t{1} << k;
        }
        std::vector<std::size_t> expected(n);
        std::iota(expected.begin(), expected.end(), std::size_t{0});
        std::stable_sort(expected.begin(), expected.end(), [&](std::size_t a, std::size_t b) {
            const std::size_t blockA = a / c_blockPairs, blockB = b / c_blockPairs;
            if (phase[blockA] != phase[blockB]) return phase[blockA] < phase[blockB];
            if (blockA != blockB) return blockA < blockB;
            return colour[a] < colour[b];
        });
        CHECK(*std::max_element(phase.begin(), phase.end()) >= 1);

        PairList inOrderList = input, backwardsList = input;
        colourPairs(inOrderList, gas.size());
        colourPairs(backwardsList, gas.size(), test::backwards);
        std::size_t misplaced = 0, segmentsBroken = 0;
        for (std::size_t q = 0; q < n; ++q) misplaced += inOrderList.xi[q] != static_cast<double>(expected[q]);
        for (std::size_t s = 0; s < inOrderList.colours(); ++s)  // a segment is one block's one colour
            for (std::size_t q = inOrderList.colourStart[s]; q < inOrderList.colourStart[s + 1]; ++q) {
                const auto first = static_cast<std::size_t>(inOrderList.xi[inOrderList.colourStart[s]]);
                const auto here = static_cast<std::size_t>(inOrderList.xi[q]);
                segmentsBroken += colour[here] != colour[first] || here / c_blockPairs != first / c_blockPairs;
            }
        CHECK(misplaced == 0);
        CHECK(segmentsBroken == 0);
        CHECK(inOrderList.blocks() == blocks);
        CHECK(inOrderList.phases() == static_cast<std::size_t>(*std::max_element(phase.begin(), phase.end()) + 1));
        for (const PairList* list : {&backwardsList}) {
            CHECK(list->i == inOrderList.i);
            CHECK(list->j == inOrderList.j);
            CHECK(list->xi == inOrderList.xi);
            CHECK(list->colourStart == inOrderList.colourStart);
            CHECK(list->blockSegmentStart == inOrderList.blockSegmentStart);
            CHECK(list->phaseBlockStart == inOrderList.phaseBlockStart);
        }
    }
}

TEST_SUITE("variant") {
    TEST_CASE("a shear-cell run with the SIMD kernel reproduces the reference run and its profiles") {
        // The SIMD forces equal the reference bit for bit and the cell's controllers use
        // only wall forces, so the whole trajectory and the averaged profiles must agree
        // exactly (a stronger check than agreement within error bars).
        REQUIRE(test::runText("variant-reference", test::profiles::variantShearCell, {"numerics.kernel=reference"}) == 0);
        REQUIRE(test::runText("variant-simd", test::profiles::variantShearCell, {"numerics.kernel=simd"}) == 0);
        for (const char* file : {"final.config", "profiles.csv"}) {
            CAPTURE(file);
            const std::string reference = test::readText(test::scratchDir("variant-reference") / "run" / file);
            CHECK(reference.size() > 1000);
            CHECK(test::readText(test::scratchDir("variant-simd") / "run" / file) == reference);
        }
    }
}

TEST_SUITE("unit") {
    TEST_CASE("the law's minimum image is PeriodicBox's -- bit for bit") {
        // the kernels keep their own copy (per instruction set, contact_law.hpp): it must not drift
        Random random(5);
        for (const bool periodicZ : {false, true}) {
            PeriodicBox box{13.7, 9.1, periodicZ};
            box.shearOffset = periodicZ ? 4.3 : 0.0;
            for (int k = 0; k < 100000; ++k) {
                double dx = random.uniform(-30, 30), dz = random.uniform(-20, 20);
                double ex = dx, ez = dz;
                const int a = box.minimumImage(dx, dz);
                const int b = minimumImage(box, ex, ez);
                REQUIRE(a == b);
                REQUIRE(dx == ex);
                REQUIRE(dz == ez);
            }
        }
    }
}
