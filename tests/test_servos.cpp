// The scenes' servos and controllers do what they promise: the Lees-Edwards height servo brings
// sigma_zz to the imposed P, the yield controller sets P_b and the line force from the averaged wall
// shear stress and the cell reaches its targets, and a pressure-controlled wall pair answers a
// load step as the damped oscillator its mass, damping and the packing's stiffness predict.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <sstream>

#include "analysis/profile_fits.hpp"
#include "profile/profile_loader.hpp"
#include "run_fixtures.hpp"
#include "scenes/height_servo.hpp"
#include "scenes/scene.hpp"
#include "scenes/shear_cell_scene.hpp"
#include "scenes/yield_controller.hpp"
#include "test_profiles.hpp"

using namespace dem2d;

namespace {

double number(const toml::table& t, const char* key) { return t[key].value_or(std::nan("")); }

}  // namespace

TEST_SUITE("physics") {
    TEST_CASE("the Lees-Edwards height servo brings sigma_zz to the imposed normal stress") {
        // a packing made at P = 1 sheared at P = 2: the box must shrink until -sigma_zz = 2 (averaged
        // over 60 t0 after a 20 t0 transient; 4 block errors)
        REQUIRE(test::runText("servo-packing", test::profiles::packing150) == 0);
        const std::string state = (test::scratchDir("servo-packing") / "run" / "final.config").string();
        REQUIRE(test::runText("servo-le", test::profiles::servoShearBox, {"scene.initial_configuration=" + state, "scene.pressure=2.0"}) == 0);
        const toml::table s = test::readSummary("servo-le");
        const double p = number(s, "pressure_box_Pw"), error = number(s, "pressure_box_Pw_err");
        CAPTURE(p);
        CAPTURE(error);
        MESSAGE("height servo: -sigma_zz = " << p << " +- " << error << " P_w for P = 2");
        CHECK(std::abs(p - 2.0) < 4 * error);
        // it started from the packing's stress (P = 1) and the servo brought it to 2; only the height moves
        std::istringstream series(test::readText(test::scratchDir("servo-le") / "run" / "timeseries.csv"));
        std::string header, first;
        std::getline(series, header);
        std::getline(series, first);
        const double startPressure = std::stod(first.substr(first.find(',', first.find(',', first.find(',', first.find(',') + 1) + 1) + 1) + 1));
        CAPTURE(startPressure);
        CHECK(std::abs(startPressure - 1.0) < 0.2);
        const Configuration before = readConfiguration(state);
        const Configuration after = readConfiguration((test::scratchDir("servo-le") / "run" / "final.config").string());
        CHECK(after.box.lx == before.box.lx);
        CHECK(after.box.lz != before.box.lz);
    }

    TEST_CASE("at lees_edwards.control = volume the box keeps its height and the pressure is measured not imposed") {
        // the same packing (made at P = 1) and the same request of P = 2 as above, at fixed volume:
        // the height stays bitwise, and the pressure is whatever the sheared packing at its packing
        // fraction has (measured 4.3 +- 0.9: at fixed volume near jamming the pressure swings by
        // tens of per cent, so no bound on it here), and I is reported from that measured pressure;
        // the LAMMPS comparison (tests/lammps_rheology.sh) checks the fixed-volume physics itself
        REQUIRE(test::runText("volume-packing", test::profiles::packing150) == 0);
        const std::string state = (test::scratchDir("volume-packing") / "run" / "final.config").string();
        REQUIRE(test::runText("volume-le", test::profiles::servoShearBox,
                              {"scene.initial_configuration=" + state, "scene.pressure=2.0", "lees_edwards.control=volume"}) == 0);
        const toml::table s = test::readSummary("volume-le");
        const double p = number(s, "pressure_box_Pw");
        CAPTURE(p);
        CHECK(p > 0);
        const double rho = 1 / (std::numbers::pi / 4);  // grain mass 1 per unit-diameter disk
        CHECK(number(s, "inertial_number") ==
              doctest::Approx(number(s, "shear_rate_per_t0") / std::sqrt(p / rho)).epsilon(1e-5));
        CHECK(s["lees_edwards_control"].value_or(std::string()) == "volume");
        CHECK_FALSE(s.contains("height_servo_response_time_t0"));
        CHECK_FALSE(s.contains("pressure_settled"));
        const Configuration before = readConfiguration(state);
        const Configuration after = readConfiguration((test::scratchDir("volume-le") / "run" / "final.config").string());
        CHECK(after.box.lx == before.box.lx);
        CHECK(after.box.lz == before.box.lz);
    }

    TEST_CASE("the yield controller reaches the targets Y_b and Y_m in a micro-rheometer") {
        // Under the stress drive the wall shear stress is imposed, so the controller's input is
        // exact: P_b = tau / (mu_c Y_b) and the line force follow, and the profile's Y (the
        // Irving-Kirkwood stress of the slabs, an independent measurement) must equal the targets.
        // Tolerance 0.002: the slabs' stress deviates from the momentum balance by ~3e-4 (kinetic
        // part, slab edges); a wrong factor in the controller (mu_c, L_x, the layer count, a sign)
        // moves Y by far more than that.
        REQUIRE(test::runText("controller-run", test::profiles::controllerMicrorheometer,
                              {"shear_cell.drive=stress", "shear_cell.shear_stress=0.3",
                               "shear_cell.measurement_controller_time=30.0"}) == 0);
        const toml::table s = test::readSummary("controller-run");
        const double yb = number(s, "yield_bulk_measured"), ym = number(s, "yield_band_measured");
        CAPTURE(yb);
        CAPTURE(ym);
        MESSAGE("controller (stress drive): Y_b = " << yb << ", Y_m = " << ym);
        CHECK(std::abs(yb - 0.8) < 0.002);
        CHECK(std::abs(ym + 0.3) < 0.002);
        // P_b = tau / (mu_c Y_b) with the run's mu_c (the committed calibration's: the profile leaves it at 0)
        CHECK(number(s, "mu_c") == 0.2627);
        CHECK(number(s, "bulk_pressure_measured_Pw") == doctest::Approx(0.3 / (number(s, "mu_c") * 0.8)).epsilon(0.002));
        CHECK(s["steady_state"].value_or(false));
        // the wall normal stress stays P_w: the layers' forces add up to zero
        CHECK(std::abs(number(s, "wall_normal_stress_Pw") - 1.0) < 4 * number(s, "wall_normal_stress_Pw_err") + 1e-3);

        // Under the velocity drive a 206-grain cell's wall stress wanders (by tens of per cent over
        // 60 t0) and the averaging controller lags it: the set points are then missed, and the run
        // must say so rather than call itself steady. Frozen at the end of the transient, P_b is the
        // controller's by the momentum balance (1 %: the slabs' stress, as above, plus the walls'
        // inertia over 60 t0).
        REQUIRE(test::runText("controller-velocity", test::profiles::controllerMicrorheometer, {"shear_cell.measurement_controller_time=30.0"}) == 0);
        const toml::table v = test::readSummary("controller-velocity");
        const double vb = number(v, "yield_bulk_measured");
        CAPTURE(vb);
        if (std::abs(vb - 0.8) > 0.01) {
            CHECK_FALSE(v["steady_state"].value_or(true));
            CHECK(v["steady_state_failed"].value_or(std::string()).find("yield_bulk") != std::string::npos);
        }
        REQUIRE(test::runText("controller-frozen", test::profiles::controllerMicrorheometer, {"shear_cell.measurement_controller_time=0.0"}) == 0);
        const toml::table f = test::readSummary("controller-frozen");
        CHECK(number(f, "bulk_pressure_setpoint_Pw") == doctest::Approx(number(f, "bulk_pressure_measured_Pw")).epsilon(0.01));
    }

    TEST_CASE("the height servo answers sigma_zz at once -- proportionally -- within its cap and never faster than 2 steps") {
        HeightServoSettings settings;
        settings.targetPressure = 2.0;
        settings.knOverP = 5e3;
        settings.responseTime = 0.01;
        settings.maxRate = 1e-2;
        settings.dt = 1e-3;
        HeightServo servo(settings);
        // over-pressed by 10 %: expand at 0.1 / (k_n/P * T)
        CHECK(servo.update(-2.2) == doctest::Approx(0.1 / (5e3 * 0.01)).epsilon(1e-12));
        // under-pressed by 5 %: compress; at the target: nothing
        CHECK(servo.update(-1.9) == doctest::Approx(-0.05 / (5e3 * 0.01)).epsilon(1e-12));
        CHECK(servo.update(-2.0) == 0.0);
        CHECK(servo.saturatedSteps() == 0);
        // far off, the rate is the cap, with the error's sign, and the step is counted as saturated
        CHECK(servo.update(-200.0) == 1e-2);
        CHECK(servo.update(0.0) == -1e-2);  // -1 / (5e3 * 0.01) = -0.02 is beyond the cap
        CHECK(servo.update(5.0) == -1e-2);
        CHECK(servo.saturatedSteps() == 3);
        CHECK(servo.steps() == 6);
        // a response time shorter than two steps is two steps: the loop gain per step
        // (k_n/P) rate dt / error stays below 1 for any profile value
        settings.responseTime = 1e-6;
        settings.maxRate = 1.0;
        HeightServo fast(settings);
        CHECK(fast.responseTime() == 2e-3);
        CHECK(fast.update(-2.2) * settings.dt * settings.knOverP / 0.1 == doctest::Approx(0.5));
    }

    TEST_CASE("the height servo's loop settles without overshoot on a stiff elastic packing at any time step") {
        // The plant: a packing whose sigma_zz / P changes by (K/P) times the strain, K = 0.9 k_n (the
        // stiffest an affine strain of disks can be). The discrete loop p_{n+1} - 1 = (1 - G)(p_n - 1),
        // G = (K/k_n) dt / T <= 0.45: monotone, and within 1e-6 after ~30 / G steps.
        for (const double dt : {1e-5, 1e-3, 1e-1}) {
            HeightServoSettings settings;
            settings.knOverP = 1e4;
            settings.responseTime = 1e-3;
            settings.maxRate = 1e9;
            settings.dt = dt;
            HeightServo servo(settings);
            double p = 1.3, previous = 1.3;
            bool monotone = true;
            for (int k = 0; k < 20000; ++k) {
                p -= 0.9 * settings.knOverP * servo.update(-p) * dt;
                monotone = monotone && p <= previous && p >= 1.0 - 1e-12;
                previous = p;
            }
            CAPTURE(dt);
            CHECK(monotone);
            CHECK(std::abs(p - 1) < 1e-6);
        }
    }

    TEST_CASE("the yield controller averages tau over controller_time and sets P_b -- the layers and the lines") {
        ShearCellSettings cell;
        cell.lx = 10;
        cell.muC = 0.28;
        cell.yieldBulk = 0.9;
        cell.yieldBand = -0.5;
        cell.hM = 2;
        cell.controllerTime = 2.0;
        YieldController controller(cell, 1.0);
        BodyForceBands bands;
        bands.lines = true;
        CHECK(controller.bulkPressure() == 1.0);  // starts where the bands exert nothing
        const double tau = 0.35, dt = 0.01, start = controller.averagedShearStress();
        for (int k = 0; k < 200; ++k) controller.update(tau, dt, bands);  // one controller time
        // exponential average: (1 - dt / T)^(T / dt) of the initial mismatch is left, ~ e^-1
        const double left = (controller.averagedShearStress() - tau) / (start - tau);
        CHECK(left == doctest::Approx(std::pow(1 - dt / 2.0, 200)).epsilon(1e-12));
        CHECK(left == doctest::Approx(std::exp(-1.0)).epsilon(0.01));
        for (int k = 0; k < 4000; ++k) controller.update(tau, dt, bands);
        const double pb = tau / (0.28 * 0.9);
        CHECK(controller.bulkPressure() == doctest::Approx(pb).epsilon(1e-8));
        CHECK(bands.layerForce == doctest::Approx((pb - 1.0) * 10).epsilon(1e-8));
        CHECK(bands.lineForce == doctest::Approx((tau - (-0.5) * 0.28 * pb) * 10).epsilon(1e-8));
        CHECK(controller.acting());
        controller.freeze();
        CHECK_FALSE(controller.acting());  // the scene then skips update() altogether
        const double lineBefore = bands.lineForce;
        controller.update(2 * tau, dt, bands);
        CHECK(controller.bulkPressure() == doctest::Approx(pb).epsilon(1e-8));  // frozen
        CHECK(bands.lineForce == lineBefore);  // exactly: the frozen bands are recomputed, not moved
        // with measurement_controller_time the frozen controller keeps averaging, over that time:
        // after a step of tau, the mismatch left after n steps is (1 - dt/T_m)^n
        cell.measurementControllerTime = 50.0;
        YieldController measuring(cell, 1.0, tau);
        measuring.freeze();
        CHECK(measuring.acting());
        for (int k = 0; k < 5000; ++k) measuring.update(1.2 * tau, dt, bands);  // one T_m
        const double leftMeasuring = (measuring.averagedShearStress() - 1.2 * tau) / (tau - 1.2 * tau);
        CHECK(leftMeasuring == doctest::Approx(std::pow(1 - dt / 50.0, 5000)).epsilon(1e-10));
        CHECK(measuring.bulkPressure() == doctest::Approx(measuring.averagedShearStress() / (0.28 * 0.9)).epsilon(1e-12));
        // Y_m follows: tau - line force / L_x = Y_m mu_c P_b at every step
        CHECK((measuring.averagedShearStress() - bands.lineForce / 10) ==
              doctest::Approx(-0.5 * 0.28 * measuring.bulkPressure()).epsilon(1e-12));
        cell.measurementControllerTime = 0.0;
        // started from a carried average, P_b is already the target's
        const YieldController carried(cell, 1.0, tau);
        CHECK(carried.bulkPressure() == doctest::Approx(pb).epsilon(1e-12));
    }
}

TEST_SUITE("physics") {
    TEST_CASE("the walls answer a pressure step as a damped oscillator of the predicted period") {
        // Exactly solvable: N columns, each a free grain between a bottom and a top wall grain, all
        // contacts vertical, frictionless and elastic (e = 1). A symmetric load step moves the walls
        // oppositely and leaves the grains at rest in the middle, so each wall of mass M hangs on N
        // springs k_n: M z'' = -N k_n (z - z_inf) - c z'. The gap is a damped oscillator of angular
        // frequency sqrt(N k_n / M - (c / 2M)^2), decay rate c / 2M and static change
        // 2 dP L_x / (N k_n). Velocity Verlet at ~1400 steps per period errs by ~1e-6 on the spring;
        // the dashpot, a velocity-dependent force, enters it at first order in gamma dt = 4e-4: the
        // tolerances are 1e-3.
        ContactSettings law;
        law.kn = 1e4;
        law.ktOverKn = 0.5;
        law.restitution = 1.0;
        law.friction = 0.0;
        const ContactParams contact = deriveContactParams(law, 1.0);
        const int columns = 10;
        const double lx = 10.0, rWall = 0.5, rFree = 0.45, load = 1.0 * lx, loadStep = 0.2 * lx;
        const double overlap0 = load / columns / law.kn;  // static overlap of each contact under the load
        const double zFree = rWall + rFree - overlap0, zTop = 2 * zFree;
        ParticleStore store;
        WallPair walls;
        for (int k = 0; k < columns; ++k) {
            GrainState g;
            g.x = k + 0.5;
            g.radius = rWall;
            g.mass = 0;
            g.kind = GrainKind::Wall;
            walls.bottom.grainIds.push_back(store.id[store.add(g)]);
            g.z = zTop;
            walls.top.grainIds.push_back(store.id[store.add(g)]);
            g.z = zFree;
            g.radius = rFree;
            g.mass = 1;
            g.kind = GrainKind::Free;
            store.add(g);
        }
        const double mass = 1000, damping = 2000;
        walls.top.z = zTop;
        for (RigidWall* w : {&walls.bottom, &walls.top}) w->mass = mass, w->damping = damping;
        walls.bottom.appliedFz = load + loadStep;  // the step: both walls pushed harder toward the grains
        walls.top.appliedFz = -(load + loadStep);
        StepSettings step;
        step.dt = timeStep(contact, 50);
        step.guards = GuardLimits{0.1, 1e3};
        Simulation sim(std::move(store), PeriodicBox{lx, 10.0, false}, contact, step);
        sim.attachWalls(walls);
        std::vector<double> t, g;
        const double g0 = sim.walls()->gap();
        while (sim.time() < 3.0) {
            sim.run(10);
            t.push_back(sim.time());
            g.push_back(sim.walls()->gap());
        }
        const double omega0 = std::sqrt(columns * law.kn / mass), gamma = damping / (2 * mass);
        const double omegaPredicted = std::sqrt(omega0 * omega0 - gamma * gamma);
        const double gInfPredicted = g0 - 2 * loadStep / (columns * law.kn);
        // g(t) = g_inf + A exp(-gamma t) cos(omega t + phase)
        const ModelFunction model = [](const Eigen::VectorXd& p, double x) {
            return p[0] + p[1] * std::exp(-p[2] * x) * std::cos(p[3] * x + p[4]);
        };
        Eigen::VectorXd start(5);
        start << gInfPredicted * (1 + 1e-6), (g0 - gInfPredicted) * 0.9, 1.2 * gamma, 0.9 * omegaPredicted, 0.0;
        const FitResult fit = fitLevenbergMarquardt(model, t, g, {}, start);
        REQUIRE(fit.converged);
        const double omega = std::abs(fit.parameters[3]), decay = fit.parameters[2];
        MESSAGE("walls: omega = " << omega << " (predicted " << omegaPredicted << ") 1/t0, decay " << decay
                                  << " (predicted " << gamma << ") 1/t0, static gap change " << g0 - fit.parameters[0]
                                  << " (predicted " << g0 - gInfPredicted << ") d");
        CHECK(std::abs(omega / omegaPredicted - 1) < 1e-3);
        CHECK(std::abs(decay / gamma - 1) < 1e-3);
        CHECK(std::abs((g0 - fit.parameters[0]) / (g0 - gInfPredicted) - 1) < 1e-4);
        // the grains stayed where they were (the antisymmetric mode does not move them)
        for (std::size_t k = 0; k < sim.store().size(); ++k)
            if (sim.store().kind[k] == GrainKind::Free) CHECK(std::abs(sim.store().z[k] - zFree) < 1e-9);
    }
}
