// The speed/accuracy tiers keep their stated error budgets (docs/speed_accuracy.md): each tier's
// mu at I = 0.1 (f = 0.4, 1000 grains) against the reference tier's value measured by the study.
// Label slow: each run is strain 1 + 4 of a 1000-grain Lees-Edwards cell (the reference tier's
// takes minutes).
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "run_fixtures.hpp"
#include "tier_profile.hpp"

using namespace dem2d;

namespace {

// From docs/results/speed_accuracy/points.csv: the reference tier (n_c = 200, k_n/P = 1e5) at
// I = 0.1, f = 0.4, strain 8 of averaging, its blocking error.
constexpr double c_referenceMu = MU_REFERENCE_VALUE;
constexpr double c_referenceMuError = MU_REFERENCE_ERROR;

struct TierBudget {
    const char* tier;
    double muBudget;  // |mu - mu_reference| the tier promises (docs/speed_accuracy.md), reduced
};

}  // namespace

TEST_SUITE("slow") {
    TEST_CASE("each tier's mu at I = 0.1 stays inside its stated budget") {
        const std::filesystem::path root(DEM2D_SOURCE_DIR);
        for (const TierBudget& t : TIER_BUDGETS) {
            CAPTURE(t.tier);
            std::vector<std::string> overrides = tierOverrides(root / "profiles" / "tiers" / (std::string(t.tier) + ".toml"));
            for (const char* o : {"lees_edwards.inertial_number=0.1", "contact.friction=0.4", "measure.transient=113.0",
                                  "measure.duration=452.0", "output.plots=false", "output.lammps_data=false"})
                overrides.emplace_back(o);
            const std::string name = std::string("tier-") + t.tier;
            REQUIRE(test::runText(name, test::readText(root / "profiles" / "lees_edwards.toml"), overrides) == 0);
            const toml::table summary = test::readSummary(name);
            const double mu = summary["blocking"]["mu"].value_or(0.0);
            const double error = summary["blocking"]["mu_err"].value_or(1.0);
            CAPTURE(mu);
            CAPTURE(error);
            // tolerance: the budget plus 3 combined standard errors of this short run and the reference
            CHECK(std::abs(mu - c_referenceMu) < t.muBudget + 3 * std::hypot(error, c_referenceMuError));
        }
    }
}
