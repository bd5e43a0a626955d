#!/usr/bin/env bash
# The project's test command: the Rust tests, then the Python package's tests.
#
# 1. `cargo test --workspace`.
# 2. A virtual environment of its own ($CARGO_TARGET_DIR/python-venv, default target/) with
#    maturin, pytest, pyarrow, dask, distributed and rerun-sdk from PyPI; the package (python/)
#    built in the dev profile, so it links the tracksim library that step 1 compiled, and
#    installed there; pytest over python/tests against the tracksim binary of the same build.
#
# Environment: PYTHON (interpreter for the venv, default python3, 3.9 or later),
# CARGO_TARGET_DIR (build folder, default ./target).
set -euo pipefail
cd "$(dirname "$0")/.."
root="$PWD"
target="${CARGO_TARGET_DIR:-$root/target}"
python="${PYTHON:-python3}"

echo "== cargo test --workspace"
cargo test --workspace

echo "== Python package: venv, build (dev profile), pytest"
start=$(date +%s)
command -v "$python" >/dev/null || { echo "test-all: $python not found (set PYTHON)" >&2; exit 1; }
venv="$target/python-venv"
if [ ! -x "$venv/bin/python" ]; then
    "$python" -m venv "$venv"
fi
pip_install() { "$venv/bin/python" -m pip install --quiet --disable-pip-version-check "$@"; }
pip_install "maturin>=1.9.4,<2" "pytest>=7" "pyarrow>=14"
# The Dask test runs an ensemble on a LocalCluster of two worker processes.
pip_install "dask>=2023.1" "distributed>=2023.1"
# The .rrd read-back test needs the Rerun SDK of the recording's version; without it that test
# is skipped and says why.
pip_install "rerun-sdk==0.36.3" || echo "test-all: rerun-sdk 0.36.3 not installed; the .rrd test will be skipped" >&2
wheels="$target/python-wheels"
rm -rf "$wheels"
(cd python && "$venv/bin/maturin" build --profile dev --interpreter "$venv/bin/python" --out "$wheels" --quiet)
pip_install --force-reinstall --no-deps "$wheels"/tracksim-*.whl

status=0
# From python/tests, so the source folder python/tracksim (no compiled module) does not shadow
# the installed package.
(cd python/tests && TRACKSIM_BIN="$target/debug/tracksim" "$venv/bin/python" -m pytest -q -p no:cacheprovider .) || status=$?
echo "Python package tests took $(( $(date +%s) - start )) s"
if [ "$status" -eq 5 ]; then
    echo "test-all: pytest collected no tests in python/tests" >&2
    exit 1
fi
exit "$status"
