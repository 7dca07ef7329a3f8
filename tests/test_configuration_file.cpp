// Configuration files: exact round trip, and clear refusals of damaged files.
#include <doctest/doctest.h>

#include <string>

#include "io/configuration_file.hpp"
#include "scene_fixtures.hpp"

using namespace dem2d;

namespace {

std::string errorOf(const std::string& text) {
    try {
        parseConfiguration(text, "bad.config");
    } catch (const std::runtime_error& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST_SUITE("unit") {
    TEST_CASE("a configuration round-trips bit for bit with its contact history") {
        const PeriodicBox box{13.7, 11.3, true};
        ParticleStore store = test::randomGas(50, box, 21);
        store.vx[3] = 1.0 / 3.0;
        store.omega[4] = -2.0e-17;
        store.invMass[5] = 0;  // an immovable grain
        store.kind[5] = GrainKind::Wall;
        const std::vector<ContactRecord> contacts{{1, 7, 1.0 / 7.0}, {2, 40, -3e-9}};
        const std::string text = formatConfiguration(store, box, contacts);
        const Configuration back = parseConfiguration(text, "mem");
        CHECK(back.box.lx == box.lx);
        CHECK(back.box.lz == box.lz);
        CHECK(back.box.periodicZ);
        REQUIRE(back.store.size() == store.size());
        for (std::uint32_t id = 0; id < store.size(); ++id) {
            const GrainState a = store.grain(store.indexOfId(id)), b = back.store.grain(back.store.indexOfId(id));
            CHECK(a.x == b.x);
            CHECK(a.z == b.z);
            CHECK(a.vx == b.vx);
            CHECK(a.vz == b.vz);
            CHECK(a.omega == b.omega);
            CHECK(a.radius == b.radius);
            CHECK(a.mass == b.mass);
            CHECK(a.kind == b.kind);
        }
        REQUIRE(back.contacts.size() == 2);
        CHECK(back.contacts[0].xi == 1.0 / 7.0);
        CHECK(back.contacts[1].xi == -3e-9);
        CHECK(formatConfiguration(back.store, back.box, back.contacts) == text);
    }

    TEST_CASE("a sheared state keeps its image offset -- shear velocity and carried scene state (format 2)") {
        PeriodicBox box{13.7, 11.3, true};
        box.shearOffset = 4.25;
        box.shearDisplacement = 4.25 + 3 * 13.7;  // the unwrapped total is not stored: the offset is what matters
        box.shearVelocity = 0.7;
        const ParticleStore store = test::randomGas(20, box, 5);
        const SceneState carried{{"shear_cell.wall_shear_stress_average_Pw", 0.337}, {"other", -1.0 / 3.0}};
        const std::string text = formatConfiguration(store, box, {}, carried);
        const Configuration back = parseConfiguration(text, "mem");
        CHECK(back.box.shearOffset == box.shearOffset);
        CHECK(back.box.shearDisplacement == box.shearOffset);
        CHECK(back.box.shearVelocity == box.shearVelocity);
        CHECK(back.sceneState == carried);
        CHECK(formatConfiguration(back.store, back.box, back.contacts, back.sceneState) == text);
        // an offset outside [0, lx) is taken modulo lx
        std::string shifted = text;
        shifted.replace(shifted.find(" 4.25 "), 6, " -9.45 ");
        CHECK(parseConfiguration(shifted, "mem").box.shearOffset == doctest::Approx(4.25).epsilon(1e-14));
    }

    TEST_CASE("version 1 configurations (no image offset -- no scene state) are still read") {
        const std::string v1 = "dem2d-configuration 1\nbox 10 8 1\ngrains 1\n0 0 1 2 0 0 0 0.5 1\ncontacts 0\n";
        const Configuration c = parseConfiguration(v1, "v1.config");
        CHECK(c.box.lx == 10);
        CHECK(c.box.shearOffset == 0);
        CHECK(c.store.size() == 1);
        CHECK(c.sceneState.empty());
    }

    TEST_CASE("damaged configurations are refused with the line") {
        const PeriodicBox box{10, 10, true};
        const std::string good = formatConfiguration(test::randomGas(5, box, 1), box, {});
        CHECK(errorOf(good).empty());
        CHECK(errorOf(good.substr(0, good.size() / 2)).find("bad.config:") != std::string::npos);
        CHECK(errorOf("dem2d-configuration 3\n").find("unsupported configuration version 3") != std::string::npos);
        CHECK(errorOf("hello\n").find("not a dem2d configuration file") != std::string::npos);
        CHECK(errorOf("dem2d-configuration 2\nbox 10 10 0 1 0\n").find("no Lees-Edwards images") != std::string::npos);
        CHECK(errorOf("dem2d-configuration 2\nbox 10 10 1 nan 0\n").find("bad.config:2") != std::string::npos);
        CHECK(errorOf("dem2d-configuration 2\nbox 10 10 1 0 0\ngrains 1\n0 0 1e999 1 0 0 0 0.5 1\n").find("bad.config:4") !=
              std::string::npos);
        CHECK(errorOf("dem2d-configuration 2\nbox 10 10 1 0 0\ngrains 1\n0 1 1 1 0 0 0 0.5 1\n").find("mass 0") !=
              std::string::npos);
        CHECK(errorOf("dem2d-configuration 1\nbox -1 10 1\n").find("bad.config:2") != std::string::npos);
    }
}
