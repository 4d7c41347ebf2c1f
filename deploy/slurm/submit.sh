#!/bin/bash
# Submits a K-shard Monte Carlo as a job array and its merge as a job that
# runs only if every shard succeeded; prints the two job ids.
#   RUNS=5000 K=50 [SEED=1] [MODES=radar,loose,tight] [SCENARIO=file.toml]
#   [WORK=dir] [ASCENT=/path/to/ascent] deploy/slurm/submit.sh
# With DependencyParameters=kill_invalid_depend in slurm.conf, a failed
# shard cancels the merge instead of leaving it pending forever.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
: "${RUNS:?set RUNS}" "${K:?set K}"
export RUNS K SEED="${SEED:-1}" MODES="${MODES:-radar,loose,tight}" WORK="${WORK:-$PWD}"
export SCENARIO="${SCENARIO:-}" ASCENT="${ASCENT:-ascent}"
mkdir -p "$WORK/logs" "$WORK/shards"
cd "$WORK"
array=$(sbatch --parsable --export=ALL --array="0-$((K - 1))" "$here/montecarlo.sbatch")
merge=$(sbatch --parsable --export=ALL --dependency="afterok:${array}" "$here/merge.sbatch")
echo "$array $merge"
