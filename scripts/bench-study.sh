#!/usr/bin/env bash
# Benchmark of parameter studies (issue 11): a 9-set study of the paper grid
# (ki × ci, 3 × 3, each set 9001 speeds × 30 strips) against the single paper
# sweep, in one run of this script, both on all cores. Prints the wall times,
# the ratio (target ≤ 9.5: a study costs no more than its sets run one after
# another) and the peak RSS of each (memory must not grow with the sets).
#   scripts/bench-study.sh
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release -q -p judder
bin=target/release/judder
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
cat > "$out/study.json" <<'JSON'
{"name": "bench-study",
 "speed_hz": {"from": 10, "to": 100, "step": 0.01},
 "hot_spots": {"from": 1, "to": 30},
 "vary": [{"param": "mechanical.ki", "values": [5e6, 6.62e6, 8e6]},
          {"param": "mechanical.ci", "values": [40, 53.9, 70]}]}
JSON

# wall seconds and peak RSS (MiB) of one command, from GNU time
measure() {
    /usr/bin/time -f "%e %M" -o "$out/time" "$@" >/dev/null
    read -r wall kib < "$out/time"
    echo "$wall $((kib / 1024))"
}
if [ ! -x /usr/bin/time ]; then
    echo "bench-study: needs GNU time (apt-get install time)" >&2
    exit 2
fi

read -r single single_mib < <(measure "$bin" sweep --out "$out/single" --quiet)
read -r study study_mib < <(measure "$bin" sweep "$out/study.json" --out "$out/study" --quiet)
sets=$(python3 -c "import json,sys; print(len(json.load(open(sys.argv[1]))['sets']))" "$out/study/study.json")
ratio=$(python3 -c "import sys; print(f'{float(sys.argv[2]) / float(sys.argv[1]):.2f}')" "$single" "$study")
# The paper's own set (ki 6.62e6, ci 53.9) is set 4: byte-identical to the single sweep.
cmp -s "$out/single/bands.json" "$out/study/sets/0004/bands.json" && same=yes || same=NO
echo "paper sweep:        ${single} s, peak RSS ${single_mib} MiB"
echo "study of ${sets} sets:   ${study} s, peak RSS ${study_mib} MiB"
echo "ratio study/single: ${ratio} (target ≤ 9.5)"
echo "set 4 bands.json identical to the single sweep's: ${same}"
