#!/usr/bin/env bash
# The one test command (README): every suite, Rust then Python.
#
#   1. cargo test --workspace --release   (library, CLI; builds target/release/sam)
#   2. a fresh virtual environment (target/python-venv), `pip install ./python` exactly as
#      the README says (pip fetches maturin, which builds crates/sam-py), then pytest,
#      numpy, pandas and dask[distributed]
#   3. pytest python/tests, which compares the package with the CLI built in step 1
#
# Exits non-zero if any suite fails. pytest's own codes pass through: 1 for failed tests,
# 5 if it collected none (so a suite that went missing fails too).
set -euo pipefail
cd "$(dirname "$0")/.."

cargo test --workspace --release

venv=target/python-venv
python=${PYTHON:-python3}
"$python" -m venv --clear "$venv"
started=$SECONDS
"$venv/bin/python" -m pip install --quiet --disable-pip-version-check ./python
echo "scripts/test.sh: pip install ./python (build and install) took $((SECONDS - started)) s"
"$venv/bin/python" -m pip install --quiet --disable-pip-version-check \
    pytest numpy pandas "dask[distributed]"

status=0
SAM_BIN="$PWD/target/release/sam" "$venv/bin/python" -m pytest python/tests -p no:cacheprovider || status=$?
if [ "$status" -ne 0 ]; then
    echo "scripts/test.sh: pytest failed (exit code $status)" >&2
    exit "$status"
fi
