//! `judder diff OLD NEW`: two sweeps or two studies compared (issue 14,
//! item 5). Small grids: 39–44 Hz in 0.05 Hz steps, n = 9..11.

mod common;

use std::path::{Path, PathBuf};

use common::{assert_input_error, judder, ok, write};

const GRID: &str =
    r#""speed_hz": {"from": 39.0, "to": 44.0, "step": 0.05}, "hot_spots": {"from": 9, "to": 11}"#;

/// Runs `judder sweep` of `file` into `dir/name` with `extra` arguments.
fn sweep(dir: &Path, file: &str, name: &str, extra: &[&str]) -> PathBuf {
    let out = dir.join(name);
    let mut args = vec!["sweep", file, "--quiet", "--out", out.to_str().unwrap()];
    args.extend(extra);
    ok(&args);
    out
}

/// `judder diff` with `args`: its exit code and stdout.
fn diff(args: &[&str]) -> (i32, String) {
    let mut all = vec!["diff"];
    all.extend(args);
    let out = judder(&all);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.is_empty(), "{args:?}: {stderr}");
    (out.status.code().unwrap(), String::from_utf8_lossy(&out.stdout).into_owned())
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn a_sweep_against_itself_and_against_ki_plus_5_percent() {
    let dir = tempfile::tempdir().unwrap();
    let file = write(dir.path(), "s.json", &format!(r#"{{"name": "d", {GRID}}}"#));
    let base = sweep(dir.path(), &file, "base", &[]);
    let again = sweep(dir.path(), &file, "again", &["--threads", "1"]);
    let stiff = sweep(dir.path(), &file, "stiff", &["--set", "mechanical.ki=6.951e6"]);

    // Itself, and the same sweep on another thread count: nothing, exit 0.
    for other in [&base, &again] {
        let (code, text) = diff(&[s(&base), s(other)]);
        assert_eq!(code, 0, "{text}");
        assert!(text.contains("no differences"), "{text}");
        let (code, text) = diff(&[s(&base), s(other), "--json"]);
        assert_eq!(code, 0);
        let v: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!((v["schema_version"].as_u64(), v["changed"].as_bool()), (Some(1), Some(false)));
        assert_eq!(v["sweep"]["intervals"].as_array().unwrap().len(), 0);
    }

    // ki + 5 %: the parameter, moved critical speeds and peaks, exit 1.
    let (code, text) = diff(&[s(&base), s(&stiff)]);
    assert_eq!(code, 1, "{text}");
    assert!(text.contains("the results differ"), "{text}");
    assert!(text.contains("mechanical.ki") && text.contains("6.62e6") && text.contains("6.951e6"), "{text}");
    assert!(text.contains("+5 %"), "{text}");
    assert!(text.contains("critical speed (onset)"), "{text}");
    assert!(text.contains("peak (global) moved"), "{text}");
    let (code, text) = diff(&[s(&base), s(&stiff), "--json"]);
    assert_eq!(code, 1);
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(v["changed"], true);
    let params = v["sweep"]["parameters"].as_array().unwrap();
    assert_eq!(params.len(), 1, "{params:?}");
    assert_eq!(params[0]["key"], "mechanical.ki");
    assert_eq!((params[0]["old"].as_f64(), params[0]["new"].as_f64()), (Some(6.62e6), Some(6.951e6)));
    // Every moved edge and peak carries its old and new values, and the
    // bands.json of each run has them.
    let bands = |d: &Path| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(d.join("bands.json")).unwrap()).unwrap()
    };
    let (old_bands, new_bands) = (bands(&base), bands(&stiff));
    let find = |b: &serde_json::Value, n: u64, branch: &str| {
        b["bands"]
            .as_array()
            .unwrap()
            .iter()
            .find(|x| x["hot_spots"] == n && x["branch"] == branch)
            .cloned()
            .unwrap()
    };
    let intervals = v["sweep"]["intervals"].as_array().unwrap();
    assert!(!intervals.is_empty());
    let mut onsets = 0;
    for i in intervals {
        let (n, branch) = (i["hot_spots"].as_u64().unwrap(), i["branch"].as_str().unwrap());
        if i["change"] == "moved" {
            assert!(find(&old_bands, n, branch)["unstable"].as_array().unwrap().contains(&i["old"]), "{i}");
            assert!(find(&new_bands, n, branch)["unstable"].as_array().unwrap().contains(&i["new"]), "{i}");
            if let Some(d) = i["from_delta_hz"].as_f64().filter(|d| d.abs() > 1e-6) {
                // Stiffer pads move the onset of the 400 Hz band up in speed.
                assert!(d > 0.0, "{i}");
                onsets += 1;
            }
        }
    }
    assert!(onsets > 0, "{intervals:?}");
    let peaks = v["sweep"]["peaks"].as_array().unwrap();
    let n10 = peaks
        .iter()
        .find(|p| p["hot_spots"] == 10 && p["branch"] == "anti-phase" && p["global"] == true)
        .unwrap_or_else(|| panic!("{peaks:?}"));
    assert_eq!(n10["change"], "moved");
    assert_eq!(n10["old"], find(&old_bands, 10, "anti-phase")["peak"]);
    assert_eq!(n10["new"], find(&new_bands, 10, "anti-phase")["peak"]);
    assert!(n10["speed_delta_hz"].as_f64().unwrap() > 0.1, "{n10}");
    // The rightmost series (the verdict) is compared too.
    assert!(peaks.iter().any(|p| p["branch"] == "rightmost"), "{peaks:?}");

    // Tolerances: wide enough, the results agree (the parameter is still
    // reported as the inputs' difference); exit 0.
    let (code, text) = diff(&[s(&base), s(&stiff), "--tol-hz", "100", "--tol-growth", "100"]);
    assert_eq!(code, 0, "{text}");
    assert!(
        text.contains("the inputs differ; the results agree within 100 Hz") && text.contains("mechanical.ki"),
        "{text}"
    );
    // Only the speed tolerance wide: the growth of the peaks still differs.
    let (code, _) = diff(&[s(&base), s(&stiff), "--tol-hz", "100"]);
    assert_eq!(code, 1);

    // --html: the page with the changed hot-spot numbers' curves.
    let page = dir.path().join("diff.html");
    let (code, _) = diff(&[s(&base), s(&stiff), "--html", s(&page)]);
    assert_eq!(code, 1);
    let html = std::fs::read_to_string(&page).unwrap();
    assert!(html.starts_with("<!DOCTYPE html>"), "{}", &html[..100]);
    assert!(html.contains("id=\"n10\"") && html.contains("<svg"), "charts of the changed n");
    assert!(html.contains("mechanical.ki"));
    assert!(!html.contains("src=\"http") && !html.contains("href=\"http"), "self-contained");
}

#[test]
fn bad_input_exits_2_and_grids_and_studies_are_compared() {
    let dir = tempfile::tempdir().unwrap();
    let file = write(dir.path(), "s.json", &format!(r#"{{"name": "d", {GRID}}}"#));
    let one = sweep(dir.path(), &file, "one", &[]);
    let study = write(
        dir.path(),
        "study.json",
        &format!(
            r#"{{"name": "st", {GRID}, "vary": [{{"param": "mechanical.ki", "values": [6.62e6, 6.951e6]}}]}}"#
        ),
    );
    let st = dir.path().join("st");
    ok(&["sweep", &study, "--quiet", "--out", s(&st)]);
    let missing = dir.path().join("missing");
    assert_input_error(&["diff", s(&one), s(&missing)], "missing: no such results directory");
    assert_input_error(&["diff", s(&one), s(&st)], "is a sweep and");
    assert_input_error(&["diff", s(&st), s(&one)], "is a study and");
    // A directory that is no finished sweep.
    let empty = dir.path().join("empty");
    std::fs::create_dir(&empty).unwrap();
    assert_input_error(&["diff", s(&empty), s(&one)], "bands.json");
    assert_input_error(&["diff", s(&one), s(&one), "--tol-hz", "-1"], "tolerance");

    // Another hot-spot range: the grid difference, and the series of n = 11
    // in the old run only.
    let narrow = write(
        dir.path(),
        "narrow.json",
        r#"{"name": "d", "speed_hz": {"from": 39.0, "to": 44.0, "step": 0.05}, "hot_spots": {"from": 9, "to": 10}}"#,
    );
    let two = sweep(dir.path(), &narrow, "two", &[]);
    let (code, text) = diff(&[s(&one), s(&two), "--json"]);
    assert_eq!(code, 1, "{text}");
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(
        v["sweep"]["grid"],
        serde_json::json!([{"what": "hot_spots", "old": [9, 10, 11], "new": [9, 10]}])
    );
    let series = v["sweep"]["series"].as_array().unwrap();
    assert_eq!(series.len(), 3, "{series:?}");
    assert!(series.iter().all(|x| x["hot_spots"] == 11 && x["change"] == "removed"));
    assert_eq!(v["sweep"]["intervals"].as_array().unwrap().len(), 0, "n = 9, 10 are the same");

    // Studies: sets matched by their values.
    let (code, text) = diff(&[s(&st), s(&st)]);
    assert_eq!(code, 0, "{text}");
    assert!(text.contains("2 sets matched"), "{text}");
    let smaller = write(
        dir.path(),
        "smaller.json",
        &format!(
            r#"{{"name": "st", {GRID}, "vary": [{{"param": "mechanical.ki", "values": [6.951e6, 8e6]}}]}}"#
        ),
    );
    let st2 = dir.path().join("st2");
    ok(&["sweep", &smaller, "--quiet", "--out", s(&st2)]);
    let page = dir.path().join("study.html");
    let (code, text) = diff(&[s(&st), s(&st2), "--json", "--html", s(&page)]);
    assert_eq!(code, 1, "{text}");
    let html = std::fs::read_to_string(&page).unwrap();
    assert!(html.contains("old only (removed)") && html.contains("new only (added)"), "{html}");
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let d = &v["study"];
    assert_eq!(d["keys"], serde_json::json!(["mechanical.ki"]));
    assert_eq!(d["matched"], 1, "{d}");
    // ki = 6.951e6 is set 1 of the first study and set 0 of the second.
    assert_eq!(d["removed"], serde_json::json!([{"index": 0, "values": [6.62e6]}]));
    assert_eq!(d["added"], serde_json::json!([{"index": 1, "values": [8e6]}]));
    assert_eq!(d["sets"].as_array().unwrap().len(), 0, "the matched set is the same map: {d}");
}
