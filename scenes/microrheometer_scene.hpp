// The micro-rheometer (paper, Fig. 2a): the shear cell plus its band, two lines of grains at
// mid-gap +- H_m whose opposite x forces set the band's yield parameter Y_m.
#pragma once

#include <span>

#include "shear_cell_scene.hpp"

namespace dem2d {

// How layered the grains of the band's core are: max over q of |sum_k exp(i q z_k)| / N over the
// core's N grains (z from mid-gap), q = 2 pi / lambda for layer spacings lambda from 0.75 to 1.15 d
// (21 values): ~ N^-1/2 for a disordered band, -> 1 for rows of grains parallel to the lines.
double layeringOrder(std::span<const double> z);

class MicrorheometerScene : public ShearCellScene {
public:
    static constexpr SceneTraits c_traits{"microrheometer", ShearCellScene::c_traits.stateRule,
                                          ShearCellScene::c_traits.steadyObservable};
    explicit MicrorheometerScene(const RunProfile& profile) : ShearCellScene(profile, c_traits) {}

protected:
    bool hasBand() const override { return true; }
    const SampledObservable& regionObservable() const override { return sampled::c_gammadotBand; }
    // yield_band_measured (inside the lines), gammadot_m (at the middle), and from the blocks: the
    // core's slope, the slope beside the band, R at the band edge, phi, Z and sliding fraction in the
    // core and beside it.
    void summarizeBand(const std::vector<double>& z, const ProfileColumn& Y, const ProfileColumn& gammadot,
                       const SlabProfiles::BlockValues& blocks, double blockTime, toml::table& summary) const override;
    // the shear cell's observables and band_layering, the band's layering order parameter
    void sample(const Simulation& sim, Measurements& m) const override;
};

}  // namespace dem2d
