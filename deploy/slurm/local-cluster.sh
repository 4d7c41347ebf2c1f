#!/bin/bash
# A real Slurm run on one machine: installs Debian's slurm-wlm and munge if
# missing, starts munged, slurmctld and slurmd without systemd on a
# private configuration, runs a K-shard Monte Carlo as a job array plus
# the dependent merge (submit.sh), checks the merged stats.json against a
# single run of the same seeds, and stops the daemons.
#   [RUNS=40] [K=4] [MODES=radar,loose,tight] [ASCENT=path] deploy/slurm/local-cluster.sh
# Needs root (the daemons run as root here). Its last output is in
# docs/scaling.md.
set -euo pipefail
RUNS=${RUNS:-40} K=${K:-4} MODES=${MODES:-radar,loose,tight}
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
ASCENT=${ASCENT:-$root/target/release/ascent}
[ -x "$ASCENT" ] || { echo "no $ASCENT: cargo build --release first" >&2; exit 1; }
if ! command -v slurmctld > /dev/null || ! command -v munged > /dev/null; then
  install() { DEBIAN_FRONTEND=noninteractive apt-get install -y -q slurm-wlm munge > /dev/null; }
  install || { apt-get update -q > /dev/null && install; }
fi
work=$(mktemp -d /tmp/ascent-slurm.XXXXXX)
host=$(hostname -s)
pids=()
stop() {
  for p in "${pids[@]}"; do kill "$p" 2> /dev/null || true; done
  wait 2> /dev/null || true
}
trap stop EXIT

# munge: its own key and socket, so nothing of the system's is touched.
mkdir -p "$work/munge"
dd if=/dev/urandom of="$work/munge/key" bs=1024 count=1 status=none
chmod 400 "$work/munge/key"
munged --force --foreground --key-file="$work/munge/key" \
  --socket="$work/munge/socket" --pid-file="$work/munge/pid" \
  --log-file="$work/munge/log" --seed-file="$work/munge/seed" &
pids+=($!)

# Slurm: no cgroups, no accounting; RealMemory below what slurmd detects
# (or the node drains); a failed shard cancels the merge.
memory=$(slurmd -C | sed -n 's/.*RealMemory=\([0-9]*\).*/\1/p' | head -1)
cpus=$(nproc)
mkdir -p "$work/state" "$work/spool"
cat > "$work/slurm.conf" << CONF
ClusterName=ascent
SlurmctldHost=$host
SlurmUser=root
AuthType=auth/munge
AuthInfo=socket=$work/munge/socket
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
DependencyParameters=kill_invalid_depend
MailProg=/bin/true
ReturnToService=2
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
NodeName=$host CPUs=$cpus RealMemory=$((memory * 9 / 10)) State=UNKNOWN
PartitionName=batch Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$work/slurm.conf
slurmctld -D -i &
pids+=($!)
slurmd -D &
pids+=($!)
for _ in $(seq 100); do
  [ "$(sinfo -h -o %T 2> /dev/null | head -1)" = idle ] && break
  sleep 0.1
done
echo "node: $(sinfo -h -o '%N %T %c CPUs %m MB')"

start=$(date +%s.%N)
read -r array merge < <(RUNS=$RUNS K=$K MODES=$MODES WORK=$work/run ASCENT=$ASCENT \
  "$here/submit.sh")
echo "submitted: array $array (0-$((K - 1))), merge $merge (afterok:$array)"
while [ -n "$(squeue -h -j "$array,$merge" 2> /dev/null)" ]; do sleep 0.2; done
state=$(scontrol show job "$merge" | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p')
echo "merge job: $state after $(echo "$(date +%s.%N) - $start" | bc) s"
for i in $(seq 0 $((K - 1))); do
  tail -n 1 "$work/run/logs/mc_${array}_$i.out"
done
[ "$state" = COMPLETED ] || { cat "$work/run/logs"/merge_*.out; exit 1; }

"$ASCENT" montecarlo --runs "$RUNS" --modes "$MODES" --out "$work/single" > /dev/null
if cmp -s "$work/run/study/stats.json" "$work/single/stats.json"; then
  echo "merged stats.json == single run's stats.json, byte for byte ($RUNS launches, $K shards)"
else
  echo "merged stats.json differs from the single run's:" >&2
  diff <(tr ',' '\n' < "$work/run/study/stats.json") <(tr ',' '\n' < "$work/single/stats.json") | head -20 >&2
  exit 1
fi
rm -rf "$work"
