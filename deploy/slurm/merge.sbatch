#!/bin/bash
# Merges the shards once every array task has succeeded (submit.sh makes
# it depend on the array with afterok).
#SBATCH --job-name=ascent-merge
#SBATCH --cpus-per-task=1
#SBATCH --output=logs/merge_%j.out
set -euo pipefail
: "${WORK:=.}"
exec "${ASCENT:-ascent}" merge "$WORK"/shards/* --out "$WORK/study"
