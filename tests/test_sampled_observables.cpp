// The sampled observables' registry (scenes/sampled_observables.hpp) against what runs sample: each
// scene's [blocking] series are exactly the registry's entries for that scene, and every entry is
// sampled by some scene (a series added without an entry cannot compile: Measurements::add takes one).
#include <doctest/doctest.h>

#include <set>
#include <string>

#include "run_fixtures.hpp"
#include "scenes/sampled_observables.hpp"
#include "test_profiles.hpp"

using namespace dem2d;

namespace {

std::set<std::string> blockingSeries(const toml::table& summary) {
    std::set<std::string> names;
    if (const toml::table* blocking = summary["blocking"].as_table())
        for (const auto& [key, value] : *blocking) {
            const std::string k(key.str());
            if (k.ends_with("_reliable")) names.insert(k.substr(0, k.size() - std::string("_reliable").size()));
        }
    return names;
}

std::set<std::string> registeredFor(const std::string& scene) {
    std::set<std::string> names;
    for (const SampledObservable& o : c_sampledObservables) {
        const std::string scenes(o.scenes);
        bool listed = scenes == "all";
        for (std::size_t at = scenes.find(scene); at != std::string::npos; at = scenes.find(scene, at + 1)) {
            const bool startsWord = at == 0 || scenes[at - 1] == ' ';
            const bool endsWord = at + scene.size() == scenes.size() || scenes[at + scene.size()] == ',';
            listed = listed || (startsWord && endsWord);
        }
        if (listed) names.insert(std::string(o.name));
    }
    return names;
}

}  // namespace

TEST_SUITE("unit") {
    TEST_CASE("every scene samples exactly the registry's observables for it -- and every entry is some scene's") {
        const std::pair<const char*, const char*> runs[] = {
            {"periodic_packing", test::profiles::packing64},
            {"lees_edwards", test::profiles::servoShearBox},
            {"shear_cell", test::profiles::smallShearCell},
            {"microrheometer", test::profiles::controllerMicrorheometer},
        };
        std::set<std::string> sampledSomewhere;
        for (const auto& run : runs) {
            const std::string scene = run.first;  // a plain variable: CAPTURE cannot take a binding (clang 14)
            const char* profile = run.second;
            CAPTURE(scene);
            const std::string name = std::string("sampled-observables-") + scene;
            REQUIRE(test::runText(name, profile, {"measure.transient=1.0", "measure.duration=2.0", "output.plots=false"}) == 0);
            const toml::table summary = test::readSummary(name);
            REQUIRE(summary["scene"].value_or(std::string()) == scene);
            const std::set<std::string> series = blockingSeries(summary);
            CHECK(series == registeredFor(scene));
            sampledSomewhere.insert(series.begin(), series.end());
        }
        for (const SampledObservable& o : c_sampledObservables) {
            CAPTURE(o.name);
            CHECK(sampledSomewhere.count(std::string(o.name)) == 1);
        }
        // the table the manual's reference is generated from lists them all
        const std::string table = sampledObservablesTable(true);
        for (const SampledObservable& o : c_sampledObservables) {
            std::string quoted(1, '`');
            quoted.append(o.name).push_back('`');
            CHECK(table.find(quoted) != std::string::npos);
        }
    }
}
