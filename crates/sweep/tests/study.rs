//! Parameter studies (issue "Parameter studies"): every set is exactly the
//! sweep of its parameters, study.csv agrees with the sets' bands, the bytes
//! do not depend on threads or interruption, bad axes are refused.

mod common;

use std::path::Path;

use common::{assert_verdicts_consistent, options, sweep};
use judder_results::{BandsFile, STUDY_CSV, StudyDoc, read_study_table, worst_band};
use judder_sweep::{Overrides, Run, Study, parse_run, run_study, run_sweep};

/// 3 × 3: contact stiffness × contact damping, both pads together.
const STUDY: &str = r#"{"name": "ki-ci", "speed_hz": {"from": 39.0, "to": 43.0, "step": 0.05},
    "hot_spots": {"from": 9, "to": 11},
    "vary": [{"param": ["mechanical.ki", "mechanical.ko"], "values": [5e6, 6.62e6, 8e6]},
             {"param": ["mechanical.ci", "mechanical.co"], "from": 20, "to": 100, "steps": 3, "scale": "log"}]}"#;

fn study(text: &str) -> Study {
    match parse_run(text, "test", Path::new("."), &Overrides::default()).unwrap() {
        Run::Study(study) => *study,
        Run::Sweep(_) => panic!("not a study"),
    }
}

fn read(path: &Path) -> Vec<u8> {
    std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn every_set_is_the_sweep_of_its_parameters_and_study_csv_agrees() {
    let study = study(STUDY);
    assert_eq!(study.sets().len(), 9);
    let dir = tempfile::tempdir().unwrap();
    let report = run_study(&study, &options(dir.path(), 2), &|_| {}).unwrap();
    let doc = StudyDoc::read(dir.path()).unwrap();
    assert_eq!(doc, report.study);
    assert_eq!(doc.columns(), ["mechanical.ki", "mechanical.ko", "mechanical.ci", "mechanical.co"]);
    let (columns, rows) = read_study_table(dir.path()).unwrap();
    assert_eq!(columns, doc.columns());
    for set in study.sets() {
        let set_dir = dir.path().join(Study::set_dir(set.index));
        assert_verdicts_consistent(&set_dir);
        // The same parameters written as a plain sweep file with a params
        // object give the same bytes.
        let ki = set.values[0];
        let ci = set.values[1];
        let plain = sweep(&format!(
            r#"{{"name": "plain", "params": {{"mechanical": {{"ki": {ki:?}, "ko": {ki:?}, "ci": {ci:?}, "co": {ci:?}}}}},
                "speed_hz": {{"from": 39.0, "to": 43.0, "step": 0.05}}, "hot_spots": {{"from": 9, "to": 11}}}}"#
        ));
        let alone = tempfile::tempdir().unwrap();
        run_sweep(&plain, &options(alone.path(), 1), &|_| {}).unwrap();
        for name in ["roots.csv", "bands.json"] {
            assert_eq!(
                read(&set_dir.join(name)),
                read(&alone.path().join(name)),
                "set {}: {name}",
                set.index
            );
        }
        // The set's own sweep.json, run alone, gives its summary too (but
        // for the run's timing).
        let own = judder_sweep::load_sweep(&set_dir.join("sweep.json")).unwrap();
        let again = tempfile::tempdir().unwrap();
        let summary = run_sweep(&own, &options(again.path(), 1), &|_| {}).unwrap().summary;
        let mut a = summary.clone();
        let b = judder_results::Summary::read(&set_dir).unwrap();
        a.run = b.run.clone();
        assert_eq!(a, b, "set {}", set.index);
        // study.csv holds exactly this set's bands.
        let bands = BandsFile::read(&set_dir).unwrap();
        let mine: Vec<_> = rows.iter().filter(|r| r.set == set.index).collect();
        assert_eq!(mine.len(), bands.bands.len());
        for (row, band) in mine.iter().zip(&bands.bands) {
            assert_eq!((row.hot_spots, row.branch.as_str()), (band.hot_spots, band.branch.as_str()));
            assert_eq!(row.peak_growth_per_s, band.peak.map(|p| p.growth_per_s));
            assert_eq!(row.first_onset_hz, band.unstable.iter().find_map(|i| i.from_hz));
            assert_eq!(row.unstable_fraction, band.unstable_fraction);
            assert_eq!(row.values, [ki, ki, ci, ci]);
        }
        assert!(worst_band(&bands.bands).is_some());
    }
    // Stiffer contacts move the n = 10 resonance peak to higher speeds.
    let peak = |set: usize| {
        rows.iter()
            .find(|r| r.set == set && r.hot_spots == 10 && r.branch == "anti-phase")
            .and_then(|r| r.peak_speed_hz)
            .unwrap()
    };
    assert!(peak(1) < peak(4) && peak(4) < peak(7), "{} {} {}", peak(1), peak(4), peak(7));
}

#[test]
fn threads_and_interruption_do_not_change_the_bytes() {
    let study = study(STUDY);
    let one = tempfile::tempdir().unwrap();
    let two = tempfile::tempdir().unwrap();
    run_study(&study, &options(one.path(), 1), &|_| {}).unwrap();
    run_study(&study, &options(two.path(), 2), &|_| {}).unwrap();
    // Interrupted: the checkpoints of some units of some sets only, then
    // resumed.
    let resumed = tempfile::tempdir().unwrap();
    let plan = judder_sweep::Plan::of_maps(study.sets().iter().map(|s| s.def.clone()).collect());
    let store = judder_sweep::Store::in_dir(resumed.path());
    for global in [0, 3, 7, plan.unit_count() - 1] {
        let unit = plan.unit(global);
        let result = judder_sweep::compute::compute_unit(&plan.maps()[unit.map], unit).unwrap();
        let (rows, count) = judder_sweep::store::unit_rows(&plan, unit, &result);
        store.save(&plan, unit, &result, &rows, count).unwrap();
    }
    let mut opts = options(resumed.path(), 2);
    opts.resume = true;
    run_study(&study, &opts, &|_| {}).unwrap();
    let mut files = vec![STUDY_CSV.to_owned(), "worst.csv".into(), "study.json".into()];
    for set in study.sets() {
        for name in ["roots.csv", "bands.json", "sweep.json", "params.json"] {
            files.push(format!("{}/{name}", Study::set_dir(set.index)));
        }
    }
    for name in &files {
        let reference = read(&one.path().join(name));
        assert_eq!(reference, read(&two.path().join(name)), "{name}: 1 vs 2 threads");
        assert_eq!(reference, read(&resumed.path().join(name)), "{name}: resumed");
    }
}

#[test]
fn bad_axes_are_refused_naming_the_axis() {
    let with = |vary: &str| {
        format!(
            r#"{{"speed_hz": {{"values": [40]}}, "hot_spots": {{"from": 10, "to": 10}}, "vary": [{vary}]}}"#
        )
    };
    for (vary, needle) in [
        (
            r#"{"param": "mechanical.kii", "values": [1]}"#,
            "vary[0] (mechanical.kii): unknown parameter `mechanical.kii`, did you mean `mechanical.ki`?",
        ),
        (r#"{"param": "mechanical.ki", "values": []}"#, "vary[0] (mechanical.ki): `values` is empty"),
        (
            r#"{"param": "mechanical.ki", "from": 1e6, "to": 2e6, "steps": 1}"#,
            "vary[0] (mechanical.ki): steps must be from 2",
        ),
        (
            r#"{"param": "mechanical.ci", "from": 0, "to": 100, "steps": 3, "scale": "log"}"#,
            "vary[0] (mechanical.ci): a log range needs both ends positive",
        ),
        (r#"{"param": "mechanical.ci", "from": -10, "to": 100, "steps": 3, "scale": "log"}"#, "log range"),
        (
            r#"{"param": "mechanical.ki", "values": [1e6, -1e6]}"#,
            "set 1 (mechanical.ki = -1000000): parameter `mechanical.ki`",
        ),
        (
            r#"{"param": "thermal.mu", "values": [0.3, 0.4]}"#,
            "vary[0] (thermal.mu): `thermal.mu` acts only through",
        ),
        (
            r#"{"param": "mechanical.ki", "values": [1e6]}, {"param": ["mechanical.ko", "mechanical.ki"], "values": [1e6]}"#,
            "`mechanical.ki` is varied by both vary[0] and vary[1]",
        ),
        (r#"{"param": "mechanical.ki", "value": [1e6]}"#, "unknown key `value` in a vary axis"),
        (r#"{"param": "mechanical.ki", "values": [1e6], "from": 1}"#, "give `values`"),
        (r#"{"values": [1e6]}"#, "needs `param`"),
        (r#"[1e6]"#, "an axis"),
    ] {
        let text = with(vary);
        let err =
            parse_run(&text, "study.json", Path::new("."), &Overrides::default()).unwrap_err().to_string();
        assert!(err.contains(needle), "{vary}:\n  {err}");
    }
    // κ made inconsistent by a set: refused naming the set.
    let text = r#"{"speed_hz": {"values": [40]}, "hot_spots": {"from": 10, "to": 10},
        "params": {"thermal": {"kappa": 6.3e-6}}, "rates": {"mode": "thermal"},
        "vary": [{"param": "thermal.lambda", "values": [31.4, 40]}]}"#;
    let err = parse_run(text, "study.json", Path::new("."), &Overrides::default()).unwrap_err().to_string();
    assert!(err.contains("set 1 (thermal.lambda = 40)") && err.contains("kappa"), "{err}");
    // Above the cell limit.
    let big = study(&with(r#"{"param": "mechanical.ki", "from": 1e6, "to": 2e6, "steps": 50}"#));
    let mut opts = options(Path::new("/nonexistent"), 1);
    opts.max_cells = 10;
    let err = judder_sweep::check_study_size(&big, &opts).unwrap_err().to_string();
    assert!(err.contains("50 cells"), "{err}");
}
