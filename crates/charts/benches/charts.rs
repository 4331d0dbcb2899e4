//! Drawing every chart of a paper-sized sweep (issue 6 target: ≤ 2 s for all
//! of them): reading the results (~55 MB of roots.csv), and rendering each
//! chart as SVG and PNG, as `judder plot DIR` does, and each chart alone.
//!
//! JUDDER_BENCH_SWEEP_DIR may name a directory holding the results of
//! `judder sweep` of the paper sweep; otherwise the setup writes a synthetic
//! sweep of the same grid (9001 speeds 10–100 Hz × n = 1..30) with the test
//! fixtures, so this crate needs no sweep driver.

#[path = "../tests/common/mod.rs"]
mod common;

use std::hint::black_box;
use std::path::PathBuf;

use criterion::{Criterion, criterion_group, criterion_main};
use judder_charts::{Format, PlotOptions, Results, figures, plot_directory};

fn paper_results() -> (Option<tempfile::TempDir>, PathBuf) {
    if let Some(dir) = std::env::var_os("JUDDER_BENCH_SWEEP_DIR") {
        return (None, PathBuf::from(dir));
    }
    let tmp = tempfile::tempdir().expect("a temporary directory");
    let sweep = common::SweepFixture {
        name: "paper-fig6".into(),
        step_hz: 0.01,
        ..common::SweepFixture::paper_like()
    };
    sweep.write(tmp.path());
    let dir = tmp.path().to_owned();
    (Some(tmp), dir)
}

fn paper_sweep_charts(c: &mut Criterion) {
    let (_keep, dir) = paper_results();
    let mut group = c.benchmark_group("paper sweep");
    group.sample_size(10);
    group.bench_function("judder plot: read + every chart, SVG and PNG", |b| {
        b.iter(|| plot_directory(black_box(&dir), &PlotOptions::default()).unwrap())
    });
    group.bench_function("read the results", |b| b.iter(|| Results::load(black_box(&dir)).unwrap()));
    let results = Results::load(&dir).unwrap();
    for figure in figures(&results, &PlotOptions::default()).unwrap() {
        for format in [Format::Svg, Format::Png] {
            group.bench_function(format!("{} {}", figure.name(), format.extension()), |b| {
                b.iter(|| figure.render(black_box(format)).unwrap())
            });
        }
    }
    group.finish();
}

criterion_group!(benches, paper_sweep_charts);
criterion_main!(benches);
