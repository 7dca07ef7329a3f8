// The micro-rheometer's own summary entries.
#include "microrheometer_scene.hpp"

#include <cmath>

#include "analysis/profile_fits.hpp"
#include "io/toml_output.hpp"

namespace dem2d {

void MicrorheometerScene::summarizeBand(const std::vector<double>& z, const ProfileColumn& Y,
                                        const ProfileColumn& gammadot, toml::table& out) const {
    const ShearCellSettings& cell = profile_.shearCell;
    double ym = 0, ym2 = 0, n = 0;
    for (std::size_t k = 0; k < z.size(); ++k)
        if (std::abs(z[k]) < cell.hM - 0.5 * cell.lineWidth && std::isfinite(Y.mean[k]))
            ym += Y.mean[k], ym2 += Y.error[k] * Y.error[k], ++n;
    if (n > 0) insertMeasured(out, "yield_band_measured", ym / n, std::sqrt(ym2) / n);
    out.insert("gammadot_m_per_t0", significant(valueAt(z, gammadot.mean, 0.0), 6));
}

}  // namespace dem2d
