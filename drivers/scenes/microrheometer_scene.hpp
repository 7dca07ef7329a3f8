// The micro-rheometer (paper, Fig. 2a): the shear cell plus its band, two lines of grains at
// mid-gap +- H_m whose opposite x forces set the band's yield parameter Y_m.
#pragma once

#include "shear_cell_scene.hpp"

namespace dem2d {

class MicrorheometerScene : public ShearCellScene {
public:
    using ShearCellScene::ShearCellScene;
    std::string_view name() const override { return "microrheometer"; }

protected:
    bool hasBand() const override { return true; }
    const char* regionObservable() const override { return "gammadot_band_per_t0"; }
    // yield_band_measured (inside the lines) and gammadot_m (at the middle).
    void summarizeBand(const std::vector<double>& z, const ProfileColumn& Y, const ProfileColumn& gammadot,
                       toml::table& summary) const override;
};

}  // namespace dem2d
