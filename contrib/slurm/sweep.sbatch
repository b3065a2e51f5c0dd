#!/usr/bin/env bash
# One shard of a datamule sweep per task of a Slurm job array (see docs/slurm.md).
#
#   sbatch --array=0-3 contrib/slurm/sweep.sbatch OUT [SWEEP ARGS...]
#
# Task I of N runs `datamule sweep --shard I/N --out OUT SWEEP ARGS...` and writes
# OUT/sweep-I-of-N.jsonl; merge.sbatch, submitted with --dependency=afterok on this array,
# merges the pieces and draws the charts (contrib/slurm/submit.sh submits both). The array must
# be 0-(N-1) with step 1, so that task IDs are the shard indices. Give the same sweep arguments
# to every task (and --no-timing for outputs byte-identical to a run on one machine).
# DATAMULE names the binary (default: `datamule` on PATH).
#SBATCH --job-name=datamule-sweep
#SBATCH --cpus-per-task=1
#SBATCH --output=datamule-sweep-%A_%a.out
set -euo pipefail

if [[ $# -lt 1 ]]; then
    echo "usage: sbatch --array=0-(N-1) sweep.sbatch OUT [SWEEP ARGS...]" >&2
    exit 2
fi
: "${SLURM_ARRAY_TASK_ID:?submit as a job array: sbatch --array=0-3 sweep.sbatch ...}"
if [[ ${SLURM_ARRAY_TASK_MIN} != 0 || ${SLURM_ARRAY_TASK_STEP:-1} != 1 \
    || ${SLURM_ARRAY_TASK_MAX} != $((SLURM_ARRAY_TASK_COUNT - 1)) ]]; then
    echo "the array must be 0-$((SLURM_ARRAY_TASK_COUNT - 1)) (task IDs are shard indices)" >&2
    exit 2
fi
out=$1
shift
exec "${DATAMULE:-datamule}" sweep \
    --shard "${SLURM_ARRAY_TASK_ID}/${SLURM_ARRAY_TASK_COUNT}" --out "$out" "$@"
