//! Regression tests named after the issue that found them.

mod common;

use common::{run_checked, sweep};
use judder_model::Branch;
use judder_results::RIGHTMOST;

/// Issue "a stability verdict that never depends on a label", reproducer 1:
/// with contacts and structure 1000× stiffer the anti-phase root (σ ≈
/// +0.089, 23 1/s) was filed as mechanical and its band read "stable".
#[test]
fn issue_10_stiff_contacts_verdict() {
    let def = sweep(
        r#"{"name":"stiff","params":{"mechanical":{"k1":1.9e9,"k2":3.6e10,"k3":1.81e11,"ki":6.62e9,"ko":6.62e9}},
            "speed_hz":{"from":40,"to":42,"step":0.05},"hot_spots":{"from":9,"to":11}}"#,
    );
    let dir = tempfile::tempdir().unwrap();
    let bands = run_checked(&def, dir.path(), 2);
    for n in 9..=11 {
        for series in ["anti-phase", "in-phase", RIGHTMOST] {
            let band = bands.bands.iter().find(|b| b.hot_spots == n && b.branch == series).unwrap();
            // Unstable over the whole grid.
            assert_eq!(band.unstable.len(), 1, "N = {n} {series}: {band:?}");
            assert_eq!((band.unstable[0].from_hz, band.unstable[0].to_hz), (None, None), "N = {n} {series}");
        }
        let anti = bands.bands.iter().find(|b| b.hot_spots == n && b.branch == "anti-phase").unwrap();
        assert!(anti.peak.unwrap().growth_per_s > 20.0, "{anti:?}");
    }
    let rows = common::rows(dir.path());
    assert!(rows.iter().all(|r| r.branch != Branch::Unlabelled && r.branch != Branch::Mechanical));
}

/// Reproducer 2: thermal coupling v × 100 over 20–60 Hz × N 5..15 used to
/// report "missing" thermal roots, unstable "mechanical" cells and bands
/// such as N = 8 anti-phase "stable" with a peak growth of 75 1/s.
#[test]
fn issue_10_strong_thermal_coupling_verdict() {
    let def = sweep(
        r#"{"name":"v100","params":{"mechanical":{"v":9.34e-8}},
            "speed_hz":{"from":20,"to":60,"step":0.5},"hot_spots":{"from":5,"to":15}}"#,
    );
    let dir = tempfile::tempdir().unwrap();
    let bands = run_checked(&def, dir.path(), 2);
    let summary = judder_results::Summary::read(dir.path()).unwrap();
    assert_eq!(summary.counts.work.uncertified_cells, 0);
    assert_eq!(summary.counts.work.unlabelled_roots, 0);
    // The in-phase root grows everywhere at this coupling: every strip is
    // unstable over the whole grid.
    for band in bands.bands.iter().filter(|b| b.branch == RIGHTMOST) {
        assert_eq!(band.unstable.len(), 1, "{band:?}");
        assert!(band.peak.unwrap().growth_per_s > 5.0, "{band:?}");
    }
    // At 30 Hz, N = 10 the root with u_i ∠19°, u_o ∠−160° is anti-phase.
    let rows = common::rows(dir.path());
    let anti = rows.iter().find(|r| r.speed_hz == 30.0 && r.hot_spots == 10 && r.branch == Branch::AntiPhase);
    assert!(anti.is_some_and(|r| (r.sigma + 0.0926).abs() < 1e-3), "{anti:?}");
}

/// Issue 10, reproducer 3: checkpoints were trusted. An edited σ digit, a
/// `certified` flag, an index, a hot-spot number, duplicated or missing
/// cells (even with the checksum recomputed to match), or an edited rows
/// block: resuming recomputes (or reformats) the unit and writes exactly
/// the files of a clean run, never panicking.
#[test]
fn issue_10_tampered_checkpoints_are_recomputed() {
    use judder_results::Checkpoint;
    use judder_sweep::compute::compute_unit;
    use judder_sweep::store::unit_rows;
    use judder_sweep::{Plan, Store, UnitId, run_sweep};

    let text = r#"{"name": "tamper", "speed_hz": {"from": 40.0, "to": 41.5, "step": 0.01}, "hot_spots": {"from": 9, "to": 10}}"#;
    let def = sweep(text);
    let clean = tempfile::tempdir().unwrap();
    run_checked(&def, clean.path(), 2);
    let read = |dir: &std::path::Path, name: &str| std::fs::read(dir.join(name)).unwrap();

    let plan = Plan::single(def.clone());
    let unit = UnitId { map: 0, index: 0 };
    let result = compute_unit(&plan.maps()[0], unit).unwrap();
    let (rows, count) = unit_rows(&plan, unit, &result);
    type Edit = fn(&mut Checkpoint);
    let edits: [(&str, Edit, bool); 7] = [
        ("a σ digit", |c| c.unit.cells[0].roots[0].sigma = 0.0123, false),
        ("the certified flag", |c| c.unit.cells[0].certified = false, false),
        ("the unit index", |c| c.unit.index = 1, true),
        ("a hot-spot number", |c| c.unit.cells[0].hot_spots = 12, true),
        (
            "duplicated cells",
            |c| {
                let cell = c.unit.cells[0].clone();
                c.unit.cells.push(cell);
            },
            true,
        ),
        ("a shortened cells array", |c| drop(c.unit.cells.pop()), true),
        ("unsorted roots", |c| c.unit.cells[0].roots.reverse(), true),
    ];
    for (what, edit, fix_checksum) in edits {
        for fix in [false, fix_checksum] {
            let out = tempfile::tempdir().unwrap();
            let store = Store::in_dir(out.path());
            store.save(&plan, unit, &result, &rows, count).unwrap();
            let path = store.checkpoint_path(0);
            let mut checkpoint = Checkpoint::from_bytes(&std::fs::read(&path).unwrap()).unwrap();
            edit(&mut checkpoint);
            if fix {
                checkpoint.checksum = Checkpoint::checksum_of(&checkpoint.unit);
            }
            std::fs::write(&path, checkpoint.to_bytes()).unwrap();
            let mut options = common::options(out.path(), 2);
            options.resume = true;
            let report = run_sweep(&def, &options, &|_| {}).unwrap();
            assert_eq!(report.summary.run.resumed_units, 0, "{what} (checksum fixed: {fix}) was trusted");
            for name in ["roots.csv", "bands.json"] {
                assert_eq!(read(clean.path(), name), read(out.path(), name), "{what}: {name}");
            }
        }
    }

    // An intact checkpoint is taken, its rows formatted again.
    let out = tempfile::tempdir().unwrap();
    let store = Store::in_dir(out.path());
    store.save(&plan, unit, &result, &rows, count).unwrap();
    let mut options = common::options(out.path(), 2);
    options.resume = true;
    let report = run_sweep(&def, &options, &|_| {}).unwrap();
    assert_eq!(report.summary.run.resumed_units, 1);
    assert_eq!(read(clean.path(), "roots.csv"), read(out.path(), "roots.csv"));
}

/// Issue 10, reproducer 2 of the files: a directory killed between writing
/// a new roots.csv and its bands.json, or changed afterwards, is refused by
/// the manifest check; a second writer into a locked directory is refused.
#[test]
fn issue_10_results_are_verified_and_directories_locked() {
    use judder_results::{SWEEP_RUN, begin_run, verify_run};

    let def = sweep(
        r#"{"name": "lock", "speed_hz": {"values": [40.0, 41.39]}, "hot_spots": {"from": 10, "to": 10}}"#,
    );
    let dir = tempfile::tempdir().unwrap();
    run_checked(&def, dir.path(), 1);
    let files = ["roots.csv", "bands.json", "summary.json"];
    verify_run(dir.path(), SWEEP_RUN, &files).unwrap();
    // A new generation begun and killed: the old files no longer verify.
    begin_run(dir.path(), SWEEP_RUN).unwrap();
    assert!(verify_run(dir.path(), SWEEP_RUN, &files).is_err());
    run_checked(&def, dir.path(), 1);
    // Cut short afterwards.
    let roots = dir.path().join("roots.csv");
    let text = std::fs::read_to_string(&roots).unwrap();
    std::fs::write(&roots, &text[..text.len() / 2]).unwrap();
    let err = verify_run(dir.path(), SWEEP_RUN, &files).unwrap_err().to_string();
    assert!(err.contains("roots.csv") && err.contains("cut short"), "{err}");
    // The lock.
    let _holder = judder_io::DirLock::acquire(dir.path(), "a test holding the directory").unwrap();
    let err =
        judder_sweep::run_sweep(&def, &common::options(dir.path(), 1), &|_| {}).unwrap_err().to_string();
    assert!(err.contains("a test holding the directory"), "{err}");
}

/// Fuzzing (`scripts/fuzz.sh checkpoint`, finding 1): a checkpoint whose
/// row count, rows-block checksum or work counts were edited, with its
/// checksum recomputed (it covers the unit only), was loaded; merge then
/// added the counts up unchecked (a u64 overflow, a panic in debug builds,
/// and counts in summary.json that disagree with roots.csv) and copied a
/// rows file whose SHA-256 the checkpoint named (the store keeps no rows
/// files since). Such a checkpoint is now recomputed.
#[test]
fn fuzz_checkpoint_rows_and_work_counts_are_checked() {
    use judder_results::Checkpoint;
    use judder_sweep::compute::compute_unit;
    use judder_sweep::store::unit_rows;
    use judder_sweep::{Plan, Store, UnitId};

    let def =
        sweep(r#"{"name": "fuzz", "speed_hz": {"values": [40, 41.39]}, "hot_spots": {"from": 9, "to": 10}}"#);
    let plan = Plan::single(def);
    let unit = UnitId { map: 0, index: 0 };
    let result = compute_unit(&plan.maps()[0], unit).unwrap();
    let (rows, count) = unit_rows(&plan, unit, &result);
    let dir = tempfile::tempdir().unwrap();
    let store = Store::in_dir(dir.path());
    store.save(&plan, unit, &result, &rows, count).unwrap();
    assert!(store.load(&plan, unit).is_some(), "an intact checkpoint loads");
    let saved = Checkpoint::from_bytes(&std::fs::read(store.checkpoint_path(0)).unwrap()).unwrap();
    let forged_rows: &[u8] = b"40.0,9,anti-phase,0.5,9.0,1.0,1.0,true\n";
    type Edit = fn(&mut Checkpoint, &[u8]);
    let edits: [(&str, Edit); 5] = [
        ("the row count", |c, _| c.rows = 0),
        ("the row count, to u64::MAX", |c, _| c.rows = u64::MAX),
        ("the cells of the work counts", |c, _| c.unit.stats.cells += 1),
        ("a work count, to u64::MAX", |c, _| c.unit.stats.newton_iterations = u64::MAX),
        ("the rows checksum, of forged rows", |c, forged| {
            c.rows_checksum = Checkpoint::rows_checksum_of(forged)
        }),
    ];
    for (what, edit) in edits {
        let mut checkpoint = saved.clone();
        edit(&mut checkpoint, forged_rows);
        checkpoint.checksum = Checkpoint::checksum_of(&checkpoint.unit);
        assert!(checkpoint.intact());
        std::fs::write(store.checkpoint_path(0), checkpoint.to_bytes()).unwrap();
        assert!(store.load(&plan, unit).is_none(), "{what} was trusted");
    }
}
