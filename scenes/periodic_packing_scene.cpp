// The periodic packing scene.
#include "periodic_packing_scene.hpp"

#include <fmt/format.h>

#include "core/observables.hpp"
#include "io/toml_output.hpp"

namespace dem2d {

std::unique_ptr<Simulation> PeriodicPackingScene::generate(Random& random) {
    PeriodicBox box{profile_.scene.lx, profile_.scene.lz, true};
    int enlargements = 0;
    ParticleStore grains = insertRandomGrains(profile_.scene, box, random, &enlargements);
    if (enlargements > 0)
        fmt::print("insertion: the seed's draw jammed; the box was stretched {} time(s) by 5 % to {:.4g} x {:.4g} d "
                   "(the compression sets the density)\n",
                   enlargements, box.lx, box.lz);
    return simulate(std::move(grains), box);
}

std::optional<PreparationReport> PeriodicPackingScene::prepare(Simulation& sim,
                                                               const std::function<void(double)>& progress) {
    return compressToPressure(sim, profile_.scene.pressure, profile_.preparation, progress);
}

std::unique_ptr<Simulation> PeriodicPackingScene::fromState(StartingState state) {
    Configuration& c = state.configuration;
    if (const std::size_t walls = wallGrainCount(c.store); walls > 0 || !c.box.periodicZ)
        throw SceneStateError(fmt::format("{}: a {} scene needs a doubly periodic state without walls; this one has {} "
                                          "wall grains{} (start a shear cell or micro-rheometer from it instead)",
                                          state.source, name(), walls, c.box.periodicZ ? "" : " and no period along z"));
    removeMeanFlow(c.store, c.box.lz);
    c.box.shearVelocity = 0;  // the offset stays, as a static tilt of the images
    c.box.shearDisplacement = c.box.shearOffset;
    return simulate(std::move(c.store), c.box, std::move(c.contacts));
}

void PeriodicPackingScene::sample(const Simulation& sim, Measurements& m) const {
    const StressTensor s = sim.stress();
    m.add(sampled::c_pressureBox, -s.zz);
    m.add(sampled::c_shearStressBox, s.xz);
    m.add(sampled::c_packingFraction, packingFraction(sim.store(), sim.box()));
}

void PeriodicPackingScene::summarize(const Simulation&, const Measurements& m, toml::table& summary) const {
    for (const SampledObservable& o : {sampled::c_pressureBox, sampled::c_shearStressBox, sampled::c_packingFraction}) {
        const MeanError v = m.blockMean(o);
        insertMeasured(summary, std::string(o.name), v.mean, v.error);
    }
}

}  // namespace dem2d
