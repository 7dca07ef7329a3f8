#!/usr/bin/env bash
# Side by side with LAMMPS, on a sheared steady state: dem2d shears a 2000-grain frictional packing
# in a Lees-Edwards box at I = 0.05 until it is steady (strain 2), then LAMMPS (Debian's, GRANULAR
# package: gran/hooke/history with limit_damping, the same law and constants, fix deform with
# remap v) and dem2d (reference and SIMD, 1 thread; SIMD 2 threads; LAMMPS 2 ranks) continue that
# same state for the same number of steps. Repetitions alternate between the codes; medians.
# Usage: bench/lammps_compare.sh [steps] [repetitions]
# Results: bench/results/lammps_compare.json (read by python -m dem2d.dashboard) and lammps_compare.txt.
set -euo pipefail
cd "$(dirname "$0")/.."
steps=${1:-20000}
reps=${2:-3}
if ! command -v lmp >/dev/null; then
  sudo=""; [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq && DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends lammps openmpi-bin
fi
cmake --preset release >/dev/null && cmake --build --preset release -j "$(nproc)" --target dem2d >/dev/null
dem2d=$PWD/build/release/drivers/dem2d
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
inertial=0.05
# the sheared steady state: 2000 grains, strain 1 of transient then strain 1 more
$dem2d run profiles/lees_edwards.toml --quiet --out "$work/state" --kernel simd --set scene.grains=2000 \
  --set scene.lx=60.0 --set scene.lz=60.0 --set lees_edwards.inertial_number=$inertial \
  --set measure.transient=22.6 --set measure.duration=22.6 --set output.plots=false >/dev/null
read -r kn kt gamman xmu dt gammadot < <(/usr/bin/python3 -c '
import tomllib, sys
s = tomllib.load(open(sys.argv[1], "rb")); c = s["contact"]
print(c["kn_Pw"], c["kt_Pw"], c["lammps_gamma_n_per_t0"], c["friction"], s["dt_t0"], s["shear_rate_per_t0"])' "$work/state/summary.toml")
cat > "$work/in.shear" <<LMP
units lj
dimension 2
atom_style sphere
boundary p p p
read_data $work/state/final.data
comm_modify vel yes
neighbor 0.3 bin
neigh_modify delay 0 every 1 check yes
pair_style gran/hooke/history $kn $kt $gamman 0.0 $xmu 1 limit_damping
pair_coeff * *
fix 1 all nve/sphere disc
fix 2 all enforce2d
fix 3 all deform 1 xy erate $gammadot remap v flip yes
timestep $dt
thermo 10000
run $steps
LMP
lammps_rate() {  # wall ns per particle-step from LAMMPS' "Loop time of T on P procs for S steps with N atoms"
  grep "Loop time" "$1" | awk '{print $4 / ($9 * $12) * 1e9}'
}
dem2d_rate() {  # kernel threads: ns per particle-step of dem2d continuing the same state
  OMP_NUM_THREADS=$2 $dem2d run profiles/lees_edwards.toml --quiet --out "$work/d-$1-$2" \
    --set scene.initial_configuration="$work/state/final.config" --set numerics.kernel="$1" \
    --set lees_edwards.inertial_number=$inertial --set measure.transient=0.0 \
    --set measure.duration=$(/usr/bin/python3 -c "print($steps*$dt)") --set measure.sample_interval=1000 \
    --set output.plots=false --set output.checkpoint_interval=0 >/dev/null
  /usr/bin/python3 -c 'import tomllib, sys; print(tomllib.load(open(sys.argv[1], "rb"))["ns_per_particle_step"])' \
    "$work/d-$1-$2/summary.toml"
}
declare -A samples
for rep in $(seq "$reps"); do
  lmp -in "$work/in.shear" -log "$work/l1.log" >/dev/null
  samples[lammps1]+="$(lammps_rate "$work/l1.log") "
  samples[simd1]+="$(dem2d_rate simd 1) "
  samples[reference1]+="$(dem2d_rate reference 1) "
  mpirun --allow-run-as-root --oversubscribe -np 2 lmp -in "$work/in.shear" -log "$work/l2.log" >/dev/null
  samples[lammps2]+="$(lammps_rate "$work/l2.log") "
  samples[simd2]+="$(dem2d_rate simd 2) "
done
kernel=$(/usr/bin/python3 -c 'import tomllib, sys; print(tomllib.load(open(sys.argv[1], "rb"))["kernel"])' "$work/d-simd-1/summary.toml")
/usr/bin/python3 - "$steps" "$reps" "$kernel" "${samples[lammps1]}" "${samples[lammps2]}" "${samples[reference1]}" \
  "${samples[simd1]}" "${samples[simd2]}" <<'PY'
import json, platform, statistics, subprocess, sys, datetime
steps, reps, kernel = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
names = ["LAMMPS 1 rank", "LAMMPS 2 ranks", "dem2d reference 1 thread", f"dem2d simd 1 thread ({kernel})",
         "dem2d simd OMP_NUM_THREADS=2 (sequential below parallel_min_grains)"]
runs = {n: [float(v) for v in s.split()] for n, s in zip(names, sys.argv[4:9])}
cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "?")
version = subprocess.run(["lmp", "-h"], capture_output=True, text=True).stdout
version = next((l.split("Simulator - ", 1)[1].strip() for l in version.splitlines() if "Simulator - " in l), "?")
git = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip()
median = {n: statistics.median(v) for n, v in runs.items()}
result = {"date": datetime.date.today().isoformat(), "git": git, "cpu": cpu, "host": platform.node(),
          "lammps": version, "state": "2000 grains, f = 0.4, Lees-Edwards at I = 0.05, steady (strain 2)",
          "steps": steps, "repetitions": reps, "ns_per_particle_step": runs, "median": median,
          "speedup_simd_vs_lammps_1": median["LAMMPS 1 rank"] / median[names[3]],
          "speedup_simd2_vs_lammps_2": median["LAMMPS 2 ranks"] / median[names[4]]}
json.dump(result, open("bench/results/lammps_compare.json", "w"), indent=1)
with open("bench/results/lammps_compare.txt", "w") as out:
    out.write(f"LAMMPS vs dem2d on {result['state']}, {steps} steps, {reps} alternating repetitions "
              f"(medians); {cpu}, {result['date']}, git {git}; LAMMPS {version}\n")
    out.write(f"{'code':44} {'ns/p-step':>10} {'LAMMPS-1/x':>11}   repetitions\n")
    for n in names:
        out.write(f"{n:44} {median[n]:10.2f} {median['LAMMPS 1 rank'] / median[n]:11.2f}   "
                  + " ".join(f"{v:.1f}" for v in runs[n]) + "\n")
print(open("bench/results/lammps_compare.txt").read())
PY
