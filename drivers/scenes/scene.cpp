// The scene base (the simulation under the profile's law and numerics) and the scene table.
#include "scene.hpp"

#include <stdexcept>

#include "lees_edwards_scene.hpp"
#include "microrheometer_scene.hpp"
#include "periodic_packing_scene.hpp"
#include "shear_cell_scene.hpp"

namespace dem2d {

StepSettings stepSettingsOf(const RunProfile& p, const ContactParams& contact) {
    StepSettings step;
    step.dt = timeStep(contact, p.numerics.stepsPerCollision);
    step.skin = p.numerics.skin;
    // numerics.kernel: a backend ("reference", "simd") or a variant's name
    if (p.numerics.kernel == "reference" || p.numerics.kernel == "simd") step.backend = backendByName(p.numerics.kernel);
    else step.kernelName = p.numerics.kernel;
    step.precision = precisionByName(p.numerics.precision);
    step.guards = p.guards;
    step.guardInterval = p.guardInterval;
    step.parallelMinGrains = static_cast<std::size_t>(p.numerics.parallelMinGrains);
    return step;
}

Scene::Scene(const RunProfile& profile)
    : profile_(profile),
      contact_(deriveContactParams(profile.contact, profile.scene.grainMass)),
      step_(stepSettingsOf(profile, contact_)) {}

std::optional<PreparationReport> Scene::prepare(Simulation&, const std::function<void(double)>&) {
    return std::nullopt;
}

std::unique_ptr<Simulation> Scene::simulate(ParticleStore store, const PeriodicBox& box,
                                            std::vector<ContactRecord> history) const {
    return std::make_unique<Simulation>(std::move(store), box, contact_, step_, std::move(history));
}

std::unique_ptr<Scene> makeScene(const RunProfile& profile) {
    const std::string& type = profile.scene.type;
    if (type == "periodic_packing") return std::make_unique<PeriodicPackingScene>(profile);
    if (type == "lees_edwards") return std::make_unique<LeesEdwardsScene>(profile);
    if (type == "shear_cell") return std::make_unique<ShearCellScene>(profile);
    if (type == "microrheometer") return std::make_unique<MicrorheometerScene>(profile);
    throw std::invalid_argument("unknown scene '" + type + "'");
}

}  // namespace dem2d
