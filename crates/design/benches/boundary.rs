//! Benchmark of `boundary` (issue 13 target: one (N, parameter) over a 5×
//! parameter range ≤ 0.5 s): N = 10, anti-phase, ki from 3e6 to 1.5e7 N/m,
//! 10–100 Hz.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use judder_design::{BoundaryRequest, trace};
use judder_det::Branch;
use judder_model::{MechanicalParams, ParamKey, ThermalRates};

fn boundary(c: &mut Criterion) {
    let request = BoundaryRequest {
        params: MechanicalParams::paper(),
        rates: ThermalRates::UNIT,
        hot_spots: 10,
        branch: Branch::AntiPhase,
        key: ParamKey::Ki,
        range: (3e6, 1.5e7),
        speed_range_hz: (10.0, 100.0),
    };
    let mut group = c.benchmark_group("boundary");
    group.sample_size(10);
    group.bench_function("N=10 anti-phase, ki 3e6..1.5e7, 10-100 Hz", |b| {
        b.iter(|| trace(black_box(&request)).unwrap())
    });
    group.finish();
}

criterion_group!(benches, boundary);
criterion_main!(benches);
