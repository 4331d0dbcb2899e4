//! `boundary` (issue "Root sensitivities, design advice and stability-
//! boundary continuation"): the traced critical speeds are the band edges
//! of sweeps at the same parameter values, and a fold is followed.

use std::path::Path;

use judder_design::{BoundaryRequest, CurveEnd, Side, trace};
use judder_det::Branch;
use judder_io::parse_setting;
use judder_model::{MechanicalParams, ParamKey, ThermalRates};
use judder_results::BandsFile;
use judder_sweep::{Overrides, Run, RunOptions, parse_run, run_sweep};

fn request(key: ParamKey, range: (f64, f64)) -> BoundaryRequest {
    BoundaryRequest {
        params: MechanicalParams::paper(),
        rates: ThermalRates::UNIT,
        hot_spots: 10,
        branch: Branch::AntiPhase,
        key,
        range,
        speed_range_hz: (10.0, 100.0),
    }
}

/// The anti-phase band edges of N = 10 in a sweep over 10–100 Hz in steps
/// of `step` Hz with `setting` (the refinement places them to 1e-9 Hz).
fn sweep_edges(setting: &str, step: f64) -> Vec<f64> {
    let text = format!(
        r#"{{"name": "n10", "speed_hz": {{"from": 10.0, "to": 100.0, "step": {step}}},
        "hot_spots": {{"from": 10, "to": 10}}}}"#
    );
    let text = text.as_str();
    let overrides = Overrides { settings: vec![parse_setting(setting).unwrap()], ..Overrides::default() };
    let Run::Sweep(def) = parse_run(text, "test", Path::new("."), &overrides).unwrap() else {
        panic!("a sweep")
    };
    let dir = tempfile::tempdir().unwrap();
    let options = RunOptions { threads: 2, max_cells: 1_000_000, ..RunOptions::in_dir(dir.path()) };
    run_sweep(&def, &options, &|_| {}).unwrap();
    let bands = BandsFile::read(dir.path()).unwrap();
    let band = bands.bands.iter().find(|b| b.hot_spots == 10 && b.branch == "anti-phase").unwrap();
    band.unstable.iter().flat_map(|i| [i.from_hz, i.to_hz]).flatten().collect()
}

#[test]
fn critical_speeds_equal_the_band_edges_of_sweeps_at_seven_contact_stiffnesses() {
    let request = request(ParamKey::Ki, (3e6, 1.5e7));
    let boundary = trace(&request).unwrap();
    assert!(
        boundary.curves.iter().all(|c| c.ends == [CurveEnd::Box, CurveEnd::Box]),
        "{:?}",
        boundary.curves
    );
    for j in 0..7 {
        let ki = 3e6 + 2e6 * j as f64;
        let traced: Vec<f64> =
            boundary.critical_speeds_at(&request, ki).unwrap().iter().map(|c| c.0).collect();
        let swept = sweep_edges(&format!("mechanical.ki={ki}"), 0.5);
        assert_eq!(traced.len(), swept.len(), "ki = {ki}: {traced:?} vs {swept:?}");
        assert!(!swept.is_empty());
        for (t, s) in traced.iter().zip(&swept) {
            assert!((t - s).abs() < 1e-6, "ki = {ki}: traced {t} vs swept {s} Hz");
        }
    }
}

#[test]
fn a_fold_between_the_seed_slices_is_followed_not_jumped() {
    // More support damping c1 closes the N = 10 bands: the low-speed band's
    // end and the high-speed band's onset meet where the boundary turns
    // back, at c1 ≈ 5241 N s/m, between the seed slices 4525 and 5262.5.
    let request = request(ParamKey::C1, (100.0, 6000.0));
    let boundary = trace(&request).unwrap();
    assert_eq!(boundary.curves.len(), 1, "one curve joins both bands: {:?}", boundary.curves.len());
    let curve = &boundary.curves[0];
    assert_eq!(curve.ends, [CurveEnd::Box, CurveEnd::Box]);
    let top = curve.points.iter().map(|p| p.param_value).fold(f64::NEG_INFINITY, f64::max);
    assert!(top > 5200.0 && top < 5262.5, "the curve turns back between the slices: {top}");
    let fold = boundary
        .folds
        .iter()
        .max_by(|a, b| a.param_value.total_cmp(&b.param_value))
        .expect("the turning point is reported");
    assert!((fold.param_value - top).abs() < 1.0, "{fold:?} vs {top}");
    // Followed: no step of the curve is long, and the sides change at the
    // folds only.
    let scale = [90.0, 5900.0];
    for pair in curve.points.windows(2) {
        let step = ((pair[1].speed_hz - pair[0].speed_hz) / scale[0])
            .hypot((pair[1].param_value - pair[0].param_value) / scale[1]);
        assert!(step <= 0.021, "a jump of {step} at {:?}", pair[0]);
    }
    let side_changes = curve.points.windows(2).filter(|p| p[0].side() != p[1].side()).count();
    assert_eq!(side_changes, boundary.folds.len());
    // Just below the top fold the band is there (an onset and an end near
    // its speed), just above it is gone.
    let below = boundary.critical_speeds_at(&request, fold.param_value - 2.0).unwrap();
    let near: Vec<_> = below.iter().filter(|c| (c.0 - fold.speed_hz).abs() < 1.0).collect();
    assert_eq!(near.len(), 2, "{below:?}");
    assert_eq!((near[0].1, near[1].1), (Side::Below, Side::Above));
    let above = boundary.critical_speeds_at(&request, fold.param_value + 2.0).unwrap();
    assert!(above.iter().all(|c| (c.0 - fold.speed_hz).abs() > 1.0), "{above:?}");
    // And a sweep fine enough to see the narrow band (0.08 Hz wide) agrees.
    for c1 in [fold.param_value - 2.0, 3050.0] {
        let traced: Vec<f64> =
            boundary.critical_speeds_at(&request, c1).unwrap().iter().map(|c| c.0).collect();
        let swept = sweep_edges(&format!("mechanical.c1={c1}"), 0.01);
        assert_eq!(traced.len(), swept.len(), "c1 = {c1}: {traced:?} vs {swept:?}");
        for (t, s) in traced.iter().zip(&swept) {
            assert!((t - s).abs() < 1e-6, "c1 = {c1}: traced {t} vs swept {s} Hz");
        }
    }
}

#[test]
fn bad_requests_are_refused() {
    let mut r = request(ParamKey::Ki, (1.5e7, 3e6));
    assert!(trace(&r).is_err(), "a reversed range");
    r.range = (3e6, 1.5e7);
    r.speed_range_hz = (0.0, 10.0);
    assert!(trace(&r).is_err(), "a zero speed");
    r.speed_range_hz = (10.0, 100.0);
    r.branch = Branch::Mechanical;
    assert!(trace(&r).is_err(), "a mechanical branch");
    r.branch = Branch::AntiPhase;
    r.key = ParamKey::Mu;
    assert!(trace(&r).is_err(), "a thermal-model parameter");
    r.key = ParamKey::Ki;
    r.range = (-1.0, 1e7);
    assert!(trace(&r).is_err(), "a negative stiffness");
}
