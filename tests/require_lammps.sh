# Sourced by the LAMMPS tests: installs Debian's lammps where it is missing and this is root, or
# exits 77 (CTest's skip) saying why.
if ! command -v lmp >/dev/null; then
  if [ "$(id -u)" -ne 0 ] || ! (apt-get update -qq && DEBIAN_FRONTEND=noninteractive \
      apt-get install -y -qq --no-install-recommends lammps >/dev/null); then
    echo "SKIPPED: LAMMPS (Debian package lammps) is not installed and cannot be installed here"
    exit 77
  fi
fi
