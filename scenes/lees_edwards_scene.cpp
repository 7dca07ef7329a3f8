// The Lees-Edwards scene.
#include "lees_edwards_scene.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "analysis/blocking_analysis.hpp"
#include "core/reduced_units.hpp"
#include "io/checkpoint_file.hpp"
#include "io/toml_output.hpp"

namespace dem2d {

double LeesEdwardsScene::shearRate() const {
    // imposed I = gammadot d / sqrt(P / rho), rho = m / (pi d^2 / 4)
    const double rho = grainDensity(profile_.scene.grainMass);
    return profile_.leesEdwards.inertialNumber * std::sqrt(profile_.scene.pressure / rho);
}

HeightServoSettings LeesEdwardsScene::servoSettings() const {
    HeightServoSettings servo;
    servo.targetPressure = profile_.scene.pressure;
    servo.knOverP = contact_.stiffnessScale / profile_.scene.pressure;  // Hertz: its stiffness at the unit force
    servo.responseTime = profile_.leesEdwards.servoResponse * contact_.collisionTime;
    servo.maxRate = profile_.leesEdwards.servoMaxRate * shearRate();
    servo.dt = step_.dt;
    return servo;
}

bool LeesEdwardsScene::servoed() const { return profile_.leesEdwards.control == LeesEdwardsControl::Pressure; }

void LeesEdwardsScene::begin(Simulation& sim) {
    const double gammadot = shearRate();
    sim.setShearRate(gammadot);
    ParticleStore& s = sim.store();
    for (std::size_t k = 0; k < s.size(); ++k) s.vx[k] += gammadot * (s.z[k] - 0.5 * sim.box().lz);
    sim.refreshForces();
    sim.trackStressZZ(servoed());
    servo_ = HeightServo(servoSettings());
}

void LeesEdwardsScene::addOperations(Operations& ops, Simulation& sim, RunPhases) {
    if (!servoed()) return;  // fixed volume: the height stays
    // sigma_zz at the end of the last step, from the step's own sums; the rate is applied at this
    // step, smoothly (an affine strain of every contact by one step's worth)
    ops.add({"height_servo", StepPoint::Before, Trigger::everyStep(), [this, &sim](std::uint64_t) {
                 sim.deformAffinely(1.0, 1.0 + servo_.update(sim.stressZZ()) * sim.dt());
             }});
}

// The servo keeps nothing between steps but its counters: a restart re-creates sigma_zz exactly
// (trackStressZZ sums the restored velocities as the kick did).
void LeesEdwardsScene::load(FieldReader&, Simulation& sim) {
    // the images move at the imposed rate: a checkpoint whose box says otherwise is not this profile's run
    if (!(std::abs(sim.shearRate() - shearRate()) <= 1e-9 * shearRate()))
        throw CheckpointError(fmt::format("checkpoint box.shear_velocity: a shear rate of {} per t0, but the profile's "
                                          "lees_edwards.inertial_number imposes {}",
                                          sim.shearRate(), shearRate()));
    sim.trackStressZZ(servoed());
    servo_ = HeightServo(servoSettings());
}

void LeesEdwardsScene::sample(const Simulation& sim, Measurements& m) const {
    PeriodicPackingScene::sample(sim, m);
    m.add(sampled::c_mu, m.at(sampled::c_shearStressBox).back() / m.at(sampled::c_pressureBox).back());
}

void LeesEdwardsScene::summarize(const Simulation& sim, const Measurements& m, toml::table& summary) const {
    PeriodicPackingScene::summarize(sim, m, summary);
    const MeanError p = m.blockMean(sampled::c_pressureBox);
    const MeanError muMean = m.blockMean(sampled::c_mu);
    insertMeasured(summary, std::string(sampled::c_mu.name), muMean.mean, muMean.error);
    const double rho = grainDensity(profile_.scene.grainMass);
    summary.insert("shear_rate_per_t0", sim.shearRate());
    summary.insert("inertial_number", significant(sim.shearRate() / std::sqrt(p.mean / rho), 6));
    summary.insert("strain_measured", significant(sim.shearRate() * m.measuredTime(), 6));
    summary.insert("lees_edwards_control", servoed() ? "pressure" : "volume");
    if (!servoed()) return;  // no servo, no imposed pressure to have settled to
    summary.insert("height_servo_response_time_t0", significant(servo_.responseTime(), 6));
    summary.insert("height_servo_max_rate_per_t0", significant(servoSettings().maxRate, 6));
    // how often the cap bound (this session's steps): near 0, the servo held P as designed
    if (servo_.steps() > 0)
        summary.insert("height_servo_saturated_fraction",
                       significant(static_cast<double>(servo_.saturatedSteps()) / static_cast<double>(servo_.steps()), 4));
    summary.insert("pressure_settled", settleChecks(m).front().ok);
}

SceneVerdict LeesEdwardsScene::verdict(const Simulation& sim, const Measurements& m) const {
    SceneVerdict v = PeriodicPackingScene::verdict(sim, m);
    v.settleChecks = settleChecks(m);
    return v;
}

std::vector<SettleCheck> LeesEdwardsScene::settleChecks(const Measurements& m) const {
    if (!servoed()) return {};  // fixed volume: the pressure is measured, not imposed
    // the height servo holds the imposed normal stress: if the averaged pressure is off by more than
    // 5 % and 2 blocking errors (honest for a drifting series, unlike the fixed blocks' error), the
    // run did not measure the state it was asked for (its transient was too short)
    const double imposed = profile_.scene.pressure;
    const BlockingEstimate pb = blockingAnalysis(m.at(sampled::c_pressureBox));
    const bool ok = std::abs(pb.mean - imposed) < std::max(0.05 * imposed, 2 * pb.error);
    return {{"pressure", ok,
             fmt::format("box pressure {:.4g} +- {:.2g} P_w for the imposed {:.4g} (within max(5 %, 2 errors))", pb.mean,
                         pb.error, imposed)}};
}

}  // namespace dem2d
