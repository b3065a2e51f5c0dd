#!/usr/bin/env bash
# The JSON Schemas under docs/ checked by python-jsonschema (PyPI, pinned in requirements-ci.txt)
# in a fresh venv: every scenario of scenarios/ planned (the paper field for k = 2 only) and the
# embedded one, then check_schemas.py on the JSON scenarios and on every plan written, the
# scenario it carries included. `cargo test` keeps the schemas current (crates/cli/tests/schema.rs).
#
#   contrib/schema/ci.sh
#
# Needs python3 (3.9 or later, with venv); DATAMULE may name an already built binary (default:
# the debug build, which shares the test build's dependencies). Installs nothing outside the
# venv (default: target/schema-ci, removed and made anew each run).
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$PWD
work=${WORK:-$root/target/schema-ci}
python=${PYTHON:-python3}

if [[ -z ${DATAMULE:-} ]]; then
    cargo build --quiet -p datamule-cli --bin datamule
    DATAMULE=$root/target/debug/datamule
fi

rm -rf "$work"
mkdir -p "$work"
"$python" -m venv "$work/venv"
"$work/venv/bin/python" -m pip install --quiet --disable-pip-version-check \
    -r "$root/contrib/schema/requirements-ci.txt"

"$DATAMULE" plan --agents 2 --no-svg --no-animation --out "$work/plans" >/dev/null
for scenario in scenarios/*.ron scenarios/*.json; do
    agents=()
    [[ $(basename "$scenario") == paper.ron ]] && agents=(--agents 2)
    "$DATAMULE" plan "$scenario" "${agents[@]}" --no-svg --no-animation --out "$work/plans" >/dev/null
done
# A replanned plan with a status file: robot 1 of the k = 2 plan lost at 40 s, robot 2's first
# node read in full as the timetable says.
first=$("$work/venv/bin/python" -c 'import json,sys; p=json.load(open(sys.argv[1])); v=p["agents"][1]["visits"][0]; print(v["node"], v["data"])' "$work/plans/paper/plan-k2.json")
read -r node bytes <<<"$first"
printf '{"format": "datamule-status", "version": 1, "read": [{"agent": 1, "node": "%s", "bytes": %s}]}\n' \
    "$node" "$bytes" >"$work/status.json"
"$DATAMULE" replan "$work/plans/paper/plan-k2.json" --at 40 --lost 1 --status "$work/status.json" \
    --out "$work/plans/replanned" >/dev/null
"$work/venv/bin/python" "$root/contrib/schema/check_schemas.py" scenarios "$work/plans" "$work/status.json"
