#!/usr/bin/env bash
# The merge of an encounter campaign's shards, run by Slurm after every array task succeeded
# (`--dependency=afterok`, scripts/slurm/submit.sh): $OUT/shard-* → $OUT/merged, the same bytes
# as one unsharded run.
#SBATCH --job-name=deconflict-merge
#SBATCH --cpus-per-task=1
#SBATCH --output=slurm-merge-%j.out
set -euo pipefail
: "${DECONFLICT:?}" "${OUT:?}" "${SHARDS:?}"
dirs=()
for i in $(seq 1 "$SHARDS"); do dirs+=("$OUT/shard-$i"); done
exec "$DECONFLICT" --quiet encounters --merge "${dirs[@]}" --out "$OUT/merged"
