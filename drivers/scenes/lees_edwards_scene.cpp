// The Lees-Edwards scene.
#include "lees_edwards_scene.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "analysis/blocking_analysis.hpp"
#include "io/checkpoint_file.hpp"
#include "io/toml_output.hpp"

namespace dem2d {

double LeesEdwardsScene::shearRate() const {
    // imposed I = gammadot d / sqrt(P / rho), rho = m / (pi d^2 / 4)
    const double rho = profile_.scene.grainMass / (std::numbers::pi / 4);
    return profile_.leesEdwards.inertialNumber * std::sqrt(profile_.scene.pressure / rho);
}

std::string LeesEdwardsScene::stateRule() const {
    return "kept: positions, spins, contact springs, box and image offset; set: the state's mean flow replaced by "
           "the imposed affine shear, the images' velocity, the height servo";
}

void LeesEdwardsScene::begin(Simulation& sim) {
    const double gammadot = shearRate();
    sim.setShearRate(gammadot);
    ParticleStore& s = sim.store();
    for (std::size_t k = 0; k < s.size(); ++k) s.vx[k] += gammadot * (s.z[k] - 0.5 * sim.box().lz);
    sim.refreshForces();
}

void LeesEdwardsScene::beforeStep(Simulation& sim) {
    // sigma_zz is measured every height_servo_interval steps (it costs a pass over the grains); the
    // strain rate it asks for (expand when over-pressed) is applied at every step. Applied as one
    // jump per interval instead, each jump strains every contact at once by up to ten steps' worth,
    // which pumps a stiff packing: the speed/accuracy study measured mu 24 % and phi 0.007 too high
    // at I = 0.01 with n_c = 10 that way (docs/speed_accuracy.md).
    const auto interval = static_cast<std::uint64_t>(profile_.leesEdwards.heightServoInterval);
    if (sim.steps() % interval == 0) {
        const double mismatch = -sim.stress().zz / profile_.scene.pressure - 1;
        servoStrainRate_ = profile_.leesEdwards.heightServoRate * std::tanh(mismatch);
    }
    sim.deformAffinely(1.0, 1.0 + servoStrainRate_ * sim.dt());
}

void LeesEdwardsScene::save(FieldWriter& w) const { w.put("lees_edwards.servo_strain_rate", servoStrainRate_); }

void LeesEdwardsScene::load(FieldReader& r, Simulation&) {
    servoStrainRate_ = r.get<double>("lees_edwards.servo_strain_rate");
}

void LeesEdwardsScene::sample(const Simulation& sim, Measurements& m) const {
    PeriodicPackingScene::sample(sim, m);
    m.add("mu", m.at("shear_stress_box_Pw").back() / m.at("pressure_box_Pw").back());
}

void LeesEdwardsScene::summarize(const Simulation& sim, const Measurements& m, toml::table& summary) const {
    PeriodicPackingScene::summarize(sim, m, summary);
    const MeanError p = m.blockMean("pressure_box_Pw");
    const MeanError muMean = m.blockMean("mu");
    insertMeasured(summary, "mu", muMean.mean, muMean.error);
    const double rho = profile_.scene.grainMass / (std::numbers::pi / 4);
    summary.insert("shear_rate_per_t0", sim.shearRate());
    summary.insert("inertial_number", significant(sim.shearRate() / std::sqrt(p.mean / rho), 6));
    summary.insert("strain_measured", significant(sim.shearRate() * m.measuredTime(), 6));
    // the height servo holds the imposed normal stress: if the averaged pressure is off by more than
    // 5 % and 2 blocking errors (honest for a drifting series, unlike the fixed blocks' error), the
    // run did not measure the state it was asked for (its transient was too short)
    const double imposed = profile_.scene.pressure;
    const BlockingEstimate pb = blockingAnalysis(m.at("pressure_box_Pw"));
    summary.insert("pressure_settled", std::abs(pb.mean - imposed) < std::max(0.05 * imposed, 2 * pb.error));
}

}  // namespace dem2d
