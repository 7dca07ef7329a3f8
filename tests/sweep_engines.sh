#!/usr/bin/env bash
# The same campaign plan under real job engines: GNU parallel runs the emitted job list unchanged
# (ENGINE=parallel), a single-node Slurm started here runs the emitted job-array script
# (ENGINE=slurm). Installs Debian's packages if missing; exits 77 (skipped), saying why, where the
# engine cannot run on this machine. Usage: sweep_engines.sh ENGINE DEM2D CAMPAIGN WORK_DIR
set -u
engine=$1
dem2d=$2
campaign=$3
work=$4
rm -rf "$work" && mkdir -p "$work"
install() {  # packages...: installs what is missing, or exits 77
  local missing=()
  for p in "$@"; do dpkg -s "$p" > /dev/null 2>&1 || missing+=("$p"); done
  [ ${#missing[@]} -eq 0 ] && return 0
  if [ "$(id -u)" -ne 0 ] || ! (apt-get update -qq && DEBIAN_FRONTEND=noninteractive \
      apt-get install -y -qq --no-install-recommends "${missing[@]}" > "$work/apt.log" 2>&1); then
    echo "SKIPPED: cannot install ${missing[*]} here (needs root and Debian's archive)"
    exit 77
  fi
}
check_done() {  # every point of the plan is done, as --status reads the directory
  "$dem2d" sweep --status "$work/out" > "$work/status.txt" || { echo "--status failed"; exit 1; }
  local total done
  total=$("$dem2d" sweep "$campaign" --dry-run | grep -c "  task ")
  done=$(awk '$2 == "done"' "$work/status.txt" | wc -l)
  [ "$done" -eq "$total" ] || { echo "$done of $total points done after $engine:"; cat "$work/status.txt"; exit 1; }
  "$dem2d" sweep "$campaign" --out "$work/out" --quiet || { echo "collecting campaign.csv failed"; exit 1; }
  echo "$engine ran the emitted plan: $done points done"
}

if [ "$engine" = parallel ]; then
  install parallel
  "$dem2d" sweep "$campaign" --out "$work/out" --emit parallel > /dev/null || exit 1
  parallel --will-cite -j 2 < "$work/out/jobs.parallel" > "$work/parallel.log" 2>&1 || {
    echo "GNU parallel reported failures:"; cat "$work/parallel.log"; exit 1; }
  check_done
  exit 0
fi

[ "$engine" = slurm ] || { echo "unknown engine $engine"; exit 2; }
install slurm-wlm munge
skip() { echo "SKIPPED: single-node Slurm could not start here: $1"; cleanup; exit 77; }
cleanup() {
  [ -n "${ctld:-}" ] && kill "$ctld" 2> /dev/null
  [ -n "${slurmd_pid:-}" ] && kill "$slurmd_pid" 2> /dev/null
  [ -n "${munged_pid:-}" ] && kill "$munged_pid" 2> /dev/null
  true
}
trap cleanup EXIT
state="$work/slurm"
mkdir -p "$state/spool" "$state/ctld" "$state/munge" "$state/run"
# munge: a private key and socket, so that no system daemon is needed or touched
dd if=/dev/urandom of="$state/munge/munge.key" bs=1024 count=1 2> /dev/null
chmod 400 "$state/munge/munge.key"
socket="$state/munge/munge.socket"
munged --key-file="$state/munge/munge.key" --socket="$socket" --pid-file="$state/munge/munged.pid" \
  --log-file="$state/munge/munged.log" --seed-file="$state/munge/seed" -f > "$state/munge/out.log" 2>&1 \
  || skip "munged did not start ($(tail -1 "$state/munge/munged.log" 2> /dev/null))"
munged_pid=$(cat "$state/munge/munged.pid" 2> /dev/null)
host=$(hostname -s)
cpus=$(nproc)
# two ports free now (not Slurm's fixed ones: two test runs at once on one machine must not collide)
read -r ctld_port slurmd_port < <(/usr/bin/python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("", 0))
print(*(x.getsockname()[1] for x in s))')
cat > "$state/slurm.conf" <<CONF
ClusterName=dem2d-test
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$socket
CredType=cred/munge
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
StateSaveLocation=$state/ctld
SlurmdSpoolDir=$state/spool
SlurmctldPidFile=$state/run/slurmctld.pid
SlurmdPidFile=$state/run/slurmd.pid
SlurmctldLogFile=$state/slurmctld.log
SlurmdLogFile=$state/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
NodeName=$host CPUs=$cpus State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$state/slurm.conf"
slurmctld -D -f "$SLURM_CONF" > "$state/ctld.out" 2>&1 &
ctld=$!
slurmd -D -f "$SLURM_CONF" > "$state/slurmd.out" 2>&1 &
slurmd_pid=$!
for _ in $(seq 1 60); do
  sinfo -h -o "%T" 2> /dev/null | grep -qE "idle|mixed" && break
  sleep 0.5
done
sinfo -h -o "%T" 2> /dev/null | grep -qE "idle|mixed" || skip "the node never came up idle ($(tail -2 "$state/slurmd.log" 2> /dev/null | tr '\n' ' '))"
"$dem2d" sweep "$campaign" --out "$work/out" --emit slurm > /dev/null || exit 1
sbatch --wait "$work/out/sweep.slurm" > "$work/sbatch.log" 2>&1 || {
  echo "the Slurm array failed:"; cat "$work/sbatch.log"; cat "$work"/out/slurm-*.log 2> /dev/null | tail -20; exit 1; }
check_done
