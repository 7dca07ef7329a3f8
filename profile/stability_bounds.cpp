// The stability map's warnings.
#include "stability_bounds.hpp"

#include "scenes/scene_types.hpp"

#include <fmt/format.h>

namespace dem2d {

std::vector<std::string> stabilityWarnings(const RunProfile& p) {
    std::vector<std::string> warnings;
    // the map was drawn for Hooke; a Hertz law is judged by its stiffness at the unit force
    const bool hertz = p.contact.law == ContactLaw::Hertz;
    if (hertz)
        warnings.push_back(fmt::format("contact.law = hertz: the stability map was drawn for the Hooke law; its bounds "
                                       "are applied to Hertz's stiffness at the unit force, {:.4g} P_w "
                                       "(docs/contact_laws.md)",
                                       stiffnessScale(p.contact)));
    const double stiffness = stiffnessScale(p.contact) / p.scene.pressure;
    const SceneType* type = findSceneType(p.scene.type);
    const bool leesEdwards = type && type->sheared;
    const double inertial = p.leesEdwards.inertialNumber;
    const std::string where = "(stability map, docs/results/stability/README.md)";
    if (stiffness <= StabilityMap::c_stiffnessAlwaysStopped)
        warnings.push_back(fmt::format("contact.kn / scene.pressure = {:g}: at or below {:g} the overlap guard stopped "
                                       "every mapped run, at every inertial number {}",
                                       stiffness, StabilityMap::c_stiffnessAlwaysStopped, where));
    else if (stiffness < StabilityMap::c_rigidStiffness)
        warnings.push_back(fmt::format("contact.kn / scene.pressure = {:g} is below the rigid limit {:g} the model is "
                                       "meant for (PHYSICS.md)",
                                       stiffness, StabilityMap::c_rigidStiffness));
    for (const auto& l : StabilityMap::c_stiffnessLimits)
        if (leesEdwards && stiffness > StabilityMap::c_stiffnessAlwaysStopped && stiffness <= l.stiffness &&
            inertial >= l.inertial) {
            warnings.push_back(fmt::format("contact.kn / scene.pressure = {:g} at lees_edwards.inertial_number = {:g}: at "
                                           "k_n/P <= {:g} the overlap guard stopped the mapped runs from I = {:g} {}",
                                           stiffness, inertial, l.stiffness, l.inertial, where));
            break;
        }
    if (leesEdwards && inertial >= StabilityMap::c_fastInertial && p.measure.transient < StabilityMap::c_fastServoTime)
        warnings.push_back(fmt::format("lees_edwards.inertial_number = {:g} with measure.transient = {:g} t0: at I >= {:g} "
                                       "the height servo had not reached the imposed pressure after {:g} t0 {}",
                                       inertial, p.measure.transient, StabilityMap::c_fastInertial,
                                       StabilityMap::c_fastServoTime, where));
    return warnings;
}

}  // namespace dem2d
