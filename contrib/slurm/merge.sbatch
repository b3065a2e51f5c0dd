#!/usr/bin/env bash
# Merges the N shards of a sweep (sweep.sbatch's job array) and draws the charts:
# OUT/sweep.jsonl in sweep order, fig2.svg, fig3.svg and comparison.md, as one unsharded run.
#
#   sbatch --dependency=afterok:ARRAY_JOB_ID contrib/slurm/merge.sbatch OUT N
#
# afterok on the array's job ID waits for every task and runs only if all succeeded.
# DATAMULE names the binary (default: `datamule` on PATH).
#SBATCH --job-name=datamule-merge
#SBATCH --cpus-per-task=1
#SBATCH --output=datamule-merge-%j.out
set -euo pipefail

if [[ $# -ne 2 ]]; then
    echo "usage: sbatch --dependency=afterok:JOB merge.sbatch OUT N" >&2
    exit 2
fi
out=$1
count=$2
pieces=()
for ((index = 0; index < count; index++)); do
    pieces+=("$out/sweep-$index-of-$count.jsonl")
done
exec "${DATAMULE:-datamule}" sweep --merge "${pieces[@]}" --out "$out"
