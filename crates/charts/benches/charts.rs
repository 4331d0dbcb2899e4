//! Drawing every chart of the paper sweep (issue 6 target: ≤ 2 s for all of
//! them): reading the results (55 MB of roots.csv), and rendering each chart
//! as SVG and PNG, as `judder plot DIR` does, and each chart alone.
//!
//! The paper sweep is run once in the setup (~7 s on 2 cores) unless
//! JUDDER_BENCH_SWEEP_DIR names a directory that already holds its results.

use std::hint::black_box;
use std::path::PathBuf;

use criterion::{Criterion, criterion_group, criterion_main};
use judder_charts::{Format, PlotOptions, Results, figures, plot_directory};
use judder_sweep::{RunOptions, paper_sweep, run_sweep};

fn paper_results() -> (Option<tempfile::TempDir>, PathBuf) {
    if let Some(dir) = std::env::var_os("JUDDER_BENCH_SWEEP_DIR") {
        return (None, PathBuf::from(dir));
    }
    let tmp = tempfile::tempdir().expect("a temporary directory");
    let dir = tmp.path().join("paper-fig6");
    let options = RunOptions {
        out_dir: dir.clone(),
        resume: false,
        restart: false,
        threads: 0,
        max_cells: u64::MAX,
        force: true,
    };
    run_sweep(&paper_sweep(), &options, &|_| {}).expect("the paper sweep runs");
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
    for figure in figures(&results, &PlotOptions::default()) {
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
