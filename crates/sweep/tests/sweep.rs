//! Sweep acceptance tests (issue 3): agreement with single-point solves,
//! determinism across thread counts and resumption, band edges and peaks,
//! asymmetric pads and α, β ≠ 1.

mod common;

use std::path::Path;

use common::{assert_verdicts_consistent, options, rows, run_checked, sweep};
use judder_det::{Branch, CharacteristicMatrix, RootOptions, SpeedLine, solve_strip};
use judder_model::ThermalRates;
use judder_results::{BandsFile, RIGHTMOST};
use judder_sweep::compute::compute_unit;
use judder_sweep::store::unit_rows;
use judder_sweep::{Plan, Store, SweepDefinition, UnitId, run_sweep};
use num_complex::Complex64;

fn read(dir: &Path, name: &str) -> String {
    std::fs::read_to_string(dir.join(name)).unwrap()
}

/// Summary without its volatile "run" object.
fn stable_summary(dir: &Path) -> serde_json::Value {
    let mut v: serde_json::Value = serde_json::from_str(&read(dir, "summary.json")).unwrap();
    v.as_object_mut().unwrap().remove("run");
    v
}

const RESONANCE: &str = r#"{"name": "resonance", "speed_hz": {"from": 38.0, "to": 45.0, "step": 0.05},
    "hot_spots": {"from": 9, "to": 11}}"#;

#[test]
fn rows_agree_with_single_point_solves_and_threads_do_not_change_bytes() {
    let def = sweep(RESONANCE);
    let one = tempfile::tempdir().unwrap();
    let two = tempfile::tempdir().unwrap();
    let report = run_sweep(&def, &options(one.path(), 1), &|_| {}).unwrap();
    run_sweep(&def, &options(two.path(), 2), &|_| {}).unwrap();
    for name in ["roots.csv", "bands.json"] {
        assert_eq!(read(one.path(), name), read(two.path(), name), "{name}");
    }
    assert_eq!(stable_summary(one.path()), stable_summary(two.path()));
    assert_eq!(report.summary.counts.work.uncertified_cells, 0);
    assert!(!one.path().join(".partial").exists());

    assert_verdicts_consistent(one.path());
    let csv = read(one.path(), "roots.csv");
    assert_eq!(
        csv.lines().next().unwrap(),
        "speed_hz,hot_spots,branch,sigma,im,growth_per_s,frequency_hz,certified"
    );
    // Every row against an independent cold solve at that point: the same
    // root with the same label is among the strip's roots.
    let rows = rows(one.path());
    for row in &rows {
        assert!(row.certified);
        let m =
            CharacteristicMatrix::new(&def.params().mechanical, row.speed_hz, ThermalRates::UNIT).unwrap();
        let strip = solve_strip(&m, row.hot_spots, def.sigma_range(), &[], &RootOptions::default()).unwrap();
        let same = strip.roots.iter().any(|r| {
            r.branch == row.branch && (r.s.re - row.sigma).abs() < 1e-9 && (r.s.im - row.im).abs() < 1e-9
        });
        assert!(same, "{row:?} vs {:?}", strip.roots);
        assert!((row.growth_per_s - row.sigma * std::f64::consts::TAU * row.speed_hz).abs() < 1e-12);
    }
    // One in-phase and one anti-phase root per cell, plus the mechanical
    // roots of the σ region.
    let thermal = rows.iter().filter(|r| r.branch.is_thermal()).count() as u64;
    assert_eq!(thermal, def.cells() * 2);
    assert_eq!(rows.len() as u64, report.summary.counts.roots);
}

#[test]
fn resumed_run_writes_the_same_files() {
    let def = sweep(RESONANCE);
    let full = tempfile::tempdir().unwrap();
    run_sweep(&def, &options(full.path(), 2), &|_| {}).unwrap();

    // What an interrupted run leaves behind: checkpoints of some units, plus
    // a stale temporary file.
    let resumed = tempfile::tempdir().unwrap();
    let partial = resumed.path().join(".partial");
    std::fs::create_dir_all(&partial).unwrap();
    save_first_unit(&def, resumed.path());
    std::fs::write(partial.join(".unit-000001.ckpt.tmp-1"), "{garbage").unwrap();
    let mut opts = options(resumed.path(), 1);
    opts.resume = true;
    let report = run_sweep(&def, &opts, &|_| {}).unwrap();
    assert_eq!(report.summary.run.resumed_units, 1);
    for name in ["roots.csv", "bands.json"] {
        assert_eq!(read(full.path(), name), read(resumed.path(), name), "{name}");
    }
    assert_eq!(stable_summary(full.path()), stable_summary(resumed.path()));

    // A checkpoint of another sweep is ignored, not trusted.
    let other = sweep(
        r#"{"speed_hz": {"from": 38.0, "to": 45.0, "step": 0.05}, "hot_spots": {"from": 9, "to": 11},
        "rates": {"mode": "fixed", "beta": 0.99}}"#,
    );
    let stale = tempfile::tempdir().unwrap();
    save_first_unit(&other, stale.path());
    let mut opts = options(stale.path(), 2);
    opts.resume = true;
    let report = run_sweep(&def, &opts, &|_| {}).unwrap();
    assert_eq!(report.summary.run.resumed_units, 0);
    assert_eq!(read(full.path(), "roots.csv"), read(stale.path(), "roots.csv"));
}

/// The merge trusts a checkpoint of its own run only while it holds the
/// bytes the run wrote: it gives the rows block the run formatted, and a
/// changed checkpoint fails its checksum and the unit is not taken.
#[test]
fn verified_files_changed_after_the_save_are_not_trusted() {
    let def = sweep(
        r#"{"name": "trust", "speed_hz": {"from": 40.0, "to": 41.5, "step": 0.01}, "hot_spots": {"from": 9, "to": 10}}"#,
    );
    let plan = Plan::single(def.clone());
    let dir = tempfile::tempdir().unwrap();
    let store = Store::in_dir(dir.path());
    store.prepare(false, false).unwrap();
    let unit = UnitId { map: 0, index: 0 };
    let result = compute_unit(&plan.maps()[0], unit).unwrap();
    let (rows, count) = unit_rows(&plan, unit, &result);
    let mut verified = vec![None; plan.unit_count()];
    verified[0] = Some(store.save(&plan, unit, &result, &rows, count).unwrap());
    let trusting = store.clone().with_verified(verified);
    let (_, got) = trusting.load_with_rows(&plan, unit).unwrap();
    assert_eq!(got, rows);
    let (_, checked) = store.load_with_rows(&plan, unit).unwrap();
    assert_eq!(checked, rows);

    let checkpoint_path = store.checkpoint_path(0);
    let bytes = std::fs::read(&checkpoint_path).unwrap();
    let mut changed = judder_results::Checkpoint::from_bytes(&bytes).unwrap();
    assert!(changed.unit.cells[0].certified);
    changed.unit.cells[0].certified = false;
    std::fs::write(&checkpoint_path, changed.to_bytes()).unwrap();
    assert!(trusting.load_with_rows(&plan, unit).is_none());
}

/// Saves the checkpoint of unit 0 of `def`, as a run killed after it would.
fn save_first_unit(def: &SweepDefinition, out: &Path) {
    let plan = Plan::single(def.clone());
    assert!(plan.unit_count() >= 2);
    let unit = UnitId { map: 0, index: 0 };
    let result = compute_unit(&plan.maps()[0], unit).unwrap();
    let (rows, count) = unit_rows(&plan, unit, &result);
    Store::in_dir(out).save(&plan, unit, &result, &rows, count).unwrap();
}

/// The root of a series ("anti-phase", "in-phase" or "rightmost") at a
/// speed, by a cold solve.
fn root_at(def: &SweepDefinition, rates: ThermalRates, n: u32, series: &str, speed: f64) -> Complex64 {
    let m = CharacteristicMatrix::new(&def.params().mechanical, speed, rates).unwrap();
    let strip = solve_strip(&m, n, def.sigma_range(), &[], &RootOptions::default()).unwrap();
    let root = if series == RIGHTMOST {
        strip.rightmost()
    } else {
        strip.branch(Branch::from_name(series).unwrap())
    };
    root.unwrap_or_else(|| panic!("{series} at {speed} Hz, N = {n}")).s
}

fn sigma_at(def: &SweepDefinition, rates: ThermalRates, n: u32, series: &str, speed: f64) -> f64 {
    root_at(def, rates, n, series, speed).re
}

/// How far, Hz, the maximum of a series' growth lies from `speed`: the
/// growth's slope there (from the cold-solved root's analytic derivative)
/// over its curvature (the difference of the slopes 1e-3 Hz either side).
fn distance_to_maximum(def: &SweepDefinition, rates: ThermalRates, n: u32, series: &str, speed: f64) -> f64 {
    let slope = |f: f64| {
        let line = SpeedLine::fixed(def.params().mechanical, f, rates);
        line.growth_slope(root_at(def, rates, n, series, f)).unwrap()
    };
    let h = 1e-3;
    let curvature = (slope(speed + h) - slope(speed - h)) / (2.0 * h);
    assert!(curvature < 0.0, "N = {n} {series}: not a maximum at {speed} Hz");
    -slope(speed) / curvature
}

fn check_edges_and_peaks(def: &SweepDefinition, dir: &Path, rates: ThermalRates) -> usize {
    let bands = BandsFile::read(dir).unwrap();
    let mut edges = 0;
    for band in &bands.bands {
        for interval in &band.unstable {
            for (edge, rising) in [(interval.from_hz, true), (interval.to_hz, false)] {
                let Some(f) = edge else { continue };
                let at = sigma_at(def, rates, band.hot_spots, &band.branch, f);
                assert!(at.abs() < 1e-9, "N = {} {}: σ({f}) = {at}", band.hot_spots, band.branch);
                let (below, above) = (
                    sigma_at(def, rates, band.hot_spots, &band.branch, f - 1e-5),
                    sigma_at(def, rates, band.hot_spots, &band.branch, f + 1e-5),
                );
                assert!(if rising { below < 0.0 && above > 0.0 } else { below > 0.0 && above < 0.0 });
                edges += 1;
            }
        }
        for peak in &band.peaks {
            let g =
                |f: f64| sigma_at(def, rates, band.hot_spots, &band.branch, f) * std::f64::consts::TAU * f;
            assert!((g(peak.speed_hz) - peak.growth_per_s).abs() < 1e-9);
            assert!(
                g(peak.speed_hz - 1e-3) < peak.growth_per_s && g(peak.speed_hz + 1e-3) < peak.growth_per_s
            );
            // Where the growth is flat, to far better than comparisons of
            // growths could place it (~1e-5 Hz).
            let off = distance_to_maximum(def, rates, band.hot_spots, &band.branch, peak.speed_hz);
            assert!(
                off.abs() < 1e-9,
                "N = {} {}: the maximum is {off:e} Hz from {peak:?}",
                band.hot_spots,
                band.branch
            );
        }
    }
    edges
}

#[test]
fn band_edges_are_zeros_of_sigma_and_peaks_are_maxima() {
    let def = sweep(RESONANCE);
    let dir = tempfile::tempdir().unwrap();
    run_checked(&def, dir.path(), 2);
    let edges = check_edges_and_peaks(&def, dir.path(), ThermalRates::UNIT);
    assert!(edges > 0, "the resonance grid crosses stability boundaries");
}

/// A peak's speed does not depend on the grid that found it: a grid
/// shifted by 0.021 Hz and twice as coarse brackets every maximum
/// differently, and the refined peaks agree to 5e-9 Hz (comparing growths,
/// they moved by up to 2e-5 Hz between two grids of the paper sweep).
#[test]
fn peaks_do_not_depend_on_the_grid() {
    let grid = r#"{"name": "grid", "speed_hz": {"from": 36, "to": 48, "step": 0.05},
        "hot_spots": {"from": 9, "to": 11}}"#;
    let shifted = r#"{"name": "shifted", "speed_hz": {"from": 36.021, "to": 47.99, "step": 0.1},
        "hot_spots": {"from": 9, "to": 11}}"#;
    let (one, two) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    let on_grid = run_checked(&sweep(grid), one.path(), 2);
    let off_grid = run_checked(&sweep(shifted), two.path(), 2);
    let mut paired = 0;
    for band in &on_grid.bands {
        let other =
            off_grid.bands.iter().find(|b| b.hot_spots == band.hot_spots && b.branch == band.branch).unwrap();
        for peak in &band.peaks {
            let nearest = other
                .peaks
                .iter()
                .map(|p| p.speed_hz - peak.speed_hz)
                .min_by(|a, b| a.abs().total_cmp(&b.abs()));
            let Some(shift) = nearest.filter(|d| d.abs() < 0.01) else { continue };
            assert!(
                shift.abs() < 5e-9,
                "N = {} {}: {peak:?} moved {shift:e} Hz",
                band.hot_spots,
                band.branch
            );
            paired += 1;
        }
    }
    assert!(paired >= 6, "{paired} peaks found on both grids");
}

#[test]
fn asymmetric_pads_and_rates_off_one() {
    let text = r#"{"name": "asym", "params": {"mechanical": {"ci": 80.0, "co": 40.0, "ki": 7.5e6, "ko": 5.5e6}},
        "speed_hz": {"from": 36.0, "to": 46.0, "step": 0.1}, "hot_spots": {"from": 9, "to": 11},
        "rates": {"mode": "fixed", "alpha": 1.00002, "beta": 0.99995}}"#;
    let def = sweep(text);
    let dir = tempfile::tempdir().unwrap();
    let report = run_sweep(&def, &options(dir.path(), 2), &|_| {}).unwrap();
    assert_verdicts_consistent(dir.path());
    let c = report.summary.counts;
    assert_eq!(c.work.uncertified_cells, 0);
    assert_eq!(c.work.missing_thermal_roots, 0);
    assert_eq!(c.bands.branch_discontinuities, 0);
    assert_eq!(c.bands.unrefined, 0);
    let rates = ThermalRates { alpha: 1.00002, beta: 0.99995 };
    check_edges_and_peaks(&def, dir.path(), rates);
    // The rows honour the rates: compare one row with a direct solve.
    let row = rows(dir.path())[0];
    let s = sigma_at(&def, rates, row.hot_spots, row.branch.name(), row.speed_hz);
    assert!((s - row.sigma).abs() < 1e-9);
    assert!((s - sigma_at(&def, ThermalRates::UNIT, 9, row.branch.name(), 36.0)).abs() > 1e-7);
}

#[test]
fn too_many_cells_is_refused_unless_forced() {
    let def = sweep(RESONANCE);
    let dir = tempfile::tempdir().unwrap();
    let mut opts = options(dir.path(), 1);
    opts.max_cells = 10;
    let err = run_sweep(&def, &opts, &|_| {}).unwrap_err();
    assert!(matches!(err, judder_sweep::SweepError::TooManyCells { limit: 10, .. }), "{err}");
    assert!(!dir.path().join("roots.csv").exists());
}

#[test]
fn thermal_rates_mode_uses_the_section_2_model() {
    let def = sweep(
        r#"{"name": "thermal", "speed_hz": {"values": [20.0, 41.39, 80.0]}, "hot_spots": {"from": 9, "to": 10},
            "rates": {"mode": "thermal", "braking_time_s": 2}}"#,
    );
    let dir = tempfile::tempdir().unwrap();
    run_checked(&def, dir.path(), 2);
    let csv = read(dir.path(), "rates.csv");
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("speed_hz,alpha,beta"));
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|x| x.parse().unwrap()).collect()).collect();
    assert_eq!(rows.len(), 3);
    for row in &rows {
        let direct =
            judder_thermal::rates_at(&def.params().thermal, std::f64::consts::TAU * row[0], 2.0, 4).unwrap();
        assert_eq!((row[1], row[2]), (direct.alpha, direct.beta));
        assert!(row[1] > 1.0 && row[1] - 1.0 < 1e-4 && row[2] < 1.0 && 1.0 - row[2] < 1e-4, "{row:?}");
    }
    // The roots are those of A(s) with these rates.
    let row = common::rows(dir.path())
        .into_iter()
        .find(|r| r.speed_hz == 41.39 && r.hot_spots == 10 && r.branch == Branch::AntiPhase)
        .unwrap();
    let rates = ThermalRates { alpha: rows[1][1], beta: rows[1][2] };
    let want = sigma_at(&def, rates, 10, "anti-phase", 41.39);
    assert!((want - row.sigma).abs() < 1e-9);
    assert!((want - sigma_at(&def, ThermalRates::UNIT, 10, "anti-phase", 41.39)).abs() > 1e-9);
}

/// A growth threshold: `above_threshold` holds the speeds where σω exceeds
/// it, each finite edge a speed where σω equals it; the weak in-phase growth
/// (≈ 0.2 1/s here) stays below 0.7 1/s.
#[test]
fn growth_threshold_intervals() {
    let def = sweep(
        r#"{"name": "threshold", "speed_hz": {"from": 38.0, "to": 45.0, "step": 0.05},
            "hot_spots": {"from": 9, "to": 11}, "threshold_growth_per_s": 0.7}"#,
    );
    let dir = tempfile::tempdir().unwrap();
    let bands = run_checked(&def, dir.path(), 2);
    assert_eq!(bands.threshold_growth_per_s, 0.7);
    let mut edges = 0;
    for band in &bands.bands {
        if band.branch == "in-phase" {
            assert!(band.above_threshold.is_empty(), "{band:?}");
            assert!(!band.unstable.is_empty());
        }
        for interval in &band.above_threshold {
            // Inside some unstable interval.
            assert!(
                band.unstable
                    .iter()
                    .any(|u| u.from_hz.is_none_or(|f| interval.from_hz.is_some_and(|g| f <= g)))
            );
            for f in [interval.from_hz, interval.to_hz].into_iter().flatten() {
                let g = sigma_at(&def, ThermalRates::UNIT, band.hot_spots, &band.branch, f)
                    * std::f64::consts::TAU
                    * f;
                assert!((g - 0.7).abs() < 1e-7, "N = {} {}: σω({f}) = {g}", band.hot_spots, band.branch);
                edges += 1;
            }
        }
    }
    assert!(edges >= 4, "{edges}");
}

/// The spreadsheet exports agree with bands.json and roots.csv: one row of
/// critical_speeds.csv per unstable interval, peaks.csv every interior peak
/// and each band's global one, growth_map.csv the rightmost growth of each
/// cell.
#[test]
fn exports_agree_with_bands_and_roots() {
    use judder_results::{CriticalSpeedRow, PeakRow, read_csv};
    let def = sweep(RESONANCE);
    let dir = tempfile::tempdir().unwrap();
    let bands = run_checked(&def, dir.path(), 2);
    let mut critical = Vec::new();
    read_csv(&dir.path().join("critical_speeds.csv"), |r: CriticalSpeedRow| {
        critical.push(r);
        Ok(())
    })
    .unwrap();
    let expected: Vec<_> = bands
        .bands
        .iter()
        .flat_map(|b| b.unstable.iter().map(move |i| (b.hot_spots, b.branch.clone(), i.from_hz, i.to_hz)))
        .collect();
    let got: Vec<_> = critical.iter().map(|r| (r.hot_spots, r.branch.clone(), r.from_hz, r.to_hz)).collect();
    assert_eq!(got, expected);
    assert!(
        read(dir.path(), "critical_speeds.csv").lines().any(|l| l.ends_with(',')),
        "an open end is an empty cell"
    );
    let mut peaks = Vec::new();
    read_csv(&dir.path().join("peaks.csv"), |r: PeakRow| {
        peaks.push(r);
        Ok(())
    })
    .unwrap();
    for band in &bands.bands {
        let mine: Vec<&PeakRow> =
            peaks.iter().filter(|p| p.hot_spots == band.hot_spots && p.branch == band.branch).collect();
        let global: Vec<_> = mine.iter().filter(|p| p.is_global).collect();
        assert_eq!(global.len(), 1, "{band:?}");
        assert_eq!(global[0].growth_per_s, band.peak.unwrap().growth_per_s);
        for p in &band.peaks {
            assert!(mine.iter().any(|r| r.speed_hz == p.speed_hz && r.growth_per_s == p.growth_per_s));
        }
        for r in &mine {
            assert_eq!(r.at_grid_edge, r.speed_hz == 38.0 || r.speed_hz == 45.0);
        }
    }
    // growth_map.csv: the rightmost growth of every cell.
    let map = read(dir.path(), "growth_map.csv");
    let mut lines = map.lines();
    assert_eq!(lines.next(), Some("speed_hz,n9,n10,n11"));
    let roots = rows(dir.path());
    let mut count = 0;
    for line in lines {
        let fields: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        for (j, n) in (9..=11).enumerate() {
            let best = roots
                .iter()
                .filter(|r| r.speed_hz == fields[0] && r.hot_spots == n)
                .map(|r| r.growth_per_s)
                .fold(f64::NEG_INFINITY, f64::max);
            assert_eq!(fields[j + 1], best, "{line}");
        }
        count += 1;
    }
    assert_eq!(count, def.speeds().len());
}

/// A merge beside the execution takes its units in any order: offered in
/// reverse on one thread, so that the one furthest ahead is dropped from
/// the pending units (at most 4 per thread) and loaded from its
/// checkpoint at the end, it writes the files the merge from checkpoints
/// writes, byte for byte.
#[test]
fn a_merge_beside_the_execution_writes_what_the_merge_from_checkpoints_writes() {
    use judder_sweep::merge::{LoadedUnit, MergeBeside, PENDING_PER_THREAD, RunContext, merge_map};
    let def = sweep(
        r#"{"name": "beside", "speed_hz": {"from": 40.0, "to": 43.2, "step": 0.01}, "hot_spots": {"from": 9, "to": 10}}"#,
    );
    let plan = Plan::single(def);
    assert_eq!(plan.unit_count(), PENDING_PER_THREAD + 2, "one unit more than can wait, and the first");
    let checkpoints = tempfile::tempdir().unwrap();
    let store = Store::in_dir(checkpoints.path());
    store.prepare(false, false).unwrap();
    let units: Vec<(UnitId, judder_results::UnitResult)> =
        plan.all_units().map(|unit| (unit, compute_unit(&plan.maps()[0], unit).unwrap())).collect();
    for (unit, result) in &units {
        let (rows, count) = unit_rows(&plan, *unit, result);
        store.save(&plan, *unit, result, &rows, count).unwrap();
    }
    let run = RunContext {
        started: std::time::Instant::now(),
        grid_s: 0.0,
        threads: 1,
        resumed_units: 0,
        shards: None,
        roots: judder_sweep::RootsFormat::Csv,
    };
    let from_checkpoints = tempfile::tempdir().unwrap();
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    pool.install(|| merge_map(&plan, 0, &store, from_checkpoints.path(), run.clone())).unwrap();
    let beside = tempfile::tempdir().unwrap();
    pool.install(|| {
        let merge = MergeBeside::new(&plan, 0, beside.path(), run.roots);
        for (unit, result) in units.into_iter().rev() {
            let (rows, count) = unit_rows(&plan, unit, &result);
            merge.offer(LoadedUnit::computed(&plan, unit, result, rows, count, false)).unwrap();
            assert_eq!(
                std::fs::read_dir(beside.path()).unwrap().count(),
                if unit.index == 0 { 2 } else { 0 },
                "the temporary roots.csv and growth_map.csv appear with the first unit merged"
            );
        }
        merge.finish(&store, run.clone(), &[]).unwrap();
    });
    for name in ["roots.csv", "growth_map.csv", "bands.json", "peaks.csv", "critical_speeds.csv"] {
        assert!(read(from_checkpoints.path(), name) == read(beside.path(), name), "{name}");
    }
    assert_eq!(stable_summary(from_checkpoints.path()), stable_summary(beside.path()));
}
