#!/usr/bin/env bash
# The Python package's CI: a fresh virtual environment, the pinned build and test tools, the
# wheel built by maturin from crates/py, installed with pip like a user would, then pytest.
#
#   contrib/python/ci.sh             # build, install, pytest
#   contrib/python/ci.sh --example   # also install matplotlib and run plot_plan.py
#                                    # (writes target/python-ci/plan-k3.png)
#
# Needs python3 (3.9 or later, with the venv module) and the Rust toolchain; installs nothing
# outside the venv (default: target/python-ci/venv, removed and made anew each run).
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$PWD
work=${WORK:-$root/target/python-ci}
python=${PYTHON:-python3}

rm -rf "$work"
mkdir -p "$work"
"$python" -m venv "$work/venv"
venv_python=$work/venv/bin/python
"$venv_python" -m pip install --quiet --disable-pip-version-check \
    -r "$root/contrib/python/requirements-ci.txt"

# The wheel of the dev profile (`PROFILE=release` for the one `pip install` builds): the dev and
# test profiles are one (Cargo.toml), so after `cargo test` only pyo3 and the bindings compile.
"$work/venv/bin/maturin" build --quiet --profile "${PROFILE:-dev}" \
    --manifest-path "$root/crates/py/Cargo.toml" --interpreter "$venv_python" --out "$work/wheels"
"$venv_python" -m pip install --quiet --disable-pip-version-check --no-index \
    "$work"/wheels/datamule_py-*.whl

# Run from outside the source tree, so `import datamule` can only find the installed wheel.
cd "$work"
"$venv_python" -m pytest -q "$root/crates/py/tests"

if [[ ${1:-} == --example ]]; then
    "$venv_python" -m pip install --quiet --disable-pip-version-check matplotlib==3.11.2
    "$venv_python" "$root/contrib/python/plot_plan.py" --k 3 --seed 2 --out "$work/plan-k3.png"
fi
