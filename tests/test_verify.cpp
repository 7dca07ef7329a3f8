// dem2d verify: a profile that passes, a planted kernel difference reported at the right step, grain
// and field, and a fingerprint from "another build" (one hash changed) reported at its step.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <regex>

#include "run_fixtures.hpp"
#include "verify_command.hpp"
#include "test_profiles.hpp"

using namespace dem2d;
namespace fs = std::filesystem;

namespace {

fs::path profileFile(const std::string& name) {
    const fs::path dir = test::scratchDir(name);
    fs::create_directories(dir);
    std::ofstream(dir / "profile.toml") << test::profiles::verifyShearBox;
    return dir / "profile.toml";
}

// The reference law, then a push of 1e-12 P_w d along x on the grain of id 7, at every evaluation.
void plantedCompute(const ContactParams& p, ParticleStore& s, PairList& pairs, const PeriodicBox& box, double dt,
                    PairRange range, ForceDiagnostics& diag) {
    selectKernel(Backend::Reference, Friction::Coulomb).compute(p, s, pairs, box, dt, range, diag);
    s.fx[s.indexOfId(7)] += 1e-12;
}
const ContactKernel c_planted{"hooke.coulomb.planted-test", ContactLaw::Hooke, Friction::Coulomb, Backend::Reference, SimdArch::None,
                              Precision::Double, plantedCompute};

// A 400-step verification that wrote its fingerprint (every 100 steps) to scratchDir(name)/golden.toml.
VerifyOptions writtenGolden(const std::string& name) {
    VerifyOptions o;
    o.profilePath = profileFile(name).string();
    o.steps = 400;
    o.goldenInterval = 100;
    o.quiet = true;
    o.writeGolden = (test::scratchDir(name) / "golden.toml").string();
    runVerification(o);
    return o;
}

}  // namespace

TEST_SUITE("physics") {
    TEST_CASE("dem2d verify passes a profile whose kernel -- threads and resumption agree bit for bit") {
        VerifyOptions o;
        o.profilePath = profileFile("verify-pass").string();
        o.steps = 600;
        o.threads = 3;
        o.quiet = true;
        o.outDirectory = (test::scratchDir("verify-pass") / "out").string();
        o.writeGolden = (test::scratchDir("verify-pass") / "golden.toml").string();
        CHECK(verifyProfile(o) == 0);
        const toml::table t = toml::parse_file(o.outDirectory + "/verify.toml");
        CHECK(t["passed"].value_or(false));
        CHECK(t["check_kernel"]["passed"].value_or(false));
        CHECK(t["check_threads"]["passed"].value_or(false));
        CHECK(t["check_resume"]["passed"].value_or(false));
        CHECK(t["steps"].value_or(0) == 600);
        CHECK(fs::exists(o.writeGolden));
        // the same run against its own fingerprint: the same bits everywhere
        VerifyOptions again = o;
        again.writeGolden.clear();
        again.against = o.writeGolden;
        const VerifyReport r = runVerification(again);
        CHECK(r.goldenChecked);
        CHECK_FALSE(r.goldenMismatch.found);
        CHECK(r.goldenSummary.find("the same bits at all") != std::string::npos);
    }

    TEST_CASE("dem2d verify reports a planted kernel difference at its first step -- grain and field") {
        // the planted force changes grain 7's velocity in the step's second half kick: the first
        // field to differ, scanning grains by id and x, z, vx, ... within a grain, is vx of grain 7,
        // at the first step verified
        VerifyOptions o;
        o.profilePath = profileFile("verify-planted").string();
        o.steps = 50;
        o.threads = 2;
        o.quiet = true;
        o.kernel = &c_planted;
        const VerifyReport r = runVerification(o);
        REQUIRE(r.checks.size() == 3);
        const FieldDifference& d = r.checks[0].first;
        REQUIRE(d.found);
        CHECK(d.grain == 7);
        CHECK(d.field == "vx");
        // the verification starts where the prepared state is: its first step is that step + 1
        CHECK(r.checks[1].passed());  // the planted kernel agrees with itself on 2 threads and resumed
        CHECK(r.checks[2].passed());
        CHECK(r.exitCode() == 4);
        o.steps = 1;
        const VerifyReport one = runVerification(o);
        CHECK(one.checks[0].first.found);  // already at the first step
        CHECK(one.checks[0].first.step == d.step);
    }

    TEST_CASE("dem2d verify reports the first step of a fingerprint from another build") {
        const VerifyOptions o = writtenGolden("verify-golden");
        // "another build": the third fingerprint's x hash differs
        std::string text = test::readText(o.writeGolden);
        const std::regex hashes(R"(hash_x = \[('[0-9a-f]+'), ('[0-9a-f]+'), ('[0-9a-f]+'))");
        std::smatch m;
        REQUIRE(std::regex_search(text, m, hashes));
        text.replace(static_cast<std::size_t>(m.position(3)), m.length(3), "'0123456789abcdef'");
        const fs::path other = test::scratchDir("verify-golden") / "other.toml";
        std::ofstream(other) << text;
        VerifyOptions against = o;
        against.writeGolden.clear();
        against.against = other.string();
        const VerifyReport r = runVerification(against);
        REQUIRE(r.goldenMismatch.found);
        const toml::table golden = toml::parse_file(other.string());
        CHECK(r.goldenMismatch.step == static_cast<std::uint64_t>(*golden["fingerprint"]["step"][2].value<std::int64_t>()));
        CHECK(r.goldenMismatch.field == "x");
        CHECK(r.goldenSummary.find("the same statistics") != std::string::npos);  // the run itself is the same
        CHECK(r.exitCode() == 4);
    }

    TEST_CASE("dem2d verify --against compares the observables where every hash agrees") {
        // issue 39: the same bits were taken as the same run without a look at the observables the file holds
        const VerifyOptions o = writtenGolden("verify-observables");
        VerifyOptions against = o;
        against.writeGolden.clear();
        against.against = o.writeGolden;
        const VerifyReport same = runVerification(against);
        CHECK_FALSE(same.goldenMismatch.found);
        CHECK(same.goldenSummary.find("and the same") != std::string::npos);
        // an observable edited in the file, every hash kept
        toml::table golden = toml::parse_file(o.writeGolden);
        toml::table* observables = golden["observables"].as_table();
        REQUIRE(observables);
        REQUIRE(!observables->empty());
        const std::string name(observables->begin()->first.str());
        toml::array* value = observables->begin()->second.as_array();
        value->replace(value->begin(), value->get(0)->value_or(0.0) + 0.01);
        const fs::path edited = test::scratchDir("verify-observables") / "edited.toml";
        std::ofstream(edited) << golden;
        against.against = edited.string();
        const VerifyReport r = runVerification(against);
        CHECK(r.goldenMismatch.found);
        CHECK(r.goldenSummary.find("the observable " + name) != std::string::npos);
        CHECK(r.exitCode() == 4);
    }
}
