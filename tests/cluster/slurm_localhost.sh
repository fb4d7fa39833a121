#!/usr/bin/env bash
# A real SLURM on localhost: installs Debian's slurm-wlm and munge, starts munged,
# slurmctld and slurmd, runs config/test.yaml with --workflow-profile profiles/slurm,
# checks that every discharge group asked for one core and that the results are identical
# to a local run (the same set of files both ways, byte for byte), then stops every daemon it
# started by its PID, cancels every SLURM job it submitted by its id, and removes every file and
# directory it created (PILESIM_SLURM_KEEP=1 keeps the work directory for a post-mortem).  Every
# wait is time-bounded: a broken cluster fails, never hangs.
# Usage: bash tests/cluster/slurm_localhost.sh [LOCAL_RUN]   (as root; 5-8 min, most of it job
# polling). LOCAL_RUN: a finished local run of config/test.yaml to compare with (the tests pass
# theirs); without it the script makes its own.
set -euo pipefail
REPO=$(cd "$(dirname "$0")/../.." && pwd)
LOCAL_RUN=${1:-}
WORK=$(mktemp -d /tmp/pilesim-slurm.XXXXXX)
PIDS=()
CREATED=()  # files and directories outside $WORK that this script made, removed in reverse order
say() { printf '[slurm-test] %s\n' "$*"; }

SYSTEM_CONF=/etc/slurm/slurm.conf
cleanup() {
  local pid
  for pid in "${PIDS[@]}"; do kill "$pid" 2>/dev/null || true; done
  for pid in "${PIDS[@]}"; do
    timeout 20 tail --pid="$pid" -f /dev/null 2>/dev/null || kill -9 "$pid" 2>/dev/null || true
  done
  say "stopped daemons: ${PIDS[*]:-none}"
  # put back whatever slurm.conf the machine had
  if [ -e "$WORK/slurm.conf.orig" ]; then mv -f "$WORK/slurm.conf.orig" "$SYSTEM_CONF"
  elif [ -e "$WORK/slurm.conf.new" ]; then rm -f "$SYSTEM_CONF"; fi
  local i
  for ((i = ${#CREATED[@]} - 1; i >= 0; i--)); do
    if [ -d "${CREATED[$i]}" ]; then rmdir "${CREATED[$i]}" 2>/dev/null || true; else rm -f "${CREATED[$i]}"; fi
  done
  say "removed what it created: ${CREATED[*]:-nothing}"
  if [ "${PILESIM_SLURM_KEEP:-0}" = 1 ]; then say "kept $WORK"; else rm -rf "$WORK"; fi
}
# jobs submitted by this script's SLURM run, cancelled by id (while slurmctld still runs)
cancel_jobs() {
  local ids
  ids=$(sed -n 's/.*submitted with SLURM jobid \([0-9]*\).*/\1/p' "$WORK/slurm.log" 2>/dev/null | sort -u | tr '\n' ' ')
  [ -z "$ids" ] || { timeout 20 scancel $ids 2>/dev/null || true; say "cancelled jobs (if still queued): $ids"; }
}
trap 'cancel_jobs; cleanup' EXIT

if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
  say "installing slurm-wlm and munge"
  export DEBIAN_FRONTEND=noninteractive
  timeout 600 apt-get update -qq
  timeout 1200 apt-get install -y -qq --no-install-recommends slurm-wlm munge >/dev/null
fi

# munge: a key, its directories, the daemon in the foreground (so that $! is its PID)
for d in /etc/munge /var/lib/munge /var/log/munge /run/munge; do
  [ -e "$d" ] || { install -d -m 0700 -o munge -g munge "$d"; CREATED+=("$d"); }
done
if [ ! -s /etc/munge/munge.key ]; then
  dd if=/dev/urandom bs=1 count=1024 of=/etc/munge/munge.key status=none
  chown munge:munge /etc/munge/munge.key
  chmod 0400 /etc/munge/munge.key
  CREATED+=(/etc/munge/munge.key)
fi
chmod 0755 "$WORK"  # munged wants every directory above its socket traversable
install -d -m 0755 -o munge -g munge "$WORK/munge"
SOCKET="$WORK/munge/munge.socket"
# as root (--force) and in the foreground, so that $! is munged itself
/usr/sbin/munged --force --foreground --socket="$SOCKET" --pid-file="$WORK/munge/munged.pid" \
  --log-file="$WORK/munge/munged.log" --seed-file="$WORK/munge/munge.seed" &
PIDS+=($!)
for _ in $(seq 50); do [ -S "$SOCKET" ] && break; sleep 0.2; done
[ -S "$SOCKET" ] || { say "munged did not start"; cat "$WORK/munge/munged.log" || true; exit 1; }

HOST=$(hostname -s)
mkdir -p "$WORK/state" "$WORK/spool"
export SLURM_CONF="$WORK/slurm.conf"
cat > "$SLURM_CONF" <<CONF
ClusterName=pilesimci
SlurmctldHost=$HOST(127.0.0.1)
SlurmctldPort=16817
SlurmdPort=16818
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$SOCKET
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
SchedulerType=sched/backfill
MinJobAge=3600
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
StateSaveLocation=$WORK/state
SlurmdSpoolDir=$WORK/spool
SlurmctldPidFile=$WORK/slurmctld.pid
SlurmdPidFile=$WORK/slurmd.pid
SlurmctldLogFile=$WORK/slurmctld.log
SlurmdLogFile=$WORK/slurmd.log
NodeName=$HOST NodeAddr=127.0.0.1 CPUs=$(nproc) RealMemory=8000 State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF

# srun inside a batch job finds its configuration at the default path only
[ -e /etc/slurm ] || { mkdir /etc/slurm; CREATED+=(/etc/slurm); }
if [ -e "$SYSTEM_CONF" ]; then cp -p "$SYSTEM_CONF" "$WORK/slurm.conf.orig"; else touch "$WORK/slurm.conf.new"; fi
cp "$SLURM_CONF" "$SYSTEM_CONF"

slurmctld -D -i -f "$SLURM_CONF" &
PIDS+=($!)
slurmd -D -f "$SLURM_CONF" &
PIDS+=($!)
say "waiting for the node"
for _ in $(seq 120); do
  state=$(timeout 5 sinfo -h -o %t 2>/dev/null | head -1 || true)
  [ "$state" = "idle" ] && break
  sleep 0.5
done
[ "${state:-}" = "idle" ] || { say "node not idle: '${state:-}'"; tail -20 "$WORK/slurmctld.log" "$WORK/slurmd.log" || true; exit 1; }
say "cluster up: $(sinfo -h -o '%P %D %c %t')"

sides=slurm
[ -n "$LOCAL_RUN" ] || sides="local slurm"
for side in $sides; do
  mkdir -p "$WORK/$side"
  cp -r "$REPO/Snakefile" "$REPO/workflow" "$REPO/config" "$REPO/profiles" "$WORK/$side/"
done

if [ -n "$LOCAL_RUN" ]; then
  say "comparing with the local run in $LOCAL_RUN"
  LOCAL=$(cd "$LOCAL_RUN" && pwd)
else
  say "local run"
  LOCAL="$WORK/local"
  (cd "$LOCAL" && timeout 1200 snakemake --cores 2 --configfile config/test.yaml -q >"$WORK/local.log" 2>&1) ||
    { say "local run failed"; tail -30 "$WORK/local.log"; exit 1; }
fi

# the profile's own --cores (1: what sizes a group job) and groups (one bank chunk's widths)
say "SLURM run"
(cd "$WORK/slurm" && timeout 1800 snakemake --workflow-profile profiles/slurm --configfile config/test.yaml \
  --jobs 4 --slurm-no-account \
  --slurm-init-seconds-before-status-checks 2 --seconds-between-status-checks 3 \
  --default-resources slurm_partition=debug runtime=20 mem_mb=1000 cpus_per_task=1 \
  >"$WORK/slurm.log" 2>&1) || { say "SLURM run failed"; tail -40 "$WORK/slurm.log"; tail -20 "$WORK/slurmctld.log"; exit 1; }
submitted=$(grep -c "Job .* has been submitted with SLURM jobid" "$WORK/slurm.log" || true)
say "SLURM jobs submitted: $submitted"
groups=$(grep -c "Group job discharges_L" "$WORK/slurm.log" || true)
say "grouped discharge jobs: $groups"
[ "$groups" -gt 0 ] || { say "the discharge chunks were not grouped"; exit 1; }
# each group is one bank chunk's discharges: never two chunks k, never two lengths L
python3 - "$WORK/slurm.log" <<'PY' || exit 1
import re
import sys

text = open(sys.argv[1]).read()
blocks = re.split(r"Group job (discharges_\S+) \(jobs in lexicogr. order\):", text)[1:]
for name, body in zip(blocks[::2], blocks[1::2]):
    # up to the next group's header: the submission lines of other jobs may come inside a listing,
    # and only grouped jobs (discharge_chunk) have the wildcards k and w
    chunks = set(re.findall(r"wildcards: L=([\d.]+), w=[\d.]+, k=(\d+)", body))
    assert len(chunks) == 1, (name, sorted(chunks))
    print(f"[slurm-test] {name}: the discharges of bank chunk {chunks.pop()}")
PY
[ "$submitted" -gt 0 ] || { say "nothing went through SLURM"; exit 1; }
# a group runs its chunks one after another (the plugin's --jobs 1 inside the job): one core each.
# Asked of the controller, which keeps finished jobs for MinJobAge (an hour here): slurmctld's log
# names the CPUs only of jobs its main scheduler starts, not of those the backfill scheduler starts.
wide=0
for id in $(sed -n 's/.*submitted with SLURM jobid \([0-9]*\) (log: .*group_discharges.*/\1/p' "$WORK/slurm.log"); do
  cpus=$(timeout 10 scontrol show job "$id" -o 2>/dev/null | sed -n 's/.* NumCPUs=\([0-9]*\) .*/\1/p' || true)
  say "group job $id: ${cpus:-?} CPU(s)"
  [ "${cpus:-0}" = 1 ] || wide=1
done
[ "$wide" = 0 ] || { say "a discharge group did not ask for exactly one core"; exit 1; }

python3 - "$LOCAL" "$WORK/slurm" <<'PY'
import sys
from pathlib import Path

local, slurm = map(Path, sys.argv[1:])
# wall times live in benchmarks/, so results/ and figures/ must hold the same files, the same bytes
def listing(root):
    return {p.relative_to(root) for d in ("results", "figures") for p in (root / d).rglob("*") if p.is_file()}


local_only, slurm_only = sorted(map(str, listing(local) - listing(slurm))), sorted(map(str, listing(slurm) - listing(local)))
assert not local_only and not slurm_only, ("only local:", local_only, "only SLURM:", slurm_only)
files = sorted(listing(local))
assert len(files) > 40, files
different = [str(f) for f in files if (local / f).read_bytes() != (slurm / f).read_bytes()]
assert not different, different
print(f"[slurm-test] identical to the local run: {len(files)} files compared byte for byte")
PY
say "OK"
