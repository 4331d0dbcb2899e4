//! `judder sweep --shard I/N`, the Slurm job-array variables and `judder
//! merge` (issue 14), end to end through the binary.

mod common;

use std::path::Path;
use std::process::{Command, Output};

use common::{assert_input_error, ok, write};

const SWEEP: &str = r#"{"name": "cli-shards", "speed_hz": {"from": 39.0, "to": 44.0, "step": 0.05},
    "hot_spots": {"from": 9, "to": 11}}"#;

/// `judder` with `args` and the environment variables `vars` (and no other
/// Slurm variable).
fn judder_env(args: &[&str], vars: &[(&str, &str)]) -> Output {
    let mut command = Command::new(env!("CARGO_BIN_EXE_judder"));
    for (name, _) in std::env::vars().filter(|(k, _)| k.starts_with("SLURM_")) {
        command.env_remove(name);
    }
    command.args(args).envs(vars.iter().copied()).output().unwrap()
}

fn bytes(dir: &Path, name: &str) -> Vec<u8> {
    std::fs::read(dir.join(name)).unwrap_or_else(|e| panic!("{}: {e}", dir.join(name).display()))
}

fn record(dir: &Path, index: usize) -> serde_json::Value {
    serde_json::from_slice(&bytes(&dir.join("shards").join(index.to_string()), "shard.json")).unwrap()
}

#[test]
fn sharded_sweep_merges_to_the_unsharded_files() {
    let tmp = tempfile::tempdir().unwrap();
    let file = write(tmp.path(), "sweep.json", SWEEP);
    let reference = tmp.path().join("ref");
    ok(&["sweep", &file, "--out", reference.to_str().unwrap(), "--quiet"]);
    let out = tmp.path().join("out");
    let dir = out.to_str().unwrap();
    for index in 0..3 {
        let shard = format!("{index}/3");
        let printed = ok(&["sweep", &file, "--out", dir, "--shard", &shard, "--threads", "1"]);
        assert!(printed.contains(&format!("shard {shard}")) && printed.contains("judder merge"), "{printed}");
    }
    assert!(!out.join("roots.csv").exists(), "a shard writes no results");
    assert_eq!(record(&out, 2)["complete"], true);
    let summary: serde_json::Value = serde_json::from_str(&ok(&["merge", dir, "--json"])).unwrap();
    assert_eq!(summary["run"]["shards"].as_array().unwrap().len(), 3);
    for name in ["roots.csv", "bands.json", "growth_map.csv", "critical_speeds.csv", "peaks.csv"] {
        assert!(bytes(&reference, name) == bytes(&out, name), "{name} differs");
    }
    // judder bands reads the merged directory (its manifest checks out).
    ok(&["bands", dir]);
}

/// roots.parquet is compared byte for byte: its writer has no timestamp or
/// other run-dependent metadata, and the merge streams the same units in the
/// same order into the same writer (one row group per unit) as the sweep.
#[test]
fn merge_format_parquet_writes_the_sweeps_roots_parquet() {
    let tmp = tempfile::tempdir().unwrap();
    let file = write(tmp.path(), "sweep.json", SWEEP);
    let reference = tmp.path().join("ref");
    ok(&["sweep", &file, "--out", reference.to_str().unwrap(), "--quiet", "--format", "parquet"]);
    let out = tmp.path().join("out");
    let dir = out.to_str().unwrap();
    // The shards are run without --format: the merge's option alone decides.
    for index in 0..2 {
        ok(&["sweep", &file, "--out", dir, "--shard", &format!("{index}/2"), "--quiet"]);
    }
    ok(&["merge", dir, "--format", "parquet", "--quiet"]);
    assert!(!reference.join("roots.csv").exists() && !out.join("roots.csv").exists());
    for name in ["roots.parquet", "bands.json", "growth_map.csv"] {
        assert!(bytes(&reference, name) == bytes(&out, name), "{name} differs");
    }
    ok(&["bands", dir]);
    // --format both: roots.csv as well, the same as a CSV merge's.
    ok(&["merge", dir, "--format", "both", "--quiet"]);
    assert!(bytes(&reference, "roots.parquet") == bytes(&out, "roots.parquet"));
    let csv = tmp.path().join("csv");
    ok(&["sweep", &file, "--out", csv.to_str().unwrap(), "--quiet"]);
    assert!(bytes(&csv, "roots.csv") == bytes(&out, "roots.csv"), "roots.csv differs");
}

#[test]
fn slurm_array_variables_select_the_same_shard_as_the_flag() {
    let tmp = tempfile::tempdir().unwrap();
    let file = write(tmp.path(), "sweep.json", SWEEP);
    let flag = tmp.path().join("flag");
    let array = tmp.path().join("array");
    for index in 0..2 {
        let shard = format!("{index}/2");
        ok(&["sweep", &file, "--out", flag.to_str().unwrap(), "--shard", &shard, "--quiet"]);
    }
    // --array=1-3:2 (tasks 1 and 3), 1 CPU per task.
    for id in ["1", "3"] {
        let out = judder_env(
            &["sweep", &file, "--out", array.to_str().unwrap(), "--quiet"],
            &[
                ("SLURM_ARRAY_TASK_ID", id),
                ("SLURM_ARRAY_TASK_MIN", "1"),
                ("SLURM_ARRAY_TASK_MAX", "3"),
                ("SLURM_ARRAY_TASK_STEP", "2"),
                ("SLURM_ARRAY_TASK_COUNT", "2"),
                ("SLURM_CPUS_PER_TASK", "1"),
            ],
        );
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    }
    for index in 0..2 {
        let (a, b) = (record(&flag, index), record(&array, index));
        assert_eq!((&b["index"], &b["count"]), (&serde_json::json!(index), &serde_json::json!(2)));
        assert_eq!(a["sweep"], b["sweep"]);
        assert_eq!(a["units"], b["units"]);
        assert_eq!(b["run"]["threads"], 1, "--threads from SLURM_CPUS_PER_TASK");
        let shard = format!("shards/{index}/.partial/unit-{index:06}.ckpt");
        assert!(bytes(&flag, &shard) == bytes(&array, &shard), "{shard}");
    }
    ok(&["merge", array.to_str().unwrap(), "--quiet"]);
    ok(&["merge", flag.to_str().unwrap(), "--quiet"]);
    assert!(bytes(&flag, "roots.csv") == bytes(&array, "roots.csv"));
}

#[test]
fn bad_shards_and_slurm_variables_exit_2_in_one_line() {
    let tmp = tempfile::tempdir().unwrap();
    let file = write(tmp.path(), "sweep.json", SWEEP);
    let out = tmp.path().join("out");
    let dir = out.to_str().unwrap();
    for (shard, needle) in [("4/4", "not below"), ("0/0", "at least 1"), ("2", "I/N")] {
        assert_input_error(&["sweep", &file, "--out", dir, "--shard", shard], needle);
    }
    for vars in [
        &[
            ("SLURM_ARRAY_TASK_ID", "2"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
            ("SLURM_ARRAY_TASK_STEP", "2"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
        ][..],
        &[("SLURM_ARRAY_TASK_ID", "1"), ("SLURM_ARRAY_TASK_COUNT", "4")][..],
        &[
            ("SLURM_ARRAY_TASK_ID", "0"),
            ("SLURM_ARRAY_TASK_MIN", "0"),
            ("SLURM_ARRAY_TASK_COUNT", "1"),
            ("SLURM_CPUS_PER_TASK", "many"),
        ][..],
    ] {
        let result = judder_env(&["sweep", &file, "--out", dir, "--quiet"], vars);
        let stderr = String::from_utf8_lossy(&result.stderr);
        assert_eq!(result.status.code(), Some(2), "{vars:?}: {stderr}");
        assert!(stderr.contains("SLURM_"), "{stderr}");
        assert_eq!(stderr.trim_end().lines().count(), 1, "{stderr}");
    }
    // Merge: no shards; then shard 1 of 2 missing; then foreign.
    assert_input_error(&["merge", dir], "no shards");
    ok(&["sweep", &file, "--out", dir, "--shard", "0/2", "--quiet"]);
    assert_input_error(&["merge", dir], "shard 1 is missing");
    let other = write(tmp.path(), "other.json", &SWEEP.replace("\"to\": 11", "\"to\": 10"));
    ok(&["sweep", &other, "--out", dir, "--shard", "1/2", "--quiet"]);
    assert_input_error(&["merge", dir], "shard 1 is of another sweep");
    assert!(!out.join("roots.csv").exists() && !out.join("manifest.json").exists(), "nothing written");
}
