//! End-to-end tests of the `judder` binary: output contracts and exit codes.

mod common;

use common::{assert_input_error, json, judder};

#[test]
fn roots_json_contract() {
    let v = json(&["roots", "--speed-hz", "41.39", "--hot-spots", "10", "--json"]);
    assert_eq!(v["speed_hz"], 41.39);
    assert_eq!(v["hot_spots"], 10);
    assert_eq!(v["region"]["sigma_min"], -0.5);
    assert_eq!(v["region"]["im_max"], 10.5);
    assert_eq!(v["certified"], true);
    let roots = v["roots"].as_array().unwrap();
    assert_eq!(v["count"].as_u64().unwrap() as usize, roots.len());
    let top = &roots[0];
    assert_eq!(top["branch"], "anti-phase");
    let sigma = top["sigma"].as_f64().unwrap();
    let growth = top["growth_per_s"].as_f64().unwrap();
    assert!((growth - sigma * 2.0 * std::f64::consts::PI * 41.39).abs() < 1e-9);
    let freq = top["frequency_hz"].as_f64().unwrap();
    assert!((freq - top["im"].as_f64().unwrap() * 41.39).abs() < 1e-9);
    assert!((top["mode"]["u_o"]["amplitude"].as_f64().unwrap() - 0.1151).abs() < 0.0015);
    for key in ["x1", "x2", "x3", "u_i", "u_o"] {
        assert!(top["mode"][key]["phase_deg"].is_number());
    }
    // Sorted by sigma, largest first.
    let sigmas: Vec<f64> = roots.iter().map(|r| r["sigma"].as_f64().unwrap()).collect();
    assert!(sigmas.windows(2).all(|w| w[0] >= w[1]));
}

#[test]
fn roots_with_rates_and_region() {
    let v = json(&[
        "roots",
        "--speed-hz",
        "20",
        "--hot-spots",
        "3",
        "--alpha",
        "1.00001",
        "--beta",
        "0.99999",
        "--sigma-min",
        "-0.2",
        "--sigma-max",
        "0.3",
        "--json",
    ]);
    assert_eq!(v["region"]["sigma_max"], 0.3);
    assert_eq!(v["certified"], true);
}

#[test]
fn modes_json_contract() {
    let v = json(&["modes", "--json"]);
    let modes = v["modes"].as_array().unwrap();
    assert_eq!(modes.len(), 3);
    assert!((modes[0]["frequency_hz"].as_f64().unwrap() - 273.0).abs() < 1.0);
    assert!((modes[1]["shape"]["x2"].as_f64().unwrap() - 0.8620).abs() < 1e-3);
    assert_eq!(modes[1]["shape"]["x1"], 1.0);
}

#[test]
fn params_json_round_trips_through_a_file() {
    let v = json(&["params", "--json"]);
    assert_eq!(v["mechanical"]["m1"], 2.2);
    assert_eq!(v["thermal"]["n_elements"], 221);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("p.json");
    std::fs::write(&path, serde_json::to_string(&v).unwrap()).unwrap();
    let again = json(&["params", "--json", "--params", path.to_str().unwrap()]);
    assert_eq!(again, v);
}

#[test]
fn bad_input_exits_2_with_one_line() {
    assert_input_error(&["roots", "--speed-hz", "-5", "--hot-spots", "10"], "rotation speed");
    assert_input_error(&["roots", "--speed-hz", "0", "--hot-spots", "10"], "rotation speed");
    assert_input_error(&["roots", "--speed-hz", "40", "--hot-spots", "0"], "hot-spot number");
    assert_input_error(&["roots", "--speed-hz", "40", "--hot-spots", "-3"], "hot-spot number");
    assert_input_error(&["roots", "--speed-hz", "40", "--hot-spots", "3", "--sigma-min", "1"], "sigma");
    assert_input_error(&["roots", "--speed-hz", "40", "--hot-spots", "3", "--beta", "-1"], "beta");
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, text: &str| {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        p.to_str().unwrap().to_owned()
    };
    let missing = dir.path().join("missing.json");
    assert_input_error(
        &["roots", "--speed-hz", "40", "--hot-spots", "3", "--params", missing.to_str().unwrap()],
        "cannot read",
    );
    let malformed = write("malformed.json", "{\"mechanical\": {\"m1\": 2.2,");
    assert_input_error(&["modes", "--params", &malformed], "malformed.json");
    let unknown = write("unknown.json", "{\"mechanical\": {\"mass\": 2.2}}");
    assert_input_error(&["params", "--params", &unknown], "unknown key `mass`");
    let negative = write("negative.json", "{\"mechanical\": {\"m3\": -58.4}}");
    assert_input_error(&["roots", "--speed-hz", "40", "--hot-spots", "3", "--params", &negative], "m3");
    assert_input_error(&["roots", "--speed-hz", "fast", "--hot-spots", "3"], "invalid value");
}

#[test]
fn every_subcommand_has_help() {
    let out = judder(&["--help"]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    for sub in ["params", "modes", "roots"] {
        assert!(text.contains(sub), "{text}");
        let help = judder(&[sub, "--help"]);
        assert!(help.status.success());
        assert!(String::from_utf8_lossy(&help.stdout).contains("--params"));
    }
}
