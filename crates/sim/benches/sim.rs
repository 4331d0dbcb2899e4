//! Benchmarks of the time-domain simulation (issue 5 target: 10 s at the
//! paper's operating point 41.39 Hz with the default M in ≤ 0.2 s; a
//! vectorised NumPy version of the same scheme takes ~8 µs per step).

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use judder_model::MechanicalParams;
use judder_sim::{AnalysisOptions, SimConfig, analyse, simulate};

fn paper_run(c: &mut Criterion) {
    let params = MechanicalParams::paper();
    let config = SimConfig::new(41.39, 10.0);
    let mut group = c.benchmark_group("simulate");
    group.sample_size(10);
    group.bench_function("10 s at 41.39 Hz, default M (2219)", |b| {
        b.iter(|| simulate(black_box(&params), black_box(&config)).unwrap())
    });
    let run = simulate(&params, &config).unwrap();
    let options = AnalysisOptions::default();
    group.bench_function("analyse the 10 s run (growth fit, 2^20-point FFT, profile)", |b| {
        b.iter(|| analyse(black_box(&run), &options).unwrap())
    });
    group.finish();
}

criterion_group!(benches, paper_run);
criterion_main!(benches);
