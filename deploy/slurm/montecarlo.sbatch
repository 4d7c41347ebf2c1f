#!/bin/bash
# One shard of a Monte Carlo study per array task (docs/scaling.md).
# Submit with submit.sh, which sets the array to 0-(K-1) and passes
# RUNS, K, SEED, MODES, SCENARIO and WORK through the environment.
#SBATCH --job-name=ascent-mc
#SBATCH --cpus-per-task=1
#SBATCH --output=logs/mc_%A_%a.out
set -euo pipefail
: "${RUNS:?}" "${K:?}" "${SEED:=1}" "${MODES:=radar,loose,tight}" "${WORK:=.}"
export RAYON_NUM_THREADS="${SLURM_CPUS_PER_TASK:-1}"
scenario_args=()
if [ -n "${SCENARIO:-}" ]; then scenario_args=(--scenario "$SCENARIO"); fi
exec "${ASCENT:-ascent}" montecarlo "${scenario_args[@]}" --runs "$RUNS" --seed "$SEED" \
    --modes "$MODES" --shard "$SLURM_ARRAY_TASK_ID/$K" \
    --out "$WORK/shards/$SLURM_ARRAY_TASK_ID"
