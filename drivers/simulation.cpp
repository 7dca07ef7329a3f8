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
      neighbors_(settings.skin) {
    if (!(settings.dt > 0)) throw std::invalid_argument("time step must be positive");
    for (std::size_t k = 0; k < store_.size(); ++k) box_.wrap(store_.x[k], store_.z[k]);
    refreshForces();
}

void Simulation::refreshForces() {
    neighbors_.rebuild(store_, box_);
    computeForces();
}

void Simulation::computeForces() {
    store_.clearForces();
    diagnostics_.clear();
    kernel_->compute(contact_, store_, neighbors_.pairs(), box_, settings_.dt, diagnostics_);
}

void Simulation::step() {
    halfKick(store_, settings_.dt);
    drift(store_, box_, settings_.dt);
    if (neighbors_.needsRebuild(store_, box_)) neighbors_.rebuild(store_, box_);
    computeForces();
    halfKick(store_, settings_.dt);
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
    for (std::size_t k = 0; k < store_.size(); ++k) {
        store_.x[k] *= sx;
        store_.z[k] *= sz;
    }
}

double Simulation::pressure() const {
    double kineticXX = 0, kineticZZ = 0;
    for (std::size_t k = 0; k < store_.size(); ++k) {
        if (store_.invMass[k] == 0) continue;
        kineticXX += store_.vx[k] * store_.vx[k] / store_.invMass[k];
        kineticZZ += store_.vz[k] * store_.vz[k] / store_.invMass[k];
    }
    return 0.5 * (diagnostics_.virialXX + diagnostics_.virialZZ + kineticXX + kineticZZ) / box_.area();
}

}  // namespace dem2d
