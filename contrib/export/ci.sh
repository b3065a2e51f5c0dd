#!/usr/bin/env bash
# `datamule export` checked by the formats' own readers: a fresh venv with pymavlink, mcap and
# mcap-ros2-support from PyPI (pinned in requirements-ci.txt), the embedded paper scenario
# planned for k = 3 (exported with --origin) and scenarios/farm-block.geojson imported and
# planned for k = 3 (exported through its own geographic reference), every format, then
# check_exports.py on each plan (docs/export.md).
#
#   contrib/export/ci.sh
#
# Needs python3 (3.9 or later, with venv) and the Rust toolchain; DATAMULE may name an already
# built binary (default: the release build, shared with contrib/python/ci.sh). Installs nothing
# outside the venv (default: target/export-ci, removed and made anew each run).
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$PWD
work=${WORK:-$root/target/export-ci}
python=${PYTHON:-python3}
origin=51.9880,5.6630

if [[ -z ${DATAMULE:-} ]]; then
    cargo build --release --quiet -p datamule-cli --bin datamule
    DATAMULE=$root/target/release/datamule
fi

rm -rf "$work"
mkdir -p "$work"
"$python" -m venv "$work/venv"
venv_python=$work/venv/bin/python
"$venv_python" -m pip install --quiet --disable-pip-version-check \
    -r "$root/contrib/export/requirements-ci.txt"

"$DATAMULE" plan --agents 3 --no-svg --no-animation --out "$work/plans" >/dev/null
"$DATAMULE" import scenarios/farm-block.geojson --out "$work/farm-block.ron" >/dev/null
"$DATAMULE" plan "$work/farm-block.ron" --agents 3 --no-svg --no-animation \
    --out "$work/plans" >/dev/null

for case in "paper --origin $origin" "farm-block"; do
    read -r name extra <<<"$case"
    plan=$work/plans/$name/plan-k3.json
    out=$work/exports/$name
    for format in waypoints qgc-plan mcap csv; do
        # shellcheck disable=SC2086 # $extra is empty or `--origin LAT,LON`
        "$DATAMULE" export "$plan" --format "$format" --out "$out" $extra >/dev/null
    done
    # shellcheck disable=SC2086
    "$venv_python" "$root/contrib/export/check_exports.py" "$plan" "$out" $extra
done

# No geographic reference and no --origin: a clear error (exit code 2) naming --origin.
set +e
message=$("$DATAMULE" export "$work/plans/paper/plan-k3.json" --format waypoints \
    --out "$work/exports/none" 2>&1)
status=$?
set -e
if [[ $status -ne 2 || $message != *"--origin LAT,LON"* ]]; then
    echo "export without a reference: exit $status, $message" >&2
    exit 1
fi
echo "contrib/export/ci.sh: ok"
