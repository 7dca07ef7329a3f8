// Homogeneous shear in a Lees-Edwards periodic box at imposed inertial number, with a height
// servo on sigma_zz = P: the periodic packing plus moving images and the servo.
#pragma once

#include "height_servo.hpp"
#include "periodic_packing_scene.hpp"

namespace dem2d {

class LeesEdwardsScene : public PeriodicPackingScene {
public:
    static constexpr SceneTraits c_traits{
        "lees_edwards",
        "kept: positions, spins, contact springs, box and image offset; set: the state's mean flow replaced by the "
        "imposed affine shear, the images' velocity, the height servo (held at control = volume)",
        sampled::c_shearStressBox.name};
    explicit LeesEdwardsScene(const RunProfile& profile) : PeriodicPackingScene(profile, c_traits) {}
    // Imposes gammadot = I sqrt(P / rho) / d: the images move, and the affine profile
    // gammadot (z - lz/2) is added to the velocities (at rest after preparation, or with the
    // state's own mean flow removed by fromState).
    void begin(Simulation& sim) override;
    // Height servo (height_servo.hpp): the box height follows sigma_zz toward P, read at every
    // step, with a response time of lees_edwards.servo_response contact times and a strain rate of
    // at most lees_edwards.servo_max_rate times the shear rate; none at lees_edwards.control = volume.
    void addOperations(Operations& ops, Simulation& sim, RunPhases phases) override;
    void load(FieldReader& r, Simulation& sim) override;
    SceneReadings readings(const Simulation& sim) const override { return {sim.shearRate()}; }
    // the periodic packing's observables and mu (sigma_xz / -sigma_zz of the sample)
    void sample(const Simulation& sim, Measurements& m) const override;
    void summarize(const Simulation& sim, const Measurements& m, toml::table& summary) const override;
    // the box's strain, and the box pressure at the imposed normal stress (no check at fixed volume)
    SceneVerdict verdict(const Simulation& sim, const Measurements& m) const override;

private:
    std::vector<SettleCheck> settleChecks(const Measurements& m) const;
    bool servoed() const;  // lees_edwards.control = pressure
    double shearRate() const;
    HeightServoSettings servoSettings() const;
    HeightServo servo_;
};

}  // namespace dem2d
