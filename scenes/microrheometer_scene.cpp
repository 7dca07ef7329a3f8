// The micro-rheometer's own summary entries.
#include "microrheometer_scene.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "analysis/block_estimators.hpp"
#include "analysis/profile_fits.hpp"
#include "io/toml_output.hpp"

namespace dem2d {

double layeringOrder(std::span<const double> z) {
    if (z.empty()) return std::nan("");
    double best = 0;
    for (int k = 0; k <= 20; ++k) {
        const double q = 2 * std::numbers::pi / (0.75 + 0.02 * k);
        double c = 0, s = 0;
        for (const double zk : z) c += std::cos(q * zk), s += std::sin(q * zk);
        best = std::max(best, std::hypot(c, s));
    }
    return best / static_cast<double>(z.size());
}

void MicrorheometerScene::sample(const Simulation& sim, Measurements& m) const {
    ShearCellScene::sample(sim, m);
    const ParticleStore& s = sim.store();
    const double middle = 0.5 * (sim.walls()->bottom.z + sim.walls()->top.z);
    const double core = profile_.shearCell.hM - 0.5 * profile_.shearCell.lineWidth;
    std::vector<double> z;
    for (std::size_t k = 0; k < s.size(); ++k)
        if (s.kind[k] == GrainKind::Free && std::abs(s.z[k] - middle) < core) z.push_back(s.z[k] - middle);
    m.add(sampled::c_bandLayering, layeringOrder(z));
}

void MicrorheometerScene::summarizeBand(const std::vector<double>& z, const ProfileColumn& Y,
                                        const ProfileColumn& gammadot, const SlabProfiles::BlockValues& blocks,
                                        double blockTime, toml::table& out) const {
    const ShearCellSettings& cell = profile_.shearCell;
    (void)Y;  // yield_band_measured: ShearCellScene::measuredYields
    out.insert("gammadot_m_per_t0", significant(valueAt(z, gammadot.mean, 0.0), 6));
    // block by block: the core between the lines, and a window of 2 d just outside each
    // line (the edge slopes of R, the packing beside the band)
    const BandWindows w = bandWindows(cell.hM, cell.lineWidth);
    const double core = w.core;
    const std::size_t ux = columnIndex(blocks, "ux_d_per_t0");
    const std::vector<double> inner = slopePerBlock(blocks, ux, z, 0.0, w.core);
    const std::vector<double> outer = slopePerBlock(blocks, ux, z, w.besideLow, w.besideHigh);
    insertBlockMeasure(out, "gammadot_m_core_per_t0", inner, blockTime);
    insertBlockMeasure(out, "gammadot_beside_band_per_t0", outer, blockTime);
    // R on magnitudes (PHYSICS.md: |gammadot| outside over |gammadot| inside); with Y_m < 0 the two
    // slopes have opposite signs
    const MeanError r = jackknifeRatio(outer, inner), rInverse = jackknifeRatio(inner, outer);
    insertMeasured(out, "R_edge_outer_over_inner", std::abs(r.mean), r.error);
    insertMeasured(out, "R_edge_inner_over_outer", std::abs(rInverse.mean), rInverse.error);
    for (const char* name : {"phi", "Z", "sliding_fraction"}) {
        const std::size_t c = columnIndex(blocks, name);
        insertBlockMeasure(out, std::string(name) + "_band", windowMeanPerBlock(blocks, c, z, 0.0, core), blockTime);
        insertBlockMeasure(out, std::string(name) + "_beside_band",
                           windowMeanPerBlock(blocks, c, z, w.besideLow, w.besideHigh), blockTime);
    }
    out.insert("profile_blocks", static_cast<std::int64_t>(blocks.blocks));
    out.insert("profile_block_time_t0", significant(blockTime, 6));
}

}  // namespace dem2d
