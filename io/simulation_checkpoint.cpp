// Simulation state to and from named checkpoint fields.
#include "simulation_checkpoint.hpp"

#include "saved_structs.hpp"
#include "state_bounds.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace dem2d {

namespace {

// The store's double fields by checkpoint name.
template <class Store>
auto storeDoubleFields(Store& s) {
    return std::array{std::pair{"store.x", &s.x},           std::pair{"store.z", &s.z},
                      std::pair{"store.vx", &s.vx},         std::pair{"store.vz", &s.vz},
                      std::pair{"store.omega", &s.omega},   std::pair{"store.fx", &s.fx},
                      std::pair{"store.fz", &s.fz},         std::pair{"store.torque", &s.torque},
                      std::pair{"store.radius", &s.radius}, std::pair{"store.inv_mass", &s.invMass},
                      std::pair{"store.inv_inertia", &s.invInertia}};
}

// The spin fields, saved empty by a store without rotation.
bool isSpinField(const std::string& name) {
    return name == "store.omega" || name == "store.torque" || name == "store.inv_inertia";
}

template <class T>
std::vector<T> live(const AlignedVector<T>& a, std::size_t n) {
    if (a.empty()) return {};  // a spin array of a store without rotation
    return std::vector<T>(a.begin(), a.begin() + static_cast<std::ptrdiff_t>(n));
}

void writeStore(FieldWriter& w, const ParticleStore& s) {
    w.put<std::uint64_t>("store.size", s.size());
    for (const auto& [name, field] : storeDoubleFields(s)) w.putArray(name, live(*field, s.size()));
    w.putArray("store.id", live(s.id, s.size()));
    w.putArray("store.kind", live(s.kind, s.size()));
}

ParticleStore readStore(FieldReader& r) {
    const auto n = r.get<std::uint64_t>("store.size");
    const auto ids = r.getArray<std::vector<std::uint32_t>>("store.id");
    const auto kinds = r.getArray<std::vector<GrainKind>>("store.kind");
    if (ids.size() != n || kinds.size() != n) throw CheckpointError("checkpoint grain arrays disagree in length");
    // grains added in id order, then put in the saved order, then every field restored bit for bit
    std::vector<std::uint32_t> indexOfId(n, static_cast<std::uint32_t>(n));
    for (std::size_t k = 0; k < n; ++k) {
        if (ids[k] >= n || indexOfId[ids[k]] != n) throw CheckpointError("checkpoint grain ids are not a permutation");
        indexOfId[ids[k]] = static_cast<std::uint32_t>(k);
    }
    ParticleStore s;
    // a store saved without rotation has empty spin fields (and n > 0 grains)
    s.setRotation(n == 0 || !r.getArray<std::vector<double>>("store.omega").empty());
    for (std::size_t grainId = 0; grainId < n; ++grainId) s.add(GrainState{});
    s.permute(ids);
    for (const auto& [name, field] : storeDoubleFields(s)) {
        const auto values = r.getArray<std::vector<double>>(name);
        const std::size_t expected = isSpinField(name) && !s.hasRotation() ? 0 : n;
        if (values.size() != expected)
            throw CheckpointError(std::string("checkpoint field '") + name + "' has the wrong length");
        if (!std::all_of(values.begin(), values.end(), [](double v) { return std::isfinite(v); }))
            throw CheckpointError(std::string("checkpoint field '") + name + "' holds a value that is not finite");
        std::copy(values.begin(), values.end(), field->begin());
    }
    std::copy(kinds.begin(), kinds.end(), s.kind.begin());
    // what ParticleStore::add would have refused, and kinds this build does not know
    for (std::size_t k = 0; k < n; ++k) {
        if (!(s.radius[k] > 0) || s.invMass[k] < 0 || (s.hasRotation() && s.invInertia[k] < 0))
            throw CheckpointError("checkpoint grain " + std::to_string(s.id[k]) +
                                  " has a radius that is not positive or a negative inverse mass or inertia");
        if (s.kind[k] != GrainKind::Free && s.kind[k] != GrainKind::Wall)
            throw CheckpointError("checkpoint grain " + std::to_string(s.id[k]) + " has an unknown kind");
        // the bounds every state reader holds a grain to (state_bounds.hpp); 1/m of a free grain
        std::string problem = state_bounds::radiusProblem(s.radius[k]);
        if (problem.empty()) problem = state_bounds::lengthProblem("x", s.x[k]);
        if (problem.empty()) problem = state_bounds::lengthProblem("z", s.z[k]);
        if (problem.empty() && s.kind[k] == GrainKind::Free)
            problem = s.invMass[k] > 0 ? state_bounds::massProblem(1 / s.invMass[k]) : "a free grain of infinite mass";
        if (problem.empty() && s.kind[k] == GrainKind::Wall && s.invMass[k] != 0) problem = "a wall grain with a mass";
        if (!problem.empty()) throw CheckpointError("checkpoint grain " + std::to_string(s.id[k]) + ": " + problem);
    }
    return s;
}







void requireBoxBounds(const PeriodicBox& box) {
    for (const std::string& problem : {state_bounds::periodProblem("box.lx", box.lx), state_bounds::periodProblem("box.lz", box.lz)})
        if (!problem.empty()) throw CheckpointError("checkpoint " + problem);
}

PeriodicBox readBox(FieldReader& r) {
    PeriodicBox b;
    loadFields(r, "box.", b);
    requireFinite("box.", b);
    requireBoxBounds(b);
    return b;
}

RigidWall readWall(FieldReader& r, const std::string& prefix) {
    RigidWall w;
    loadFields(r, prefix, w);
    requireFinite(prefix, w);
    return w;
}

}  // namespace

void writeSimulationFields(FieldWriter& w, const Simulation& sim) {
    w.put<std::uint64_t>("simulation.steps", sim.steps());
    saveFields(w, "box.", sim.box());
    writeStore(w, sim.store());
    saveFields(w, "list.", sim.neighborList().state());
    saveFields(w, "forces.", sim.forces());
    w.put("walls.present", sim.walls().has_value());
    if (sim.walls()) {
        saveFields(w, "walls.bottom.", sim.walls()->bottom);
        saveFields(w, "walls.top.", sim.walls()->top);
    }
}

Simulation readSimulationFields(FieldReader& r, const ContactParams& contact, const StepSettings& settings) {
    Simulation::SavedState saved;
    saved.steps = r.get<std::uint64_t>("simulation.steps");
    const PeriodicBox box = readBox(r);
    ParticleStore store = readStore(r);
    NeighborList::State& list = saved.list;
    loadFields(r, "list.", list);
    const std::size_t n = store.size();
    // everything the kernels and the step index with, checked before anything runs on it
    try {
        list.validate(store);
    } catch (const std::invalid_argument& e) {
        throw CheckpointError(std::string("checkpoint ") + e.what());
    }
    requireFinite("box.", box);
    if (!(box.lx > 0) || !(box.lz > 0)) throw CheckpointError("checkpoint box.lx/box.lz: periods must be positive");
    requireBoxBounds(box);
    // the neighbour search needs periods of at least twice the largest pair reach
    double largest = 0;
    for (std::size_t k = 0; k < n; ++k) largest = std::max(largest, store.radius[k]);
    const double reach = 2 * largest + settings.skin;
    if (box.lx < 2 * reach || (box.periodicZ && box.lz < 2 * reach))
        throw CheckpointError("checkpoint box.*: a period shorter than twice the neighbour cutoff (grain diameter + skin)");
    loadFields(r, "forces.", saved.diagnostics);
    requireFinite("forces.", saved.diagnostics);
    if (saved.diagnostics.maxOverlapIdI >= std::max<std::size_t>(n, 1) ||
        saved.diagnostics.maxOverlapIdJ >= std::max<std::size_t>(n, 1))
        throw CheckpointError("checkpoint forces.max_overlap_id_*: not a grain of the store");
    if (r.get<bool>("walls.present")) {
        saved.walls = WallPair{readWall(r, "walls.bottom."), readWall(r, "walls.top.")};
        std::vector<bool> seen(n, false);
        for (const RigidWall* w : {&saved.walls->bottom, &saved.walls->top}) {
            if (!(w->mass > 0) || w->damping < 0)
                throw CheckpointError("checkpoint walls.*.mass/damping: a wall's mass must be positive, its damping not negative");
            for (const std::uint32_t id : w->grainIds) {
                if (id >= n || seen[id] || store.kind[store.indexOfId(id)] != GrainKind::Wall)
                    throw CheckpointError("checkpoint walls.*.grain_ids: grain " + std::to_string(id) +
                                          " is not a wall grain of the store, or belongs to two walls");
                seen[id] = true;
            }
        }
    }
    return Simulation::restored(std::move(store), box, contact, settings, std::move(saved));
}

Configuration readConfigurationFields(FieldReader& r) {
    Configuration c;
    c.box = readBox(r);
    const ParticleStore saved = readStore(r);
    const auto i = r.getArray<std::vector<std::int64_t>>("list.i");
    const auto j = r.getArray<std::vector<std::int64_t>>("list.j");
    const auto xi = r.getArray<std::vector<double>>("list.xi");
    if (j.size() != i.size() || xi.size() != i.size()) throw CheckpointError("checkpoint pair arrays disagree in length");
    for (std::uint32_t grainId = 0; grainId < saved.size(); ++grainId) c.store.add(saved.grain(saved.indexOfId(grainId)));
    for (std::size_t p = 0; p < i.size(); ++p) {
        if (xi[p] == 0.0) continue;
        if (i[p] < 0 || j[p] < 0 || static_cast<std::size_t>(i[p]) >= saved.size() ||
            static_cast<std::size_t>(j[p]) >= saved.size())
            throw CheckpointError("checkpoint pair index out of range");
        const std::uint32_t a = saved.id[static_cast<std::size_t>(i[p])], b = saved.id[static_cast<std::size_t>(j[p])];
        c.contacts.push_back({std::min(a, b), std::max(a, b), xi[p]});
    }
    return c;
}

}  // namespace dem2d
