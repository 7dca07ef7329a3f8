// Fuzz target: the LAMMPS data-file reader (atom_style sphere, 2D, optional tilt).
#include "fuzz_readers.hpp"

DEM2D_FUZZ_TARGET(readLammpsData)
