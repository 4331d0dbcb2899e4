#!/usr/bin/env bash
# Cost per cell across the paper grid (issue 15: "no corner of the grid
# costs more than 2x the average cell"). Splits the paper sweep's grid
# (10-100 Hz in 0.01 Hz steps x N 1-30) into 3 x 3 regions, speed thirds x
# hot-spot thirds, sweeps each on one thread with the release binary and
# prints per region the time per cell of the units (summary.json's grid_s:
# solving and checkpointing, not the final merge), the argument-principle and Newton
# evaluations per cell, and the worst region against the whole grid's mean.
#   scripts/bench-corners.sh [REPEATS]     best of REPEATS (default 3) per region
set -euo pipefail
cd "$(dirname "$0")/.."
repeats=${1:-3}
cargo build --release -q -p judder
bin=target/release/judder
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

speeds=("10 40" "40.01 70" "70.01 100")
strips=("1 10" "11 20" "21 30")
for s in "${speeds[@]}"; do
    read -r from to <<<"$s"
    for n in "${strips[@]}"; do
        read -r lo hi <<<"$n"
        name="f${from}-${to}_n${lo}-${hi}"
        cat >"$work/$name.json" <<EOF
{
  "name": "$name",
  "speed_hz": { "from": $from, "to": $to, "step": 0.01 },
  "hot_spots": { "from": $lo, "to": $hi },
  "rates": { "mode": "fixed", "alpha": 1.0, "beta": 1.0 },
  "region": { "sigma_min": -0.5, "sigma_max": 0.5 }
}
EOF
        for r in $(seq "$repeats"); do
            "$bin" sweep "$work/$name.json" --out "$work/$name-$r" --threads 1 --quiet
        done
    done
done

python3 - "$work" "$repeats" <<'PY'
import glob, json, os, sys
work, repeats = sys.argv[1], int(sys.argv[2])
rows = []
for spec in sorted(glob.glob(os.path.join(work, "*.json"))):
    name = os.path.basename(spec)[:-5]
    runs = [json.load(open(os.path.join(work, f"{name}-{r}", "summary.json"))) for r in range(1, repeats + 1)]
    grid = min(run["run"]["grid_s"] for run in runs)
    c = runs[0]["counts"]
    rows.append((name, c["cells"], grid, c["argument_principle_evaluations"], c["newton_evaluations"]))
cells = sum(r[1] for r in rows)
total = sum(r[2] for r in rows)
mean = 1e6 * total / cells
print(f"paper grid in 3 x 3 regions, 1 thread, best of {repeats}; time of the units (grid_s) per cell")
print(f"{'region':<28}{'cells':>8}{'us/cell':>10}{'x mean':>8}{'AP/cell':>9}{'Newton/cell':>12}")
for name, n, grid, ap, newton in rows:
    us = 1e6 * grid / n
    print(f"{name:<28}{n:>8}{us:>10.2f}{us / mean:>8.2f}{ap / n:>9.1f}{newton / n:>12.1f}")
worst = max(rows, key=lambda r: r[2] / r[1])
print(f"mean {mean:.2f} us/cell; worst region {worst[0]}: {1e6 * worst[2] / worst[1]:.2f} us/cell, "
      f"{1e6 * worst[2] / worst[1] / mean:.2f}x the mean (target <= 2)")
PY
