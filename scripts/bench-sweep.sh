#!/usr/bin/env bash
# Benchmark of the main job: the paper sweep, 9001 speeds x 30 strips, every
# cell certified, on 1 and on 2 threads, side by side with a baseline release
# binary built from an earlier commit (issue 15: the ratio in one run).
# Prints per binary the best wall time over the repeats, µs per cell (wall
# time x threads / cells), argument-principle and Newton evaluations per
# cell and the 1 -> 2 thread speedup, then the ratios to the baseline, and
# checks that both give the same roots (to 1e-12) and that the current one
# gives byte-identical roots.csv on 1 and 2 threads.
#   scripts/bench-sweep.sh [REPEATS] [BASELINE_COMMIT]
# REPEATS defaults to 3; BASELINE_COMMIT to f967f57, the last commit before
# issue 15 (built once into target/bench-baseline/COMMIT with a git worktree;
# "none" skips it).
set -euo pipefail
cd "$(dirname "$0")/.."
repeats=${1:-3}
baseline=${2:-f967f57}
cargo build --release -q -p judder
current=target/release/judder
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

baseline_bin=""
if [ "$baseline" != none ]; then
    commit=$(git rev-parse --short=12 "$baseline^{commit}")
    tree=target/bench-baseline/$commit
    baseline_bin=$tree/target/release/judder
    if [ ! -x "$baseline_bin" ]; then
        echo "building the baseline $commit (once) in $tree"
        git worktree prune
        [ -d "$tree/src" ] || git worktree add -f --detach "$tree/src" "$commit" >/dev/null
        (cd "$tree/src" && CARGO_TARGET_DIR=../target cargo build --release -q -p judder)
        git worktree remove --force "$tree/src"
    fi
fi

field() { # file, python expression on the summary d
    python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print($2)" "$1"
}

run() { # binary, label, threads -> appends "label threads wall" to $out/times
    local bin=$1 label=$2 threads=$3 dir="$out/$2-t$3"
    rm -rf "$dir"
    "$bin" sweep --out "$dir" --threads "$threads" --quiet
    echo "$label $threads $(field "$dir/summary.json" "d['run']['wall_time_s']")" >>"$out/times"
}

# Alternate the binaries so that both see the same machine.
for _ in $(seq "$repeats"); do
    for threads in 1 2; do
        [ -n "$baseline_bin" ] && run "$baseline_bin" baseline "$threads"
        run "$current" current "$threads"
    done
done
cmp -s "$out/current-t1/roots.csv" "$out/current-t2/roots.csv" && same=yes || same=NO

python3 - "$out" "$repeats" "${commit:-}" <<'PY'
import csv, json, os, sys
out, repeats, commit = sys.argv[1], int(sys.argv[2]), sys.argv[3]
best = {}
for line in open(os.path.join(out, "times")):
    label, threads, wall = line.split()
    key = (label, int(threads))
    best[key] = min(best.get(key, float("inf")), float(wall))
labels = [l for l in ("baseline", "current") if (l, 1) in best]
figures = {}
for label in labels:
    counts = json.load(open(os.path.join(out, f"{label}-t1", "summary.json")))["counts"]
    cells = counts["cells"]
    t1, t2 = best[(label, 1)], best[(label, 2)]
    figures[label] = dict(
        t1=t1, t2=t2, cells=cells,
        us1=1e6 * t1 / cells, us2=1e6 * 2 * t2 / cells,
        ap=counts["argument_principle_evaluations"] / cells,
        newton=counts["newton_evaluations"] / cells,
        uncertified=counts["uncertified_cells"],
    )
print(f"paper sweep: {figures['current']['cells']} cells (9001 speeds x 30 strips), best of {repeats}")
for label in labels:
    f = figures[label]
    name = f"baseline {commit}" if label == "baseline" else "current"
    print(f"  {name}:")
    print(f"    1 thread : {f['t1']:6.2f} s  {f['us1']:6.2f} us per cell   (target <= 3 us)")
    print(f"    2 threads: {f['t2']:6.2f} s  {f['us2']:6.2f} us per cell-thread   (target <= 0.5 s)")
    print(f"    speedup 1 -> 2 threads: {f['t1'] / f['t2']:.2f}x   (target >= 1.85x)")
    print(f"    evaluations per cell: {f['ap']:.1f} argument principle + {f['newton']:.1f} Newton;"
          f" uncertified cells: {f['uncertified']}")
if "baseline" in figures:
    b, c = figures["baseline"], figures["current"]
    print(f"  current / baseline: 1 thread {c['t1'] / b['t1']:.3f}, 2 threads {c['t2'] / b['t2']:.3f}")
    def rows(label):
        with open(os.path.join(out, f"{label}-t1", "roots.csv")) as f:
            return list(csv.reader(f))
    ra, rb = rows("baseline"), rows("current")
    if len(ra) != len(rb):
        print(f"  roots: DIFFERENT row counts {len(ra)} and {len(rb)}")
    else:
        keys = sum(x[:3] != y[:3] for x, y in zip(ra[1:], rb[1:]))
        d = max((max(abs(float(x[3]) - float(y[3])), abs(float(x[4]) - float(y[4])))
                 for x, y in zip(ra[1:], rb[1:]) if x[:3] == y[:3]), default=0.0)
        print(f"  roots vs baseline: {len(ra) - 1} rows, {keys} differently keyed,"
              f" max |difference| in sigma or Im s {d:.1e}   (target <= 1e-12)")
PY
echo "  roots.csv identical for 1 and 2 threads: $same"
