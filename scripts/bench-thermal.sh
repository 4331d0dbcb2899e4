#!/usr/bin/env bash
# Benchmarks of the thermal model (issue 4): the criterion bench of one 10 s
# run at 251 rad/s (target <= 20 ms), then the wall time of rates_for_speeds
# on the paper sweep's 9001 speeds with 2 threads and with 1 (target <= 30 s
# on 2 cores). Usage: scripts/bench-thermal.sh [--quick]  (--quick: skip criterion)
set -euo pipefail
cd "$(dirname "$0")/.."

if [[ "${1:-}" != "--quick" ]]; then
    cargo bench -p judder-thermal --bench thermal
fi
cargo build --release -p judder-thermal --example rates_sweep
for threads in 2 1; do
    RAYON_NUM_THREADS=$threads cargo run --quiet --release -p judder-thermal --example rates_sweep
done
