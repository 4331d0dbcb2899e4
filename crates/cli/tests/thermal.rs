//! End-to-end tests of `judder thermal` (issue 4): the JSON contract, the
//! files written, and exit code 2 for bad input.

mod common;

use common::{assert_input_error, json, judder, number};

use std::f64::consts::PI;

/// Table 1's example, ω = 251 rad/s for 10 s: every key, in order, with the
/// paper's numbers (q_in = 1.021e7 W/m², h = 32.6 W/(m²K), loss 0.395 %).
#[test]
fn thermal_json_contract() {
    let out = judder(&["thermal", "--omega", "251", "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    // The keys, in the documented order.
    let order = [
        "schema_version",
        "params",
        "omega_rad_s",
        "speed_hz",
        "duration_s",
        "q_in_w_m2",
        "h_w_m2k",
        "loss_ratio",
        "dt_s",
        "dt_max_s",
        "steps_per_rev",
        "alpha",
        "beta",
        "final",
        "surface_inner_k",
        "surface_outer_k",
        "mean_k",
        "thickness_m",
        "energy_error",
    ];
    let positions: Vec<usize> =
        order.iter().map(|k| text.find(&format!("\"{k}\":")).unwrap_or_else(|| panic!("{k}"))).collect();
    assert!(positions.windows(2).all(|w| w[0] < w[1]), "{text}");
    assert_eq!(v.as_object().unwrap().len(), 15);
    assert_eq!(v["schema_version"], 1);
    assert_eq!(v["params"]["thermal"]["mu"], 0.3);
    assert_eq!(v["final"].as_object().unwrap().len(), 4);
    assert_eq!(v["omega_rad_s"], 251.0);
    assert!((number(&v, "speed_hz") - 251.0 / (2.0 * PI)).abs() < 1e-12);
    assert_eq!((number(&v, "q_in_w_m2") / 1e4).round(), 1021.0);
    assert_eq!((number(&v, "h_w_m2k") * 10.0).round(), 326.0);
    assert!((number(&v, "loss_ratio") - 0.00395).abs() <= 0.00005, "{v}");
    assert_eq!(v["steps_per_rev"], 96);
    let (dt, dt_max) = (number(&v, "dt_s"), number(&v, "dt_max_s"));
    assert!((dt - 2.0 * PI / 251.0 / 96.0).abs() < 1e-18 && dt < dt_max);
    let (alpha, beta) = (number(&v, "alpha"), number(&v, "beta"));
    assert!(alpha > 1.0 && alpha < 1.0 + 1e-4 && beta < 1.0 && beta > 1.0 - 1e-4, "{v}");
    let f = &v["final"];
    assert!(number(f, "surface_inner_k") > 600.0 && number(f, "mean_k") > 500.0, "{v}");
    assert!(number(f, "thickness_m") > 0.028);
    assert!(number(&v, "energy_error").abs() < 1e-9);
}

#[test]
fn speed_hz_and_refinement() {
    let v = json(&["thermal", "--speed-hz", "41.39", "--duration", "2", "--refine", "2", "--json"]);
    assert_eq!(v["speed_hz"], 41.39);
    assert!((number(&v, "omega_rad_s") - 2.0 * PI * 41.39).abs() < 1e-12);
    // T = 24.16 ms, Δz²/(2κ) = 1.299 ms: M_min = 24, K = 2.
    assert_eq!(v["steps_per_rev"], 48);
    let explicit =
        json(&["thermal", "--speed-hz", "41.39", "--duration", "2", "--steps-per-rev", "48", "--json"]);
    assert_eq!(explicit, v);
    let human = judder(&["thermal", "--omega", "251", "--duration", "1"]);
    assert!(human.status.success());
    let text = String::from_utf8(human.stdout).unwrap();
    assert!(text.contains("W/m²") && text.contains("alpha = 1.0000"), "{text}");
}

/// --out writes thermal.csv (decimated, with the last step) and
/// revolutions.csv, consistent with the JSON.
#[test]
fn out_writes_both_files() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let v = json(&["thermal", "--omega", "251", "--out", out.to_str().unwrap(), "--json"]);
    let thermal = std::fs::read_to_string(out.join("thermal.csv")).unwrap();
    let mut lines = thermal.lines();
    assert_eq!(lines.next(), Some("t_s,surface_inner_k,surface_outer_k,mean_k,thickness_m"));
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|x| x.parse().unwrap()).collect()).collect();
    assert!(rows.len() <= 20_000 && rows.len() > 10_000, "{}", rows.len());
    assert!(rows.iter().all(|r| r.len() == 5));
    assert_eq!(rows[0], [0.0, 293.0, 293.0, 293.0, 0.028]);
    let last = rows.last().unwrap();
    // 38 349 steps of T/96: the last row is the last step, as in the JSON.
    assert!((last[0] - 38_349.0 * number(&v, "dt_s")).abs() < 1e-12, "{last:?}");
    assert_eq!(last[1], number(&v["final"], "surface_inner_k"));
    assert_eq!(last[3], number(&v["final"], "mean_k"));
    assert_eq!(last[4], number(&v["final"], "thickness_m"));

    let revolutions = std::fs::read_to_string(out.join("revolutions.csv")).unwrap();
    let mut lines = revolutions.lines();
    assert_eq!(lines.next(), Some("index,t_entry_s,u_in_m,u_out_m,alpha,beta"));
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|x| x.parse().unwrap()).collect()).collect();
    assert_eq!(rows.len(), 399);
    assert_eq!(rows[0][..3], [0.0, 0.0, 0.028]);
    let last = rows.last().unwrap();
    assert_eq!(last[0], 398.0);
    assert_eq!((last[4], last[5]), (number(&v, "alpha"), number(&v, "beta")));
    assert!(rows.iter().all(|r| r[4] > 1.0 && r[5] < 1.0));
    let mut files: Vec<String> =
        std::fs::read_dir(&out).unwrap().map(|e| e.unwrap().file_name().into_string().unwrap()).collect();
    files.sort();
    assert_eq!(
        files,
        [".lock", "manifest.json", "revolutions.csv", "thermal.csv", "thermal.json"],
        "no temporaries"
    );
}

#[test]
fn bad_input_exits_2_with_one_line() {
    assert_input_error(&["thermal"], "--speed-hz");
    assert_input_error(&["thermal", "--omega", "251", "--speed-hz", "40"], "cannot be used with");
    assert_input_error(&["thermal", "--omega", "0"], "angular speed");
    assert_input_error(&["thermal", "--omega", "-251"], "angular speed");
    assert_input_error(&["thermal", "--speed-hz", "-40"], "rotation speed");
    assert_input_error(&["thermal", "--omega", "251", "--duration", "0"], "duration");
    assert_input_error(&["thermal", "--omega", "251", "--duration", "-1"], "duration");
    assert_input_error(&["thermal", "--omega", "251", "--refine", "0"], "refinement factor");
    assert_input_error(&["thermal", "--omega", "251", "--refine", "-1"], "invalid value");
    assert_input_error(&["thermal", "--omega", "251", "--steps-per-rev", "20"], "multiple of 6");
    assert_input_error(&["thermal", "--omega", "251", "--steps-per-rev", "18"], "smallest valid M is 24");
    // Shorter than a revolution: no α, β (null), not an error.
    let short = common::json(&["thermal", "--omega", "251", "--duration", "0.01", "--json"]);
    assert!(short["alpha"].is_null() && short["beta"].is_null(), "{short}");
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, text: &str| {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        p.to_str().unwrap().to_owned()
    };
    for (name, thermal, needle) in [
        ("lambda.json", r#"{"lambda": 0}"#, "lambda"),
        ("rho.json", r#"{"rho": -7180}"#, "rho"),
        ("h.json", r#"{"H": 0}"#, "H"),
        ("n.json", r#"{"n_elements": 3}"#, "n_elements"),
    ] {
        let path = write(name, &format!(r#"{{"thermal": {thermal}}}"#));
        assert_input_error(&["thermal", "--omega", "251", "--params", &path], needle);
    }
    // A finer grid (n = 2000) with the paper grid's M violates Eq. 6: refused with the numbers.
    let fine = write("fine.json", r#"{"thermal": {"n_elements": 2000}}"#);
    let out = judder(&["thermal", "--omega", "251", "--steps-per-rev", "96", "--params", &fine]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("Eq. 6") && stderr.contains("dt = T/M"), "{stderr}");
}
