//! End-to-end tests of the design commands: `judder roots --sensitivity`,
//! `judder advise` and `judder boundary` (files, charts, exit codes), each
//! checked against re-solved roots of the binary itself.

mod common;

use common::{assert_input_error, json, number, ok, write};

use std::path::Path;

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// The anti-phase root of `roots --json` at one speed and N = 10, with
/// extra `--set` settings.
fn anti_phase(speed_hz: &str, sets: &[String]) -> serde_json::Value {
    let mut args = vec!["roots", "--speed-hz", speed_hz, "--hot-spots", "10", "--json"];
    for set in sets {
        args.extend(["--set", set.as_str()]);
    }
    let doc = json(&args);
    doc["roots"].as_array().unwrap().iter().find(|r| r["branch"] == "anti-phase").unwrap().clone()
}

#[test]
fn roots_sensitivity_ranks_every_parameter_and_agrees_with_re_solved_roots() {
    let root = anti_phase("41.39", &[]);
    let args = ["roots", "--speed-hz", "41.39", "--hot-spots", "10", "--sensitivity", "--json"];
    let doc = json(&args);
    let roots = doc["roots"].as_array().unwrap();
    let with = roots.iter().find(|r| r["branch"] == "anti-phase").unwrap();
    assert_eq!(with["ill_conditioned"], false);
    let entries = with["sensitivity"].as_array().unwrap();
    let names: Vec<&str> = entries.iter().map(|e| e["param"].as_str().unwrap()).collect();
    for name in ["mechanical.m1", "mechanical.ki", "mechanical.v", "rates.alpha", "rates.beta", "speed_hz"] {
        assert!(names.contains(&name), "{name} missing from {names:?}");
    }
    assert_eq!(names.len(), 17, "14 mechanical parameters, α, β and the speed: {names:?}");
    let ranks: Vec<f64> = entries.iter().map(|e| number(e, "growth_change_per_percent").abs()).collect();
    assert!(ranks.windows(2).all(|w| w[0] >= w[1]), "ranked by |growth_change_per_percent|: {ranks:?}");

    // d(growth)/d(ki) against a central difference of re-solved roots.
    let ki = entries.iter().find(|e| e["param"] == "mechanical.ki").unwrap();
    let (value, slope) = (number(ki, "value"), number(ki, "d_growth_per_s"));
    assert_eq!(value, 6.62e6);
    let h = 1e-4 * value;
    let growth = |v: f64| number(&anti_phase("41.39", &[format!("mechanical.ki={v}")]), "growth_per_s");
    let difference = (growth(value + h) - growth(value - h)) / (2.0 * h);
    assert!((slope - difference).abs() <= 1e-5 * difference.abs(), "{slope} vs {difference}");
    let per_percent = number(ki, "growth_change_per_percent");
    assert!((per_percent - 0.01 * value * slope).abs() <= 1e-12 * per_percent.abs());
    assert_eq!(number(&root, "growth_per_s"), number(with, "growth_per_s"));

    // The human table names the parameters with their units.
    let text = ok(&["roots", "--speed-hz", "41.39", "--hot-spots", "10", "--sensitivity"]);
    assert!(text.contains("mechanical.ki") && text.contains("N/m"), "{text}");
}

const SMALL: &str = r#"{"name": "small", "speed_hz": {"from": 39.0, "to": 44.0, "step": 0.05}, "hot_spots": {"from": 9, "to": 11}}"#;

#[test]
fn advise_checks_its_predictions_on_the_most_dangerous_band() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("small");
    ok(&["sweep", &write(dir.path(), "s.json", SMALL), "--out", s(&out), "--quiet"]);
    let advice = json(&["advise", s(&out), "--top", "1", "--proposals", "1", "--json"]);
    let band = &advice["bands"][0];
    assert_eq!((band["hot_spots"].as_u64(), band["branch"].as_str()), (Some(10), Some("anti-phase")));
    assert!((number(band, "peak_speed_hz") - 41.38949).abs() < 1e-4, "{band}");
    let effects = band["effects"].as_array().unwrap();
    assert!(effects.len() >= 10, "{effects:?}");
    for effect in effects {
        for step in ["plus_one_percent", "minus_one_percent"] {
            let check = &effect[step];
            let (predicted, actual) =
                (number(check, "predicted_growth_change_per_s"), number(check, "actual_growth_change_per_s"));
            let off = (actual - predicted).abs() > 0.2 * actual.abs();
            assert_eq!(check["growth_prediction_off"].as_bool(), Some(off), "{effect}");
        }
    }
    // The proposal re-solved: its verified peak is what a sweep at that
    // value gives.
    let proposal = &band["proposals"][0];
    let (param, value) = (proposal["param"].as_str().unwrap(), number(proposal, "value"));
    assert_eq!(proposal["verified"]["reached"], true, "{proposal}");
    let changed = dir.path().join("changed");
    let set = format!("{param}={value}");
    let sweep =
        write(dir.path(), "n10.json", &SMALL.replace(r#""from": 9, "to": 11"#, r#""from": 10, "to": 10"#));
    ok(&["sweep", &sweep, "--out", s(&changed), "--quiet", "--set", &set]);
    let bands = json(&["bands", s(&changed), "--json"]);
    let entry =
        bands["bands"].as_array().unwrap().iter().find(|b| b["branch"] == "anti-phase").unwrap().clone();
    let verified = number(&proposal["verified"], "peak_growth_per_s");
    assert!(verified < 0.0);
    assert!(number(&entry, "/peak/growth_per_s") < 0.0, "{entry}");
    assert!(entry["unstable"].as_array().unwrap().is_empty(), "{entry}");

    let text = ok(&["advise", s(&out), "--top", "1", "--proposals", "1"]);
    assert!(text.contains("n = 10") || text.contains("N = 10"), "{text}");
}

#[test]
fn boundary_writes_its_files_and_chart_and_its_critical_speeds_are_roots_with_sigma_zero() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("boundary");
    let args = [
        "boundary",
        "--hot-spots",
        "10",
        "--param",
        "mechanical.ki",
        "--from",
        "3e6",
        "--to",
        "1.5e7",
        "--out",
        s(&out),
        "--plot",
        "--json",
    ];
    let doc = json(&args);
    for name in
        ["boundary.csv", "boundary.json", "manifest.json", "charts/boundary.svg", "charts/boundary.png"]
    {
        assert!(out.join(name).exists(), "{name}");
    }
    let csv = std::fs::read_to_string(out.join("boundary.csv")).unwrap();
    assert!(csv.starts_with("param_value,speed_hz,branch,side,curve\n"), "{}", &csv[..80]);
    assert_eq!(doc["shading"].as_array().unwrap().len(), 121);
    // Each critical speed of a slice: the anti-phase root there has σ = 0
    // and grows on the side boundary.json says.
    let slice = &doc["slices"][4];
    let ki = number(slice, "param_value");
    assert_eq!(ki, 9e6);
    let speeds = slice["critical_speeds"].as_array().unwrap();
    assert_eq!(speeds.len(), 2, "{slice}");
    for critical in speeds {
        let f = number(critical, "speed_hz");
        let set = [format!("mechanical.ki={ki}")];
        let sigma = |f: f64| number(&anti_phase(&format!("{f}"), &set), "sigma");
        assert!(sigma(f).abs() < 1e-9, "σ({f}) = {}", sigma(f));
        let above = sigma(f + 0.01) > 0.0;
        assert_eq!(above, critical["side"] == "above", "{critical}");
    }
    // `judder plot` draws it again from the files.
    let plotted = ok(&["plot", s(&out)]);
    assert!(plotted.contains("wrote 1 charts"), "{plotted}");
}

#[test]
fn design_commands_refuse_bad_requests_with_exit_2() {
    let base = ["boundary", "--hot-spots", "10", "--from", "3e6", "--to", "1.5e7"];
    assert_input_error(&[&base[..], &["--param", "mechanical.kk"]].concat(), "unknown parameter");
    assert_input_error(&[&base[..], &["--param", "thermal.mu"]].concat(), "does not enter");
    let reversed =
        ["boundary", "--hot-spots", "10", "--param", "mechanical.ki", "--from", "2e7", "--to", "3e6"];
    assert_input_error(&reversed, "increasing");
    let negative =
        ["boundary", "--hot-spots", "10", "--param", "mechanical.ki", "--from", "-1", "--to", "3e6"];
    assert_input_error(&negative, "--from");
    let dir = tempfile::tempdir().unwrap();
    assert_input_error(&["advise", s(dir.path())], "bands.json");
}
