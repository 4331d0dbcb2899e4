#!/usr/bin/env bash
# Tests of the Python module `judder` (crates/python), as CI runs them: a fresh
# virtual environment, the test dependencies from PyPI, the wheel built by
# maturin and installed, then pytest over crates/python/tests, which compares
# every function with the CLI's --json output (built here too).
#
#   scripts/python-test.sh                 # venv in target/python-test-venv
#   PYTHON=python3.12 scripts/python-test.sh
#   JUDDER_PYTHON_PROFILE=release scripts/python-test.sh
#
# The wheel and the CLI are built with the same cargo profile (default: dev,
# which the workspace builds at opt-level 2, as `cargo test` does), so the
# comparison is of one build. Measured on 2 cores, 3 min 48 s in all: the pip
# install ~40 s, the CLI 3 min when .ci/run's earlier `cargo build -p judder`
# is not there to reuse, the wheel 30 s after that (4–8 min from nothing:
# maturin builds the library crates for the module's own feature set), the
# 30 tests 5 s.
set -euo pipefail
cd "$(dirname "$0")/.."

python=${PYTHON:-python3}
profile=${JUDDER_PYTHON_PROFILE:-dev}
venv=${JUDDER_PYTHON_VENV:-target/python-test-venv}

echo "== fresh venv: $venv ($($python --version))"
rm -rf "$venv"
"$python" -m venv "$venv"
export VIRTUAL_ENV="$PWD/$venv"
export PATH="$VIRTUAL_ENV/bin:$PATH"
pip install --quiet --upgrade pip
pip install --quiet maturin pytest numpy pandas pyarrow polars duckdb matplotlib

echo "== CLI ($profile profile)"
cargo build --profile "$profile" -p judder
case "$profile" in
    dev) export JUDDER="$PWD/target/debug/judder" ;;
    *) export JUDDER="$PWD/target/$profile/judder" ;;
esac

echo "== wheel (maturin build --profile $profile) and install"
rm -rf target/wheels
maturin build --profile "$profile" -m crates/python/Cargo.toml --out target/wheels --quiet
pip install --quiet --force-reinstall --no-deps target/wheels/judder-*.whl

echo "== pytest crates/python/tests"
(cd crates/python/tests && python -m pytest -q -p no:cacheprovider .)
