#!/usr/bin/env bash
# Benchmark of the main job (issue 3): the paper sweep, 9001 speeds × 30 strips,
# every cell certified, on 1 and on 2 threads. Prints wall time, µs per cell
# (wall time × threads / cells) and the speedup. Targets: ≤ 3 s on 2 cores,
# speedup ≥ 1.8.
#   scripts/bench-sweep.sh [REPEATS]    (default 3; the best run of each is kept)
set -euo pipefail
cd "$(dirname "$0")/.."
repeats=${1:-3}
cargo build --release -q -p judder
bin=target/release/judder
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

best() { # threads -> best wall time over the repeats, from summary.json
    local threads=$1 best=""
    for _ in $(seq "$repeats"); do
        "$bin" sweep --out "$out/t$threads" --threads "$threads" --quiet
        t=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['run']['wall_time_s'])" "$out/t$threads/summary.json")
        if [ -z "$best" ] || python3 -c "import sys; sys.exit(0 if float(sys.argv[1]) < float(sys.argv[2]) else 1)" "$t" "$best"; then
            best=$t
        fi
    done
    echo "$best"
}

t1=$(best 1)
t2=$(best 2)
cmp -s "$out/t1/roots.csv" "$out/t2/roots.csv" && same=yes || same=NO
cells=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['counts']['cells'])" "$out/t2/summary.json")
python3 - "$t1" "$t2" "$cells" "$same" <<'PY'
import sys
t1, t2, cells, same = float(sys.argv[1]), float(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
print(f"paper sweep: {cells} cells (9001 speeds x 30 strips), certified")
print(f"  1 thread : {t1:6.2f} s  {1e6 * t1 / cells:6.2f} us per cell")
print(f"  2 threads: {t2:6.2f} s  {1e6 * 2 * t2 / cells:6.2f} us per cell-thread   (target <= 3 s)")
print(f"  speedup 1 -> 2 threads: {t1 / t2:.2f}x   (target >= 1.8x)")
print(f"  roots.csv identical for 1 and 2 threads: {same}")
PY
