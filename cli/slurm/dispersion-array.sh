#!/bin/bash
# A landing dispersion split over a SLURM job array: one shard per array task, merged by a
# dependent job into exactly the result a single run gives (docs/studies.md, "Dispersion on a cluster").
#
#   sbatch cli/slurm/dispersion-array.sh                      # 64 tasks, 10^7 samples
#   SPEC=my-dispersion.ron SAMPLES=1000000 sbatch --array=0-15 cli/slurm/dispersion-array.sh
#
# `airbag dispersion` reads its shard from SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN and
# SLURM_ARRAY_TASK_COUNT, so the array may start at any id; --shard I/N overrides them.
#SBATCH --job-name=airbag-dispersion
#SBATCH --array=0-63
#SBATCH --cpus-per-task=4
#SBATCH --mem-per-cpu=500M
#SBATCH --time=02:00:00
#SBATCH --output=dispersion-parts/%A_%a.log
set -euo pipefail

SPEC=${SPEC:-presets/tl-stream-dispersion.ron}
SAMPLES=${SAMPLES:-10000000}
AIRBAG=${AIRBAG:-airbag}
OUT=${OUT:-dispersion-parts}
mkdir -p "$OUT"

# Each task writes its part atomically (a partial file never looks complete to the merge).
part="$OUT/part-${SLURM_ARRAY_TASK_ID}.json"
"$AIRBAG" dispersion "$SPEC" --samples "$SAMPLES" --threads "${SLURM_CPUS_PER_TASK:-1}" \
    --json > "$part.tmp"
mv "$part.tmp" "$part"

# The last task to finish does not know it is last: the merge is a separate job, submitted by
# cli/slurm/submit.sh with --dependency=afterok on this array.
