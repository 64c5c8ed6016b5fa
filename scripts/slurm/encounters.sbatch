#!/usr/bin/env bash
# One shard of an encounter campaign as a Slurm array task (docs/guarantees.md, "On a cluster").
# Submitted by scripts/slurm/submit.sh; array task i of n runs `deconflict encounters --shard i/n`
# into $OUT/shard-i. Re-submitting resumes: finished blocks are skipped.
#
# Environment (exported by submit.sh): DECONFLICT (the binary), OUT, THEOREM, COUNT, DT, SEED,
# EXTRA (more `encounters` flags, e.g. "--speeds unequal").
#SBATCH --job-name=deconflict-encounters
#SBATCH --cpus-per-task=1
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail
: "${DECONFLICT:?}" "${OUT:?}" "${THEOREM:?}" "${COUNT:?}"
i="${SLURM_ARRAY_TASK_ID:?not an array task}"
n="${SLURM_ARRAY_TASK_COUNT:?not an array task}"
# One rayon thread per allocated CPU.
threads="${SLURM_CPUS_PER_TASK:-1}"
# shellcheck disable=SC2086
exec "$DECONFLICT" --quiet encounters --theorem "$THEOREM" --count "$COUNT" \
  --dt "${DT:-0.01}" --seed "${SEED:-1}" --shard "$i/$n" --threads "$threads" \
  --out "$OUT/shard-$i" ${EXTRA:-}
