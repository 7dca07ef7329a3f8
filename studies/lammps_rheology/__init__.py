"""The lammps rheology study (see its README.md)."""
