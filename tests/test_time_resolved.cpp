// The instruments that tell drift from noise from the estimator (issue 22): the CSV table writer,
// the trend across blocks, the per-block estimators, Z and the sliding fraction in the slab
// profiles, the time-resolved profiles of a run and the realization statistics.
#include <doctest/doctest.h>

#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "analysis/block_estimators.hpp"
#include "analysis/stationarity.hpp"
#include "core/random.hpp"
#include "campaign/ensemble_stats.hpp"
#include "io/csv_table.hpp"
#include "run_fixtures.hpp"
#include "test_profiles.hpp"

using namespace dem2d;

TEST_SUITE("unit") {
    TEST_CASE("the CSV table writes shortest round-trip numbers -- quotes by RFC 4180 and refuses a short row") {
        CsvTable t({{"path", ""}, {"P", "Pw"}, {"n", ""}, {"ok", ""}, {"empty", ""}}, "a comment\nof two lines");
        t.addRow({std::string("runs/a,b \"c\""), 0.1, std::int64_t{3}, true, std::monostate{}});
        t.addRow({std::string("plain"), 1.0 / 3.0, std::int64_t{-1}, false, std::nan("")});
        const std::string text = t.text();
        CHECK(text.starts_with("# a comment\n# of two lines\npath,P_Pw,n,ok,empty\n"));
        CHECK(text.find("\"runs/a,b \"\"c\"\"\",0.1,3,true,\n") != std::string::npos);
        // 1/3 written so that it reads back to the same double
        const std::string third = CsvTable::field(1.0 / 3.0);
        CHECK(std::stod(third) == 1.0 / 3.0);
        CHECK(third.size() <= 18);
        CHECK(CsvTable::field(std::nan("")) == "nan");
        CHECK(CsvTable::field(-INFINITY) == "-inf");
        CHECK(CsvTable::quoted("a\nb") == "\"a\nb\"");
        CHECK_THROWS_AS(t.addRow({1.0, 2.0}), std::invalid_argument);
        CHECK(t.rowCount() == 2);
    }

    TEST_CASE("the trend across blocks finds a drift of known slope and none in white noise") {
        Random random(3);
        // 40 blocks of 500 t0: a drift of 1e-4 per t0 under noise of s.d. 0.05 per block mean; the
        // least-squares slope error is 0.05 / sqrt(sum (t - tbar)^2) = 0.05 / (500 sqrt(40 (40^2-1) / 12))
        const double expectedError = 0.05 / (500.0 * std::sqrt(40.0 * (40.0 * 40.0 - 1) / 12.0));
        int found = 0, falseAlarms = 0;
        for (int trial = 0; trial < 200; ++trial) {
            std::vector<double> drifting(40), flat(40);
            for (int b = 0; b < 40; ++b) {
                const double noise = 0.05 * std::sqrt(12.0) * (random.uniform(0, 1) - 0.5);
                drifting[b] = 1.0 + 1e-4 * (b + 0.5) * 500 + noise;
                flat[b] = 1.0 + noise;
            }
            const Trend d = trendOfBlockMeans(drifting, 500), f = trendOfBlockMeans(flat, 500);
            REQUIRE(d.defined());
            CHECK(d.slopeError == doctest::Approx(expectedError).epsilon(0.4));
            found += !d.stationary();
            falseAlarms += !f.stationary();
            if (trial == 0) CHECK(d.relativeDrift() == doctest::Approx(d.slope * 19500 / d.mean));
        }
        // slope / error = 1e-4 / 5.4e-5 ~ 1.8 per trial... so the power at 2 sigma is ~45 %; the
        // false-alarm rate at 2 sigma is ~5 % (t with 38 dof: 5.3 %)
        CHECK(found > 60);
        CHECK(falseAlarms < 25);
        // a series cut into blocks: an exact line is a trend of that slope with zero error
        std::vector<double> line(1000);
        for (int k = 0; k < 1000; ++k) line[k] = 2.0 + 0.01 * k * 0.1;  // sample time 0.1: slope 0.01 per t0
        const Trend l = trendOfSeries(line, 10, 0.1);
        CHECK(l.slope == doctest::Approx(0.01).epsilon(1e-9));
        CHECK(l.slopeError < 1e-12);
        CHECK_FALSE(trendOfBlockMeans(std::vector<double>{1.0, 2.0, 3.0}, 1.0).defined());  // fewer than 4 blocks
    }

    TEST_CASE("per-block estimators: window means -- two-sided slopes and the jackknife ratio") {
        SlabProfiles::BlockValues v;
        v.names = {"ux", "phi"};
        v.blocks = 3;
        v.slabs = 8;
        const std::vector<double> z{-3.5, -2.5, -1.5, -0.5, 0.5, 1.5, 2.5, 3.5};
        v.values.assign(v.blocks * v.slabs * 2, 0.0);
        // u_x = 0.1 b z inside |z| < 2, u_x = 0.3 z + 0.5 sign(z) outside (another slope, an offset);
        // phi = 0.8 + 0.01 b
        for (std::size_t b = 0; b < 3; ++b)
            for (std::size_t k = 0; k < 8; ++k) {
                const double zk = z[k];
                v.values[(b * 8 + k) * 2] = std::abs(zk) < 2 ? 0.1 * (b + 1.0) * zk : 0.3 * zk + (zk > 0 ? 0.5 : -0.5);
                v.values[(b * 8 + k) * 2 + 1] = 0.8 + 0.01 * b;
            }
        const auto inner = slopePerBlock(v, 0, z, 0.0, 2.0), outer = slopePerBlock(v, 0, z, 2.0, 4.0);
        for (std::size_t b = 0; b < 3; ++b) {
            CHECK(inner[b] == doctest::Approx(0.1 * (b + 1.0)));
            CHECK(outer[b] == doctest::Approx(0.3));  // each side's own intercept: the offset does not enter
        }
        const auto phi = windowMeanPerBlock(v, 1, z, 0.0, 2.0);
        CHECK(phi[2] == doctest::Approx(0.82));
        const MeanError m = meanOverBlocks(phi);
        CHECK(m.mean == doctest::Approx(0.81));
        CHECK(m.error == doctest::Approx(0.01 / std::sqrt(3.0)));
        // jackknife of sum(outer)/sum(inner) = 0.9 / 0.6 = 1.5; leave-one-out values 0.6/0.5, 0.6/0.4, 0.6/0.3
        const MeanError r = jackknifeRatio(outer, inner);
        CHECK(r.mean == doctest::Approx(1.5));
        const double l[3] = {1.2, 1.5, 2.0}, lm = (1.2 + 1.5 + 2.0) / 3;
        double s = 0;
        for (double x : l) s += (x - lm) * (x - lm);
        CHECK(r.error == doctest::Approx(std::sqrt(2.0 / 3.0 * s)));
        CHECK(columnIndex(v, "phi") == 1);
        CHECK_THROWS(columnIndex(v, "Z"));
    }

    TEST_CASE("slab profiles count contacts per grain and the sliding fraction in the slab of each free end") {
        ParticleStore s;
        for (const double z : {0.25, 0.75, 0.8}) {
            GrainState g;
            g.x = 1, g.z = z, g.radius = 0.5, g.mass = 1;
            s.add(g);
        }
        SlabProfiles p(0.0, 0.5, 2, 4.0, 2, 1);
        // three contacts: (0,1) sliding, (1,2) not, and (0, a wall grain) sliding: slab 0 holds grain 0
        // (2 contacts, both sliding), slab 1 grains 1 and 2 (3 contact ends, 1 sliding)
        std::vector<ContactSample> c{{0, -0.5, 0, 0, 0.25, 0.75, true, true, true},
                                     {0, -0.05, 0, 0, 0.75, 0.8, true, true, false},
                                     {0, 0.25, 0, 0, 0.25, 0.0, true, false, true}};
        for (int k = 0; k < 2; ++k) p.addSample(s, 0.0, 0.0, c, {});
        const auto columns = p.columns(0.3, 1.0);
        auto col = [&](const char* name) {
            for (const auto& cc : columns)
                if (cc.name == name) return cc;
            FAIL("no column");
            return columns.front();
        };
        CHECK(col("Z").mean[0] == 2.0);
        CHECK(col("Z").mean[1] == 1.5);
        CHECK(col("sliding_fraction").mean[0] == 1.0);
        CHECK(col("sliding_fraction").mean[1] == doctest::Approx(1.0 / 3.0));
        CHECK(col("mean_diameter_d").mean[1] == 1.0);
    }

    TEST_CASE("realization statistics: mean -- s.d. -- standard error and the runs' own errors") {
        toml::table a, b, c;
        a.insert("x", 1.0), a.insert("x_err", 0.1);
        b.insert("x", 2.0), b.insert("x_err", 0.3);
        toml::table blocking;
        blocking.insert("x_err", 0.2);
        c.insert("x", 3.0), c.insert("x_err", 9.0), c.insert("blocking", blocking);  // blocking wins
        const EnsembleStats e = ensembleStats({&a, &b, &c}, "x");
        CHECK(e.n == 3);
        CHECK(e.mean == 2.0);
        CHECK(e.sd == doctest::Approx(1.0));
        CHECK(e.sem == doctest::Approx(1.0 / std::sqrt(3.0)));
        CHECK(e.runError == doctest::Approx(std::sqrt((0.01 + 0.09 + 0.04) / 3)));
        CHECK(e.spreadOverRunError() == doctest::Approx(1.0 / std::sqrt(0.14 / 3)));
        CHECK(ensembleStats({&a}, "y").n == 0);
    }
}

TEST_SUITE("physics") {
    TEST_CASE("a run's time-resolved profiles average to its profiles -- and summary.toml has each trend") {
        REQUIRE(test::runText("time-resolved", test::profiles::timeResolvedPacking) == 0);
        const auto dir = test::scratchDir("time-resolved") / "run";
        // profiles_blocks.csv: block, t_start, t_end, z, then the columns; phi of each slab averaged
        // over the blocks is profiles.csv's phi
        std::istringstream in(test::readText(dir / "profiles_blocks.csv"));
        std::string line;
        std::vector<std::string> header;
        std::map<double, std::vector<double>> phiByZ;
        std::set<int> blocks;
        while (std::getline(in, line)) {
            if (line.starts_with("#")) continue;
            std::vector<std::string> cells;
            std::stringstream row(line);
            for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
            if (header.empty()) {
                header = cells;
                continue;
            }
            blocks.insert(std::stoi(cells[0]));
            phiByZ[std::stod(cells[3])].push_back(std::stod(cells[4]));
        }
        CHECK(header[4] == "phi");
        CHECK(blocks.size() == 5);
        const auto profiles = test::readProfiles("time-resolved");
        REQUIRE(profiles.at("phi").size() == phiByZ.size());
        std::size_t k = 0;
        for (const auto& [z, values] : phiByZ) {
            double mean = 0;
            for (double x : values) mean += x / static_cast<double>(values.size());
            CHECK(profiles.at("phi")[k] == doctest::Approx(mean).epsilon(1e-12));
            ++k;
        }
        const toml::table s = test::readSummary("time-resolved");
        CHECK(s["trend"]["pressure_box_Pw_slope_per_t0"].is_number());
        CHECK(s["trend"]["blocks"].value_or(0) == 5);
        CHECK(s["steady_state"].is_boolean());
    }
}
