#!/usr/bin/env bash
# LAMMPS round trip (CTest label `lammps`): Debian's LAMMPS reads the data files dem2d writes (a
# sheared Lees-Edwards state with its tilt, a shear cell with walls) and computes the same forces on
# its first (setup) step; dem2d reads a sheared state that LAMMPS wrote (tilt flipped by LAMMPS,
# box origin anywhere, image flags) and computes the same forces as LAMMPS does on it.
# Usage: lammps_roundtrip.sh DEM2D_BINARY WORK_DIR. Exit 77 (skipped) when LAMMPS cannot be installed.
#
# LAMMPS runs gran/hooke/history with limit_damping: like dem2d, no attractive normal force when the
# dashpot outweighs the spring. Why the setup step: a data file holds no contact springs, and on its setup step LAMMPS does not
# update its shear history, so both codes evaluate the law with zero springs and the same
# velocities: normal spring + dashpot, no tangential force. After the first real step the codes
# differ by design (documented in docs/howto/states.md): LAMMPS updates its history by rotating the spring
# into the new tangent plane and puts the contact point at the grain surface (lever arm r, ours
# r - delta/2).
set -euo pipefail
dem2d=$1
work=$2
here=$(cd "$(dirname "$0")" && pwd)
. "$here/require_lammps.sh"
rm -rf "$work" && mkdir -p "$work" && cd "$work"
py=/usr/bin/python3
compare="$py $here/lammps_compare_forces.py"

# 1. a sheared Lees-Edwards state, its image offset written as a LAMMPS tilt
"$dem2d" run "$here/../profiles/lees_edwards.toml" --quiet --out le --set scene.grains=200 --set scene.lx=18.0 \
  --set scene.lz=18.0 --set lees_edwards.inertial_number=0.05 --set measure.transient=5.0 \
  --set measure.duration=10.0 --set output.plots=false --set output.checkpoint_interval=0 >/dev/null
grep -q " xy xz yz" le/final.data || { echo "the sheared state has no tilt"; exit 1; }
read -r kn kt gamman dt < <($py -c '
import sys, tomllib
s = tomllib.load(open("le/summary.toml", "rb"))
c = s["contact"]
print(c["kn_Pw"], c["kt_Pw"], c["lammps_gamma_n_per_t0"], s["dt_t0"])')

lammps_forces() {  # data file, output prefix, xmu, boundary[, pair style]: LAMMPS' setup forces and masses
  local style=${5:-"gran/hooke/history $kn $kt $gamman 0.0 $3 1 limit_damping"}
  cat > "$2.in" <<LMP
units lj
dimension 2
atom_style sphere
atom_modify map array
boundary $4
read_data $1
group walls type 2
comm_modify vel yes
neighbor 0.3 bin
pair_style $style
pair_coeff * *
fix freeze walls freeze
timestep $dt
dump forces all custom 1 $2.dump id type mass fx fy tqz
dump_modify forces format float %.17g sort id
run 0
LMP
  lmp -in "$2.in" -log "$2.log" >/dev/null || { echo "LAMMPS failed on $1:"; tail -5 "$2.log"; exit 1; }
}

dem2d_forces() {  # data file, output dir, scene profile, overrides...: dem2d's forces of the loaded state
  local data=$1 out=$2 profile=$3
  shift 3
  "$dem2d" run "$here/../profiles/$profile" --quiet --out "$out" --set scene.initial_configuration="$data" \
    --set measure.transient=0.0 --set measure.duration=0.0 --set output.plots=false \
    --set output.checkpoint_interval=0 "$@" >/dev/null
}

# 2. zero velocities: elastic forces only, across the tilted images
$py "$here/lammps_compare_forces.py" --zero-velocities le/final.data le0.data
lammps_forces le0.data lmp0 0.4 "p p p"
dem2d_forces le0.data d0 default.toml
$compare lmp0.dump d0/final.xyz "sheared state, zero velocities"

# 3. random velocities (no mean flow, so the periodic scene keeps them): the dashpots too
$py "$here/lammps_compare_forces.py" --random-velocities le/final.data le1.data
lammps_forces le1.data lmp1 0.4 "p p p"
dem2d_forces le1.data d1 default.toml
$compare lmp1.dump d1/final.xyz "sheared state, random velocities"

# 3b. the Hertz law (issue 27): gran/hertz/history, the same state with random velocities (spring and
#     dashpot times sqrt(R_eff delta)); k_n chosen so that its stiffness at the unit force is the Hooke
#     k_n of the run (docs/contact_laws.md), gamma_n from dem2d's own [contact] table
hertz_kn=$($py -c "print(repr(($kn / (0.75 * 2 ** (1 / 3))) ** 1.5))")
dem2d_forces le1.data dh default.toml --set contact.law=hertz --set contact.kn="$hertz_kn"
read -r hkn hkt hgamman < <($py -c '
import tomllib
c = tomllib.load(open("dh/summary.toml", "rb"))["contact"]
assert c["law"] == "hertz", c
print(c["kn_Pw"], c["kt_Pw"], c["lammps_gamma_n_per_t0"])')
lammps_forces le1.data lmph 0.4 "p p p" "gran/hertz/history $hkn $hkt $hgamman 0.0 0.4 1 limit_damping"
$compare lmph.dump dh/final.xyz "Hertz law, sheared state, random velocities"

# 3c. Hertz after one real step, history advanced on both sides: e = 1 (no dashpot, so that LAMMPS's
#     setup forces after `run 1` -- which use the full-step velocities -- are the step's forces), the
#     random velocities, no spin at the start (so the first step's tangential increment does not see
#     the codes' different lever arms); both integrate one velocity-Verlet step, LAMMPS's `run 0`
#     then evaluates the law with the spring it advanced, dem2d writes the forces of its one step
$py "$here/lammps_compare_forces.py" --random-velocities-no-spin le/final.data le2.data
dem2d_forces le2.data dh1e default.toml --set contact.law=hertz --set contact.kn="$hertz_kn" --set contact.restitution=1.0
read -r dt1 ekt < <($py -c '
import tomllib
s = tomllib.load(open("dh1e/summary.toml", "rb"))
print(repr(s["dt_t0"]), s["contact"]["kt_Pw"])')
dem2d_forces le2.data dh1 default.toml --set contact.law=hertz --set contact.kn="$hertz_kn" --set contact.restitution=1.0 \
  --set measure.duration="$dt1"
grep -q "^steps = 1$" dh1/summary.toml || { echo "dem2d did not run exactly one step"; grep "^steps" dh1/summary.toml; exit 1; }
cat > step1.in <<LMP
units lj
dimension 2
atom_style sphere
atom_modify map array
boundary p p p
read_data le2.data
comm_modify vel yes
neighbor 0.3 bin
pair_style gran/hertz/history $hertz_kn $ekt 0.0 0.0 0.4 1 limit_damping
pair_coeff * *
fix move all nve/sphere disc
fix plane all enforce2d
timestep $dt1
run 1
dump forces all custom 1 lmph1.dump id type mass fx fy tqz
dump_modify forces format float %.17g sort id
run 0
LMP
lmp -in step1.in -log step1.log >/dev/null || { echo "LAMMPS failed on the Hertz step:"; tail -5 step1.log; exit 1; }
$compare lmph1.dump dh1/final.xyz "Hertz law after one step (history advanced), e = 1" --with-torques

# 4. a shear cell: LAMMPS reads its walls (type 2, frozen); elastic forces on the free grains
"$dem2d" run "$here/../profiles/shear_cell.toml" --quiet --out cell --set shear_cell.lx=10.0 \
  --set shear_cell.layer_thickness=2.0 --set shear_cell.h_b=3.0 --set measure.transient=20.0 \
  --set measure.duration=1.0 --set output.plots=false --set output.checkpoint_interval=0 >/dev/null
$py "$here/lammps_compare_forces.py" --zero-velocities cell/final.data cell0.data
lammps_forces cell0.data lmpcell 0.4 "p f p"
dem2d_forces cell0.data dcell shear_cell.toml --set shear_cell.lx=10.0 --set shear_cell.layer_thickness=2.0 \
  --set shear_cell.h_b=3.0 --set shear_cell.wall_speed=0.0
$compare lmpcell.dump dcell/final.xyz "shear cell, zero velocities" --free-only

# 5. LAMMPS shears the state (its tilt flips past lx/2), writes it; dem2d reads what LAMMPS wrote
cat > shear.in <<LMP
units lj
dimension 2
atom_style sphere
atom_modify map array
boundary p p p
read_data le/final.data
comm_modify vel yes
neighbor 0.3 bin
pair_style gran/hooke/history $kn $kt $gamman 0.0 0.0 1 limit_damping
pair_coeff * *
fix move all nve/sphere disc
fix plane all enforce2d
fix shear all deform 1 xy erate 0.5 remap v flip yes
timestep $dt
run 5000
unfix shear
velocity all set 0.0 0.0 0.0
dump forces all custom 1 lmpw.dump id type mass fx fy tqz
dump_modify forces format float %.17g sort id
run 0
write_data lmp.data
LMP
lmp -in shear.in -log shear.log >/dev/null || { echo "LAMMPS failed shearing the state:"; tail -5 shear.log; exit 1; }
# the tilt grew past lx/2 on the way (xy0 + erate ly t), so LAMMPS flipped the box to the other side
$py - "$dt" <<'PY'
import sys
def box(path):
    text = open(path).read().split("\n")
    get = lambda tag: [float(w) for w in next(l for l in text if l.endswith(tag)).split()[:2]]
    (xlo, xhi), (ylo, yhi), xy = get("xlo xhi"), get("ylo yhi"), get("xy xz yz")[0]
    return xhi - xlo, yhi - ylo, xy
lx, ly, before = box("le/final.data")
_, _, after = box("lmp.data")
unflipped = before + 0.5 * ly * 5000 * float(sys.argv[1])
print(f"LAMMPS tilt: {before:.4g} -> {after:.4g} d (unflipped {unflipped:.4g} d, lx = {lx:.4g} d)")
ok = abs(unflipped) > lx / 2 and abs(after) <= lx / 2 and abs((unflipped - after) / lx - round((unflipped - after) / lx)) < 1e-6
sys.exit(0 if ok else "LAMMPS did not flip its box as expected")
PY
dem2d_forces lmp.data dw default.toml --set contact.friction=0.0
$compare lmpw.dump dw/final.xyz "state sheared and written by LAMMPS"
echo "LAMMPS round trip: ok"
