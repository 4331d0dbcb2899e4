//! Sharded runs (issue 14): 1, 3 and 4 shards merged give the unsharded
//! run's files byte for byte, for a sweep and for a study; a half-computed
//! shard resumed still merges identically; the merge refuses a missing, a
//! half-written and a foreign shard; the Slurm array variables select the
//! same shards as `--shard`.

mod common;

use std::path::Path;

use common::options;
use judder_sweep::store::Store;
use judder_sweep::{
    Overrides, RootsFormat, Run, RunSource, Shard, SweepError, merge_shards, run_shard, run_study, run_sweep,
};

const SWEEP: &str = r#"{"name": "shards", "speed_hz": {"from": 39.0, "to": 44.0, "step": 0.05},
    "hot_spots": {"from": 9, "to": 11}}"#;

/// Thermal rates over four units (201 speeds): a unit's interval of the
/// rates ends at the next unit's first speed, so shards that run different
/// units alone must still give every speed the same rates.
const THERMAL: &str = r#"{"name": "shards-thermal", "speed_hz": {"from": 39.0, "to": 49.0, "step": 0.05},
    "hot_spots": {"from": 10, "to": 10}, "rates": {"mode": "thermal", "braking_time_s": 3, "refine": 2}}"#;

/// 2 × 2: contact stiffness × contact damping.
const STUDY: &str = r#"{"name": "shards-study", "speed_hz": {"from": 39.0, "to": 44.0, "step": 0.05},
    "hot_spots": {"from": 9, "to": 11},
    "vary": [{"param": "mechanical.ki", "values": [5e6, 8e6]},
             {"param": ["mechanical.ci", "mechanical.co"], "values": [30, 60]}]}"#;

fn source(text: &str) -> RunSource {
    RunSource::parse(text, "test", Path::new("."), &Overrides::default()).unwrap()
}

/// The unsharded run of `text` into `dir`.
fn unsharded(text: &str, dir: &Path) {
    match source(text).resolve().unwrap() {
        Run::Sweep(def) => drop(run_sweep(&def, &options(dir, 2), &|_| {}).unwrap()),
        Run::Study(study) => drop(run_study(&study, &options(dir, 2), &|_| {}).unwrap()),
    }
}

/// Every shard of `count` of `text` into `dir`.
fn shards(text: &str, dir: &Path, count: usize) {
    let source = source(text);
    for index in 0..count {
        run_shard(&source, Shard::new(index, count).unwrap(), &options(dir, 1), &|_| {}).unwrap();
    }
}

/// Every file under `dir` (relative names, sorted), but the lock, the
/// shards and the checkpoints.
fn files(dir: &Path) -> Vec<String> {
    fn walk(root: &Path, dir: &Path, out: &mut Vec<String>) {
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            let name = path.strip_prefix(root).unwrap().to_str().unwrap().to_owned();
            if name == ".lock" || name.ends_with("/.lock") || name == "shards" || name == ".partial" {
                continue;
            }
            if path.is_dir() {
                walk(root, &path, out);
            } else {
                out.push(name);
            }
        }
    }
    let mut out = Vec::new();
    walk(dir, dir, &mut out);
    out.sort();
    out
}

/// A JSON file without its `run` object, and a manifest without the
/// summary.json entries (whose hash covers `run`).
fn without_run(path: &Path) -> serde_json::Value {
    let mut doc: serde_json::Value = serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap();
    if path.ends_with("summary.json") {
        doc.as_object_mut().unwrap().remove("run").expect("a run object");
    }
    if path.ends_with("manifest.json") {
        for run in doc["runs"].as_object_mut().unwrap().values_mut() {
            run["files"].as_array_mut().unwrap().retain(|f| f["name"] != "summary.json");
        }
    }
    doc
}

/// The merged directory has exactly the unsharded run's files, byte for
/// byte, but for summary.json's `run` (and the manifest's hash of it);
/// returns the merged summaries' `run.shards`.
fn assert_same(reference: &Path, merged: &Path) -> Vec<serde_json::Value> {
    let names = files(reference);
    assert_eq!(names, files(merged), "the same files");
    assert!(names.iter().any(|n| n.ends_with("roots.csv")));
    let mut shards = Vec::new();
    for name in &names {
        let (a, b) = (reference.join(name), merged.join(name));
        if name.ends_with("summary.json") || name.ends_with("manifest.json") {
            assert_eq!(without_run(&a), without_run(&b), "{name} without run");
            if name.ends_with("summary.json") {
                let doc: serde_json::Value = serde_json::from_slice(&std::fs::read(&b).unwrap()).unwrap();
                shards.push(doc["run"]["shards"].clone());
            }
        } else {
            assert!(std::fs::read(&a).unwrap() == std::fs::read(&b).unwrap(), "{name} differs");
        }
    }
    shards
}

#[test]
fn one_three_and_four_shards_merge_to_the_unsharded_sweep() {
    let reference = tempfile::tempdir().unwrap();
    unsharded(SWEEP, reference.path());
    for count in [1, 3, 4] {
        let dir = tempfile::tempdir().unwrap();
        shards(SWEEP, dir.path(), count);
        // A shard writes only its checkpoints and its record.
        assert_eq!(files(dir.path()), Vec::<String>::new());
        let report = merge_shards(dir.path(), 2, RootsFormat::Csv).unwrap();
        assert_eq!(report.shards.len(), count);
        let recorded = assert_same(reference.path(), dir.path());
        assert_eq!(recorded[0].as_array().unwrap().len(), count, "summary.json records the {count} shards");
    }
}

#[test]
fn shards_of_a_thermal_rates_sweep_merge_to_the_unsharded_sweep() {
    let reference = tempfile::tempdir().unwrap();
    unsharded(THERMAL, reference.path());
    assert!(files(reference.path()).contains(&"rates.csv".to_owned()));
    let dir = tempfile::tempdir().unwrap();
    shards(THERMAL, dir.path(), 3);
    merge_shards(dir.path(), 1, RootsFormat::Csv).unwrap();
    assert_same(reference.path(), dir.path());
}

#[test]
fn one_three_and_four_shards_merge_to_the_unsharded_study() {
    let reference = tempfile::tempdir().unwrap();
    unsharded(STUDY, reference.path());
    for count in [1, 3, 4] {
        let dir = tempfile::tempdir().unwrap();
        shards(STUDY, dir.path(), count);
        merge_shards(dir.path(), 2, RootsFormat::Csv).unwrap();
        let recorded = assert_same(reference.path(), dir.path());
        assert_eq!(recorded.len(), 4, "one summary per set");
    }
}

#[test]
fn units_are_dealt_round_robin_and_balanced() {
    let plan = source(STUDY).resolve().unwrap().plan();
    assert_eq!(plan.unit_count(), 8); // 4 sets × 101 speeds in units of 64
    let mut seen = Vec::new();
    for index in 0..3 {
        let shard = Shard::new(index, 3).unwrap();
        let units: Vec<usize> =
            plan.shard_units(shard).map(|u| plan.maps()[u.map].first_unit() + u.index).collect();
        assert!(units.iter().all(|g| g % 3 == index));
        seen.extend(units);
    }
    seen.sort_unstable();
    assert_eq!(seen, (0..8).collect::<Vec<_>>());
}

#[test]
fn a_shard_interrupted_and_resumed_merges_identically() {
    // Four units: shard 1 of 2 runs units 1 and 3.
    const SWEEP: &str = r#"{"name": "shards", "speed_hz": {"from": 39.0, "to": 49.0, "step": 0.05},
        "hot_spots": {"from": 9, "to": 10}}"#;
    let reference = tempfile::tempdir().unwrap();
    unsharded(SWEEP, reference.path());
    let dir = tempfile::tempdir().unwrap();
    shards(SWEEP, dir.path(), 2);
    // Shard 1 "killed": a checkpoint gone and its record not complete.
    let shard = Store::shard_dir(dir.path(), 1);
    let store = Store::in_dir(&shard);
    std::fs::remove_file(store.checkpoint_path(3)).unwrap();
    let record = shard.join("shard.json");
    let text = std::fs::read_to_string(&record).unwrap().replace("\"complete\": true", "\"complete\": false");
    std::fs::write(&record, text).unwrap();
    let error = merge_shards(dir.path(), 1, RootsFormat::Csv).unwrap_err();
    assert!(matches!(error, SweepError::Shard { index: 1, .. }), "{error}");
    // Without --resume its checkpoints are not thrown away.
    let one = Shard::new(1, 2).unwrap();
    assert!(matches!(
        run_shard(&source(SWEEP), one, &options(dir.path(), 1), &|_| {}),
        Err(SweepError::Interrupted { .. })
    ));
    let mut resume = options(dir.path(), 1);
    resume.resume = true;
    let doc = run_shard(&source(SWEEP), one, &resume, &|_| {}).unwrap();
    assert!(doc.complete);
    assert_eq!(doc.run.unwrap().resumed_units, doc.units - 1);
    merge_shards(dir.path(), 1, RootsFormat::Csv).unwrap();
    assert_same(reference.path(), dir.path());
}

#[test]
fn merge_refuses_missing_half_written_and_foreign_shards() {
    let dir = tempfile::tempdir().unwrap();
    let problem = |dir: &Path| match merge_shards(dir, 1, RootsFormat::Csv) {
        Err(SweepError::Shard { index, problem, .. }) => (index, problem),
        other => panic!("expected a refused shard, got {other:?}"),
    };
    assert!(matches!(merge_shards(dir.path(), 1, RootsFormat::Csv), Err(SweepError::NoShards { .. })));
    let source = source(SWEEP);
    let three = |index| Shard::new(index, 3).unwrap();
    run_shard(&source, three(0), &options(dir.path(), 1), &|_| {}).unwrap();
    run_shard(&source, three(2), &options(dir.path(), 1), &|_| {}).unwrap();
    // Missing.
    let (index, message) = problem(dir.path());
    assert_eq!(index, 1);
    assert!(message.contains("is missing"), "{message}");
    assert!(!dir.path().join("roots.csv").exists() && !dir.path().join("manifest.json").exists());
    // Half-written: a complete record, a checkpoint lost.
    run_shard(&source, three(1), &options(dir.path(), 1), &|_| {}).unwrap();
    let lost = Store::in_dir(&Store::shard_dir(dir.path(), 1)).checkpoint_path(1);
    let saved = std::fs::read(&lost).unwrap();
    std::fs::write(&lost, &saved[..saved.len() / 2]).unwrap();
    let (index, message) = problem(dir.path());
    assert_eq!(index, 1);
    assert!(message.contains("unit 1") && message.contains("half-written"), "{message}");
    assert!(!dir.path().join("roots.csv").exists() && !dir.path().join("manifest.json").exists());
    std::fs::write(&lost, &saved).unwrap();
    // Foreign: shard 2 of another sweep (another grid).
    let other = self::source(&SWEEP.replace("\"to\": 11", "\"to\": 12"));
    let mut restart = options(dir.path(), 1);
    restart.restart = true;
    run_shard(&other, three(2), &restart, &|_| {}).unwrap();
    let (index, message) = problem(dir.path());
    assert_eq!(index, 2);
    assert!(message.contains("another sweep"), "{message}");
    // Of another shard count.
    run_shard(&source, Shard::new(2, 4).unwrap(), &restart, &|_| {}).unwrap();
    let (index, message) = problem(dir.path());
    assert_eq!(index, 2);
    assert!(message.contains("another run"), "{message}");
    run_shard(&source, three(2), &restart, &|_| {}).unwrap();
    merge_shards(dir.path(), 1, RootsFormat::Csv).unwrap();
    assert!(dir.path().join("roots.csv").exists());
}

#[test]
fn slurm_array_variables_select_the_shard() {
    let env = |vars: &'static [(&'static str, &'static str)]| {
        move |name: &str| vars.iter().find(|(k, _)| *k == name).map(|(_, v)| (*v).to_owned())
    };
    assert_eq!(Shard::from_slurm(env(&[])), Ok(None));
    // --array=0-3
    let plain = env(&[
        ("SLURM_ARRAY_TASK_ID", "2"),
        ("SLURM_ARRAY_TASK_MIN", "0"),
        ("SLURM_ARRAY_TASK_MAX", "3"),
        ("SLURM_ARRAY_TASK_COUNT", "4"),
    ]);
    assert_eq!(Shard::from_slurm(plain), Ok(Some(Shard::parse("2/4").unwrap())));
    // --array=1-7:2: tasks 1, 3, 5, 7 are shards 0..3.
    for (id, index) in [("1", 0), ("3", 1), ("5", 2), ("7", 3)] {
        let vars = move |name: &str| {
            match name {
                "SLURM_ARRAY_TASK_ID" => Some(id),
                "SLURM_ARRAY_TASK_MIN" => Some("1"),
                "SLURM_ARRAY_TASK_MAX" => Some("7"),
                "SLURM_ARRAY_TASK_STEP" => Some("2"),
                "SLURM_ARRAY_TASK_COUNT" => Some("4"),
                _ => None,
            }
            .map(str::to_owned)
        };
        assert_eq!(Shard::from_slurm(vars), Ok(Some(Shard::new(index, 4).unwrap())), "task {id}");
    }
    // Inconsistent: off the step, beyond the count, MIN missing, MAX wrong.
    for vars in [
        env(&[
            ("SLURM_ARRAY_TASK_ID", "4"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
            ("SLURM_ARRAY_TASK_STEP", "2"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
        ]),
        env(&[("SLURM_ARRAY_TASK_ID", "9"), ("SLURM_ARRAY_TASK_MIN", "1"), ("SLURM_ARRAY_TASK_COUNT", "4")]),
        env(&[("SLURM_ARRAY_TASK_ID", "1"), ("SLURM_ARRAY_TASK_COUNT", "4")]),
        env(&[
            ("SLURM_ARRAY_TASK_ID", "1"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
            ("SLURM_ARRAY_TASK_MAX", "9"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
        ]),
        env(&[("SLURM_ARRAY_TASK_ID", "x"), ("SLURM_ARRAY_TASK_MIN", "0"), ("SLURM_ARRAY_TASK_COUNT", "4")]),
        env(&[("SLURM_ARRAY_TASK_ID", "0"), ("SLURM_ARRAY_TASK_MIN", "0"), ("SLURM_ARRAY_TASK_COUNT", "0")]),
    ] {
        assert!(Shard::from_slurm(vars).is_err());
    }
    for bad in ["4/4", "0/0", "1", "a/2", "-1/2"] {
        assert!(Shard::parse(bad).is_err(), "{bad}");
    }
}

#[test]
fn a_recorded_source_resolves_to_the_same_run() {
    for text in [SWEEP, STUDY] {
        let read = source(text);
        let definition = serde_json::to_value(read.file()).unwrap();
        let again =
            RunSource::from_parts(&definition, read.params().clone(), read.file_sha256(), "record").unwrap();
        assert_eq!(again.resolve().unwrap(), read.resolve().unwrap());
    }
}
