//! Benchmarks of the Section 2 thermal model (issue 4 targets): one 10 s run
//! at the paper's ω = 251 rad/s with the default step (K = 4, M = 96,
//! 38 349 steps; target ≤ 20 ms), with and without the per-step series, and
//! the same run on the full grid (asymmetric heating, no mirror shortcut).
//! The 9001-speed `rates_for_speeds` timing is `scripts/bench-thermal.sh`.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use judder_model::ThermalParams;
use judder_thermal::{ThermalRun, rates_at, simulate};

fn paper_run(c: &mut Criterion) {
    let params = ThermalParams::paper();
    let run = ThermalRun::new(251.0, 10.0);
    c.bench_function("simulate 10 s at 251 rad/s (K = 4, series kept)", |b| {
        b.iter(|| simulate(black_box(&params), black_box(&run)).unwrap())
    });
    c.bench_function("rates_at 10 s at 251 rad/s (K = 4)", |b| {
        b.iter(|| rates_at(black_box(&params), black_box(251.0), 10.0, ThermalRun::DEFAULT_REFINE).unwrap())
    });
    let asymmetric = ThermalRun { heating_outer: 0.999, ..run };
    c.bench_function("simulate 10 s at 251 rad/s, full grid (asymmetric pads)", |b| {
        b.iter(|| simulate(black_box(&params), black_box(&asymmetric)).unwrap())
    });
}

criterion_group!(benches, paper_run);
criterion_main!(benches);
