#!/usr/bin/env bash
# The thermal-rates paper sweep against the fixed-rates one (issue 15:
# "thermal-rates paper sweep <= 1.5x the fixed-rates one, with alpha - 1
# and 1 - beta within 0.1 % of the per-speed thermal model at every grid
# speed"). Runs sweeps/paper-fig6.json and sweeps/paper-fig6-thermal.json
# alternately on THREADS threads (default 2), best of REPEATS (default 3),
# prints both wall times and their ratio, then computes the thermal model
# exactly at all 9001 speeds (the rates_sweep example of judder-thermal)
# and prints the largest relative error of alpha - 1 and of 1 - beta in the
# sweep's rates.csv.
#   scripts/bench-thermal-rates.sh [REPEATS] [THREADS]
set -euo pipefail
cd "$(dirname "$0")/.."
repeats=${1:-3}
threads=${2:-2}
cargo build --release -q -p judder
cargo build --release -q -p judder-thermal --example rates_sweep
bin=target/release/judder
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

best() { # name -> best wall time in seconds of the runs recorded
    sort -n "$work/$1.times" | head -1
}
for r in $(seq "$repeats"); do
    for name in paper-fig6 paper-fig6-thermal; do
        rm -rf "$work/$name"
        TIMEFORMAT=%R
        { time "$bin" sweep "sweeps/$name.json" --out "$work/$name" --threads "$threads" --quiet; } 2>>"$work/$name.times"
    done
done
fixed=$(best paper-fig6)
thermal=$(best paper-fig6-thermal)
echo "paper sweep on $threads thread(s), best of $repeats:"
echo "  fixed rates  : $fixed s"
echo "  thermal rates: $thermal s"
echo "  thermal / fixed: $(python3 -c "print(f'{$thermal / $fixed:.3f}')")   (target <= 1.5)"

RAYON_NUM_THREADS=$threads target/release/examples/rates_sweep "$work/exact.csv" | head -1
python3 - "$work/paper-fig6-thermal/rates.csv" "$work/exact.csv" <<'PY'
import csv, sys
sweep = sorted(csv.DictReader(open(sys.argv[1])), key=lambda r: float(r["speed_hz"]))
exact = sorted(csv.DictReader(open(sys.argv[2])), key=lambda r: float(r["speed_hz"]))
assert len(sweep) == len(exact) == 9001, (len(sweep), len(exact))
worst = {"alpha - 1": (0.0, None), "1 - beta": (0.0, None)}
same = 0
for s, e in zip(sweep, exact):
    f = float(e["speed_hz"])
    assert abs(float(s["speed_hz"]) - f) < 1e-9, (s["speed_hz"], f)
    a, b = float(s["alpha"]), float(s["beta"])
    ea, eb = float(e["alpha"]), float(e["beta"])
    same += (a, b) == (ea, eb)
    for key, got, want in (("alpha - 1", a - 1, ea - 1), ("1 - beta", 1 - b, 1 - eb)):
        error = abs(got - want) / abs(want)
        if error > worst[key][0]:
            worst[key] = (error, f)
print(f"rates.csv against the thermal model at all {len(exact)} speeds "
      f"({same} computed exactly by the sweep, the rest interpolated):")
for key, (error, f) in worst.items():
    print(f"  {key}: largest relative error {error:.2e} at {f} Hz   (target <= 1e-3)")
PY
