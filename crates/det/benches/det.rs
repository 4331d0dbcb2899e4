//! Benchmarks of the characteristic determinant (issue 2 targets):
//! one evaluation of ln det A with its logarithmic derivative (≤ 150 ns) and
//! one certified all-roots strip (≤ 50 µs), on the paper's operating point
//! 41.39 Hz, N = 10 (Fig. 6 / Table 4); and the sensitivities of one root
//! to every parameter (issue 13: ≤ 2 µs). Issue 15: the logarithmic
//! derivative ≤ 40 ns per point, ≤ 20 ns per point for a segment's nodes
//! together, side by side with the adjugate form it replaced.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use judder_det::contour::SEGMENT_NODES;
use judder_det::{
    CharacteristicMatrix, DEFAULT_SIGMA_RANGE, Parameter, Region, RootDerivatives, RootOptions, StripSolver,
    find_roots, solve_strip,
};
use judder_model::{MechanicalParams, ThermalRates};
use num_complex::Complex64;

fn paper_point() -> CharacteristicMatrix {
    CharacteristicMatrix::new(&MechanicalParams::paper(), 41.39, ThermalRates::UNIT).unwrap()
}

fn evaluation(c: &mut Criterion) {
    let matrix = paper_point();
    let s = Complex64::new(0.0065, 10.0058);
    c.bench_function("evaluate (closed form, with ln det)", |b| b.iter(|| matrix.evaluate(black_box(s))));
    c.bench_function("log_derivative (closed form)", |b| b.iter(|| matrix.log_derivative(black_box(s))));
    c.bench_function("log_derivative (adjugate form, before issue 15)", |b| {
        b.iter(|| matrix.log_derivative_adjugate(black_box(s)))
    });
    // The SEGMENT_NODES (15) nodes of one quadrature segment on the right
    // edge of strip N = 10 (σ = 0.5), together: the time divided by 15 is
    // per point.
    let (mid, half) = (Complex64::new(0.5, 10.0), Complex64::new(0.0, 0.5));
    let mut values = [Complex64::default(); SEGMENT_NODES];
    c.bench_function("log_derivatives, one 15-node segment (closed form)", |b| {
        b.iter(|| matrix.segment_log_derivatives(black_box(mid), black_box(half), &mut values))
    });
    c.bench_function("log_derivative (faer LU)", |b| b.iter(|| matrix.log_derivative_faer(black_box(s))));
    c.bench_function("null_vector", |b| b.iter(|| matrix.null_vector(black_box(s))));
    c.bench_function("face_phase_deg (closed form)", |b| b.iter(|| matrix.face_phase_deg(black_box(s))));
}

fn strip(c: &mut Criterion) {
    let matrix = paper_point();
    let options = RootOptions::default();
    let region = Region::strip(10, DEFAULT_SIGMA_RANGE.0, DEFAULT_SIGMA_RANGE.1).unwrap();
    c.bench_function("certified roots, strip N=10 at 41.39 Hz", |b| {
        b.iter(|| find_roots(&matrix, black_box(&region), &[], &options))
    });
    c.bench_function("solve_strip (roots + modes + branches), N=10", |b| {
        b.iter(|| solve_strip(&matrix, black_box(10), DEFAULT_SIGMA_RANGE, &[], &options).unwrap())
    });
    c.bench_function("solve_labelled_from (roots + branches, as a sweep), N=10", |b| {
        b.iter(|| {
            StripSolver::new(&matrix, DEFAULT_SIGMA_RANGE, &options)
                .solve_labelled_from(black_box(10), &[], Vec::new())
                .unwrap()
        })
    });
    let low = Region::strip(3, DEFAULT_SIGMA_RANGE.0, DEFAULT_SIGMA_RANGE.1).unwrap();
    c.bench_function("certified roots, strip N=3 at 41.39 Hz", |b| {
        b.iter(|| find_roots(&matrix, black_box(&low), &[], &options))
    });
}

fn sensitivities(c: &mut Criterion) {
    let matrix = paper_point();
    let strip = solve_strip(&matrix, 10, DEFAULT_SIGMA_RANGE, &[], &RootOptions::default()).unwrap();
    let s = strip.rightmost().unwrap().s;
    let parameters = Parameter::all();
    c.bench_function("sensitivities of one root to every parameter", |b| {
        b.iter(|| {
            let derivatives = RootDerivatives::at(&matrix, black_box(s));
            parameters
                .iter()
                .map(|&p| derivatives.growth_and_frequency(p))
                .fold(0.0, |acc, (g, f)| acc + g + f)
        })
    });
}

criterion_group!(benches, evaluation, strip, sensitivities);
criterion_main!(benches);
