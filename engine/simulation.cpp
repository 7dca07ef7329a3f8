// The simulation: construction, the stages' building blocks, the step's guards and the box stress
// (the stage table and its runner: step_stages.cpp).
#include "simulation.hpp"

#include <algorithm>
#include <chrono>
#include <exception>
#include <stdexcept>

#include <string>

#include "core/velocity_verlet.hpp"
#include "work_chunks.hpp"

namespace dem2d {

Simulation::Simulation(ParticleStore store, const PeriodicBox& box, const ContactParams& contact,
                       const StepSettings& settings, std::vector<ContactRecord> history)
    : Simulation(RestoreTag{}, std::move(store), box, contact, settings) {
    for (std::size_t k = 0; k < store_.size(); ++k) box_.wrap(store_.x[k], store_.z[k]);
    if (!history.empty()) neighbors_.seedHistory(std::move(history));
    refreshForces();
}

Simulation::Simulation(RestoreTag, ParticleStore store, const PeriodicBox& box, const ContactParams& contact,
                       const StepSettings& settings)
    : store_(std::move(store)),
      box_(box),
      contact_(contact),
      settings_(settings),
      kernel_(settings.kernel ? settings.kernel
              : settings.kernelName.empty()
                  ? &selectKernel(settings.backend, contact.friction > 0 ? Friction::Coulomb : Friction::Off,
                                  settings.precision, contact.law)
                  : &kernelByName(settings.kernelName)),
      rotation_(contact.friction > 0 ? Rotation::On : Rotation::Off),
      neighbors_(settings.skin) {
    if (!(settings.dt > 0)) throw std::invalid_argument("time step must be positive");
    if ((kernel_->friction == Friction::Coulomb) != (contact.friction > 0))
        throw std::invalid_argument("kernel " + std::string(kernel_->name) + " does not match the friction coefficient");
    if (kernel_->law != contact.law)
        throw std::invalid_argument("kernel " + std::string(kernel_->name) + " does not match the contact law");
    if (!runsHere(*kernel_)) throw std::invalid_argument("kernel " + std::string(kernel_->name) + " does not run on this CPU");
    // a frictionless scene has no torques: it stores and integrates no spin
    store_.setRotation(rotation_ == Rotation::On);
}

Simulation Simulation::restored(ParticleStore store, const PeriodicBox& box, const ContactParams& contact,
                                const StepSettings& settings, SavedState state) {
    Simulation sim(RestoreTag{}, std::move(store), box, contact, settings);
    sim.neighbors_.restore(std::move(state.list), sim.store_);
    sim.diagnostics_ = state.diagnostics;
    sim.steps_ = state.steps;
    sim.walls_ = std::move(state.walls);
    return sim;
}

void Simulation::attachWalls(const WallPair& walls) {
    if (box_.periodicZ) throw std::invalid_argument("walls need a box that is not periodic along z");
    walls_ = walls;
    setWallGrainVelocities(store_, walls_->bottom);
    setWallGrainVelocities(store_, walls_->top);
    computeForces(0.0);
}

void Simulation::setBodyForces(const BodyForceBands& bands) {
    if (!walls_) throw std::invalid_argument("body-force bands are placed relative to walls: attach walls first");
    bands_ = bands;
}

void Simulation::setShearRate(double gammadot) {
    if (!box_.periodicZ) throw std::invalid_argument("Lees-Edwards shear needs a box periodic along z");
    box_.shearVelocity = gammadot * box_.lz;
}

void Simulation::refreshForces() {
    neighbors_.rebuild(store_, box_);
    computeForces(0.0);
}

void Simulation::computeForces(double springDt) {
    store_.clearForces();
    evaluateForces(springDt);
}

void Simulation::evaluateForces(double springDt) {
    diagnostics_.clear();
    contactForcesByColour(springDt, parallelStep() ? team_ : nullptr);
    bodyAndWallForces();
}

void Simulation::bodyAndWallForces() {
    if (walls_) {
        sumWallForces(store_, walls_->bottom);
        sumWallForces(store_, walls_->top);
    }
    if (bands_) {
        const BodyForceBands& b = *bands_;
        const double bottomSurface = walls_->bottom.z + b.wallSurface;
        const double topSurface = walls_->top.z - b.wallSurface;
        lastBands_[0] = {bottomSurface, bottomSurface + b.layerThickness, 0, b.layerForce};
        lastBands_[1] = {topSurface - b.layerThickness, topSurface, 0, -b.layerForce};
        const double middle = 0.5 * (walls_->bottom.z + walls_->top.z), w = 0.5 * b.lineWidth;
        const double low = middle - b.lineOffset, high = middle + b.lineOffset;
        lastBands_[2] = {low - w, low + w, b.lines ? b.lineForce : 0, 0};
        lastBands_[3] = {high - w, high + w, b.lines ? -b.lineForce : 0, 0};
        const int bandsInUse = b.lines ? 4 : 2;
        applyBandForces(store_, {lastBands_, static_cast<std::size_t>(bandsInUse)}, bandCounts_);
    }
}

void Simulation::kickGrains(GrainRange range) {
    if (rotation_ == Rotation::On) halfKick<Rotation::On>(store_, settings_.dt, range);
    else halfKick<Rotation::Off>(store_, settings_.dt, range);
}

void Simulation::finalKickChunk(std::size_t k) {
    const std::size_t n = store_.size();
    const GrainRange r{k * c_grainChunk, std::min(n, (k + 1) * c_grainChunk)};
    if (!trackStressZZ_) return kickGrains(r);
    kineticZZChunks_[k] = rotation_ == Rotation::On ? halfKickSummingKineticZZ<Rotation::On>(store_, settings_.dt, r)
                                                    : halfKickSummingKineticZZ<Rotation::Off>(store_, settings_.dt, r);
}

void Simulation::mergeKineticZZ() {
    if (!trackStressZZ_) return;
    kineticZZ_ = 0;
    for (const double part : kineticZZChunks_) kineticZZ_ += part;
}

void Simulation::trackStressZZ(bool on) {
    trackStressZZ_ = on;
    kineticZZChunks_.assign(on ? chunks(store_.size(), c_grainChunk) : 0, 0.0);
    if (!on) return;
    // the state as it is now, summed by chunk exactly as the kick sums it
    const std::size_t n = store_.size();
    for (std::size_t k = 0; k < kineticZZChunks_.size(); ++k)
        kineticZZChunks_[k] = sumKineticZZ(store_, {k * c_grainChunk, std::min(n, (k + 1) * c_grainChunk)});
    mergeKineticZZ();
}

double Simulation::stressZZ() const {
    if (!trackStressZZ_) throw std::logic_error("stressZZ() needs trackStressZZ(true)");
    return -(kineticZZ_ + diagnostics_.virialZZ) / box_.area();
}

void Simulation::kickWalls() {
    if (!walls_) return;
    wallHalfKick(walls_->bottom, settings_.dt);
    wallHalfKick(walls_->top, settings_.dt);
    setWallGrainVelocities(store_, walls_->bottom);
    setWallGrainVelocities(store_, walls_->top);
}

void Simulation::kickAndDriftGrains(GrainRange range) {
    if (rotation_ == Rotation::On) kickAndDrift<Rotation::On>(store_, box_, settings_.dt, range);
    else kickAndDrift<Rotation::Off>(store_, box_, settings_.dt, range);
}

PeriodicBox Simulation::boxAfterStep() const {
    PeriodicBox after = box_;
    if (after.sheared()) after.advanceShear(settings_.dt);
    return after;
}

bool Simulation::parallelStep() const {
    return threads() > 1 && kernel_->colourParallel() && store_.size() >= settings_.parallelMinGrains;
}

void Simulation::step() {
    try {
        runStages();
    } catch (const InstabilityError& e) {
        throw InstabilityError(steps_ + 1, e.quantity(), "step " + std::to_string(steps_ + 1) + ": " + e.what());
    }
    const auto guardsStart = timing_ ? std::chrono::steady_clock::now() : std::chrono::steady_clock::time_point{};
    ++steps_;
    // one comparison per step: the guard judges the largest overlap of its whole interval
    const ForceDiagnostics& d = diagnostics_;
    if (d.maxOverlapFraction > guardPeak_.fraction) guardPeak_ = {d.maxOverlapFraction, d.maxOverlapIdI, d.maxOverlapIdJ};
    if (d.maxOverlapFraction > samplePeak_.fraction) samplePeak_ = {d.maxOverlapFraction, d.maxOverlapIdI, d.maxOverlapIdJ};
    if (steps_ % static_cast<std::uint64_t>(settings_.guardInterval) == 0) {
        ForceDiagnostics judged = diagnostics_;
        judged.maxOverlapFraction = guardPeak_.fraction;
        judged.maxOverlapIdI = guardPeak_.idI;
        judged.maxOverlapIdJ = guardPeak_.idJ;
        guardPeak_ = {};
        checkStability(store_, judged, settings_.guards, steps_);
    }
    if (!timing_) return;
    stageTimes_.guards += std::chrono::duration<double>(std::chrono::steady_clock::now() - guardsStart).count();
    ++stageTimes_.steps;
}

void Simulation::run(std::uint64_t steps) {
    withThreadTeam([&] {
        for (std::uint64_t k = 0; k < steps; ++k) step();
    });
}

void Simulation::deformAffinely(double sx, double sz) {
    box_.lx *= sx;
    box_.lz *= sz;
    box_.shearVelocity *= sz;
    if (sx != 1.0)
        for (std::size_t k = 0; k < store_.size(); ++k) store_.x[k] *= sx;
    for (std::size_t k = 0; k < store_.size(); ++k) store_.z[k] *= sz;
}

StressTensor Simulation::stress() const {
    StressTensor s;
    const double gammadot = shearRate();
    for (std::size_t k = 0; k < store_.size(); ++k) {
        if (store_.invMass[k] == 0) continue;
        const double m = 1 / store_.invMass[k];
        const double ux = store_.vx[k] - gammadot * (store_.z[k] - 0.5 * box_.lz);
        s.xx -= m * ux * ux;
        s.zz -= m * store_.vz[k] * store_.vz[k];
        s.xz -= m * ux * store_.vz[k];
    }
    s.zx = s.xz;
    s.xx -= diagnostics_.virialXX;
    s.zz -= diagnostics_.virialZZ;
    // sigma_ij = -(1/A) sum F_i r_j: sigma_xz is the x traction on a z-facing surface
    s.xz -= diagnostics_.virialZX;
    s.zx -= diagnostics_.virialXZ;
    const double area = box_.area();
    s.xx /= area;
    s.zz /= area;
    s.xz /= area;
    s.zx /= area;
    return s;
}

}  // namespace dem2d
