#!/usr/bin/env bash
# mu(I) and phi(I) of the Hertz law side by side with LAMMPS (issue 27, CTest labels `lammps` and
# `slow`): at each inertial number dem2d shears a Lees-Edwards packing at the imposed pressure (its
# servo: the ensemble mu(I) and phi(I) are defined in) to a steady state; from that state, written as
# a LAMMPS data file with its height scaled to the servo run's mean packing fraction, both codes shear at fixed volume (LAMMPS has no height servo: dem2d runs
# lees_edwards.control = volume) for the same strain with the same law, time step and sampling, in
# one run of this script. Both measure the pressure P and mu = -p_xz / p_zz every 50 steps; at the
# common packing fraction phi the codes agree on the state if they agree on P (so on I) and mu --
# that is, each code's phi(I) and mu(I) pass through the same point. python -m studies.lammps_rheology.lammps_rheology
# tabulates, plots and judges (|difference| < 3 combined errors).
#
# Usage: lammps_rheology.sh DEM2D_BINARY WORK_DIR [full]
#   default: 400 grains, short runs (the CTest); full: 1000 grains, the study of docs/contact_laws.md
# Exit 77 (skipped) when LAMMPS cannot be installed.
set -euo pipefail
dem2d=$(realpath "$1")
work=$2
scale=${3:-test}
here=$(cd "$(dirname "$0")" && pwd)
py=/usr/bin/python3
. "$here/require_lammps.sh"
case $scale in
  # the servo run's transient and measured strains, then the fixed-volume runs' transient and measured strains
  test) grains=400 side=28.0 servo_transient=3 servo_strain=3 transient_strain=1 strain=8 ;;
  full) grains=1000 side=40.0 servo_transient=5 servo_strain=10 transient_strain=2 strain=30 ;;
  *) echo "scale must be test or full, not $scale"; exit 2 ;;
esac
blocks=16
# k_n whose stiffness at the unit force is 1e4 P_w, as the Hooke tiers (docs/contact_laws.md)
hertz_kn=1088700.0
rm -rf "$work" && mkdir -p "$work" && cd "$work"
common=(--quiet --set scene.grains=$grains --set scene.lx=$side --set scene.lz=$side --set contact.law=hertz
        --set contact.kn=$hertz_kn --set output.plots=false --set output.checkpoint_interval=0)

for inertial in 0.1 0.03 0.01; do
  # 1. the servo's steady state at this I (prepared, then sheared: its transient and measured strains)
  gd=$($py -c "print($inertial * (3.141592653589793 / 4) ** 0.5)")  # gammadot at P = 1 (grain mass 1), for the lengths
  "$dem2d" run "$here/../profiles/lees_edwards.toml" "${common[@]}" --out "P$inertial" \
    --set lees_edwards.inertial_number=$inertial --set measure.transient="$($py -c "print($servo_transient / $gd)")" \
    --set measure.duration="$($py -c "print($servo_strain / $gd)")"
  read -r gd dt phi < <($py -c "
import tomllib
s = tomllib.load(open('P$inertial/summary.toml', 'rb'))
print(repr(s['shear_rate_per_t0']), repr(s['dt_t0']), repr(s['packing_fraction']))")
  # the servo's last state, its height scaled to the run's mean packing fraction (studies.lammps_rheology.lammps_rheology)
  PYTHONPATH="$here/../python:$here/.." $py -m studies.lammps_rheology.lammps_rheology rescale "P$inertial/final.data" "S$inertial.data" \
    --packing-fraction "$phi" --shear-rate "$gd"
  transient_steps=$($py -c "print(round($transient_strain / $gd / $dt / 50) * 50)")
  block_steps=$($py -c "print(round($strain / $blocks / $gd / $dt / 50) * 50)")
  # 2. dem2d at fixed volume from that state: the same steps as LAMMPS below
  "$dem2d" run "$here/../profiles/lees_edwards.toml" "${common[@]}" --out "V$inertial" \
    --set lees_edwards.inertial_number=$inertial --set lees_edwards.control=volume \
    --set scene.initial_configuration="S$inertial.data" --set measure.blocks=$blocks \
    --set measure.transient="$($py -c "print(repr($transient_steps * $dt))")" \
    --set measure.duration="$($py -c "print(repr($blocks * $block_steps * $dt))")"
  # 3. LAMMPS at fixed volume from the same state: the same law (gran/hertz/history, LAMMPS's
  #    gamma_n from dem2d's [contact] table, no tangential dashpot as dem2d's default), disks'
  #    moment of inertia, the same dt; the kinetic stress with dem2d's streaming profile
  #    gammadot (y - ly/2) removed (the state's mean flow is centred there, and LAMMPS keeps it)
  read -r kn kt gamman f < <($py -c "
import tomllib
c = tomllib.load(open('V$inertial/summary.toml', 'rb'))['contact']
assert c['law'] == 'hertz', c
print(c['kn_Pw'], c['kt_Pw'], c['lammps_gamma_n_per_t0'], c['friction'])")
  cat > "L$inertial.in" <<LMP
units lj
dimension 2
atom_style sphere
atom_modify map array
boundary p p p
read_data S$inertial.data
comm_modify vel yes
neighbor 0.3 bin
neigh_modify delay 0 every 1 check yes
pair_style gran/hertz/history $kn $kt $gamman 0.0 $f 1 limit_damping
pair_coeff * *
fix move all nve/sphere disc
fix plane all enforce2d
fix shear all deform 1 xy erate $gd remap v flip yes
timestep $dt
thermo 100000
run $transient_steps
reset_timestep 0
variable yc equal 0.5*(ylo+yhi)
variable kxy atom mass*(vx-$gd*(y-v_yc))*vy
variable kyy atom mass*vy*vy
compute kinetic all reduce sum v_kxy v_kyy
compute virial all pressure NULL virial
variable p equal c_virial[2]+c_kinetic[2]/(lx*ly)
variable mu equal -(c_virial[4]+c_kinetic[1]/(lx*ly))/v_p
fix blocks all ave/time 50 $((block_steps / 50)) $block_steps v_p v_mu file L$inertial.blocks
run $((blocks * block_steps))
LMP
  lmp -in "L$inertial.in" -log "L$inertial.log" >/dev/null || { echo "LAMMPS failed at I = $inertial:"; tail -5 "L$inertial.log"; exit 1; }
done
PYTHONPATH="$here/../python:$here/.." $py -m studies.lammps_rheology.lammps_rheology report . --inertial 0.1 0.03 0.01
