#!/usr/bin/env bash
# Proves the Slurm path on this machine (docs/guarantees.md, "On a cluster"): a one-node Slurm
# from Debian's packages, a two-shard array of `deconflict encounters --shard i/2` and an afterok
# merge job, then checks that the merge holds the full count and the same bytes as one
# unsharded run. Not part of .ci/run (it installs packages and starts daemons); run as root:
#
#   bash scripts/slurm/prove-single-node.sh [COUNT]      (default 4000 encounters, theorem 2)
#
# Installs slurm-wlm and munge with apt-get if missing, writes its own munge key, slurm.conf and
# state under a temporary directory (nothing in /etc is changed but munge's default key, created
# only if the package left none), starts munged, slurmctld and slurmd, and stops exactly those
# processes (by the pids they recorded) when it ends, however it ends.
set -euo pipefail
count="${1:-4000}"
repo="$(cd "$(dirname "$0")/../.." && pwd)"
started=$(date +%s)
if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
  DEBIAN_FRONTEND=noninteractive apt-get install -y slurm-wlm munge >/dev/null
fi
bin="${DECONFLICT:-${CARGO_TARGET_DIR:-$repo/target}/release/deconflict}"
[ -x "$bin" ] || (cd "$repo" && cargo build --release -p deconflict-cli)

state="$(mktemp -d /tmp/deconflict-slurm.XXXXXX)"
chmod 755 "$state"
pids=()
cleanup() {
  local p pid
  for p in "${pids[@]}"; do
    [ -f "$p" ] || continue
    pid="$(cat "$p")"
    kill "$pid" 2>/dev/null || continue
    # Wait (up to 20 s) until it has shut down, so that no daemon outlives the script.
    for _ in $(seq 1 40); do kill -0 "$pid" 2>/dev/null || break; sleep 0.5; done
  done
}
trap cleanup EXIT

# munge: a key of our own and a socket in the state directory.
mkdir -p "$state/munge"
dd if=/dev/urandom of="$state/munge/munge.key" bs=1024 count=1 status=none
chown -R munge:munge "$state/munge" 2>/dev/null || true
chmod 700 "$state/munge"
chmod 400 "$state/munge/munge.key"
socket="$state/munge/munge.socket"
munged --key-file="$state/munge/munge.key" --socket="$socket" \
  --pid-file="$state/munge/munged.pid" --log-file="$state/munge/munged.log" \
  --seed-file="$state/munge/munged.seed" --force
pids+=("$state/munge/munged.pid")

host="$(hostname -s)"
node="$(slurmd -C | head -1)"   # NodeName=... CPUs=... RealMemory=... as this machine has them
cat > "$state/slurm.conf" <<CONF
ClusterName=deconflict
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$socket
CredType=cred/munge
StateSaveLocation=$state/ctld
SlurmdSpoolDir=$state/slurmd
SlurmctldPidFile=$state/slurmctld.pid
SlurmdPidFile=$state/slurmd.pid
SlurmctldLogFile=$state/slurmctld.log
SlurmdLogFile=$state/slurmd.log
SlurmctldPort=16817
SlurmdPort=16818
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
ReturnToService=2
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
$node State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
mkdir -p "$state/ctld" "$state/slurmd"
export SLURM_CONF="$state/slurm.conf"
slurmctld -i
pids+=("$state/slurmctld.pid")
slurmd
pids+=("$state/slurmd.pid")
for _ in $(seq 1 30); do
  sinfo -h -o %T 2>/dev/null | grep -qE '^(idle|mixed|allocated)' && break
  sleep 1
done
sinfo

out="$state/run"
submitted=$(DECONFLICT="$bin" bash "$repo/scripts/slurm/submit.sh" "$out" 2 "$count" 2)
echo "$submitted"
merge_job=$(echo "$submitted" | sed -n 's/.*merge job \([0-9]*\).*/\1/p')
# Wait for the merge job to leave the queue.
for _ in $(seq 1 600); do
  squeue -h -j "$merge_job" 2>/dev/null | grep -q . || break
  sleep 1
done
squeue || true
cat "$out"/slurm-*.out 2>/dev/null || true
test -f "$out/merged/encounters.json" || { echo "FAIL: no merged encounters.json" >&2; exit 1; }
merged_count=$(python3 -c "import json; print(json.load(open('$out/merged/encounters.json'))['count'])")
echo "merged count: $merged_count of $count"
[ "$merged_count" = "$count" ] || { echo "FAIL: merged $merged_count of $count" >&2; exit 1; }
"$bin" --quiet encounters --theorem 2 --count "$count" --out "$state/unsharded" >/dev/null
for f in encounters.json blocks.csv losses.csv; do
  cmp "$out/merged/$f" "$state/unsharded/$f" || { echo "FAIL: $f differs" >&2; exit 1; }
done
echo "PASS: two-shard Slurm array + afterok merge = unsharded run, bit for bit ($(( $(date +%s) - started )) s, state in $state)"
