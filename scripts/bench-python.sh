#!/usr/bin/env bash
# The Python module's costs (issue 16), all release builds, on this machine:
#   1. overhead per `judder.roots` call: Python's time per call minus the Rust
#      computation's (crates/api/examples/roots_timing.rs); target ≤ 5 µs;
#   2. `judder.sweep` of the paper grid against `judder sweep` (best of 3 each,
#      wall time); target ≤ 1.05×;
#   3. roots.parquet against roots.csv of that sweep: size (target ≤ 40 %) and
#      write time as the merge writes them (target ≤ the CSV's;
#      crates/results/examples/roots_formats.rs).
#
#   scripts/bench-python.sh            # venv in target/bench-python-venv
#   ROUNDS=1 scripts/bench-python.sh   # one sweep of each instead of three
#
# Measured on 2 cores shared with another build (ROUNDS=1, 7 min 50 s, most
# of it the release builds): roots Rust 26.1 µs, + to_json 37.5 µs;
# judder.roots (judder.Root records) 28.1 µs: overhead 2.0 µs over the Rust
# call (target ≤ 5 µs met; 1.6 µs of it the Python wrapper judder.roots →
# judder._native.roots, 26.5 µs); judder.roots_document 43.5 µs (overhead
# 17.4 µs over the Rust call, 6.0 µs over Rust + to_json: the JSON value
# tree and its conversion); paper sweep CLI 2.96 s, judder.sweep 3.07 s
# (1.04×), the files identical; roots.parquet 18.4 MB = 32.4 % of
# roots.csv's 56.6 MB, written in 0.32 s against 0.67 s (0.47×). The
# overhead is the difference of two ~30 µs timings (each the best of 5
# rounds), taken one after the other on a shared machine: it is noisy.
set -euo pipefail
cd "$(dirname "$0")/.."

rounds=${ROUNDS:-3}
venv=${JUDDER_PYTHON_VENV:-target/bench-python-venv}
if [[ ! -x "$venv/bin/python" ]]; then
    "${PYTHON:-python3}" -m venv "$venv"
    "$venv/bin/pip" install --quiet maturin numpy
fi
export VIRTUAL_ENV="$PWD/$venv"
export PATH="$VIRTUAL_ENV/bin:$PATH"

echo "== release builds (CLI, examples, wheel)" >&2
cargo build --release -p judder --quiet
cargo build --release -p judder-api -p judder-results --examples --quiet
maturin build --release -m crates/python/Cargo.toml --out target/wheels-release --quiet >&2
pip install --quiet --force-reinstall --no-deps target/wheels-release/judder-*.whl

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

rust=$(target/release/examples/roots_timing 20000)
rust_us=$(awk '/^rust_roots_json_us/ {print $2}' <<<"$rust")
rust_plain_us=$(awk '/^rust_roots_us/ {print $2}' <<<"$rust")

python - "$rust_us" "$rust_plain_us" "$rounds" "$work" <<'PY'
import subprocess, sys, time, timeit

import judder

rust_json_us, rust_us, rounds, work = float(sys.argv[1]), float(sys.argv[2]), int(sys.argv[3]), sys.argv[4]

def per_call(stmt, number=20000):
    return min(timeit.repeat(stmt, number=number, repeat=5, globals=globals())) / number * 1e6

records_us = per_call("judder.roots(41.39, 10)")
native_us = per_call("judder._native.roots(41.39, 10)")
document_us = per_call("judder.roots_document(41.39, 10)")
overhead_us = records_us - rust_us
print(f"roots (41.39 Hz, N = 10): Rust {rust_us:.2f} µs per call, with to_json {rust_json_us:.2f} µs")
print(f"  judder.roots (judder.Root records): {records_us:.2f} µs per call: overhead {overhead_us:.2f} µs over the Rust call "
      f"(target ≤ 5 µs: {'met' if overhead_us <= 5 else 'MISSED'})")
print(f"    of which the Python wrapper (judder.roots over judder._native.roots, {native_us:.2f} µs): {records_us - native_us:.2f} µs")
print(f"  judder.roots_document: {document_us:.2f} µs per call: overhead {document_us - rust_us:.2f} µs over the Rust call, "
      f"{document_us - rust_json_us:.2f} µs over the Rust call + to_json")

def best(f):
    times = []
    for _ in range(rounds):
        started = time.perf_counter()
        f()
        times.append(time.perf_counter() - started)
    return min(times)

cli = best(lambda: subprocess.run(["target/release/judder", "sweep", "--out", f"{work}/cli", "--quiet", "--restart"], check=True))
py = best(lambda: judder.sweep(None, out=f"{work}/py", restart=True))
print(f"paper sweep (270 030 cells), best of {rounds}: CLI {cli:.2f} s, judder.sweep {py:.2f} s: ratio {py / cli:.3f} (target ≤ 1.05)")
for name in ["roots.csv", "bands.json"]:
    same = open(f"{work}/cli/{name}", "rb").read() == open(f"{work}/py/{name}", "rb").read()
    print(f"  {name} identical: {same}")
PY

formats=$(target/release/examples/roots_formats "$work/cli")
awk '
    /^rows/ {rows = $2}
    /^csv_bytes/ {cb = $2}
    /^parquet_bytes/ {pb = $2}
    /^csv_write_s/ {cs = $2}
    /^parquet_write_s/ {ps = $2}
    END {
        printf "roots of the paper sweep (%d rows): roots.csv %.1f MB, roots.parquet %.1f MB: %.1f %% (target ≤ 40 %%)\n", rows, cb / 1e6, pb / 1e6, 100 * pb / cb
        printf "  write: roots.csv %.3f s, roots.parquet %.3f s: ratio %.2f (target ≤ 1)\n", cs, ps, ps / cs
    }' <<<"$formats"
