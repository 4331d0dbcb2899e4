//! The paper's Fig. 6 sweep (docs/model.md §8): the n = 10 anti-phase growth peaks
//! at 41.39 Hz with judder at 413.9 Hz, and for every n the anti-phase peak
//! satisfies speed × n ≈ 414 Hz (judder frequency ≈ the 400 Hz mode).

mod common;

use judder_det::Branch;
use judder_results::RIGHTMOST;
use judder_sweep::{RunOptions, paper_sweep, run_sweep};

#[test]
fn fig_6_peaks() {
    let def = paper_sweep();
    let dir = tempfile::tempdir().unwrap();
    let options = RunOptions { max_cells: 1_000_000, ..RunOptions::in_dir(dir.path()) };
    let report = run_sweep(&def, &options, &|_| {}).unwrap();
    let c = report.summary.counts;
    assert_eq!(c.work.cells, 270_030);
    assert_eq!(c.work.uncertified_cells, 0);
    assert_eq!(c.work.missing_thermal_roots, 0);
    assert_eq!(c.work.unlabelled_roots, 0);
    assert_eq!(c.work.unstable_mechanical_cells, 0);
    // Two thermal roots per cell, and the damped mechanical roots that fall
    // in the σ region near the resonances.
    let rows = common::rows(dir.path());
    assert_eq!(rows.iter().filter(|r| r.branch.is_thermal()).count(), 2 * 270_030);
    assert!(rows.iter().all(|r| r.branch.is_thermal() || (r.branch == Branch::Mechanical && r.sigma < 0.0)));
    assert_eq!(c.roots, rows.len() as u64);
    common::assert_verdicts_consistent(dir.path());
    assert_eq!(c.bands.unrefined, 0);
    assert_eq!(c.bands.branch_discontinuities, 0);
    let anti = |n: u32| {
        report
            .bands
            .bands
            .iter()
            .find(|b| b.hot_spots == n && b.branch == Branch::AntiPhase.name())
            .unwrap_or_else(|| panic!("band N = {n}"))
    };
    // The verdict: with α = β = 1 the in-phase root grows slowly almost
    // everywhere, so every strip's rightmost root is unstable over the whole
    // grid; at the resonance the anti-phase root is the rightmost one, so
    // the verdict's peak is the anti-phase peak.
    let peak10 = anti(10).peak.unwrap();
    let rightmost10 = report.bands.bands.iter().find(|b| b.hot_spots == 10 && b.branch == RIGHTMOST).unwrap();
    let verdict_peak = rightmost10.peak.unwrap();
    assert!((verdict_peak.growth_per_s - peak10.growth_per_s).abs() < 1e-9, "{verdict_peak:?} vs {peak10:?}");
    assert!((verdict_peak.speed_hz - peak10.speed_hz).abs() < 1e-9, "{verdict_peak:?} vs {peak10:?}");
    assert!((peak10.speed_hz - 41.39).abs() <= 0.01, "{peak10:?}");
    assert!((peak10.frequency_hz - 413.9).abs() <= 0.5, "{peak10:?}");
    assert!(peak10.growth_per_s > 0.0);
    // Every n whose resonance n·f ≈ 414 Hz falls inside 10–100 Hz. For
    // n = 5..27 it is the global maximum; for n ≥ 28 the growth at the 100 Hz
    // end of the grid (n·f ≥ 2.8 kHz, above every structural mode, where the
    // thermal loop gain approaches 1 + αv·ki) is slightly larger, so the
    // resonance is the largest interior peak.
    for n in 5..=30 {
        let band = anti(n);
        let peak = *band.peaks.iter().max_by(|a, b| a.growth_per_s.total_cmp(&b.growth_per_s)).unwrap();
        if n <= 27 {
            assert_eq!(band.peak, Some(peak), "N = {n}");
        }
        let product = peak.speed_hz * f64::from(n);
        assert!((product - 414.0).abs() < 3.0, "N = {n}: {peak:?}, speed × N = {product}");
        assert!((peak.frequency_hz - product).abs() < 1.0, "N = {n}: {peak:?}");
    }
}
