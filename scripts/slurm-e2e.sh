#!/usr/bin/env bash
# End-to-end test of the cluster path on a real Slurm: a single-node cluster on localhost
# (munged, slurmctld, slurmd from Debian's packages, installed when missing), the job
# array and merge job that `tissuegrowth slurm` writes, submitted with sbatch, waited for
# with a bounded timeout, and the merged file checked against the manifest. Every daemon
# started here is stopped again, by the process id it was started with.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BIN=${TISSUEGROWTH_BIN:-$ROOT/target/release/tissuegrowth}
TIMEOUT=${SLURM_E2E_TIMEOUT:-300}
SUDO=$([ "$(id -u)" = 0 ] || echo sudo)

if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
  echo "slurm-e2e: installing Debian's slurm-wlm and munge"
  $SUDO apt-get update -qq && $SUDO apt-get install -y -qq slurm-wlm munge >/dev/null
fi

SCRATCH=$(mktemp -d /tmp/tg-slurm.XXXXXX)
PIDS=()
cleanup() {
  for pid in "${PIDS[@]}"; do $SUDO kill "$pid" 2>/dev/null || true; done
  sleep 1
  for pid in "${PIDS[@]}"; do $SUDO kill -9 "$pid" 2>/dev/null || true; done
  rm -rf "$SCRATCH"
}
trap cleanup EXIT

# munge: a key where Debian's package expects it, owned by munge, mode 400.
if [ ! -s /etc/munge/munge.key ]; then
  $SUDO dd if=/dev/urandom of=/etc/munge/munge.key bs=1 count=1024 status=none
fi
$SUDO chown munge:munge /etc/munge/munge.key && $SUDO chmod 400 /etc/munge/munge.key
$SUDO mkdir -p /run/munge && $SUDO chown munge:munge /run/munge
if ! pgrep -x munged >/dev/null; then
  $SUDO runuser -u munge -- /usr/sbin/munged --pid-file=/run/munge/tg-e2e.pid --socket=/run/munge/munge.socket.2
  for _ in $(seq 50); do [ -s /run/munge/tg-e2e.pid ] && break; sleep 0.1; done
  PIDS+=("$(cat /run/munge/tg-e2e.pid)")
fi

HOST=$(hostname -s)
MEM=$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 - 1024 ))
mkdir -p "$SCRATCH/state" "$SCRATCH/spool"
cat > "$SCRATCH/slurm.conf" <<CONF
ClusterName=tissuegrowth-e2e
SlurmctldHost=$HOST
SlurmUser=root
AuthType=auth/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
MpiDefault=none
ReturnToService=2
StateSaveLocation=$SCRATCH/state
SlurmdSpoolDir=$SCRATCH/spool
SlurmctldPidFile=$SCRATCH/slurmctld.pid
SlurmdPidFile=$SCRATCH/slurmd.pid
SlurmctldLogFile=$SCRATCH/slurmctld.log
SlurmdLogFile=$SCRATCH/slurmd.log
NodeName=$HOST CPUs=$(nproc) RealMemory=$MEM State=UNKNOWN
PartitionName=e2e Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$SCRATCH/slurm.conf
$SUDO env SLURM_CONF="$SLURM_CONF" slurmctld
for _ in $(seq 100); do [ -s "$SCRATCH/slurmctld.pid" ] && break; sleep 0.1; done
PIDS+=("$(cat "$SCRATCH/slurmctld.pid")")
$SUDO env SLURM_CONF="$SLURM_CONF" slurmd
for _ in $(seq 100); do [ -s "$SCRATCH/slurmd.pid" ] && break; sleep 0.1; done
PIDS+=("$(cat "$SCRATCH/slurmd.pid")")
for _ in $(seq 120); do sinfo -h -o %T 2>/dev/null | grep -qx idle && break; sleep 0.5; done
sinfo -h -o "%N %T %c" || true
sinfo -h -o %T | grep -qx idle || { echo "slurm-e2e: the node never became idle"; cat "$SCRATCH"/*.log; exit 1; }

# The manifest: the nightly finite-volume set, sharded over 3 array tasks of 1 CPU.
MANIFEST=$ROOT/experiments/nightly/kt.yaml
RUNS=$("$BIN" plan "$MANIFEST" | head -1 | sed -n 's/^[^:]*: \([0-9]*\) runs.*/\1/p')
cd "$SCRATCH"
"$BIN" slurm "$MANIFEST" --shards 3 --cpus 1 --time 00:10:00 --mem 500M --partition e2e --dir "$SCRATCH/job"
jid=$(sbatch --parsable "$SCRATCH/job/array.sbatch")
mid=$(sbatch --parsable --dependency=afterok:"${jid%%;*}" "$SCRATCH/job/merge.sbatch")
echo "slurm-e2e: array job $jid, merge job $mid"
deadline=$(( $(date +%s) + TIMEOUT ))
while [ -n "$(squeue -h -j "${jid%%;*},${mid%%;*}" 2>/dev/null)" ]; do
  if [ "$(date +%s)" -gt "$deadline" ]; then
    echo "slurm-e2e: jobs still queued after ${TIMEOUT}s"; squeue; cat "$SCRATCH"/job/*.log 2>/dev/null; exit 1
  fi
  sleep 1
done
MERGED=$SCRATCH/job/nightly-kt.h5
if [ ! -f "$MERGED" ]; then
  echo "slurm-e2e: no merged file"; cat "$SCRATCH"/job/*.log "$SCRATCH"/*.log 2>/dev/null; exit 1
fi
cat "$SCRATCH/job/merge.log"
"$BIN" check "$MERGED" --max-cell-error 1e-10 > "$SCRATCH/check.txt"
head -1 "$SCRATCH/check.txt"
grep -q "^$MERGED: $RUNS runs," "$SCRATCH/check.txt" || { echo "slurm-e2e: expected $RUNS runs"; exit 1; }
echo "slurm-e2e: 1 passed, 0 failed"
