// Reading a starting state from any of dem2d's state files, and the scenes' common rules.
#include "starting_state.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "io/checkpoint_file.hpp"
#include "io/lammps_data_file.hpp"
#include "io/simulation_checkpoint.hpp"

namespace dem2d {

StartingState readStartingState(const std::string& path) {
    StartingState state;
    state.source = path;
    if (path.ends_with(".data") || path.ends_with(".lammps")) {
        state.configuration = readLammpsData(path);
    } else if (path.ends_with(".dem2d")) {
        FieldReader r = readCheckpointFile(path);
        state.configuration = readConfigurationFields(r);
        constexpr std::string_view c_prefix = "scene_state.";
        for (const std::string& name : r.namesWithPrefix(c_prefix))
            state.configuration.sceneState[name.substr(c_prefix.size())] = r.get<double>(name);
    } else if (path.ends_with(".config")) {
        state.configuration = readConfiguration(path);
    } else {
        throw std::runtime_error(path + ": unknown state file (dem2d reads .config, .data / .lammps and .dem2d)");
    }
    return state;
}

void requireIntegrable(const StartingState& state, const ContactSettings& contact, double dt) {
    const ParticleStore& s = state.configuration.store;
    double lightest = INFINITY;
    std::uint32_t lightestId = 0;
    for (std::size_t k = 0; k < s.size(); ++k)
        if (s.kind[k] == GrainKind::Free && s.invMass[k] > 0 && 1 / s.invMass[k] < lightest)
            lightest = 1 / s.invMass[k], lightestId = s.id[k];
    if (!std::isfinite(lightest)) return;
    const ContactParams params = deriveContactParams(contact, lightest);
    const double bound = 0.5 * params.criticalTimeStep;
    if (dt <= bound) return;
    throw SceneStateError(fmt::format("{}: its lightest grain (id {}, mass {:.6g} m) needs a time step of at most {:.4g} "
                                      "t0 with this contact law (half its critical step), but the profile's is {:.4g} "
                                      "t0: raise numerics.n_c by {:.3g} at least, or use a state of grains of "
                                      "scene.grain_mass",
                                      state.source, lightestId, lightest, bound, dt, dt / bound));
}

std::size_t wallGrainCount(const ParticleStore& store) {
    std::size_t walls = 0;
    for (std::size_t k = 0; k < store.size(); ++k) walls += store.kind[k] == GrainKind::Wall ? 1 : 0;
    return walls;
}

double removeMeanFlow(ParticleStore& s, double lz) {
    // least squares vx = a + b (z - lz/2) over the free grains
    double n = 0, sz = 0, szz = 0, sv = 0, szv = 0, svz = 0;
    for (std::size_t k = 0; k < s.size(); ++k) {
        if (s.kind[k] != GrainKind::Free) continue;
        const double z = s.z[k] - 0.5 * lz;
        n += 1, sz += z, szz += z * z, sv += s.vx[k], szv += z * s.vx[k], svz += s.vz[k];
    }
    if (n == 0) return 0;
    const double variance = szz - sz * sz / n;
    const double b = variance > 0 ? (szv - sz * sv / n) / variance : 0.0;
    const double a = (sv - b * sz) / n, meanVz = svz / n;
    for (std::size_t k = 0; k < s.size(); ++k) {
        if (s.kind[k] != GrainKind::Free) continue;
        s.vx[k] -= a + b * (s.z[k] - 0.5 * lz);
        s.vz[k] -= meanVz;
    }
    return b;
}

WallPair wallsOfState(const StartingState& state) {
    const ParticleStore& s = state.configuration.store;
    double zLow = INFINITY, zHigh = -INFINITY;
    for (std::size_t k = 0; k < s.size(); ++k)
        if (s.kind[k] == GrainKind::Wall) zLow = std::min(zLow, s.z[k]), zHigh = std::max(zHigh, s.z[k]);
    if (!(zHigh > zLow))
        throw SceneStateError(state.source + ": the state has no two walls (rows of wall grains at two heights)");
    const double middle = 0.5 * (zLow + zHigh);
    WallPair walls;
    for (RigidWall* wall : {&walls.bottom, &walls.top}) {
        const bool bottom = wall == &walls.bottom;
        double zMin = INFINITY, zMax = -INFINITY, vMin = INFINITY, vMax = -INFINITY;
        for (std::uint32_t grainId = 0; grainId < s.size(); ++grainId) {
            const std::size_t k = s.indexOfId(grainId);
            if (s.kind[k] != GrainKind::Wall || (s.z[k] < middle) != bottom) continue;
            wall->grainIds.push_back(grainId);
            zMin = std::min(zMin, s.z[k]), zMax = std::max(zMax, s.z[k]);
            vMin = std::min(vMin, s.vz[k]), vMax = std::max(vMax, s.vz[k]);
        }
        if (zMax - zMin > 1e-6)
            throw SceneStateError(fmt::format("{}: the {} wall's grains are not at one height (they span {:.3g} d): "
                                              "not a rigid wall",
                                              state.source, bottom ? "bottom" : "top", zMax - zMin));
        // the middle of the range: exactly the rows' height when its grains share one
        wall->z = zMin + 0.5 * (zMax - zMin);
        wall->vz = vMin + 0.5 * (vMax - vMin);
    }
    return walls;
}

}  // namespace dem2d
