// Run profiles: defaults, overrides, and a clear message (key, file, line) for each kind of bad input.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "profile/profile_loader.hpp"
#include "profile/profile_schema.hpp"
#include "run_fixtures.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

using namespace dem2d;

namespace {

// The message of the ProfileError that loading text raises ("" if none).
std::string errorOf(const std::string& text, const std::vector<std::string>& overrides = {}) {
    try {
        loadProfileFromString(text, "bad.toml", overrides);
    } catch (const ProfileError& e) {
        return e.what();
    }
    return "";
}

bool contains(const std::string& haystack, const std::string& needle) {
    return haystack.find(needle) != std::string::npos;
}

}  // namespace

TEST_SUITE("unit") {
    TEST_CASE("an empty profile resolves to the documented defaults") {
        const RunProfile p = loadProfileFromString("", "empty.toml");
        CHECK(p.contact.kn == 1e4);
        CHECK(p.contact.ktOverKn == 0.5);
        CHECK(p.contact.restitution == 0.9);
        CHECK(p.contact.friction == 0.4);
        CHECK(p.numerics.stepsPerCollision == 50);
        CHECK(p.scene.diameterMin == 0.8);
        CHECK(p.scene.diameterMax == 1.2);
        // the printable resolved profile names every key
        CHECK(contains(p.resolvedToml, "kt_over_kn = 0.5"));
        CHECK(contains(p.resolvedToml, "max_overlap_fraction"));
        CHECK(contains(p.resolvedToml, "[preparation]"));
    }

    TEST_CASE("values come from the file and from --set with integers accepted for numbers") {
        const RunProfile p = loadProfileFromString("[contact]\nkn = 20000\nfriction = 0.1\n", "x.toml",
                                                   {"contact.friction=0", "output.directory=runs/elsewhere"});
        CHECK(p.contact.kn == 2e4);
        CHECK(p.contact.friction == 0.0);
        CHECK(p.output.directory == "runs/elsewhere");
    }

    TEST_CASE("unknown keys and sections are refused with a did-you-mean hint and the line") {
        const std::string e = errorOf("[contact]\nkn = 1e4\nrestitutoin = 0.5\n");
        CHECK(contains(e, "bad.toml:3"));
        CHECK(contains(e, "unknown key 'contact.restitutoin'"));
        CHECK(contains(e, "did you mean 'restitution'?"));
        const std::string s = errorOf("[contacts]\nkn = 1e4\n");
        CHECK(contains(s, "bad.toml:1"));
        CHECK(contains(s, "unknown section [contacts] (did you mean 'contact'?)"));
        CHECK(contains(errorOf("", {"numerics.nc=50"}), "--set numerics.nc=50: unknown key 'numerics.nc' (did you mean 'n_c'?)"));
    }

    TEST_CASE("wrong types are refused with the expected type") {
        const std::string e = errorOf("[contact]\nkn = \"stiff\"\n");
        CHECK(contains(e, "bad.toml:2"));
        CHECK(contains(e, "contact.kn must be a number, not a string"));
        CHECK(contains(errorOf("[scene]\ngrains = 20.5\n"), "scene.grains must be an integer, not a number"));
    }

    TEST_CASE("physically invalid values are refused each with its rule") {
        struct Case {
            std::string text, expected;
        };
        const Case cases[] = {
            {"[contact]\nkn = 0\n", "bad.toml:2: contact.kn = 0: must be in (0, inf)"},
            {"[contact]\nkn = -5.0\n", "bad.toml:2: contact.kn = -5: must be in (0, inf)"},
            {"[contact]\nrestitution = 1.5\n", "bad.toml:2: contact.restitution = 1.5: must be in (0, 1]"},
            {"[contact]\nrestitution = 0\n", "contact.restitution = 0: must be in (0, 1]"},
            {"[contact]\nfriction = -0.1\n", "bad.toml:2: contact.friction = -0.1: must be in [0, inf)"},
            {"[numerics]\nn_c = 3\n", "bad.toml:2: numerics.n_c = 3: below the stability bound n_c >= 4"},
            // found by fuzz_profile_schema: a subnormal mass made the contact frequency infinite
            {"[scene]\ngrain_mass = 1e-312\n", "scene.grain_mass = 1e-312: 1e-312 with contact.k_n = 10000 gives a contact time"},
            // and an extreme damping made the n_c bound overflow an int
            {"[contact]\nrestitution = 1e-300\n", "below the stability bound n_c >= "},
            {"[scene]\ngrains = 100000\n", "bad.toml:2: scene.grains = 100000: more grains than fit the box"},
            {"[scene]\ndiameter_min = 1.3\n", "scene.diameter_max = 1.2: must be at least scene.diameter_min"},
            {"[numerics]\nkernel = \"fast\"\n", "bad.toml:2: numerics.kernel = 'fast': unknown kernel 'fast'"},
            {"[scene]\ntype = \"hourglass\"\n", "bad.toml:2: scene.type = 'hourglass': unknown scene"},
            {"[numerics]\nprecision = \"quad\"\n", "numerics.precision = 'quad': unknown precision 'quad'"},
            {"[contact]\nlaw = \"jkr\"\n", "contact.law = 'jkr': must be one of: hooke, hertz"},
            {"[contact]\nlaw = \"hertz\"\n[numerics]\nkernel = \"hooke.coulomb.reference\"\n",
             "numerics.kernel = 'hooke.coulomb.reference': its law does not match contact.law"},
            {"[numerics]\nkernel = \"reference\"\nprecision = \"mixed\"\n", "the reference kernel is double precision only"},
            {"[numerics]\nkernel = \"hooke.coulomb.simd-avx2.float\"\n",
             "its precision is float but numerics.precision is double"},
        };
        for (const auto& c : cases) {
            CAPTURE(c.text);
            const std::string e = errorOf(c.text);
            CAPTURE(e);
            CHECK(contains(e, c.expected));
        }
    }

    TEST_CASE("values that used to run are refused: an infinite yield -- an overlap fraction >= 1 -- a negative seed") {
        CHECK(contains(errorOf("[shear_cell]\nyield_bulk = inf\n"), "bad.toml:2: shear_cell.yield_bulk = inf: must be a finite number"));
        CHECK(contains(errorOf("[contact]\nkn = nan\n"), "contact.kn = nan: must be a finite number"));
        CHECK(contains(errorOf("", {"measure.duration=-inf"}), "--set measure.duration=-inf: measure.duration = -inf: must be a finite number"));
        CHECK(contains(errorOf("[guards]\nmax_overlap_fraction = 2.0\n"), "guards.max_overlap_fraction = 2: must be in (0, 1)"));
        CHECK(contains(errorOf("[guards]\nmax_overlap_fraction = 1.0\n"), "guards.max_overlap_fraction = 1: must be in (0, 1)"));
        CHECK(contains(errorOf("[numerics]\nseed = -1\n"), "numerics.seed = -1: must be in [0, inf)"));
    }

    TEST_CASE("every problem is reported at once -- whatever phase finds it") {
        // an unknown key and a wrong type (found while merging) no longer hide bad values
        // (found when checking ranges and rules)
        const std::string e = errorOf("[scene]\nbogus = 1\n[contact]\nkn = \"stiff\"\nfriction = -1.0\n[guards]\nmax_overlap_fraction = 3.0\n");
        CHECK(contains(e, "bad.toml:2: unknown key 'scene.bogus'"));
        CHECK(contains(e, "bad.toml:4: contact.kn must be a number, not a string"));
        CHECK(contains(e, "bad.toml:5: contact.friction = -1: must be in [0, inf)"));
        CHECK(contains(e, "bad.toml:7: guards.max_overlap_fraction = 3: must be in (0, 1)"));
    }

    TEST_CASE("the committed profiles/defaults.toml is the one the schema generates") {
        // one declaration (profile/profile_schema.hpp); the file is its readable copy. On a failure:
        //   dem2d profile --defaults > profiles/defaults.toml
        const std::string committed = test::readText(std::filesystem::path(DEM2D_SOURCE_DIR) / "profiles" / "defaults.toml");
        CHECK(committed == defaultsToml());
        // and it reads back to the schema's defaults, key for key and type for type
        const toml::table parsed = toml::parse(committed);
        CHECK(parsed == profileDefaults());
        std::size_t keys = 0;
        for (auto&& [section, table] : parsed) keys += table.as_table()->size();
        CHECK(keys == profileSchema().size());
    }

    TEST_CASE("the schema: every number has a range and a unit -- every key a doc -- each default inside its range") {
        int numbers = 0;
        for (const ProfileField& f : profileSchema()) {
            CAPTURE(f.dotted());
            CHECK_FALSE(f.doc.empty());
            const bool number = f.typeName() == "number" || f.typeName() == "integer";
            CHECK(f.range.has_value() == number);
            CHECK(f.unit.empty() == !number);
            numbers += number;
        }
        CHECK(numbers >= 50);
        CHECK(findProfileField("numerics.n_c") != nullptr);
        CHECK(findProfileField("numerics.nc") == nullptr);
        // the interval parser refuses what the schema must not declare
        CHECK_THROWS(parseFieldRange("(1, 0)"));
        CHECK_THROWS(parseFieldRange("[0, inf]"));
        CHECK_THROWS(parseFieldRange("0, 1"));
        CHECK(parseFieldRange("(0, 1]").contains(1.0));
        CHECK_FALSE(parseFieldRange("(0, 1]").contains(0.0));
    }

    TEST_CASE("the loader enforces each declared bound") {
        // for each bound: a value on it is accepted iff the bound is closed, a value just outside is
        // refused naming the range. Rules between keys can refuse a value the range allows, so each
        // probe sets only its key and the message checked is the range's.
        auto rangeRefusal = [](const std::string& key, const std::string& valueText) {
            try {
                loadProfileFromString("", "range.toml", {key + "=" + valueText});
                return std::string();
            } catch (const ProfileError& e) {
                const std::string m = e.what();
                return m.find(key + " = ") != std::string::npos && m.find("must be in ") != std::string::npos ? m : std::string();
            }
        };
        for (const ProfileField& f : profileSchema()) {
            if (!f.range) continue;
            const std::string key = f.dotted();
            const FieldRange& range = *f.range;
            CAPTURE(key);
            const bool integer = f.typeName() == "integer";
            auto text = [&](double v) { return integer ? std::to_string(static_cast<long long>(v)) : fmt::format("{}", v); };
            const double step = integer ? 1.0 : std::max(1e-9, 1e-6 * std::abs(range.lo));
            if (std::isfinite(range.lo)) {
                CHECK(rangeRefusal(key, text(range.lo)).empty() == range.loClosed);
                CHECK_FALSE(rangeRefusal(key, text(range.lo - step)).empty());
            }
            if (std::isfinite(range.hi)) {
                const double hiStep = integer ? 1.0 : std::max(1e-9, 1e-6 * std::abs(range.hi));
                CHECK(rangeRefusal(key, text(range.hi)).empty() == range.hiClosed);
                CHECK_FALSE(rangeRefusal(key, text(range.hi + hiStep)).empty());
            }
        }
        // an enumerated text is refused outside its names
        CHECK(contains(errorOf("", {"shear_cell.drive=torque"}), "shear_cell.drive = 'torque': must be one of: velocity, stress"));
    }

    TEST_CASE("a resolved profile is in the schema's order -- says each number's unit -- and reads back to itself") {
        const RunProfile p = loadProfileFromString("[contact]\nfriction = 0.25\n", "units.toml");
        CHECK(contains(p.resolvedToml, "lx = 60.0  # d\n"));
        CHECK(contains(p.resolvedToml, "max_time = 500.0  # t0\n"));
        CHECK(contains(p.resolvedToml, "friction = 0.25\n"));
        CHECK(p.resolvedToml.find("[scene]") < p.resolvedToml.find("[output]"));
        const RunProfile again = loadProfileFromString(p.resolvedToml, "again.toml");
        CHECK(again.resolvedToml.substr(again.resolvedToml.find("[scene]")) == p.resolvedToml.substr(p.resolvedToml.find("[scene]")));
    }

    TEST_CASE("every problem is reported at once and syntax errors give the line") {
        const std::string e = errorOf("[contact]\nkn = -1.0\nfriction = -2.0\n");
        CHECK(contains(e, "bad.toml:2"));
        CHECK(contains(e, "bad.toml:3"));
        CHECK(contains(errorOf("[contact]\nkn = = 3\n"), "bad.toml:2: TOML syntax error"));
        CHECK(contains(errorOf("", {"contact.kn"}), "expected section.key=value"));
    }

    TEST_CASE("the profiles shipped in profiles/ all load") {
        int count = 0;
        for (const auto& entry : std::filesystem::directory_iterator(DEM2D_SOURCE_DIR "/profiles")) {
            if (entry.path().extension() != ".toml") continue;
            CAPTURE(entry.path().string());
            CHECK_NOTHROW(loadProfile(entry.path().string()));
            ++count;
        }
        CHECK(count >= 2);
    }
}

TEST_SUITE("unit") {
    TEST_CASE("settings outside the stability map's stable region are warned about with the map's numbers") {
        // One case each side of every bound of profile/stability_bounds.hpp (the numbers of
        // docs/results/stability/stability_map.csv).
        auto warnings = [](const std::vector<std::string>& overrides) {
            return loadProfileFromString("[scene]\ntype = \"lees_edwards\"\n", "map.toml", overrides).warnings;
        };
        auto joined = [](const std::vector<std::string>& w) {
            std::string all;
            for (const auto& s : w) all += s + "\n";
            return all;
        };
        // the default (k_n/P = 1e4, I = 0.1) is inside
        CHECK(warnings({}).empty());
        // k_n/P <= 30: every mapped run stopped
        CHECK(contains(joined(warnings({"contact.kn=30.0"})), "at or below 30 the overlap guard stopped every mapped run"));
        CHECK_FALSE(contains(joined(warnings({"contact.kn=31.0"})), "every mapped run"));
        // the bound is on k_n / P, not on k_n
        CHECK(contains(joined(warnings({"contact.kn=60.0", "scene.pressure=2.0"})), "every mapped run"));
        // below the rigid limit 1e3
        CHECK(contains(joined(warnings({"contact.kn=999.0"})), "below the rigid limit 1000"));
        CHECK(warnings({"contact.kn=1000.0"}).empty());
        // k_n/P <= 100 from I = 0.3
        CHECK(contains(joined(warnings({"contact.kn=100.0", "lees_edwards.inertial_number=0.3"})),
                       "k_n/P <= 100 the overlap guard stopped the mapped runs from I = 0.3"));
        CHECK_FALSE(contains(joined(warnings({"contact.kn=100.0", "lees_edwards.inertial_number=0.29"})), "from I = 0.3"));
        CHECK_FALSE(contains(joined(warnings({"contact.kn=101.0", "lees_edwards.inertial_number=0.3"})), "from I = 0.3"));
        // k_n/P <= 1000 from I = 1
        CHECK(contains(joined(warnings({"contact.kn=1000.0", "lees_edwards.inertial_number=1.0", "measure.transient=50.0"})),
                       "k_n/P <= 1000 the overlap guard stopped the mapped runs from I = 1"));
        CHECK(warnings({"contact.kn=1001.0", "lees_edwards.inertial_number=1.0", "measure.transient=50.0"}).empty());
        // a Hertz law is judged by its stiffness at the unit force: k_n = 1e4 is 438 P_w, below the rigid limit
        CHECK(contains(joined(warnings({"contact.law=hertz", "contact.kn=1e4"})), "is below the rigid limit"));
        CHECK(contains(joined(warnings({"contact.law=hertz", "contact.kn=1.1e6"})), "drawn for the Hooke law"));
        CHECK_FALSE(contains(joined(warnings({"contact.law=hertz", "contact.kn=1.1e6"})), "rigid limit"));
        // I >= 0.3 needs a transient of 20 t0 for the height servo
        CHECK(contains(joined(warnings({"lees_edwards.inertial_number=0.3", "measure.transient=19.0"})),
                       "the height servo had not reached the imposed pressure after 20 t0"));
        CHECK(warnings({"lees_edwards.inertial_number=1.0", "measure.transient=20.0"}).empty());
        CHECK(warnings({"lees_edwards.inertial_number=0.29", "measure.transient=1.0"}).empty());
        // the Lees-Edwards bounds do not apply to the walled scenes
        CHECK(loadProfileFromString("[scene]\ntype = \"shear_cell\"\n", "map.toml",
                                    {"lees_edwards.inertial_number=1.0", "measure.transient=1.0"})
                  .warnings.empty());
    }

    TEST_CASE("a retired key is refused for a new run with what replaced it -- and ignored in a finished run's profile") {
        const std::string old = "[lees_edwards]\nheight_servo_rate = 0.05\nheight_servo_interval = 10\n";
        try {
            loadProfileFromString(old, "old.toml");
            FAIL("a retired key was accepted for a new run");
        } catch (const ProfileError& e) {
            const std::string what = e.what();
            CHECK(what.find("old.toml:2: lees_edwards.height_servo_rate was retired") != std::string::npos);
            CHECK(what.find("lees_edwards.servo_response") != std::string::npos);
            CHECK(what.find("old.toml:3: lees_edwards.height_servo_interval was retired") != std::string::npos);
        }
        const RunProfile p = loadProfileFromString(old, "old.toml", {}, ProfileReading::FinishedRun);
        CHECK(p.leesEdwards.servoResponse == 0.2);  // the default: the old keys meant nothing to it
        // an unknown key is still unknown in a finished run's profile
        CHECK_THROWS_AS(loadProfileFromString("[lees_edwards]\nheight_servo_speed = 1\n", "x.toml", {},
                                              ProfileReading::FinishedRun),
                        ProfileError);
    }
}
