// Shear-cell construction (walls, grain insertion) and the yield-parameter controller.
#include "shear_cell_scene.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

namespace dem2d {

namespace {

// A periodic row of grains along x at height z; diameters from the distribution,
// spacing scaled so that the row closes on itself over lx.
std::vector<std::uint32_t> addWallRow(ParticleStore& store, double lx, double z, const PackingSceneSettings& scene,
                                      Random& random) {
    std::vector<double> diameters;
    double total = 0;
    while (total < lx) {
        diameters.push_back(random.uniform(scene.diameterMin, scene.diameterMax));
        total += diameters.back();
    }
    const double scale = lx / total;
    std::vector<std::uint32_t> ids;
    double x = 0;
    for (const double d : diameters) {
        GrainState g;
        g.x = x + 0.5 * d * scale;
        g.z = z;
        g.radius = 0.5 * d;
        g.mass = 0;  // moved as a rigid body, never by the integrator
        g.kind = GrainKind::Wall;
        x += d * scale;
        const std::size_t index = store.add(g);
        ids.push_back(store.id[index]);
    }
    return ids;
}

}  // namespace

ShearCellScene buildShearCell(const RunProfile& profile, Random& random) {
    const ShearCellSettings& cell = profile.shearCell;
    const PackingSceneSettings& scene = profile.scene;
    const double dMin = scene.diameterMin, dMax = scene.diameterMax;
    const double meanArea = std::numbers::pi / 4 * (dMax * dMax + dMax * dMin + dMin * dMin) / 3;
    const double lx = cell.lx;
    const double gap = cell.gap();
    const double wallSurface = 0.25 * (dMin + dMax);  // mean wall-grain radius

    ShearCellScene out;
    out.freeGrains = static_cast<std::size_t>(std::llround(cell.fillFraction * lx * gap / meanArea));
    const double insertHeight = static_cast<double>(out.freeGrains) * meanArea / (cell.insertFraction * lx);

    const std::vector<std::uint32_t> bottomIds = addWallRow(out.store, lx, 0.0, scene, random);
    const double topZ = 2 * wallSurface + insertHeight;
    const std::vector<std::uint32_t> topIds = addWallRow(out.store, lx, topZ, scene, random);

    // random sequential insertion between the walls, no overlap with grains or walls
    out.box = PeriodicBox{lx, topZ + 10, false};
    constexpr int c_attempts = 200000;
    for (std::size_t k = 0; k < out.freeGrains; ++k) {
        GrainState g;
        g.radius = 0.5 * random.uniform(dMin, dMax);
        g.mass = scene.grainMass;
        bool placed = false;
        for (int attempt = 0; attempt < c_attempts && !placed; ++attempt) {
            g.x = random.uniform(0, lx);
            g.z = random.uniform(wallSurface + g.radius, topZ - wallSurface - g.radius);
            placed = true;
            for (std::size_t j = 0; j < out.store.size() && placed; ++j) {
                double dx = g.x - out.store.x[j], dz = g.z - out.store.z[j];
                if (std::abs(dz) > 2 * dMax) continue;
                out.box.minimumImage(dx, dz);
                const double reach = g.radius + out.store.radius[j];
                placed = dx * dx + dz * dz >= reach * reach;
            }
        }
        if (!placed)
            throw std::runtime_error("cannot insert grain " + std::to_string(k) + " of the shear cell without overlap "
                                     "(lower shear_cell.insert_fraction)");
        out.store.add(g);
    }

    auto makeWall = [&](const std::vector<std::uint32_t>& ids, double z, double sign) {
        RigidWall w;
        w.grainIds = ids;
        w.z = z;
        w.mass = cell.wallMass > 0 ? cell.wallMass : static_cast<double>(ids.size()) * scene.grainMass;
        w.damping = cell.wallDamping;
        w.appliedFz = -sign * scene.pressure * lx;  // toward the grains
        if (cell.drive == ShearDrive::Velocity) {
            w.drive = WallDrive::Velocity;
            w.vx = sign * 0.5 * cell.wallSpeed;
        } else {
            w.drive = WallDrive::Force;
            w.appliedFx = sign * cell.shearStress * lx;
        }
        return w;
    };
    out.walls.bottom = makeWall(bottomIds, 0.0, -1.0);
    out.walls.top = makeWall(topIds, topZ, +1.0);

    out.bands.wallSurface = wallSurface;
    out.bands.layerThickness = cell.layerThickness;
    out.bands.layerForce = 0;
    out.bands.lineOffset = cell.hM;
    out.bands.lineWidth = cell.lineWidth;
    out.bands.lineForce = 0;
    out.bands.lines = cell.hasBand();
    return out;
}

YieldController::YieldController(const ShearCellSettings& cell, double wallPressure)
    : cell_(cell), wallPressure_(wallPressure) {
    // start where the bands exert nothing: P_b = P_w
    tauAverage_ = cell.muC * cell.yieldBulk * wallPressure;
    bulkPressure_ = wallPressure;
}

void YieldController::applyTo(BodyForceBands& bands) const {
    const double lx = cell_.lx;
    bands.layerForce = (bulkPressure_ - wallPressure_) * lx;
    const double tauBand = cell_.yieldBand * cell_.muC * bulkPressure_;
    bands.lineForce = cell_.hasBand() ? (tauAverage_ - tauBand) * lx : 0.0;
}

void YieldController::update(double wallShearStress, double dt, BodyForceBands& bands) {
    if (!frozen_) {
        tauAverage_ += (wallShearStress - tauAverage_) * std::min(1.0, dt / cell_.controllerTime);
        bulkPressure_ = std::max(0.0, tauAverage_) / (cell_.muC * cell_.yieldBulk);
    }
    applyTo(bands);
}

}  // namespace dem2d
