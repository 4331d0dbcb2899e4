//! `--set KEY=VALUE` on every command that takes `--params`, and studies
//! from the command line.

mod common;

use common::{assert_input_error, judder, ok, read, write};

/// Every command that takes --params gives the same output with
/// `--set mechanical.ki=8e6 --set mechanical.c2=100` as with a parameter
/// file saying the same.
#[test]
fn set_equals_the_equivalent_params_file_for_every_command() {
    let dir = tempfile::tempdir().unwrap();
    let file = write(dir.path(), "p.json", r#"{"mechanical": {"ki": 8e6, "c2": 100}}"#);
    let set = ["--set", "mechanical.ki=8e6", "--set", "mechanical.c2=100"];
    let file_args = ["--params", file.as_str()];
    for command in [
        vec!["params", "--json"],
        vec!["modes", "--json"],
        vec!["roots", "--speed-hz", "44.3", "--hot-spots", "10", "--json"],
        vec!["thermal", "--omega", "251", "--duration", "0.5", "--json"],
        vec!["simulate", "--speed-hz", "44.3", "--duration", "1", "--json"],
    ] {
        let with_set: Vec<&str> = command.iter().copied().chain(set).collect();
        let with_file: Vec<&str> = command.iter().copied().chain(file_args).collect();
        assert_eq!(ok(&with_set), ok(&with_file), "{command:?}");
    }
    // The merged file is printed by `params --json`.
    let merged: serde_json::Value =
        serde_json::from_str(&ok(&["params", "--json", "--set", "mechanical.ki=8e6"])).unwrap();
    assert_eq!(merged["mechanical"]["ki"], 8e6);
    assert_eq!(merged["mechanical"]["ko"], 6.62e6);
    // The rates: --set rates.alpha is --alpha.
    let a = ok(&["roots", "--speed-hz", "30", "--hot-spots", "8", "--json", "--set", "rates.alpha=1.00002"]);
    let b = ok(&["roots", "--speed-hz", "30", "--hot-spots", "8", "--json", "--alpha", "1.00002"]);
    assert_eq!(a, b);
    // A sweep: the same roots and bands.
    let sweep = write(
        dir.path(),
        "s.json",
        r#"{"name": "s", "speed_hz": {"from": 43.0, "to": 45.0, "step": 0.1}, "hot_spots": {"from": 9, "to": 10}}"#,
    );
    let (one, two) = (dir.path().join("one"), dir.path().join("two"));
    let mut args = vec!["sweep", sweep.as_str(), "--quiet", "--out", one.to_str().unwrap()];
    args.extend(set);
    ok(&args);
    ok(&["sweep", &sweep, "--quiet", "--out", two.to_str().unwrap(), "--params", &file]);
    for name in ["roots.csv", "bands.json", "summary.json"] {
        let strip = |text: String| -> String {
            let mut v: serde_json::Value =
                serde_json::from_str(&text).unwrap_or(serde_json::Value::String(text));
            if let Some(o) = v.as_object_mut() {
                o.remove("run");
            }
            v.to_string()
        };
        assert_eq!(strip(read(&one, name)), strip(read(&two, name)), "{name}");
    }
}

#[test]
fn bad_settings_and_axes_exit_2_with_one_line() {
    assert_input_error(&["params", "--set", "ki=8e6"], "did you mean `mechanical.ki`");
    assert_input_error(&["params", "--set", "mechanical.ki"], "KEY=VALUE");
    assert_input_error(&["params", "--set", "mechanical.ki=-1"], "mechanical.ki");
    assert_input_error(&["params", "--set", "rates.alpha=1.1"], "does not use the thermal rates");
    assert_input_error(
        &["roots", "--speed-hz", "30", "--hot-spots", "8", "--alpha", "1", "--set", "rates.alpha=1.1"],
        "not both",
    );
    let dir = tempfile::tempdir().unwrap();
    let base = r#""speed_hz": {"values": [40]}, "hot_spots": {"from": 10, "to": 10}"#;
    for (vary, needle) in [
        (r#"{"param": "mechanical.kk", "values": [1]}"#, "vary[0] (mechanical.kk)"),
        (r#"{"param": "mechanical.ki", "values": []}"#, "`values` is empty"),
        (r#"{"param": "mechanical.ki", "from": 1e6, "to": 2e6, "steps": 1}"#, "steps must be from 2"),
        (r#"{"param": "mechanical.ci", "from": 0, "to": 10, "steps": 3, "scale": "log"}"#, "log range"),
    ] {
        let file = write(dir.path(), "bad.json", &format!(r#"{{{base}, "vary": [{vary}]}}"#));
        assert_input_error(&["sweep", &file, "--out", dir.path().join("o").to_str().unwrap()], needle);
    }
    let file = write(
        dir.path(),
        "big.json",
        &format!(
            r#"{{{base}, "vary": [{{"param": "mechanical.ki", "from": 1e6, "to": 2e6, "steps": 20}}]}}"#
        ),
    );
    assert_input_error(
        &["sweep", &file, "--max-cells", "10", "--out", dir.path().join("o").to_str().unwrap()],
        "--max-cells",
    );
}

#[test]
fn bands_reads_a_study_and_one_of_its_sets() {
    let dir = tempfile::tempdir().unwrap();
    let file = write(
        dir.path(),
        "study.json",
        r#"{"name": "pads", "speed_hz": {"from": 40.0, "to": 44.0, "step": 0.1}, "hot_spots": {"from": 9, "to": 10},
            "vary": [{"param": ["mechanical.ki", "mechanical.ko"], "values": [5e6, 8e6]}]}"#,
    );
    let out = dir.path().join("out");
    let run = judder(&["sweep", &file, "--out", out.to_str().unwrap()]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(stdout.contains("2 parameter sets"), "{stdout}");
    let table = ok(&["bands", out.to_str().unwrap()]);
    assert!(table.contains("mechanical.ki") && table.lines().count() >= 2 + 2 * 3, "{table}");
    let one = ok(&["bands", out.to_str().unwrap(), "--set", "1"]);
    assert!(one.contains("rightmost") && !one.contains("mechanical.ki"), "{one}");
    assert_input_error(&["bands", out.to_str().unwrap(), "--set", "5"], "sets 0 to 1");

    // `sweep --plot` of a study draws the study charts, as `judder plot` does.
    let plotted = dir.path().join("plotted");
    let stdout = ok(&["sweep", &file, "--out", plotted.to_str().unwrap(), "--plot"]);
    assert!(stdout.contains("wrote 2 charts (4 files)"), "{stdout}");
    for name in ["study-peak-growth.svg", "study-peak-growth.png", "study-onset.svg", "study-onset.png"] {
        assert!(plotted.join("charts").join(name).exists(), "{name}");
    }
}
