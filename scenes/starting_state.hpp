// A saved state that a scene starts from, whatever file holds it (dem2d configuration, LAMMPS
// data file, checkpoint), and the pieces of the scenes' rules for taking it over.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

#include "core/contact_params.hpp"
#include "engine/wall_pair.hpp"
#include "io/configuration_file.hpp"

namespace dem2d {

struct StartingState {
    Configuration configuration;  // box, grains in id order, live contacts, carried scene state
    std::string source;           // the file, for messages
};

// A state that does not fit the scene asked to start from it.
class SceneStateError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// Reads .config (dem2d configuration), .data / .lammps (LAMMPS data file) or .dem2d (a checkpoint:
// its grains, box, contact springs and carried scene state). Throws with the path on bad input.
StartingState readStartingState(const std::string& path);

// Refuses (SceneStateError) a state the profile's time step cannot integrate: its lightest free
// grain, with the profile's contact law, needs a step below half the velocity-Verlet critical one
// (the loader's bound for the profile's own grain mass, held for every grain of the state).
void requireIntegrable(const StartingState& state, const ContactSettings& contact, double dt);

// Counts of a state's grains by kind.
std::size_t wallGrainCount(const ParticleStore& store);

// Removes the mean flow from the free grains' velocities: the least-squares profile
// vx = a + b (z - lz/2) and the mean vz. Returns b, the shear rate removed (1/t0).
double removeMeanFlow(ParticleStore& store, double lz);

// The two walls of a state with wall grains: rows split at the middle of their heights, each
// row at one height (within 1e-6 d), z velocity from its grains. Drive, mass and load are the
// scene's. Throws SceneStateError naming the state where it has no such two rows.
WallPair wallsOfState(const StartingState& state);

}  // namespace dem2d
