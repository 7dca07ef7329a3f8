// LAMMPS data files (2D, atom_style sphere; LAMMPS' y is our z): written for LAMMPS runs and
// comparisons, read back as initial configurations.
#pragma once

#include <string>

#include "configuration_file.hpp"

namespace dem2d {

// Atom types: 1 free grain, 2 wall grain. Density is the 2D one, mass / (pi r^2).
// Atoms: id type diameter density x y z; Velocities: id vx vy vz wx wy wz.
std::string formatLammpsData(const ParticleStore& store, const PeriodicBox& box);
void writeLammpsData(const std::string& path, const ParticleStore& store, const PeriodicBox& box);

// Reads what formatLammpsData writes (and hand-written files of the same layout:
// sections in any order, comments, image flags ignored). Ids are renumbered 0..N-1
// in the order of the LAMMPS ids. Throws std::runtime_error with the line.
Configuration parseLammpsData(const std::string& text, const std::string& sourceName);
Configuration readLammpsData(const std::string& path);

}  // namespace dem2d
