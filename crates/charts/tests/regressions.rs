//! Regression tests named after the finding that found them (fuzzing:
//! `scripts/fuzz.sh report`, the minimised inputs in
//! `fuzz/corpus/report/regression-*`).

mod common;

use std::time::{Duration, SystemTime};

use judder_charts::{Format, ImageFormat, PlotOptions, ReportOptions, Results, figures, render_report};
use judder_results::{RunWriter, THERMAL_CSV, THERMAL_RUN, ThermalRow};

use common::{png_size, svg};

/// A thermal run of thermal.csv alone, one row per (t, inner, outer, mean,
/// thickness).
fn thermal_run(rows: &[[f64; 5]]) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    let samples: Vec<ThermalRow> = rows
        .iter()
        .map(|&[t_s, surface_inner_k, surface_outer_k, mean_k, thickness_m]| ThermalRow {
            t_s,
            surface_inner_k,
            surface_outer_k,
            mean_k,
            thickness_m,
        })
        .collect();
    let mut run = RunWriter::begin(dir.path(), THERMAL_RUN).unwrap();
    run.csv(THERMAL_CSV, &samples).unwrap();
    run.finish("test").unwrap();
    dir
}

/// Every chart of `dir` renders as SVG and as PNG of its size, and the
/// report renders.
fn every_chart_renders(dir: &std::path::Path, case: &str) {
    let results = Results::load(dir).unwrap();
    let options = PlotOptions::default();
    let all = figures(&results, &options).unwrap();
    assert!(!all.is_empty(), "{case}: no charts");
    for figure in &all {
        let text = svg(figure);
        assert!(text.starts_with("<svg") && text.trim_end().ends_with("</svg>"), "{case}: {}", figure.name());
        let png = figure.render(Format::Png).unwrap_or_else(|e| panic!("{case}: {}: {e}", figure.name()));
        assert_eq!(png_size(&png), (options.size.width, options.size.height), "{case}: {}", figure.name());
    }
    let report = ReportOptions { plot: options, images: ImageFormat::Svg, program: "judder test".into() };
    let html = render_report(&results, &report, SystemTime::UNIX_EPOCH + Duration::from_secs(1_765_624_264))
        .unwrap_or_else(|e| panic!("{case}: report: {e}"));
    assert!(html.contains("</html>"), "{case}");
}

/// Fuzzing (`scripts/fuzz.sh report`, finding 1): the last 5 % of a run
/// of two samples is its last sample, whose face temperatures are
/// 318.187829160 K and 318.18783081 K, so the right panel of Fig. 2 spans
/// 1.7 µK. The line drawing found each point's pixel column by mapping
/// (t, 0 K), 1.9e8 axis heights below the panel: plotters' i32 pixel
/// arithmetic overflowed (a panic in debug builds, a wrapped coordinate in
/// release ones). Columns are now found on the axis itself.
#[test]
fn fuzz_report_1_thin_temperature_range_draws() {
    let dir = thermal_run(&[[0.0, 277.0, 36.0, 36.0, 804.0], [17.0, 318.187829160, 318.18783081, 1.0, 70.0]]);
    every_chart_renders(dir.path(), "finding 1");
}

/// The same kind of degenerate data, each axis in turn: constant values, ranges a few ulps wide, ranges at the ends of f64,
/// subnormal values. Every chart is drawn (no panic, no overflow).
#[test]
fn degenerate_thermal_ranges_draw() {
    let max = f64::MAX;
    let cases: [(&str, Vec<[f64; 5]>); 6] = [
        ("constant", vec![[0.0, 300.0, 300.0, 300.0, 0.028], [1.0, 300.0, 300.0, 300.0, 0.028]]),
        (
            "a few ulps",
            vec![
                [1.0, 300.0, 300.0, 300.0, 0.028],
                [1.0 + f64::EPSILON, 300.0 + 1e-13, 300.0, 300.0 + 1e-13, 0.028 + 1e-17],
            ],
        ),
        ("the ends of f64", vec![[0.0, -max, max, -max, max], [1.0, max, -max, max, -max]]),
        ("huge times", vec![[-max, 300.0, 301.0, 300.0, 0.028], [max, 310.0, 309.0, 305.0, 0.028]]),
        ("subnormal", vec![[0.0, 5e-324, 1e-323, 5e-324, 5e-324], [5e-324, 1e-323, 5e-324, 1e-323, 1e-323]]),
        (
            "far from zero, thin",
            vec![
                [0.0, 1e15, 1e15, 1e15, 1e15],
                [1e-300, 1e15 + 0.125, 1e15 + 0.25, 1e15 + 0.125, 1e15 + 0.125],
            ],
        ),
    ];
    for (case, rows) in cases {
        let dir = thermal_run(&rows);
        every_chart_renders(dir.path(), case);
    }
}
