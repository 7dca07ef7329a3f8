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

    TEST_CASE("damaged configurations are refused with the line") {
        const PeriodicBox box{10, 10, true};
        const std::string good = formatConfiguration(test::randomGas(5, box, 1), box, {});
        CHECK(errorOf(good).empty());
        CHECK(errorOf(good.substr(0, good.size() / 2)).find("bad.config:") != std::string::npos);
        CHECK(errorOf("dem2d-configuration 3\n").find("unsupported configuration version 3") != std::string::npos);
        CHECK(errorOf("hello\n").find("not a dem2d configuration file") != std::string::npos);
        CHECK(errorOf("dem2d-configuration 1\nbox -1 10 1\n").find("bad.config:2") != std::string::npos);
    }
}
