#!/usr/bin/env bash
# make test-slurm: the distributed path of a sweep tested on a real Slurm.
#
# Usage: harness/orchestration/test_slurm.sh MPCBENCH   (as root, from anywhere)
#
# Installs slurm-wlm and munge from Debian when they are missing, starts a
# one-node cluster on this machine (munged, slurmctld and slurmd with a
# temporary slurm.conf and state under a temporary directory, on ports of
# their own), runs configs/sweeps/tiny.json as a Slurm job array and locally,
# and checks that the two collected tables agree on every deterministic
# column. The daemons it started are stopped on exit, whatever happened.
set -euo pipefail

[[ $# -eq 1 && -x $1 ]] || { echo "usage: harness/orchestration/test_slurm.sh MPCBENCH" >&2; exit 2; }
mpcbench=$(realpath "$1")
root=$(cd "$(dirname "$0")/../.." && pwd)
python=${PYTHON:-/usr/bin/python3}
sweep_file=configs/sweeps/tiny.json
cd "$root"

missing=$(for p in slurm-wlm munge; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || echo "$p"; done)
if [[ -n $missing ]]; then
  [[ $(id -u) == 0 ]] || { echo "test-slurm: run as root to apt-get install:" $missing >&2; exit 1; }
  echo "test-slurm: installing" $missing
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $missing > /dev/null
fi

tmp=$(mktemp -d /tmp/mpcbench-slurm.XXXXXX)
pids=()
stop() {
  for pid in "${pids[@]}"; do kill "$pid" 2> /dev/null || true; done
  for pid in "${pids[@]}"; do wait "$pid" 2> /dev/null || true; done
  rm -rf "$tmp"
}
trap stop EXIT

# munge: a key and a socket of this test's own, so that a munged already
# running (or none) does not matter.
mkdir -p "$tmp/munge" "$tmp/state" "$tmp/spool"
chmod 711 "$tmp/munge"  # clients reach the socket; the key stays root's
dd if=/dev/urandom of="$tmp/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$tmp/munge/munge.key"
socket=$tmp/munge/munge.socket
munged --foreground --force --key-file="$tmp/munge/munge.key" --socket="$socket" \
  --pid-file="$tmp/munge/munged.pid" --log-file="$tmp/munge/munged.log" \
  --seed-file="$tmp/munge/munged.seed" > "$tmp/munge/munged.out" 2>&1 &
pids+=($!)

host=$(hostname -s)
export SLURM_CONF=$tmp/slurm.conf
cat > "$SLURM_CONF" <<EOF
ClusterName=mpcbench-test
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
SlurmctldPort=16817
SlurmdPort=16818
AuthType=auth/munge
AuthInfo=socket=$socket
CredType=cred/munge
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
ReturnToService=2
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
NodeName=$host CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
for _ in $(seq 50); do [[ -S $socket ]] && break; sleep 0.1; done
slurmctld -D -i -f "$SLURM_CONF" > "$tmp/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" > "$tmp/slurmd.out" 2>&1 &
pids+=($!)
for _ in $(seq 100); do
  sinfo -h -o %T 2> /dev/null | grep -q idle && break
  sleep 0.2
done
if ! sinfo -h -o %T 2> /dev/null | grep -q idle; then
  echo "test-slurm: the one-node cluster did not come up; its logs:" >&2
  tail -n 20 "$tmp"/slurmctld.log "$tmp"/slurmd.log "$tmp"/*.out >&2 || true
  exit 1
fi
echo "test-slurm: one-node cluster up ($host, $(nproc) CPUs)"

local_dir=$tmp/local slurm_dir=$tmp/slurm
"$python" harness/orchestration sweep "$sweep_file" --mpcbench "$mpcbench" --out "$local_dir"
"$python" harness/orchestration sweep "$sweep_file" --mpcbench "$mpcbench" --out "$slurm_dir" --jobs-only
n=$(wc -l < "$slurm_dir/jobs.txt")
# One array task per job line, as README.md shows for an existing cluster.
sbatch --wait --array="1-$n" --chdir="$root" --output="$slurm_dir/task-%a.out" \
  --wrap "harness/orchestration/run_job.sh '$mpcbench' '$slurm_dir/runs' \"\$(sed -n \"\${SLURM_ARRAY_TASK_ID}p\" '$slurm_dir/jobs.txt')\""
"$python" harness/orchestration sweep "$sweep_file" --mpcbench "$mpcbench" --out "$slurm_dir" --collect-only
"$python" - "$local_dir/sweep.json" "$slurm_dir/sweep.json" <<'EOF'
import json, sys
# Timing columns differ between two runs of one config (configs/README.md).
timing = {"solve_time_us.p50", "solve_time_us.p99", "deadline_misses"}
local, slurm = (json.load(open(p))["rows"] for p in sys.argv[1:])
strip = lambda rows: [{k: v for k, v in r.items() if k not in timing} for r in rows]
if strip(local) != strip(slurm):
    sys.exit(f"test-slurm: the Slurm array's table differs from the local one:\n"
             f"  local {strip(local)}\n  slurm {strip(slurm)}")
print(f"test-slurm: {len(slurm)} runs of the Slurm array equal the local run's")
EOF
