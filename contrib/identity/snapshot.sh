#!/usr/bin/env bash
# Writes every output a refactoring must not change into DIR, with the given `datamule` binary:
# each scenario of scenarios/ and the embedded one, both presets, k = 2..5 (as many as it has starts) (plan JSON, SVG, HTML),
# a two-preset sweep of the embedded scenario and a generated field, and an mTSP run. Compare two
# snapshots with `diff -r` (or `cmp` file by file): a refactoring is exact when they are equal.
#
#   contrib/identity/snapshot.sh target/release/datamule /tmp/before
set -euo pipefail
bin=$(realpath "$1")
out=$2
cd "$(dirname "$0")/../.."
rm -rf "$out"
mkdir -p "$out"
for preset in paper improved; do
    "$bin" plan --preset "$preset" --out "$out/plans-$preset" > "$out/plan-embedded-$preset.txt"
    for scenario in scenarios/*.ron scenarios/*.json; do
        "$bin" plan "$scenario" --preset "$preset" --out "$out/plans-$preset" \
            > "$out/plan-$(basename "$scenario")-$preset.txt"
    done
done
"$bin" sweep --seeds 1..2 --agents 2..4 --preset paper,improved --no-timing --out "$out/sweep-embedded" > /dev/null
"$bin" sweep --generate 20,5 --seeds 1..2 --agents 2,3 --preset paper,improved --no-timing --out "$out/sweep-generated" > /dev/null
tsp=${TSPLIB:-../shared/benchmarks/tsplib}/eil51.tsp
"$bin" mtsp "$tsp" -m 3 --seed 1 > "$out/mtsp-eil51-paper.txt"
"$bin" mtsp "$tsp" -m 3 --seed 1 --preset improved --cycles 20 > "$out/mtsp-eil51-improved.txt"
# Timings printed in the tables are not part of the plan: drop lines that carry a wall time.
# and the output folder's own name, so that two snapshots compare.
sed -i -E -e '/(CPU|wall| in [0-9.]+ ?m?s)/d' -e "s|$out|OUT|g" "$out"/*.txt
find "$out" -name summary.txt -exec sed -i "s|$out|OUT|g" {} +
echo "snapshot: $(find "$out" -type f | wc -l) files in $out"
