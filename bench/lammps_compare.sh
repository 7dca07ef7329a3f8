#!/usr/bin/env bash
# Side by side with LAMMPS: installs Debian's lammps (GRANULAR package, pair gran/hooke/history),
# runs it on the same sheared dense packing (written by dem2d as a LAMMPS data file) with the same
# contact law, on 1 and 2 MPI ranks, and compares ns/particle-step with dem2d's reference and SIMD
# kernels on 1 and 2 threads. Only this benchmark installs LAMMPS; the tests never need it.
# Usage: bench/lammps_compare.sh [steps]   (results: bench/results/lammps_compare.txt)
set -euo pipefail
cd "$(dirname "$0")/.."
steps=${1:-4000}
if ! command -v lmp >/dev/null; then
  sudo=""; [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq && DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends lammps openmpi-bin
fi
cmake --preset release >/dev/null && cmake --build --preset release -j "$(nproc)" --target dem2d >/dev/null
dem2d=build/release/drivers/dem2d
work=$(mktemp -d)
# a dense frictional packing of 2000 grains at P = 1, written as final.data
$dem2d run profiles/default.toml --quiet --out "$work/packing" --set measure.duration=0.0 --set output.plots=false >/dev/null
# contact parameters exactly as dem2d derives them (gamma_n = eta_n / m_eff for LAMMPS)
read -r kn kt gamman xmu dt < <($dem2d profile profiles/default.toml | /usr/bin/python3 -c '
import sys, math, re
text = sys.stdin.read()
def get(section, key):
    block = text.split("[" + section + "]")[1].split("[")[0]
    return float(re.search(r"^" + key + r"\s*=\s*([^\s#]+)", block, re.M).group(1))
kn, ratio, e, f, nc = get("contact", "kn"), get("contact", "kt_over_kn"), get("contact", "restitution"), get("contact", "friction"), get("numerics", "n_c")
summary = open("'"$work"'/packing/summary.toml").read()
dt = float(re.search(r"^dt_t0 = (\S+)", summary, re.M).group(1))
# zeta of the clamped law, as dem2d solves it: read it back from dt = t_c / n_c is not enough, so recompute
def clamped(z):
    wd = math.sqrt(1 - z * z); ph = math.pi - math.atan2(2 * z * wd, 1 - 2 * z * z); tf = ph / wd
    return -math.exp(-z * tf) * (math.cos(ph) - z / wd * math.sin(ph))
lo, hi = 0.0, 0.999
for _ in range(200):
    mid = 0.5 * (lo + hi)
    lo, hi = (mid, hi) if clamped(mid) > e else (lo, mid)
zeta = 0.5 * (lo + hi)
meff = 0.5
gamman = 2 * zeta * math.sqrt(kn * meff) / meff
print(kn, ratio * kn, gamman, f, dt)')
gammadot=0.0886
cat > "$work/in.shear" <<LMP
units lj
dimension 2
atom_style sphere
boundary p p p
read_data $work/packing/final.data
change_box all triclinic
set group all mass 1.0
comm_modify vel yes
neighbor 0.3 bin
neigh_modify delay 0 every 1 check yes
pair_style gran/hooke/history $kn $kt $gamman 0.0 $xmu 1
pair_coeff * *
fix 1 all nve/sphere disc
fix 2 all enforce2d
fix 3 all deform 1 xy erate $gammadot remap v
timestep $dt
thermo 1000
run $steps
LMP
lammps_rate() {  # ns per particle-step from LAMMPS' "Loop time"
  grep "Loop time" "$1" | awk '{print $4 / ($9 * $12) * 1e9}'
}
lmp -in "$work/in.shear" -log "$work/lmp1.log" >/dev/null
mpirun --allow-run-as-root --oversubscribe -np 2 lmp -in "$work/in.shear" -log "$work/lmp2.log" >/dev/null
dem2d_rate() {  # ns per particle-step of a dem2d Lees-Edwards run on the same packing
  OMP_NUM_THREADS=$2 $dem2d run profiles/lees_edwards.toml --quiet --out "$work/dem2d-$1-$2" \
    --set scene.initial_configuration="$work/packing/final.data" --set numerics.kernel="$1" \
    --set measure.transient=0.0 --set measure.duration=$(/usr/bin/python3 -c "print($steps*$dt)") \
    --set output.plots=false --set output.checkpoint_interval=0 >/dev/null
  grep ns_per_particle_step "$work/dem2d-$1-$2/summary.toml" | awk '{print $3}'
}
l1=$(lammps_rate "$work/lmp1.log"); l2=$(lammps_rate "$work/lmp2.log")
r1=$(dem2d_rate reference 1); s1=$(dem2d_rate simd 1); s2=$(dem2d_rate simd 2)
{
  echo "LAMMPS vs dem2d, 2000 grains, dense frictional packing sheared at gammadot = $gammadot, $steps steps"
  echo "LAMMPS $(lmp -h | grep -m1 -o 'Simulator - .*' | cut -d' ' -f3-), gran/hooke/history, kn=$kn kt=$kt gamma_n=$gamman xmu=$xmu dt=$dt"
  printf "%-28s %10s %10s\n" "code" "ns/p-step" "LAMMPS-1/x"
  for row in "LAMMPS 1 rank:$l1" "LAMMPS 2 ranks:$l2" "dem2d reference 1 thread:$r1" "dem2d simd 1 thread:$s1" "dem2d simd 2 threads:$s2"; do
    label=${row%%:*}; value=${row##*:}
    printf "%-28s %10.2f %10.2f\n" "$label" "$value" "$(/usr/bin/python3 -c "print($l1/$value)")"
  done
} | tee bench/results/lammps_compare.txt
rm -rf "$work"
