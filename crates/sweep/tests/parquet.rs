//! roots.parquet (issue 16): the same rows as roots.csv, bit for bit, one row
//! group per unit, recorded in the manifest; the other files do not change
//! with the format; a cancelled run keeps its checkpoints and resumes.

mod common;

use judder_results::{
    ROOTS_CSV, ROOTS_PARQUET, RootRow, RootsFormat, SWEEP_RUN, read_roots_parquet, verify_run,
};
use judder_sweep::{Cancel, RunOptions, SweepError, run_sweep};

const SWEEP: &str = r#"{"name": "parquet", "speed_hz": {"from": 40.0, "to": 44.0, "step": 0.05},
    "hot_spots": {"from": 8, "to": 12}}"#;

fn run(dir: &std::path::Path, roots: RootsFormat) {
    let options = RunOptions { roots, ..common::options(dir, 2) };
    run_sweep(&common::sweep(SWEEP), &options, &|_| {}).unwrap();
}

#[test]
fn parquet_rows_equal_the_csv_rows_bit_for_bit() {
    let both = tempfile::tempdir().unwrap();
    run(both.path(), RootsFormat::Both);
    let csv = common::rows(both.path());
    let mut parquet: Vec<RootRow> = Vec::new();
    read_roots_parquet(&both.path().join(ROOTS_PARQUET), |row| {
        parquet.push(row);
        Ok(())
    })
    .unwrap();
    assert_eq!(csv.len(), parquet.len());
    assert!(csv.len() > 100);
    for (a, b) in csv.iter().zip(&parquet) {
        let bits =
            |r: &RootRow| [r.speed_hz, r.sigma, r.im, r.growth_per_s, r.frequency_hz].map(f64::to_bits);
        assert_eq!(bits(a), bits(b));
        assert_eq!((a.hot_spots, a.branch, a.certified), (b.hot_spots, b.branch, b.certified));
    }
    verify_run(both.path(), SWEEP_RUN, &[ROOTS_CSV, ROOTS_PARQUET]).unwrap();

    // Parquet only: no roots.csv, the same roots.parquet and bands.json bytes.
    let only = tempfile::tempdir().unwrap();
    run(only.path(), RootsFormat::Parquet);
    assert!(!only.path().join(ROOTS_CSV).exists());
    for name in [ROOTS_PARQUET, "bands.json", "growth_map.csv"] {
        assert_eq!(
            std::fs::read(only.path().join(name)).unwrap(),
            std::fs::read(both.path().join(name)).unwrap(),
            "{name}"
        );
    }
    verify_run(only.path(), SWEEP_RUN, &[ROOTS_PARQUET]).unwrap();
    let mut rows = 0;
    judder_results::read_roots(only.path(), |_| {
        rows += 1;
        Ok(())
    })
    .unwrap();
    assert_eq!(rows, csv.len());
}

#[test]
fn a_changed_parquet_file_fails_verification() {
    let dir = tempfile::tempdir().unwrap();
    run(dir.path(), RootsFormat::Parquet);
    let path = dir.path().join(ROOTS_PARQUET);
    let mut bytes = std::fs::read(&path).unwrap();
    let middle = bytes.len() / 2;
    bytes[middle] ^= 1;
    std::fs::write(&path, bytes).unwrap();
    let err = verify_run(dir.path(), SWEEP_RUN, &[ROOTS_PARQUET]).unwrap_err().to_string();
    assert!(err.contains("SHA-256"), "{err}");
}

#[test]
fn a_cancelled_run_keeps_its_checkpoints_and_resumes_to_the_same_bytes() {
    let reference = tempfile::tempdir().unwrap();
    run(reference.path(), RootsFormat::Csv);
    let dir = tempfile::tempdir().unwrap();
    let cancel = Cancel::new();
    let options = RunOptions { cancel: cancel.clone(), threads: 1, ..common::options(dir.path(), 1) };
    // Cancelled once the first unit is done.
    let err = run_sweep(&common::sweep(SWEEP), &options, &|_| cancel.cancel()).unwrap_err();
    match &err {
        SweepError::Cancelled { done, units, .. } => assert!(*done >= 1 && done < units, "{err}"),
        other => panic!("expected Cancelled, got {other}"),
    }
    assert!(!dir.path().join(ROOTS_CSV).exists());
    let options = RunOptions { resume: true, ..common::options(dir.path(), 2) };
    let report = run_sweep(&common::sweep(SWEEP), &options, &|_| {}).unwrap();
    assert!(report.summary.run.resumed_units >= 1);
    for name in [ROOTS_CSV, "bands.json"] {
        assert_eq!(
            std::fs::read(dir.path().join(name)).unwrap(),
            std::fs::read(reference.path().join(name)).unwrap(),
            "{name}"
        );
    }
}
