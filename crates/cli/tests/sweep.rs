//! End-to-end tests of `judder sweep` and `judder bands`: output files,
//! determinism across threads, resumption after a kill, bad input.

mod common;

use common::{checkpoints, judder, read, write};

use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const SMALL: &str = r#"{"name": "small", "speed_hz": {"from": 39.0, "to": 44.0, "step": 0.05}, "hot_spots": {"from": 9, "to": 11}}"#;

#[test]
fn sweep_writes_results_and_bands_reads_them() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = write(dir.path(), "s.json", SMALL);
    let out = dir.path().join("out");
    let run = judder(&["sweep", &sweep, "--out", out.to_str().unwrap(), "--threads", "2"]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(stdout.contains("certified: 303 of 303 cells"), "{stdout}");
    let csv = read(&out, "roots.csv");
    assert!(csv.starts_with("speed_hz,hot_spots,branch,sigma,im,growth_per_s,frequency_hz,certified\n"));
    // One in-phase and one anti-phase root per cell, and the damped
    // mechanical roots inside the σ region.
    let thermal = csv.lines().filter(|l| l.contains(",anti-phase,") || l.contains(",in-phase,")).count();
    assert_eq!(thermal, 2 * 303);
    let summary_rows = csv.lines().count() - 1;
    let summary: serde_json::Value = serde_json::from_str(&read(&out, "summary.json")).unwrap();
    assert_eq!(summary["schema_version"], 1);
    assert_eq!(summary["counts"]["cells"], 303);
    assert_eq!(summary["counts"]["roots"], summary_rows);
    assert_eq!(summary["run"]["threads"], 2);
    assert_eq!(summary["params"]["mechanical"]["m1"], 2.2);

    let bands = judder(&["bands", out.to_str().unwrap()]);
    assert!(bands.status.success());
    let text = String::from_utf8_lossy(&bands.stdout);
    // Most dangerous first: the N = 10 band peaks at 41.39 Hz (its verdict,
    // the rightmost root, and its anti-phase root, the same root there).
    let first_rows: Vec<&str> = text.lines().skip(2).take(2).collect();
    assert!(first_rows.iter().all(|r| r.starts_with("10  ")), "{text}");
    assert!(first_rows.iter().any(|r| r.starts_with("10  anti-phase")), "{text}");
    let json = judder(&["bands", out.to_str().unwrap(), "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&json.stdout).unwrap();
    assert_eq!(v["bands"].as_array().unwrap().len(), 9);
    let peak = &v["bands"][0]["peak"];
    assert!((peak["speed_hz"].as_f64().unwrap() - 41.39).abs() < 0.01);
}

#[test]
fn same_bytes_for_one_and_two_threads() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = write(dir.path(), "s.json", SMALL);
    for threads in ["1", "2"] {
        let out = dir.path().join(threads);
        let run = judder(&["sweep", &sweep, "--out", out.to_str().unwrap(), "--threads", threads, "--quiet"]);
        assert!(run.status.success());
    }
    for name in ["roots.csv", "bands.json"] {
        assert_eq!(read(&dir.path().join("1"), name), read(&dir.path().join("2"), name), "{name}");
    }
}

#[test]
fn a_killed_sweep_resumes_to_the_same_files() {
    let dir = tempfile::tempdir().unwrap();
    // Enough units (64 speeds each) that the kill lands half-way.
    let sweep = write(
        dir.path(),
        "s.json",
        r#"{"name": "long", "speed_hz": {"from": 20.0, "to": 60.0, "step": 0.01}, "hot_spots": {"from": 1, "to": 12}}"#,
    );
    let reference = dir.path().join("reference");
    let run = judder(&["sweep", &sweep, "--out", reference.to_str().unwrap(), "--quiet"]);
    assert!(run.status.success());

    let out = dir.path().join("killed");
    let mut child = Command::new(env!("CARGO_BIN_EXE_judder"))
        .args(["sweep", &sweep, "--out", out.to_str().unwrap(), "--quiet", "--threads", "1"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let partial = out.join(".partial");
    let started = Instant::now();
    loop {
        let done = checkpoints(&out);
        if done >= 3 || started.elapsed() > Duration::from_secs(60) {
            break;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap();
    let status = child.wait().unwrap();
    assert!(!status.success(), "the sweep finished before it could be killed");
    assert!(!out.join("roots.csv").exists());

    let resumed = judder(&["sweep", &sweep, "--out", out.to_str().unwrap(), "--resume", "--json"]);
    assert!(resumed.status.success(), "{}", String::from_utf8_lossy(&resumed.stderr));
    let summary: serde_json::Value = serde_json::from_slice(&resumed.stdout).unwrap();
    assert!(summary["run"]["resumed_units"].as_u64().unwrap() >= 3, "{summary}");
    for name in ["roots.csv", "bands.json"] {
        assert_eq!(read(&reference, name), read(&out, name), "{name}");
    }
    assert!(!partial.exists());
}

#[test]
fn bad_sweeps_exit_2_with_one_line() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        ("missing.json", None, "cannot read sweep file"),
        ("malformed.json", Some("{\"speed_hz\": "), "malformed.json"),
        (
            "reversed.json",
            Some(r#"{"speed_hz": {"from": 50, "to": 40, "step": 1}, "hot_spots": {"from": 1, "to": 2}}"#),
            "reversed",
        ),
        (
            "step.json",
            Some(r#"{"speed_hz": {"from": 40, "to": 50, "step": 0}, "hot_spots": {"from": 1, "to": 2}}"#),
            "step",
        ),
        (
            "unknown.json",
            Some(r#"{"speed_hz": {"values": [40]}, "hot_spots": {"from": 1, "to": 2}, "speeds": 3}"#),
            "unknown field",
        ),
        (
            "mass.json",
            Some(
                r#"{"params": {"mechanical": {"m2": -1}}, "speed_hz": {"values": [40]}, "hot_spots": {"from": 1, "to": 2}}"#,
            ),
            "m2",
        ),
        (
            "huge.json",
            Some(
                r#"{"speed_hz": {"from": 1, "to": 1000, "step": 0.0001}, "hot_spots": {"from": 1, "to": 300}}"#,
            ),
            "--force",
        ),
    ];
    for (name, text, needle) in cases {
        let path = match text {
            Some(t) => write(dir.path(), name, t),
            None => dir.path().join(name).to_str().unwrap().to_owned(),
        };
        let out = dir.path().join("out");
        let run = judder(&["sweep", &path, "--out", out.to_str().unwrap()]);
        assert_eq!(run.status.code(), Some(2), "{name}");
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert!(stderr.contains(needle), "{name}: {stderr}");
        assert_eq!(stderr.trim_end().lines().count(), 1, "{name}: {stderr}");
    }
    // bands on a directory without results, and with a malformed file.
    let empty = dir.path().join("empty");
    std::fs::create_dir_all(&empty).unwrap();
    let run = judder(&["bands", empty.to_str().unwrap()]);
    assert_eq!(run.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&run.stderr).contains("bands.json"));
    // A bands.json no run recorded is not read.
    write(&empty, "bands.json", "{\"schema_version\": 1, \"bands\": [{]}");
    let run = judder(&["bands", empty.to_str().unwrap()]);
    assert_eq!(run.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&run.stderr).contains("manifest.json"));
}

#[test]
fn checkpoints_are_never_discarded_silently() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = write(dir.path(), "s.json", SMALL);
    let out = dir.path().join("out");
    let partial = out.join(".partial");
    std::fs::create_dir_all(&partial).unwrap();
    std::fs::write(partial.join("unit-000000.ckpt"), "{}").unwrap();
    let run = judder(&["sweep", &sweep, "--out", out.to_str().unwrap(), "--quiet"]);
    assert_eq!(run.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(stderr.contains("--resume") && stderr.contains("--restart"), "{stderr}");
    assert!(partial.join("unit-000000.ckpt").exists());
    let run = judder(&["sweep", &sweep, "--out", out.to_str().unwrap(), "--quiet", "--restart"]);
    assert!(run.status.success());
    assert!(!partial.exists());
}
