// The step pipeline of a simulation, run sequentially.
#include "simulation.hpp"

#include <stdexcept>

#include "core/velocity_verlet.hpp"

namespace dem2d {

Simulation::Simulation(ParticleStore store, const PeriodicBox& box, const ContactParams& contact,
                       const StepSettings& settings)
    : Simulation(RestoreTag{}, std::move(store), box, contact, settings) {
    for (std::size_t k = 0; k < store_.size(); ++k) box_.wrap(store_.x[k], store_.z[k]);
    refreshForces();
}

Simulation::Simulation(RestoreTag, ParticleStore store, const PeriodicBox& box, const ContactParams& contact,
                       const StepSettings& settings)
    : store_(std::move(store)),
      box_(box),
      contact_(contact),
      settings_(settings),
      kernel_(&selectKernel(settings.backend, contact.friction > 0 ? Friction::Coulomb : Friction::Off)),
      rotation_(contact.friction > 0 ? Rotation::On : Rotation::Off),
      neighbors_(settings.skin) {
    if (!(settings.dt > 0)) throw std::invalid_argument("time step must be positive");
}

Simulation Simulation::restored(ParticleStore store, const PeriodicBox& box, const ContactParams& contact,
                                const StepSettings& settings, SavedState state) {
    Simulation sim(RestoreTag{}, std::move(store), box, contact, settings);
    sim.neighbors_.restore(std::move(state.list));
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
    computeForces();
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
    computeForces();
}

void Simulation::computeForces() {
    store_.clearForces();
    diagnostics_.clear();
    kernel_->compute(contact_, store_, neighbors_.pairs(), box_, settings_.dt, diagnostics_);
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
        for (int k = 0; k < bandsInUse; ++k) bandCounts_[k] = applyBandForce(store_, lastBands_[k]);
    }
}

void Simulation::kick() {
    if (rotation_ == Rotation::On) halfKick<Rotation::On>(store_, settings_.dt);
    else halfKick<Rotation::Off>(store_, settings_.dt);
    if (walls_) {
        wallHalfKick(walls_->bottom, settings_.dt);
        wallHalfKick(walls_->top, settings_.dt);
        setWallGrainVelocities(store_, walls_->bottom);
        setWallGrainVelocities(store_, walls_->top);
    }
}

void Simulation::step() {
    kick();
    drift(store_, box_, settings_.dt);
    if (walls_) {
        walls_->bottom.z += settings_.dt * walls_->bottom.vz;
        walls_->top.z += settings_.dt * walls_->top.vz;
    }
    if (box_.sheared()) box_.advanceShear(settings_.dt);
    if (neighbors_.needsRebuild(store_, box_)) neighbors_.rebuild(store_, box_);
    computeForces();
    kick();
    ++steps_;
    if (steps_ % static_cast<std::uint64_t>(settings_.guardInterval) == 0)
        checkStability(store_, diagnostics_, settings_.guards, steps_);
}

void Simulation::run(std::uint64_t steps) {
    for (std::uint64_t k = 0; k < steps; ++k) step();
}

void Simulation::deformAffinely(double sx, double sz) {
    box_.lx *= sx;
    box_.lz *= sz;
    box_.shearVelocity *= sz;
    for (std::size_t k = 0; k < store_.size(); ++k) {
        store_.x[k] *= sx;
        store_.z[k] *= sz;
    }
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
