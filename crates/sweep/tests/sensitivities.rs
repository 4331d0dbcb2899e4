//! sensitivities.json (issue "Root sensitivities"): every band edge and
//! peak's derivatives agree with central differences of the same sweep's
//! band refinement re-run at θ ± h, for every parameter.

mod common;

use std::path::Path;

use common::options;
use judder_io::parse_setting;
use judder_results::{BandsFile, SENSITIVITIES_JSON, SensitivitiesFile, SensitivityStatus};
use judder_sweep::{Overrides, Run, SweepDefinition, parse_run, run_sweep};

/// Asymmetric pads and α, β ≠ 1, around the N = 9–11 anti-phase bands.
const SWEEP: &str = r#"{"name": "sens", "speed_hz": {"from": 20.0, "to": 70.0, "step": 0.5},
    "hot_spots": {"from": 9, "to": 11},
    "params": {"mechanical": {"ki": 7.2e6, "co": 41.0}},
    "rates": {"mode": "fixed", "alpha": 1.1, "beta": 0.995},
    "sensitivity": true}"#;

fn definition(settings: &[String]) -> SweepDefinition {
    let overrides = Overrides {
        settings: settings.iter().map(|s| parse_setting(s).unwrap()).collect(),
        ..Overrides::default()
    };
    match parse_run(SWEEP, "test", Path::new("."), &overrides).unwrap() {
        Run::Sweep(def) => *def,
        Run::Study(_) => panic!("not a sweep"),
    }
}

fn bands(def: &SweepDefinition) -> BandsFile {
    let dir = tempfile::tempdir().unwrap();
    run_sweep(def, &options(dir.path(), 2), &|_| {}).unwrap().bands
}

/// Every edge speed of the unstable intervals, in sensitivities.json order.
fn edges(bands: &BandsFile) -> Vec<f64> {
    bands.bands.iter().flat_map(|b| b.unstable.iter().flat_map(|i| [i.from_hz, i.to_hz]).flatten()).collect()
}

/// Every interior peak (speed, growth).
fn peaks(bands: &BandsFile) -> Vec<(f64, f64)> {
    bands.bands.iter().flat_map(|b| b.peaks.iter().map(|p| (p.speed_hz, p.growth_per_s))).collect()
}

fn close(x: f64, y: f64, rel: f64, abs: f64) -> bool {
    (x - y).abs() <= rel * x.abs().max(y.abs()) + abs
}

#[test]
fn edge_and_peak_derivatives_match_the_refinement_rerun_at_theta_plus_minus_h() {
    let base = definition(&[]);
    let dir = tempfile::tempdir().unwrap();
    let report = run_sweep(&base, &options(dir.path(), 2), &|_| {}).unwrap();
    let file = SensitivitiesFile::read(dir.path()).unwrap();
    assert!(dir.path().join(SENSITIVITIES_JSON).exists());
    assert_eq!(file.edges.len(), edges(&report.bands).len(), "one entry per refined edge");
    assert_eq!(file.peaks.len(), peaks(&report.bands).len(), "one entry per interior peak");
    assert!(
        file.edges.len() >= 3 && file.peaks.len() >= 3,
        "{} edges, {} peaks",
        file.edges.len(),
        file.peaks.len()
    );
    assert!(file.edges.iter().all(|e| e.status == SensitivityStatus::Ok));
    assert!(file.peaks.iter().all(|p| p.status == SensitivityStatus::Ok));
    assert_eq!(file.parameters.len(), 16);
    for (j, parameter) in file.parameters.iter().enumerate() {
        let h = 2e-4 * parameter.value;
        let at = |sign: f64| definition(&[format!("{}={}", parameter.param, parameter.value + sign * h)]);
        let (plus, minus) = (bands(&at(1.0)), bands(&at(-1.0)));
        let percent = 0.01 * parameter.value;
        let (ep, em) = (edges(&plus), edges(&minus));
        assert_eq!(ep.len(), file.edges.len(), "{}: the same edges at θ + h", parameter.param);
        assert_eq!(em.len(), file.edges.len(), "{}: the same edges at θ − h", parameter.param);
        for (k, edge) in file.edges.iter().enumerate() {
            let fd = (ep[k] - em[k]) / (2.0 * h) * percent;
            let analytic = edge.sensitivity[j].speed_change_per_percent;
            // The refinement's 1e-9 Hz over 2h, per percent: 2.5e-8 Hz.
            assert!(
                close(analytic, fd, 1e-5, 5e-8),
                "{} edge of N = {} {} at {} Hz: {analytic} vs {fd} Hz per %",
                parameter.param,
                edge.hot_spots,
                edge.branch,
                edge.speed_hz
            );
        }
        let (pp, pm) = (peaks(&plus), peaks(&minus));
        assert_eq!(pp.len(), file.peaks.len(), "{}: the same peaks", parameter.param);
        for (k, peak) in file.peaks.iter().enumerate() {
            let s = &peak.sensitivity[j];
            let fd_growth = (pp[k].1 - pm[k].1) / (2.0 * h) * percent;
            let fd_speed = (pp[k].0 - pm[k].0) / (2.0 * h) * percent;
            assert!(
                close(s.growth_change_per_percent, fd_growth, 1e-5, 1e-9),
                "{} peak growth of N = {} {} at {} Hz: {} vs {fd_growth} 1/s per %",
                parameter.param,
                peak.hot_spots,
                peak.branch,
                peak.speed_hz,
                s.growth_change_per_percent
            );
            // The refinement places a peak to 1e-6 Hz: 2.5e-5 Hz per % over 2h.
            assert!(
                close(s.speed_change_per_percent, fd_speed, 1e-3, 5e-5),
                "{} peak speed of N = {} {} at {} Hz: {} vs {fd_speed} Hz per %",
                parameter.param,
                peak.hot_spots,
                peak.branch,
                peak.speed_hz,
                s.speed_change_per_percent
            );
        }
    }
}

#[test]
fn without_the_flag_no_sensitivities_are_written() {
    let def =
        judder_sweep::parse_sweep(&SWEEP.replace(",\n    \"sensitivity\": true", ""), "test", Path::new("."))
            .unwrap();
    assert!(!def.sensitivity());
    let dir = tempfile::tempdir().unwrap();
    run_sweep(&def, &options(dir.path(), 1), &|_| {}).unwrap();
    assert!(!dir.path().join(SENSITIVITIES_JSON).exists());
}
