// The scene base (the simulation under the profile's law and numerics) and the scene table.
#include "scene.hpp"

#include "scene_types.hpp"

#include <stdexcept>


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

Scene::Scene(const RunProfile& profile, SceneTraits traits)
    : profile_(profile),
      contact_(deriveContactParams(profile.contact, profile.scene.grainMass)),
      step_(stepSettingsOf(profile, contact_)),
      traits_(traits) {}

std::optional<PreparationReport> Scene::prepare(Simulation&, const std::function<void(double)>&) {
    return std::nullopt;
}

std::unique_ptr<Simulation> Scene::simulate(ParticleStore store, const PeriodicBox& box,
                                            std::vector<ContactRecord> history) const {
    return std::make_unique<Simulation>(std::move(store), box, contact_, step_, std::move(history));
}

std::unique_ptr<Scene> makeScene(const RunProfile& profile) {
    const SceneType* type = findSceneType(profile.scene.type);
    if (!type) throw std::invalid_argument("unknown scene '" + profile.scene.type + "' (available: " + sceneTypeNames() + ")");
    return type->make(profile);
}

}  // namespace dem2d
