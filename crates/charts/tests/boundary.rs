//! The stability boundary chart: drawn from boundary.csv and boundary.json
//! as `judder boundary --out` writes them, its shading, folds and the
//! parameter set's value marked; files that disagree are refused naming
//! the file.

mod common;

use common::boundary_into;
use judder_charts::{Figure, Format, PlotOptions, Results, figures};
use judder_results::{BOUNDARY_CSV, ResultsError};

fn boundary_figure(results: &Results) -> Figure<'_> {
    let mut all = figures(results, &PlotOptions::default()).unwrap();
    assert_eq!(all.len(), 1, "a boundary directory draws the boundary chart only");
    all.remove(0)
}

#[test]
fn the_boundary_chart_shades_the_unstable_side_and_marks_folds_and_the_parameter_set() {
    let dir = tempfile::tempdir().unwrap();
    boundary_into(dir.path(), None);
    let results = Results::load(dir.path()).unwrap();
    let figure = boundary_figure(&results);
    assert_eq!(figure.name(), "boundary");
    assert_eq!(figure.title(), "Stability boundary of n = 10, anti-phase root: ki vs speed");
    let caption = figure.caption();
    for needle in [
        "2 curves of σ = 0",
        "ring marks the fold",
        "ki = 6.62e6 N/m",
        "mechanical.ki from 3e6 N/m to 15e6 N/m",
    ] {
        assert!(caption.contains(needle), "{needle:?} not in: {caption}");
    }
    let svg = String::from_utf8(figure.render(Format::Svg).unwrap()).unwrap();
    // One tooltip per shaded interval: 121 rows, 2 intervals where ki > 8e6.
    let shaded = svg.matches(": unstable ").count();
    let above_fold = (0..=120).filter(|j| 3e6 + 12e6 * f64::from(*j) / 120.0 > 8e6).count();
    assert_eq!(shaded, 121 + above_fold, "one tooltip per shaded interval");
    assert_eq!(svg.matches("fold: the boundary turns back at ki = 8e6 N/m, 70 Hz").count(), 1);
    assert!(svg.contains("parameter set: ki = 6.62e6 N/m"));
    assert!(svg.contains("fill=\"#FCBBA1\""), "the unstable region is shaded");
    let png = figure.render(Format::Png).unwrap();
    assert!(png.starts_with(b"\x89PNG"));
}

#[test]
fn a_boundary_whose_files_disagree_is_refused_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    boundary_into(dir.path(), Some(40));
    let err = Results::load(dir.path()).unwrap_err();
    let message = err.to_string();
    assert!(err.is_input(), "{message}");
    assert!(message.contains(BOUNDARY_CSV) && message.contains("[41, 61]"), "{message}");
    assert!(matches!(err, judder_charts::ChartError::Results(ResultsError::Malformed { .. })), "{message}");
}
