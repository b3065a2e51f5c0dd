#!/usr/bin/env bash
# Submits a sweep in N shards (a job array of sweep.sbatch) and the merge job that runs after
# all of them succeeded; prints the two job IDs (array, merge).
#
#   contrib/slurm/submit.sh N OUT [SWEEP ARGS...]
#   e.g. contrib/slurm/submit.sh 4 sweep-out --generate 40,15 --seeds 1..10 --no-timing
#
# Extra sbatch options (partition, account, time) go in SBATCH_* variables or
# SUBMIT_OPTIONS, e.g. SUBMIT_OPTIONS="--partition=short --time=01:00:00".
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
if [[ $# -lt 2 || ! $1 =~ ^[1-9][0-9]*$ ]]; then
    echo "usage: $0 N OUT [SWEEP ARGS...]" >&2
    exit 2
fi
count=$1
out=$2
shift 2
mkdir -p "$out"
read -r -a options <<< "${SUBMIT_OPTIONS:-}"
array=$(sbatch --parsable "${options[@]}" --array="0-$((count - 1))" \
    "$here/sweep.sbatch" "$out" "$@")
array=${array%%;*}
merge=$(sbatch --parsable "${options[@]}" --dependency="afterok:$array" \
    "$here/merge.sbatch" "$out" "$count")
merge=${merge%%;*}
echo "$array $merge"
