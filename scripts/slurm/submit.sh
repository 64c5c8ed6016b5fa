#!/usr/bin/env bash
# Submits an encounter campaign to Slurm: an array of SHARDS tasks (`encounters --shard i/n`)
# and a merge job that starts only when all of them succeeded (afterok). Prints both job ids.
#
#   scripts/slurm/submit.sh OUT THEOREM COUNT SHARDS [sbatch options...]
#   e.g. scripts/slurm/submit.sh /scratch/enc-t2 2 100000000 200 --partition=batch
#
# DECONFLICT (default: `deconflict` on PATH), DT (0.01), SEED (1) and EXTRA (more flags) are
# passed to the tasks. OUT must be on a file system every node sees.
set -euo pipefail
if [ $# -lt 4 ]; then
  sed -n '2,10p' "$0" >&2
  exit 2
fi
out="$1" theorem="$2" count="$3" shards="$4"
shift 4
here="$(cd "$(dirname "$0")" && pwd)"
mkdir -p "$out"
out="$(cd "$out" && pwd)"
export DECONFLICT="${DECONFLICT:-$(command -v deconflict)}" OUT="$out" THEOREM="$theorem" \
  COUNT="$count" SHARDS="$shards" DT="${DT:-0.01}" SEED="${SEED:-1}" EXTRA="${EXTRA:-}"
array=$(sbatch --parsable --export=ALL --chdir="$out" --array="1-$shards" "$@" \
  "$here/encounters.sbatch")
array="${array%%;*}"
merge=$(sbatch --parsable --export=ALL --chdir="$out" --dependency="afterok:$array" "$@" \
  "$here/merge.sbatch")
merge="${merge%%;*}"
echo "array job $array ($shards shards), merge job $merge (afterok:$array); result: $out/merged/encounters.json"
