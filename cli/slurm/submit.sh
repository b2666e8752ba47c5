#!/bin/bash
# Submits the dispersion array and its merge: ./cli/slurm/submit.sh [extra sbatch args]
set -euo pipefail
here=$(dirname "$0")
array=$(sbatch --parsable "$@" "$here/dispersion-array.sh")
sbatch --dependency=afterok:"$array" "$here/merge.sh"
