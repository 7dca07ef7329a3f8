// The step pipeline of a simulation, run sequentially.
#include "simulation.hpp"

#include <stdexcept>

#include "core/velocity_verlet.hpp"

namespace dem2d {

Simulation::Simulation(ParticleStore store, const PeriodicBox& box, const ContactParams& contact,
                       const StepSettings& settings)
    : store_(std::move(store)),
      box_(box),
      contact_(contact),
      settings_(settings),
      kernel_(&selectKernel(settings.backend, contact.friction > 0 ? Friction::Coulomb : Friction::Off)),
      rotation_(contact.friction > 0 ? Rotation::On : Rotation::Off),
      neighbors_(settings.skin) {
    if (!(settings.dt > 0)) throw std::invalid_argument("time step must be positive");
    for (std::size_t k = 0; k < store_.size(); ++k) box_.wrap(store_.x[k], store_.z[k]);
    refreshForces();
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
        bandCounts_[0] = applyBandForce(store_, {bottomSurface, bottomSurface + b.layerThickness, 0, b.layerForce});
        bandCounts_[1] = applyBandForce(store_, {topSurface - b.layerThickness, topSurface, 0, -b.layerForce});
        if (b.lines) {
            const double middle = 0.5 * (walls_->bottom.z + walls_->top.z), w = 0.5 * b.lineWidth;
            const double low = middle - b.lineOffset, high = middle + b.lineOffset;
            bandCounts_[2] = applyBandForce(store_, {low - w, low + w, b.lineForce, 0});
            bandCounts_[3] = applyBandForce(store_, {high - w, high + w, -b.lineForce, 0});
        }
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
    s.xz -= diagnostics_.virialXZ;
    s.zx -= diagnostics_.virialZX;
    const double area = box_.area();
    s.xx /= area;
    s.zz /= area;
    s.xz /= area;
    s.zx /= area;
    return s;
}

}  // namespace dem2d
