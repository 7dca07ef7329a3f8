// The speed/accuracy tiers keep their stated error budgets (docs/speed_accuracy.md): the fast and
// default tiers' mu and phi against the reference tier's, all three run here on the same scene:
// 1000-grain Lees-Edwards at I = 0.01, f = 0.4 (the quasi-static regime, where the study found the
// time step and the stiffness matter), strain 0.6 + 2.5. Label slow: the reference tier's run
// takes a few minutes.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <string>

#include "run_fixtures.hpp"
#include "profile/tier_profile.hpp"

using namespace dem2d;

namespace {

struct Measured {
    double mu, muError, phi, phiError;
};

Measured runTier(const std::string& tier) {
    const std::filesystem::path root(DEM2D_SOURCE_DIR);
    std::vector<std::string> overrides = tierOverrides(root / "profiles" / "tiers" / (tier + ".toml"));
    for (const char* o : {"lees_edwards.inertial_number=0.01", "contact.friction=0.4", "measure.transient=68.0",
                          "measure.duration=282.0", "output.plots=false", "output.lammps_data=false"})
        overrides.emplace_back(o);
    const std::string name = "tier-" + tier;
    REQUIRE(test::runText(name, test::readText(root / "profiles" / "lees_edwards.toml"), overrides) == 0);
    const toml::table s = test::readSummary(name);
    // every number must be there: a missing one fails here, it does not become 0 +- 1
    for (const char* key : {"mu", "mu_err", "packing_fraction", "packing_fraction_err"}) {
        CAPTURE(key);
        REQUIRE(s["blocking"][key].is_number());
    }
    return {*s["blocking"]["mu"].value<double>(), *s["blocking"]["mu_err"].value<double>(),
            *s["blocking"]["packing_fraction"].value<double>(), *s["blocking"]["packing_fraction_err"].value<double>()};
}

std::filesystem::path tierFile(const std::string& tier) {
    return std::filesystem::path(DEM2D_SOURCE_DIR) / "profiles" / "tiers" / (tier + ".toml");
}

// The tier's [budget], which must state mu and phi (a missing one fails here, it is not 0).
std::map<std::string, double> statedBudget(const std::string& tier) {
    const std::map<std::string, double> budget = tierBudget(tierFile(tier));
    REQUIRE(budget.count("mu") == 1);
    REQUIRE(budget.count("packing_fraction") == 1);
    return budget;
}

}  // namespace

TEST_SUITE("unit") {
    TEST_CASE("the fast and default tiers state budgets for mu and phi -- the reference tier none") {
        // written from the measured rows by python -m studies.speed_accuracy.tier_budgets (docs/speed_accuracy.md);
        // a budget must be a positive number smaller than the quantity (mu ~ 0.1-0.4, phi ~ 0.8)
        for (const std::string tier : {"fast", "default"}) {
            CAPTURE(tier);
            const std::map<std::string, double> budget = statedBudget(tier);
            CHECK(budget.at("mu") > 0);
            CHECK(budget.at("mu") < 0.05);
            CHECK(budget.at("packing_fraction") > 0);
            CHECK(budget.at("packing_fraction") < 0.01);
        }
        CHECK(tierBudget(tierFile("reference")).empty());
    }
}

TEST_SUITE("slow") {
    TEST_CASE("the fast and default tiers stay inside their stated budgets against the reference tier") {
        const Measured reference = runTier("reference");
        // each tier's [budget] (profiles/tiers/<tier>.toml: the bounds |d| + 2 s of docs/speed_accuracy.md,
        // the largest over I = 0.1 and 0.01, f = 0.4 and 0, written by python -m studies.speed_accuracy.tier_budgets)
        for (const std::string tier : {"fast", "default"}) {
            CAPTURE(tier);
            const std::map<std::string, double> budget = statedBudget(tier);
            const double muBudget = budget.at("mu"), phiBudget = budget.at("packing_fraction");
            const Measured m = runTier(tier);
            CAPTURE(m.mu);
            CAPTURE(reference.mu);
            CAPTURE(m.phi);
            CAPTURE(reference.phi);
            // the budget plus 3 combined standard errors of these short runs
            CHECK(std::abs(m.mu - reference.mu) < muBudget + 3 * std::hypot(m.muError, reference.muError));
            CHECK(std::abs(m.phi - reference.phi) < phiBudget + 3 * std::hypot(m.phiError, reference.phiError));
        }
    }
}
