// LAMMPS data files (2D, atom_style sphere; LAMMPS' y is our z): written for LAMMPS runs and
// comparisons, read back as initial configurations.
#pragma once

#include <string>

#include "configuration_file.hpp"

namespace dem2d {

// Atom types: 1 free grain, 2 wall grain (mass 0 for us, density 1 for LAMMPS, which must
// freeze them). Density is what LAMMPS' atom_style sphere turns into our mass, also in 2D:
// mass / (4/3 pi r^3).
// Atoms: id type diameter density x y z; Velocities: id vx vy vz wx wy wz. A Lees-Edwards
// image offset is written as the tilt xy, reduced to [-lx/2, lx/2) as LAMMPS requires.
std::string formatLammpsData(const ParticleStore& store, const PeriodicBox& box);
void writeLammpsData(const std::string& path, const ParticleStore& store, const PeriodicBox& box);

// The tilt LAMMPS accepts for an image offset: offset modulo lx, in [-lx/2, lx/2).
double reducedTilt(double offset, double lx);

// Reads what formatLammpsData and LAMMPS' write_data write (sections in any order,
// comments, image flags ignored, any tilt taken modulo lx). Without wall grains (type 2) the
// box is doubly periodic and positions are taken relative to (xlo, ylo); with them it is
// bounded along y and y is kept. Ids are renumbered 0..N-1 in the order of the LAMMPS ids.
// Throws std::runtime_error with the line.
Configuration parseLammpsData(const std::string& text, const std::string& sourceName);
Configuration readLammpsData(const std::string& path);

}  // namespace dem2d
