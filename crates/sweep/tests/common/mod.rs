//! Helpers shared by the judder-sweep test binaries: running a sweep, and
//! the checks every sweep's files must pass.
#![allow(dead_code)]

use std::collections::BTreeMap;
use std::path::Path;

use judder_results::{BandsFile, RIGHTMOST, RootRow, read_csv};
use judder_sweep::{RunOptions, SweepDefinition, parse_sweep, run_sweep};

/// A sweep definition from JSON text.
pub fn sweep(text: &str) -> SweepDefinition {
    parse_sweep(text, "test", Path::new(".")).unwrap()
}

/// Run options into `dir` with `threads` workers.
pub fn options(dir: &Path, threads: usize) -> RunOptions {
    RunOptions { threads, max_cells: 1_000_000, ..RunOptions::in_dir(dir) }
}

/// Runs `def` into `dir`, checks its verdicts ([`assert_verdicts_consistent`])
/// and returns the bands.
pub fn run_checked(def: &SweepDefinition, dir: &Path, threads: usize) -> BandsFile {
    let report = run_sweep(def, &options(dir, threads), &|_| {}).unwrap();
    assert_verdicts_consistent(dir);
    report.bands
}

/// Every row of roots.csv in `dir`.
pub fn rows(dir: &Path) -> Vec<RootRow> {
    let mut rows = Vec::new();
    read_csv(&dir.join("roots.csv"), |row: RootRow| {
        rows.push(row);
        Ok(())
    })
    .unwrap();
    rows
}

/// Whether `speed` lies in one of the unstable intervals of a band (an
/// open end runs to the grid's edge).
fn covered(intervals: &[judder_results::Interval], speed: f64) -> bool {
    intervals.iter().any(|i| {
        i.from_hz.is_none_or(|from| from <= speed + 1e-9) && i.to_hz.is_none_or(|to| speed <= to + 1e-9)
    })
}

/// Whether `speed` lies strictly inside an unstable interval (1e-9 Hz
/// from its edges).
fn inside(intervals: &[judder_results::Interval], speed: f64) -> bool {
    intervals.iter().any(|i| {
        i.from_hz.is_none_or(|from| from < speed - 1e-9) && i.to_hz.is_none_or(|to| speed < to - 1e-9)
    })
}

/// The verdict of every band never contradicts the roots: wherever the
/// series' root (rightmost: the cell's largest σ, whatever its label) has
/// σ > 0 at a certified grid cell, an unstable interval covers that speed;
/// a band whose peak grows is not "stable"; and wherever any root of a
/// strip is unstable, its rightmost band is.
pub fn assert_verdicts_consistent(dir: &Path) {
    let bands = BandsFile::read(dir).unwrap();
    let mut by_band: BTreeMap<(u32, String), Vec<(f64, f64)>> = BTreeMap::new();
    let mut rightmost: BTreeMap<(u32, u64), (f64, f64)> = BTreeMap::new();
    for row in rows(dir).iter().filter(|r| r.certified) {
        let key = (row.hot_spots, row.speed_hz.to_bits());
        let entry = rightmost.entry(key).or_insert((row.speed_hz, row.sigma));
        entry.1 = entry.1.max(row.sigma);
        if row.branch.is_thermal() {
            let series = by_band.entry((row.hot_spots, row.branch.name().to_owned())).or_default();
            // The labelled series is the rightmost root with the label.
            match series.last_mut() {
                Some(last) if last.0 == row.speed_hz => last.1 = last.1.max(row.sigma),
                _ => series.push((row.speed_hz, row.sigma)),
            }
        }
    }
    for (&(n, _), &(speed, sigma)) in &rightmost {
        by_band.entry((n, RIGHTMOST.to_owned())).or_default().push((speed, sigma));
    }
    for band in &bands.bands {
        let at = format!("{}: N = {} {}", dir.display(), band.hot_spots, band.branch);
        if band.peak.is_some_and(|p| p.growth_per_s > 0.0) {
            assert!(!band.unstable.is_empty(), "{at} reads stable with a growing peak {:?}", band.peak);
        }
        for &(speed, sigma) in by_band.get(&(band.hot_spots, band.branch.clone())).into_iter().flatten() {
            if sigma > 1e-12 {
                assert!(
                    covered(&band.unstable, speed),
                    "{at}: σ = {sigma} > 0 at {speed} Hz outside {:?}",
                    band.unstable
                );
            }
            if sigma < -1e-12 {
                assert!(
                    !inside(&band.unstable, speed),
                    "{at}: σ = {sigma} < 0 at {speed} Hz inside {:?}",
                    band.unstable
                );
            }
        }
    }
    for band in bands.bands.iter().filter(|b| b.branch == RIGHTMOST) {
        for other in bands.bands.iter().filter(|b| b.hot_spots == band.hot_spots && b.branch != RIGHTMOST) {
            for interval in &other.unstable {
                for speed in [interval.from_hz, interval.to_hz].into_iter().flatten() {
                    assert!(
                        covered(&band.unstable, speed),
                        "N = {}: {} unstable at {speed} Hz but the rightmost is not",
                        band.hot_spots,
                        other.branch
                    );
                }
            }
        }
    }
}
