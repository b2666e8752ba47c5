#!/bin/bash
# Merges the parts of cli/slurm/dispersion-array.sh into one result (run after the array).
#SBATCH --job-name=airbag-merge
#SBATCH --cpus-per-task=1
#SBATCH --mem=4G
#SBATCH --time=00:30:00
#SBATCH --output=dispersion-merge-%j.log
set -euo pipefail
AIRBAG=${AIRBAG:-airbag}
OUT=${OUT:-dispersion-parts}
"$AIRBAG" merge "$OUT"/part-*.json > "${RESULT:-dispersion.json}"
