// Shear-cell construction (walls, grain insertion), its start from a state, the controller's
// stages, and the cell's summary (wall stresses, measured Y_b, ell, gammadot_b).
#include "shear_cell_scene.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "analysis/block_estimators.hpp"
#include "analysis/fit_windows.hpp"
#include "analysis/profile_fits.hpp"
#include "analysis/stationarity.hpp"
#include "core/reduced_units.hpp"
#include "engine/stop_request.hpp"
#include "io/saved_structs.hpp"
#include "io/toml_output.hpp"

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

// The walls' mass, damping, load toward the grains and x drive, from the profile.
void configureWalls(WallPair& walls, const RunProfile& profile) {
    const ShearCellSettings& cell = profile.shearCell;
    for (const double sign : {-1.0, 1.0}) {
        RigidWall& w = sign < 0 ? walls.bottom : walls.top;
        w.mass = cell.wallMass > 0 ? cell.wallMass : static_cast<double>(w.grainIds.size()) * profile.scene.grainMass;
        w.damping = cell.wallDamping;
        w.appliedFz = -sign * profile.scene.pressure * cell.lx;  // toward the grains
        if (cell.drive == ShearDrive::Velocity) {
            w.drive = WallDrive::Velocity;
            w.vx = sign * 0.5 * cell.wallSpeed;
            w.appliedFx = 0;
        } else {
            w.drive = WallDrive::Force;
            w.appliedFx = sign * cell.shearStress * cell.lx;
        }
    }
}

// Distance from a wall's centre line to its surface: the mean wall-grain radius (reduced, d).
double wallSurface(const PackingSceneSettings& scene) { return 0.25 * (scene.diameterMin + scene.diameterMax); }

// Where the bands act (their forces are the controller's): layers next to the walls' surfaces,
// lines at mid-gap +- H_m when the cell has a band.
BodyForceBands bandsOf(const RunProfile& profile) {
    BodyForceBands bands;
    bands.wallSurface = wallSurface(profile.scene);
    bands.layerThickness = profile.shearCell.layerThickness;
    bands.lineOffset = profile.shearCell.hM;
    bands.lineWidth = profile.shearCell.lineWidth;
    bands.lines = profile.shearCell.hasBand();
    return bands;
}

}  // namespace

namespace {

double meanGrainArea(const PackingSceneSettings& scene) {
    const double dMin = scene.diameterMin, dMax = scene.diameterMax;
    return std::numbers::pi / 4 * (dMax * dMax + dMax * dMin + dMin * dMin) / 3;
}

}  // namespace

double shearCellFreeGrains(const RunProfile& profile) {
    const ShearCellSettings& cell = profile.shearCell;
    return std::round(cell.fillFraction * cell.lx * cell.gap() / meanGrainArea(profile.scene));
}

double shearCellWallGrains(const RunProfile& profile) {
    return 2 * std::ceil(profile.shearCell.lx / (0.5 * (profile.scene.diameterMin + profile.scene.diameterMax)) + 1);
}

GeneratedShearCell buildShearCell(const RunProfile& profile, Random& random) {
    const ShearCellSettings& cell = profile.shearCell;
    const PackingSceneSettings& scene = profile.scene;
    const double dMin = scene.diameterMin, dMax = scene.diameterMax;
    const double meanArea = meanGrainArea(scene);
    const double lx = cell.lx;
    const double surface = wallSurface(scene);

    GeneratedShearCell out;
    out.freeGrains = static_cast<std::size_t>(shearCellFreeGrains(profile));
    const double insertHeight = static_cast<double>(out.freeGrains) * meanArea / (cell.insertFraction * lx);

    const std::vector<std::uint32_t> bottomIds = addWallRow(out.store, lx, 0.0, scene, random);
    const double topZ = 2 * surface + insertHeight;
    const std::vector<std::uint32_t> topIds = addWallRow(out.store, lx, topZ, scene, random);

    // random sequential insertion between the walls, no overlap with grains or walls
    out.box = PeriodicBox{lx, topZ + 10, false};
    constexpr int c_attempts = 200000;
    for (std::size_t k = 0; k < out.freeGrains; ++k) {
        throwIfStopRequested();
        GrainState g;
        g.radius = 0.5 * random.uniform(dMin, dMax);
        g.mass = scene.grainMass;
        bool placed = false;
        for (int attempt = 0; attempt < c_attempts && !placed; ++attempt) {
            g.x = random.uniform(0, lx);
            g.z = random.uniform(surface + g.radius, topZ - surface - g.radius);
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

    out.walls.bottom.grainIds = bottomIds;
    out.walls.top.grainIds = topIds;
    out.walls.top.z = topZ;
    configureWalls(out.walls, profile);

    out.bands = bandsOf(profile);
    return out;
}


ShearCellScene::ShearCellScene(const RunProfile& profile, SceneTraits traits) : Scene(profile, traits) {}

void ShearCellScene::attachStages(Simulation& sim, const WallPair& walls, const SceneState& carried) {
    sim.attachWalls(walls);
    bands_ = bandsOf(profile_);
    bands_.lines = hasBand();
    const auto tau = carried.find(c_carriedShearStress);
    controller_ = tau == carried.end() ? YieldController(profile_.shearCell, profile_.scene.pressure)
                                       : YieldController(profile_.shearCell, profile_.scene.pressure, tau->second);
    controller_.applyTo(bands_);
    sim.setBodyForces(bands_);
}

std::unique_ptr<Simulation> ShearCellScene::generate(Random& random) {
    GeneratedShearCell cell = buildShearCell(profile_, random);
    auto sim = simulate(std::move(cell.store), cell.box);
    attachStages(*sim, cell.walls, {});
    return sim;
}

std::unique_ptr<Simulation> ShearCellScene::fromState(StartingState state) {
    Configuration& c = state.configuration;
    const ShearCellSettings& cell = profile_.shearCell;
    if (wallGrainCount(c.store) == 0 || c.box.periodicZ)
        throw SceneStateError(fmt::format("{}: a {} starts from a state with walls (a shear-cell or micro-rheometer "
                                          "state); this one has none (periodic packings and Lees-Edwards states "
                                          "start those scenes, or generate the cell: scene.initial_configuration = '')",
                                          state.source, name()));
    if (std::abs(c.box.lx - cell.lx) > 1e-9 * cell.lx)
        throw SceneStateError(fmt::format("{}: the state's period L_x = {} d differs from shear_cell.lx = {} d",
                                          state.source, c.box.lx, cell.lx));
    WallPair walls = wallsOfState(state);
    const double gap = walls.gap() - 2 * wallSurface(profile_.scene);
    if (std::abs(gap / cell.gap() - 1) > 0.1)
        throw SceneStateError(fmt::format(
            "{}: the state's gap between the wall surfaces is {:.4g} d, but this profile's 2 Delta + 2 (H_b + H_m) is "
            "{:.4g} d (more than 10 % apart: set shear_cell.h_b, h_m, layer_thickness to the state's geometry)",
            state.source, gap, cell.gap()));
    configureWalls(walls, profile_);
    c.box.lx = cell.lx;
    auto sim = simulate(std::move(c.store), c.box, std::move(c.contacts));
    attachStages(*sim, walls, c.sceneState);
    return sim;
}

void ShearCellScene::addOperations(Operations& ops, Simulation& sim, RunPhases phases) {
    const std::uint64_t* transientEnd = phases.transientEnd;
    ops.add({"yield_controller", StepPoint::After, Trigger::everyStep(), [this, &sim, transientEnd](std::uint64_t step) {
                 // after the transient the controller is frozen (the bands stay as they were, and the wall
                 // stress is not summed each step) unless measurement_controller_time keeps it acting; a run
                 // without a transient (measure.transient = 0) has no step that ends it: it freezes at its first
                 if (step > *transientEnd) controller_.freeze();
                 if (controller_.acting()) controller_.update(sim.walls()->shearStress(sim.box().lx), sim.dt(), bands_);
                 if (step == *transientEnd) controller_.freeze();
                 sim.setBodyForces(bands_);
             }});
}

namespace {

double meanShearRate(const Simulation& sim, double halfWidth) {
    // least-squares slope of u_x against z over the free grains within halfWidth of mid-gap
    const ParticleStore& s = sim.store();
    const double middle = 0.5 * (sim.walls()->bottom.z + sim.walls()->top.z);
    double n = 0, sz = 0, szz = 0, sv = 0, szv = 0;
    for (std::size_t k = 0; k < s.size(); ++k) {
        const double z = s.z[k] - middle;
        if (s.kind[k] != GrainKind::Free || std::abs(z) >= halfWidth) continue;
        n += 1, sz += z, szz += z * z, sv += s.vx[k], szv += z * s.vx[k];
    }
    const double variance = szz - sz * sz / std::max(n, 1.0);
    return n >= 2 && variance > 0 ? (szv - sz * sv / n) / variance : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

void ShearCellScene::sample(const Simulation& sim, Measurements& m) const {
    const WallPair& w = *sim.walls();
    const ShearCellSettings& cell = profile_.shearCell;
    m.add(sampled::c_wallNormalStress, w.normalStress(sim.box().lx));
    m.add(sampled::c_wallShearStress, w.shearStress(sim.box().lx));
    m.add(sampled::c_gap, w.gap());
    m.add(sampled::c_gammadotMid, meanShearRate(sim, 0.5 * (cell.hB + cell.hM)));
    if (hasBand()) m.add(sampled::c_gammadotBand, meanShearRate(sim, cell.hM - 0.5 * cell.lineWidth));
}

SceneReadings ShearCellScene::readings(const Simulation& sim) const {
    const WallPair& w = *sim.walls();
    return {std::abs(w.top.vx - w.bottom.vx) / w.gap(), controller_.bulkPressure(), bands_.lineForce};
}

void ShearCellScene::save(FieldWriter& w) const {
    saveFields(w, "bands.", bands_);
    saveFields(w, "controller.", controller_.state());
    for (const auto& [name, value] : carriedState()) w.put("scene_state." + name, value);
}

void ShearCellScene::load(FieldReader& r, Simulation& sim) {
    loadFields(r, "bands.", bands_);
    requireFinite("bands.", bands_);
    // where the bands act is the profile's; only their forces are the controller's state
    const BodyForceBands declared = bandsOf(profile_);
    if (bands_.wallSurface != declared.wallSurface || bands_.layerThickness != declared.layerThickness ||
        bands_.lineOffset != declared.lineOffset || bands_.lineWidth != declared.lineWidth ||
        bands_.lines != hasBand())
        throw CheckpointError("checkpoint bands.*: the bands' geometry (wall surface, layer thickness, line offset "
                              "and width, lines) is not the profile's");
    YieldController::State state{};
    loadFields(r, "controller.", state);
    requireFinite("controller.", state);
    controller_ = YieldController(profile_.shearCell, profile_.scene.pressure);
    controller_.restore(state);
    for (const auto& [name, value] : carriedState()) r.get<double>("scene_state." + name);  // derived: read, not used
    sim.setBodyForces(bands_);
}

SceneState ShearCellScene::carriedState() const { return {{c_carriedShearStress, controller_.averagedShearStress()}}; }

void ShearCellScene::summarize(const Simulation&, const Measurements& m, toml::table& out) const {
    const ShearCellSettings& cell = profile_.shearCell;
    auto put = [&](const SampledObservable& o) {
        const MeanError v = m.blockMean(o);
        insertMeasured(out, std::string(o.name), v.mean, v.error);
    };
    auto value = [&](const std::string& key, double v) { out.insert(key, significant(v, 6)); };
    put(sampled::c_wallNormalStress);
    put(sampled::c_wallShearStress);
    put(sampled::c_gap);
    value("bulk_pressure_setpoint_Pw", controller_.bulkPressure());
    value("line_force_Pw_d", bands_.lineForce);
    out.insert("yield_bulk_target", cell.yieldBulk);
    out.insert("yield_band_target", hasBand() ? cell.yieldBand : 0.0);
    out.insert("mu_c", cell.muC);
    if (!m.profilesReady()) return;
    const SlabProfiles& profiles = *m.profiles;
    const auto columns = profiles.columns(cell.muC, grainDensity(profile_.scene.grainMass));
    auto column = [&](const std::string& name) -> const ProfileColumn& {
        for (const auto& c : columns)
            if (c.name == name) return c;
        throw std::logic_error("no profile column " + name);
    };
    std::vector<double> z(profiles.slabCount());
    for (std::size_t k = 0; k < z.size(); ++k) z[k] = profiles.slabCentre(k);
    const ProfileColumn& P = column("P_Pw");
    const ProfileColumn& Y = column("Y");
    const ProfileColumn& ux = column("ux_d_per_t0");
    const ProfileColumn& gd = column("gammadot_per_t0");
    // measured Y in the bulk: outside the band's lines, 1 d inside the bulk edges
    const double bulkEdge = bulkFitHalfWidth(cell.hB, cell.hM), bandEdge = hasBand() ? cell.hM + cell.lineWidth : 0.0;
    double pb = 0, npb = 0;
    for (std::size_t k = 0; k < z.size(); ++k) {
        const double a = std::abs(z[k]);
        if (a >= bulkEdge || a <= bandEdge) continue;
        if (std::isfinite(P.mean[k])) pb += P.mean[k], ++npb;
    }
    const MeasuredYields yields = measuredYields(m);
    if (std::isfinite(yields.bulk.mean)) insertMeasured(out, "yield_bulk_measured", yields.bulk.mean, yields.bulk.error);
    if (std::isfinite(yields.band.mean)) insertMeasured(out, "yield_band_measured", yields.band.mean, yields.band.error);
    if (npb > 0) value("bulk_pressure_measured_Pw", pb / npb);
    // the relaxation length where the bulk is uniform: no band, or a band whose lines exert nothing
    // (Y_m = Y_b: the line force tau - Y_m mu_c P_b vanishes with P_b = tau / (mu_c Y_b))
    if (!hasBand() || cell.yieldBand == cell.yieldBulk) {
        const SinhProfileFit fit = fitSinhProfile(z, ux.mean, ux.error, -bulkEdge, bulkEdge);
        if (fit.converged) {
            insertMeasured(out, "ell_d", fit.ell, fit.ellError);
            out.insert("ell_fit_chi2_per_dof", significant(fit.chi2PerDof, 3));
            value("ell_fit_window_d", bulkEdge);
        } else {
            out.insert("ell_fit", "failed: " + fit.message);
        }
    }
    // gammadot_b: where Y crosses 1 coming from each wall
    const double top = z.back(), bottom = z.front();
    value("gammadot_b_top_per_t0", valueWhereCrossing(z, gd.mean, Y.mean, 1.0, top - 1.0, 0.0));
    value("gammadot_b_bottom_per_t0", valueWhereCrossing(z, gd.mean, Y.mean, 1.0, bottom + 1.0, 0.0));
    // the time-resolved profiles: the middle of the bulk (outside the band), block by block, with
    // its trend (a compacting middle slows the creep long after the band looks steady)
    const SlabProfiles::BlockValues blocks = profiles.blockValues(cell.muC, grainDensity(profile_.scene.grainMass));
    const double blockTime = static_cast<double>(profiles.samplesPerBlock()) * m.sampleTime;
    const std::vector<double> phiMiddle =
        windowMeanPerBlock(blocks, columnIndex(blocks, "phi"), z, bandEdge, 0.5 * (cell.hB + cell.hM) + cell.hM);
    insertBlockMeasure(out, "phi_middle", phiMiddle, blockTime);
    summarizeBand(z, Y, gd, blocks, blockTime, out);
}

ShearCellScene::MeasuredYields ShearCellScene::measuredYields(const Measurements& m) const {
    MeasuredYields out;
    if (!m.profilesReady()) return out;
    const ShearCellSettings& cell = profile_.shearCell;
    const SlabProfiles& profiles = *m.profiles;
    const auto columns = profiles.columns(cell.muC, grainDensity(profile_.scene.grainMass));
    const ProfileColumn& Y = *std::find_if(columns.begin(), columns.end(), [](const auto& c) { return c.name == "Y"; });
    // the bulk: outside the band's lines, 1 d inside the bulk edges; the band: inside its lines
    const double bulkEdge = bulkFitHalfWidth(cell.hB, cell.hM), bandEdge = hasBand() ? cell.hM + cell.lineWidth : 0.0;
    const double core = cell.hM - 0.5 * cell.lineWidth;
    double yb = 0, yb2 = 0, nb = 0, ym = 0, ym2 = 0, nm = 0;
    for (std::size_t k = 0; k < profiles.slabCount(); ++k) {
        const double a = std::abs(profiles.slabCentre(k));
        if (!std::isfinite(Y.mean[k])) continue;
        if (a < bulkEdge && a > bandEdge) yb += Y.mean[k], yb2 += Y.error[k] * Y.error[k], ++nb;
        if (hasBand() && a < core) ym += Y.mean[k], ym2 += Y.error[k] * Y.error[k], ++nm;
    }
    if (nb > 0) out.bulk = {yb / nb, std::sqrt(yb2) / nb};
    if (nm > 0) out.band = {ym / nm, std::sqrt(ym2) / nm};
    return out;
}

SceneVerdict ShearCellScene::verdict(const Simulation&, const Measurements& m) const {
    const MeanError rate = m.blockMean(regionObservable());
    SceneVerdict verdict{std::isfinite(rate.mean) ? std::abs(rate.mean) * m.measuredTime() : 0.0, {}};
    const ShearCellSettings& cell = profile_.shearCell;
    std::vector<SettleCheck>& checks = verdict.settleChecks;
    const MeanError gap = m.blockMean(sampled::c_gap);
    const double surfaces = gap.mean - 2 * wallSurface(profile_.scene);
    checks.push_back({"gap", std::abs(surfaces / cell.gap() - 1) <= 0.1,
                      fmt::format("walls {:.4g} d apart against the geometry's 2 Delta + 2 (H_b + H_m) = {:.4g} d "
                                  "(within 10 %)",
                                  surfaces, cell.gap())});
    const Trend gapTrend = trendOfSeries(m.at(sampled::c_gap), std::max<std::size_t>(m.blocks, 4), m.sampleTime);
    const double drift = gapTrend.defined() ? gapTrend.relativeDrift() : 0.0;
    checks.push_back({"gap_drift", std::abs(drift) <= 0.01,
                      fmt::format("the gap drifts by {:.3g} of itself over the measurement (within 1 %)", drift)});
    const MeanError wall = m.blockMean(sampled::c_wallNormalStress);
    const double pw = profile_.scene.pressure;
    checks.push_back({"wall_pressure", std::abs(wall.mean - pw) <= std::max(0.05 * pw, 3 * wall.error),
                      fmt::format("wall normal stress {:.4g} +- {:.2g} P_w (within max(5 %, 3 errors) of {:.4g})",
                                  wall.mean, wall.error, pw)});
    const double tolerance = profile_.measure.setPointTolerance;
    const MeasuredYields y = measuredYields(m);
    auto setPoint = [&](const char* name, const MeanError& measured, double target) {
        checks.push_back({name, std::abs(measured.mean - target) <= tolerance,
                          fmt::format("{} measured {:.4g} against the target {:.4g} (within {:.3g})", name,
                                      measured.mean, target, tolerance)});
    };
    setPoint("yield_bulk", y.bulk, cell.yieldBulk);
    if (hasBand()) setPoint("yield_band", y.band, cell.yieldBand);
    return verdict;
}

void insertBlockMeasure(toml::table& out, const std::string& key, const std::vector<double>& perBlock, double blockTime) {
    const MeanError v = meanOverBlocks(perBlock);
    insertMeasured(out, key, v.mean, v.error);
    const Trend trend = trendOfBlockMeans(perBlock, blockTime);
    if (trend.defined()) insertMeasured(out, key + "_slope_per_t0", trend.slope, trend.slopeError);
}

}  // namespace dem2d
