// The Lees-Edwards rheology does not depend on the time step (issue 21): mu and phi at I = 0.01,
// f = 0.4, are the same at n_c = 10, 20 and 50 within two combined errors. The old height servo read
// sigma_zz every 10 steps and held its rate in between, which sampled the contact network's vibration
// at a fixed phase where 10 steps were half a contact period (n_c = 20) or one (n_c = 10): mu came out
// +0.04 and +0.02 high there, 10 to 20 errors. These tests fail on that servo.
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "run_fixtures.hpp"

using namespace dem2d;

namespace {

struct Rheology {
    double mu, muErr, phi, phiErr;
};

// A sheared Lees-Edwards box at I = 0.01 (gammadot = 0.00886 / t0), its own packing from the seed.
Rheology rheologyAt(int grains, double side, int nc, int seed, double transient, double duration) {
    const std::string text = "[scene]\ntype = \"lees_edwards\"\ngrains = " + std::to_string(grains) +
                             "\nlx = " + std::to_string(side) + "\nlz = " + std::to_string(side) +
                             "\n[preparation]\nmax_strain_rate = 0.05\nmax_time = 100.0\n"
                             "[lees_edwards]\ninertial_number = 0.01\n"
                             "[numerics]\nkernel = \"simd\"\n"
                             "[output]\nplots = false\nlammps_data = false\ncheckpoint_interval = 0\n";
    const std::string name = "nc-" + std::to_string(grains) + "-" + std::to_string(nc) + "-" + std::to_string(seed);
    REQUIRE(test::runText(name, text,
                          {"numerics.n_c=" + std::to_string(nc), "numerics.seed=" + std::to_string(seed),
                           "measure.transient=" + std::to_string(transient), "measure.duration=" + std::to_string(duration)}) ==
            0);
    const toml::table s = test::readSummary(name);
    const auto get = [&](const char* key) { return s[key].value_or(std::nan("")); };
    return {get("mu"), get("mu_err"), get("packing_fraction"), get("packing_fraction_err")};
}

// |a - b| < 2 sqrt(e_a^2 + e_b^2): two independent measurements of one quantity
void checkSame(const std::string& what, int nc, double a, double ea, double b, double eb) {
    const double d = a - b, s = std::sqrt(ea * ea + eb * eb);
    MESSAGE(what << " at n_c = " << nc << " minus n_c = 50: " << d << " +- " << s << " (" << d / s << " s)");
    CHECK(std::abs(d) < 2 * s);
}

}  // namespace

TEST_SUITE("physics") {
    TEST_CASE("mu and phi at I = 0.01 are the same at n_c = 10 and 20 as at n_c = 50 (500 grains -- one seed)") {
        // the CI-sized check: strain 0.5 + 2.7; the old servo's bias was ~ +0.04 in mu at n_c = 20 and
        // +0.008 in phi at n_c = 10, five to seven times this size's combined errors (0.007, 0.0011)
        const Rheology ref = rheologyAt(500, 28.3, 50, 1, 56.0, 300.0);
        for (const int nc : {10, 20}) {
            const Rheology fast = rheologyAt(500, 28.3, nc, 1, 56.0, 300.0);
            checkSame("mu", nc, fast.mu, fast.muErr, ref.mu, ref.muErr);
            checkSame("phi", nc, fast.phi, fast.phiErr, ref.phi, ref.phiErr);
        }
    }
}

TEST_SUITE("slow") {
    // (no comma in the name: doctest filters split on commas, and a name that the filter splits gets no
    // CTest label, so the release and ci presets would run this slow test)
    TEST_CASE("mu and phi at I = 0.01 and f = 0.4 do not depend on n_c from 10 to 50 over two seeds") {
        // 1000 grains, strain 0.6 + 5 per run; each n_c's value is the mean of two seeds, its error
        // half the root sum of their squared errors; the comparison is with n_c = 50
        Rheology mean[3]{};
        const int steps[3] = {10, 20, 50};
        for (int k = 0; k < 3; ++k)
            for (int seed : {1, 2}) {
                const Rheology r = rheologyAt(1000, 40.0, steps[k], seed, 68.0, 564.0);
                mean[k].mu += r.mu / 2, mean[k].phi += r.phi / 2;
                mean[k].muErr += r.muErr * r.muErr / 4, mean[k].phiErr += r.phiErr * r.phiErr / 4;
            }
        for (Rheology& m : mean) m.muErr = std::sqrt(m.muErr), m.phiErr = std::sqrt(m.phiErr);
        for (int k = 0; k < 2; ++k) {
            checkSame("mu", steps[k], mean[k].mu, mean[k].muErr, mean[2].mu, mean[2].muErr);
            checkSame("phi", steps[k], mean[k].phi, mean[k].phiErr, mean[2].phi, mean[2].phiErr);
        }
    }
}
