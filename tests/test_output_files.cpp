// Output formats parse back: VTK PolyData, extended XYZ, LAMMPS data (exact round trip); and the
// slab profiles' exact disk areas.
#include <doctest/doctest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <regex>
#include <sstream>

#include "analysis/slab_profiles.hpp"
#include "io/lammps_data_file.hpp"
#include "scene_fixtures.hpp"
#include "io/snapshot_files.hpp"
#include "kernels/contact_law.hpp"
#include "run/profile_sampling.hpp"

using namespace dem2d;

namespace {

ParticleStore sampleStore() {
    const PeriodicBox box{12.5, 9.25, true};
    ParticleStore store = test::randomGas(23, box, 17);
    store.invMass[4] = 0;  // a wall grain
    store.invInertia[4] = 0;
    store.kind[4] = GrainKind::Wall;
    for (std::size_t k = 0; k < store.size(); ++k) {
        store.fx[k] = 0.1 * static_cast<double>(k);
        store.fz[k] = -1.0 / 3.0;
        store.torque[k] = 1e-7 * static_cast<double>(k);
    }
    return store;
}

// Numbers of the DataArray called name in a .vtp text.
std::vector<double> vtpArray(const std::string& text, const std::string& name) {
    const auto start = text.find("Name=\"" + name + "\"");
    REQUIRE(start != std::string::npos);
    const auto open = text.find('>', start) + 1;
    const auto close = text.find("</DataArray>", open);
    std::istringstream values(text.substr(open, close - open));
    std::vector<double> out;
    for (double v; values >> v;) out.push_back(v);
    return out;
}

}  // namespace

TEST_SUITE("unit") {
    TEST_CASE("VTK PolyData snapshots parse back with every grain and field") {
        const ParticleStore s = sampleStore();
        const std::string vtp = formatVtp(s, 2.5);
        CHECK(vtp.find("<VTKFile type=\"PolyData\"") != std::string::npos);
        CHECK(vtp.find("NumberOfPoints=\"23\"") != std::string::npos);
        const auto points = vtpArray(vtp, "Points");
        const auto velocity = vtpArray(vtp, "velocity");
        const auto radius = vtpArray(vtp, "radius");
        const auto torque = vtpArray(vtp, "torque");
        REQUIRE(points.size() == 3 * s.size());
        REQUIRE(velocity.size() == 3 * s.size());
        for (std::size_t k = 0; k < s.size(); ++k) {
            CHECK(points[3 * k] == s.x[k]);
            CHECK(points[3 * k + 1] == s.z[k]);
            CHECK(velocity[3 * k] == s.vx[k]);
            CHECK(radius[k] == s.radius[k]);
            CHECK(torque[k] == s.torque[k]);
        }
        CHECK(vtpArray(vtp, "offsets").back() == 23);
    }

    TEST_CASE("extended XYZ snapshots parse back: count -- lattice -- properties -- values") {
        const ParticleStore s = sampleStore();
        const PeriodicBox box{12.5, 9.25, true};
        std::istringstream in(formatExtendedXyz(s, box, 1.0));
        std::size_t n = 0;
        in >> n;
        CHECK(n == s.size());
        std::string header;
        std::getline(in, header);
        std::getline(in, header);
        CHECK(std::regex_search(header, std::regex("Lattice=\"12.5 0 0 0 9.25 0 0 0 1\"")));
        CHECK(header.find("Properties=id:I:1:species:S:1:kind:S:1:radius:R:1:pos:R:3:velo:R:3:omega:R:1:force:R:3:"
                          "torque:R:1") != std::string::npos);
        for (std::size_t k = 0; k < n; ++k) {
            std::uint32_t id = 0;
            std::string species, kind;
            double r, x, y, z, vx, vy, vz, w, fx, fy, fz, t;
            const bool parsed =
                static_cast<bool>(in >> id >> species >> kind >> r >> x >> y >> z >> vx >> vy >> vz >> w >> fx >> fy >> fz >> t);
            REQUIRE(parsed);
            CHECK(id == s.id[k]);
            CHECK(species == (s.kind[k] == GrainKind::Wall ? "He" : "H"));  // element symbols, as ASE requires
            CHECK(kind == (s.kind[k] == GrainKind::Wall ? "wall" : "grain"));
            CHECK(x == s.x[k]);
            CHECK(y == s.z[k]);
            CHECK(vy == s.vz[k]);
            CHECK(w == s.omega[k]);
            CHECK(fy == s.fz[k]);
        }
    }

    TEST_CASE("LAMMPS data files round-trip exactly") {
        const ParticleStore s = sampleStore();
        const PeriodicBox box{12.5, 9.25, true};
        const std::string text = formatLammpsData(s, box);
        CHECK(text.find("Atoms # sphere") != std::string::npos);
        const Configuration back = parseLammpsData(text, "mem.data");
        REQUIRE(back.store.size() == s.size());
        CHECK(back.box.lx == box.lx);
        CHECK(back.box.lz == box.lz);
        for (std::uint32_t id = 0; id < s.size(); ++id) {
            const GrainState a = s.grain(s.indexOfId(id)), b = back.store.grain(back.store.indexOfId(id));
            CHECK(b.x == a.x);
            CHECK(b.z == a.z);
            CHECK(b.vx == a.vx);
            CHECK(b.vz == a.vz);
            CHECK(b.omega == a.omega);
            CHECK(b.radius == a.radius);
            CHECK(b.kind == a.kind);
            // mass travels as the density LAMMPS turns back into it, m / (4/3 pi r^3): one rounding each way
            CHECK(b.mass == doctest::Approx(a.mass).epsilon(4e-16));
        }
        // written again, positions and velocities are the same text (only densities may move by an ulp)
        const std::string again = formatLammpsData(back.store, back.box);
        CHECK(again.substr(again.find("Velocities")) == text.substr(text.find("Velocities")));
        CHECK_THROWS_WITH_AS(parseLammpsData("title\n\n3 atoms\n0 5 xlo xhi\n0 5 ylo yhi\n\nAtoms\n\n1 1 1.0 1.27 1 1 0\n",
                                             "bad.data"),
                             doctest::Contains("header declares 3 atoms, found 1"), std::runtime_error);
    }

    TEST_CASE("damaged LAMMPS data files are refused with the line and the reason") {
        const std::string head = "title\n\n1 atoms\n0 5 xlo xhi\n0 5 ylo yhi\n\nAtoms # sphere\n\n";
        auto refusal = [](const std::string& text) {
            try {
                parseLammpsData(text, "bad.data");
            } catch (const std::runtime_error& e) {
                return std::string(e.what());
            }
            return std::string();
        };
        CHECK(refusal(head + "1 1 1.0 1.27 1 1 0\n").empty());  // the good file
        CHECK(refusal(head + "1 1 -1.0 1.27 1 1 0\n").find("bad.data:9: diameter must be positive and finite") != std::string::npos);
        // inf and nan are not numbers to the reader's stream: refused as malformed
        CHECK(refusal(head + "1 1 inf 1.27 1 1 0\n").find("bad.data:9: expected 'id type diameter density x y z'") != std::string::npos);
        CHECK(refusal(head + "1 1 1.0 1.27 nan 1 0\n").find("bad.data:9: expected 'id type diameter density x y z'") != std::string::npos);
        CHECK(refusal(head + "1 1 1.0 0 1 1 0\n").find("bad.data:9: density must be positive, positions finite") != std::string::npos);
        CHECK(refusal(head + "1 1 1.0\n").find("bad.data:9: expected 'id type diameter density x y z'") != std::string::npos);
        CHECK(refusal(head + "1 1 1.0 1.27 1 1 0\n\nVelocities\n\n1 nan 0 0 0 0 0\n").find("bad.data:13: expected") != std::string::npos);
        CHECK(refusal("title\n\n1 atoms\n5 0 xlo xhi\n0 5 ylo yhi\n\nAtoms # sphere\n\n1 1 1.0 1.27 1 1 0\n").find("xhi must exceed xlo") != std::string::npos);
        CHECK(refusal("title\n\n1 atoms\n0 5 xlo xhi\n0 5 ylo yhi\n\nAtoms # atomic\n").find("bad.data:7: Atoms section of style 'atomic'") != std::string::npos);
        CHECK(refusal("title\n\n1 atoms\n0 5 xlo xhi\n0 5 ylo yhi\n\nBonds\n").find("bad.data:7: unsupported section 'Bonds'") != std::string::npos);
    }

    TEST_CASE("a Lees-Edwards image offset is written as a tilt LAMMPS accepts and read back modulo lx") {
        ParticleStore s;
        for (int k = 0; k < 4; ++k) {
            GrainState g;
            g.x = 1.0 + 2.5 * k;
            g.z = 0.5 + 2.0 * k;
            s.add(g);
        }
        for (const double offset : {0.3, 6.0, 9.9}) {
            CAPTURE(offset);
            PeriodicBox box{10.0, 8.0, true};
            box.shearOffset = offset;
            box.shearVelocity = 0.5;
            const std::string text = formatLammpsData(s, box);
            const auto at = text.find(" 0 0 xy xz yz");
            REQUIRE(at != std::string::npos);
            const double tilt = std::stod(text.substr(text.rfind('\n', at) + 1));
            CHECK(tilt >= -5.0);
            CHECK(tilt < 5.0);
            CHECK(std::abs(tilt - offset) == doctest::Approx(offset < 5 ? 0.0 : 10.0));
            CHECK(parseLammpsData(text, "mem.data").box.shearOffset == doctest::Approx(offset).epsilon(1e-14));
        }
        CHECK(reducedTilt(-12.0, 10.0) == doctest::Approx(-2.0));
        CHECK(reducedTilt(5.0, 10.0) == doctest::Approx(-5.0));
    }

    TEST_CASE("a data file as LAMMPS' write_data writes it is read: origin -- image flags -- any tilt") {
        // LAMMPS: box origin anywhere, tilt beyond lx, image flags after each atom, 17-digit numbers
        const std::string lammps =
            "LAMMPS data file via write_data, version 29 Sep 2021, timestep = 2000\n\n2 atoms\n1 atom types\n\n"
            "-1.5 8.5 xlo xhi\n2.0000000000000000e+00 1.0e+01 ylo yhi\n-0.5 0.5 zlo zhi\n-13 0 0 xy xz yz\n\n"
            "Atoms # sphere\n\n2 1 0.9 2.6198 4.5 9.5 0 0 -1 0\n1 1 1.1 1.4349 -1.0 2.5 0 1 0 0\n\n"
            "Velocities\n\n1 0.5 -0.25 0 0 0 2.0\n2 0 0 0 0 0 0\n";
        const Configuration c = parseLammpsData(lammps, "lmp.data");
        REQUIRE(c.store.size() == 2);
        CHECK(c.box.periodicZ);
        CHECK(c.box.lx == 10.0);
        CHECK(c.box.lz == 8.0);
        CHECK(c.box.shearOffset == doctest::Approx(7.0));  // -13 modulo 10
        const GrainState first = c.store.grain(c.store.indexOfId(0));  // LAMMPS id 1
        CHECK(first.x == doctest::Approx(0.5));
        CHECK(first.z == doctest::Approx(0.5));
        CHECK(first.vx == 0.5);
        CHECK(first.omega == 2.0);
        CHECK(first.mass == doctest::Approx(1.4349 * 4.0 / 3.0 * std::numbers::pi * 0.55 * 0.55 * 0.55));
        CHECK_THROWS_WITH_AS(parseLammpsData("t\n\n1 atoms\n0 5 xlo xhi\n0 5 ylo yhi\n\nAtoms # atomic\n\n1 1 1 1 0\n", "a.data"),
                             doctest::Contains("dem2d reads atom_style sphere"), std::runtime_error);
    }

    TEST_CASE("slab packing fractions sum to the total grain area to round-off") {
        // exact disk areas per slab: summing phi * slab area over all slabs must give
        // sum pi r^2 for grains well inside the grid (relative 1e-12: round-off of asin sums)
        const PeriodicBox box{15, 15, true};
        ParticleStore s = test::randomGas(80, box, 3);
        SlabProfiles profiles(-7.0, 0.37, 38, box.lx, 2, 1);
        for (int sample = 0; sample < 2; ++sample) profiles.addSample(s, 7.5, 0.0, {}, {});
        const auto columns = profiles.columns(0.3, 4 / std::numbers::pi);
        double area = 0, expected = 0;
        for (std::size_t k = 0; k < profiles.slabCount(); ++k) area += columns[0].mean[k] * box.lx * profiles.slabWidth();
        for (std::size_t k = 0; k < s.size(); ++k)
            if (std::abs(s.z[k] - 7.5) + s.radius[k] < 7.0) expected += std::numbers::pi * s.radius[k] * s.radius[k];
            else if (std::abs(s.z[k] - 7.5) - s.radius[k] < 7.0) expected = std::numeric_limits<double>::quiet_NaN();
        if (std::isnan(expected)) {
            // some grain straddles the grid edge: compare with a periodic grid instead
            SlabProfiles periodic(-7.5, 0.5, 30, box.lx, 2, 1);
            for (int sample = 0; sample < 2; ++sample) periodic.addSample(s, 7.5, 15.0, {}, {});
            const auto c = periodic.columns(0.3, 4 / std::numbers::pi);
            area = 0;
            for (std::size_t k = 0; k < periodic.slabCount(); ++k) area += c[0].mean[k] * box.lx * 0.5;
            expected = 0;
            for (std::size_t k = 0; k < s.size(); ++k) expected += std::numbers::pi * s.radius[k] * s.radius[k];
        }
        CHECK(area == doctest::Approx(expected).epsilon(1e-12));
        CHECK(diskAreaBetween(0.0, 0.5, -1, 1) == doctest::Approx(std::numbers::pi / 4).epsilon(1e-15));
        CHECK(diskAreaBetween(0.0, 0.5, 0, 1) == doctest::Approx(std::numbers::pi / 8).epsilon(1e-15));
    }

    TEST_CASE("a grain or a branch on a slab boundary falls in the slab above it and off the grid in none") {
        // the slab index is floor((z - zMin) / width) on [0, count) and none elsewhere (NaN included),
        // taken without a floor: grains exactly on boundaries, just below the grid and at its top
        const double width = 0.5, zMin = -1.0;
        const std::size_t count = 4;
        ParticleStore s;
        for (const double z : {-1.0, -0.5, 0.0, 0.5, 0.999999999, -1.0 - 1e-12, 1.0, std::nan("")})
            s.add(GrainState{.x = 1, .z = z, .radius = 0.01});
        SlabProfiles profiles(zMin, width, count, 10.0, 2, 2);
        // a branch from z = -0.75 down to -1.25 (half off the grid), and one from 0.25 to exactly 0.5
        const ContactSample across{0, 0.5, 0, 1, -0.75, -1.25, true, false};
        const ContactSample toBoundary{0, -0.25, 0, 1, 0.25, 0.5, true, true};
        const std::vector<ContactSample> contacts = {across, toBoundary};
        profiles.addSample(s, 0.0, 0.0, contacts, {});
        auto sum = [&](std::size_t slab, SlabProfiles::Field f) { return profiles.rawSums()[slab * SlabProfiles::c_fieldCount + f]; };
        CHECK(sum(0, SlabProfiles::c_count) == 1);  // -1.0; -1 - 1e-12 is below the grid
        CHECK(sum(1, SlabProfiles::c_count) == 1);  // -0.5
        CHECK(sum(2, SlabProfiles::c_count) == 1);  // 0.0
        CHECK(sum(3, SlabProfiles::c_count) == 2);  // 0.5 and 0.999999999; 1.0 is the top, off the grid
        // the first branch deposits half of F_z r_z = 0.5 in slab 0 (the rest is off the grid), the second
        // all of its -0.25 in slab 2: the length inside slab 3 ([0.5, 1)) is 0
        CHECK(sum(0, SlabProfiles::c_contactZZ) == doctest::Approx(0.25).epsilon(1e-15));
        CHECK(sum(2, SlabProfiles::c_contactZZ) == doctest::Approx(-0.25).epsilon(1e-15));
        CHECK(sum(3, SlabProfiles::c_contactZZ) == 0.0);
        CHECK(sum(0, SlabProfiles::c_contactEnds) == 1);  // the free end at -0.75; -1.25 is not free
        CHECK(sum(2, SlabProfiles::c_contactEnds) == 1);
        CHECK(sum(3, SlabProfiles::c_contactEnds) == 1);
    }

    TEST_CASE("a sample's slab areas are bitwise the plain formula's slab by slab") {
        // the sampler skips asin at boundaries that miss a disk and reuses a boundary shared by two
        // slabs; neither may change a bit of the plain r^2 (t sqrt(1 - t^2) + asin t + pi/2) per slab
        auto plainBelow = [](double zc, double r, double h) {
            const double t = std::clamp((h - zc) / r, -1.0, 1.0);
            return r * r * (t * std::sqrt(1 - t * t) + std::asin(t) + 0.5 * std::numbers::pi);
        };
        auto bits = [](double v) { return std::bit_cast<std::uint64_t>(v); };
        for (const double h : {-2.0, -0.6, -0.5, -0.31, 0.0, 0.2, 0.5, 0.6, 3.0})
            CHECK(bits(diskAreaBelow(0.05, 0.5, h)) == bits(plainBelow(0.05, 0.5, h)));
        const PeriodicBox box{15, 15, true};
        const ParticleStore s = test::randomGas(120, box, 5);
        for (const double width : {0.5, 0.37}) {  // boundaries shared exactly, and rounded apart
            const auto count = static_cast<std::size_t>(std::ceil(15 / width));
            const double zMin = -0.5 * width * static_cast<double>(count);
            SlabProfiles profiles(zMin, width, count, box.lx, 2, 2);  // the sample stays in the open block
            profiles.addSample(s, 7.5, 0.0, {}, {});
            std::vector<double> expected(count, 0.0);
            for (std::size_t k = 0; k < s.size(); ++k) {
                const double zc = s.z[k] - 7.5, r = s.radius[k];
                for (std::size_t j = 0; j < count; ++j) {
                    const double a = zMin + static_cast<double>(j) * width;
                    if (a + width < zc - r || a > zc + r) continue;  // untouched slabs add nothing (+0 or 0)
                    expected[j] += plainBelow(zc, r, a + width) - plainBelow(zc, r, a);
                }
            }
            for (std::size_t j = 0; j < count; ++j)
                CHECK(bits(profiles.rawSums()[j * SlabProfiles::c_fieldCount + SlabProfiles::c_area]) == bits(expected[j]));
        }
    }
}

TEST_SUITE("unit") {
    TEST_CASE("the contact samples skip apart pairs early and are bitwise those of every pair through the law") {
        // a sheared, compressed gas (contacts and pairs apart in one list): the sampler's early skip
        // of apart pairs must leave exactly the samples of evaluating every pair with the law
        const PeriodicBox box{15, 15, true};
        const ContactParams params = deriveContactParams(test::paperContact(), 1.0);
        Simulation sim(test::randomGas(150, box, 5), box, params, test::stepSettings(params, 50));
        sim.deformAffinely(0.8, 0.8);
        sim.setShearRate(0.1);
        sim.refreshForces();
        sim.run(200);
        std::vector<ContactSample> sampled;
        const OverlapStatistics overlaps = sampleContacts(sim, sampled);
        // the overlaps come from the sampler's pass: contactOverlaps' own pass, bit for bit
        const OverlapStatistics own = contactOverlaps(sim.store(), sim.neighborList().pairs(), sim.box());
        CHECK(own.contacts > 20);
        CHECK(overlaps.contacts == own.contacts);
        CHECK(std::bit_cast<std::uint64_t>(overlaps.mean) == std::bit_cast<std::uint64_t>(own.mean));
        CHECK(std::bit_cast<std::uint64_t>(overlaps.max) == std::bit_cast<std::uint64_t>(own.max));
        std::vector<ContactSample> every;
        const PairList& pairs = sim.neighborList().pairs();
        for (std::size_t p = 0; p < pairs.size(); ++p) {
            const PairState<double> pair = gatherPair(sim.store(), sim.box(), pairs.i[p], pairs.j[p]);
            double xi = pairs.xi[p];
            const PairForce<double> f = pairContact<ContactLaw::Hooke, Friction::Coulomb>(sim.contact(), pair, xi, 0.0);
            if (f.overlap > 0) every.push_back({pair.dx, pair.dz, f.fx, f.fz, 0, 0});
        }
        CAPTURE(pairs.size());
        REQUIRE(every.size() > 20);
        CHECK(pairs.size() > 2 * every.size());  // most of the list is apart: the skip matters
        REQUIRE(sampled.size() == every.size());
        std::size_t equal = 0;
        for (std::size_t k = 0; k < every.size(); ++k)
            equal += sampled[k].dx == every[k].dx && sampled[k].fx == every[k].fx && sampled[k].fz == every[k].fz ? 1 : 0;
        CHECK(equal == every.size());
    }
}
