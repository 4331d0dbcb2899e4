//! End-to-end tests of `judder simulate`: the JSON contract, the files it
//! writes and its exit codes (issue 5).

mod common;

use common::{assert_input_error, json, judder, number, read};

/// The contract of issue 5 at the paper's operating point (10 s, default M):
/// simulation and linear analysis agree, 10 hot spots out of phase, and the
/// Fig. 10 map above 600 K.
#[test]
fn json_contract_at_41_39_hz() {
    let v = json(&["simulate", "--speed-hz", "41.39", "--json"]);
    assert_eq!(v["speed_hz"], 41.39);
    assert!((number(&v, "/duration_s") - 10.0).abs() < 1e-5);
    assert_eq!(v["steps_per_rev"], 2219);
    assert_eq!(v["hot_spots"], 10);
    assert_eq!(v["hot_spots_outer"], 10);
    assert_eq!(v["linear"]["hot_spots"], 10);
    assert_eq!(v["linear"]["branch"], "anti-phase");
    assert_eq!(v["linear"]["certified"], true);
    assert_eq!(v["linear"]["hot_spot_range"], serde_json::json!([1, 30]));
    let growth = number(&v, "/growth_per_s");
    let linear = number(&v, "/linear/growth_per_s");
    assert!((growth / linear - 1.0).abs() < 0.005, "{growth} vs {linear}");
    assert!((number(&v, "/agreement/growth_relative_difference") - (growth / linear - 1.0)).abs() < 1e-15);
    let peak = number(&v, "/peak_frequency_hz");
    assert!((peak - number(&v, "/linear/frequency_hz")).abs() < 0.05, "{peak}");
    assert!((peak - 414.14).abs() < 0.01, "{peak}");
    assert!(180.0 - number(&v, "/u_phase_deg").abs() < 10.0);
    assert!(number(&v, "/max_surface_temp_k") > 600.0);
    assert_eq!(number(&v, "/hot_spot_map/dtv_um"), 10.0);
    assert!(v["hot_spot_map"]["note"].as_str().unwrap().contains("shape"));
    assert!(number(&v, "/hot_spot_map/max_inner_k") <= number(&v, "/max_surface_temp_k"));
    assert_eq!(v["schema_version"], 1);
}

/// `--out` writes the five files; simulation.json is the --json output.
#[test]
fn out_writes_every_file() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let args = [
        "simulate",
        "--speed-hz",
        "41.39",
        "--duration",
        "2",
        "--steps-per-rev",
        "1200",
        "--dtv-um",
        "20",
        "--out",
        out.to_str().unwrap(),
        "--json",
    ];
    let printed = json(&args);
    let written: serde_json::Value = serde_json::from_str(&read(&out, "simulation.json")).unwrap();
    assert_eq!(printed, written);
    assert_eq!(written["steps_per_rev"], 1200);
    assert_eq!(number(&written, "/hot_spot_map/dtv_um"), 20.0);

    let waveform = read(&out, "waveform.csv");
    let mut lines = waveform.lines();
    assert_eq!(lines.next(), Some("t_s,x1_m,x2_m,x3_m,u_i_m,u_o_m"));
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|x| x.parse().unwrap()).collect()).collect();
    // 2 s at 1200 × 41.39 steps/s = 99 336 steps: decimated to ≤ 50 000 rows.
    assert!(rows.len() <= 50_001 && rows.len() > 40_000, "{}", rows.len());
    assert_eq!(rows[0][..4], [0.0, 1e-6, 0.0, 0.0]);
    // u_i(0) = −αv·ki·x1(0) (Eq. 13 with zero history), u_o(0) = 0.
    assert!((rows[0][4] + 9.34e-10 * 6.62e6 * 1e-6).abs() < 1e-24, "{:?}", rows[0]);
    assert_eq!(rows[0][5], 0.0);
    assert!(rows.iter().all(|r| r.len() == 6));
    assert!(rows.windows(2).all(|w| w[1][0] > w[0][0]));

    let spectrum = read(&out, "spectrum.csv");
    assert!(spectrum.starts_with("frequency_hz,amplitude\n"));
    let bins: Vec<(f64, f64)> = spectrum
        .lines()
        .skip(1)
        .map(|l| {
            let (f, a) = l.split_once(',').unwrap();
            (f.parse().unwrap(), a.parse().unwrap())
        })
        .collect();
    let top = bins.iter().skip(1).max_by(|a, b| a.1.total_cmp(&b.1)).unwrap();
    assert!((top.0 - number(&written, "/peak_frequency_hz")).abs() < 0.1, "{top:?}");

    let profile = read(&out, "profile.csv");
    assert!(profile.starts_with("angle_deg,u_i_m,u_o_m\n"));
    assert_eq!(profile.lines().count(), 1 + 1200);
    let hotspots = read(&out, "hotspots.csv");
    assert!(hotspots.starts_with("angle_deg,temperature_inner_k,temperature_outer_k\n"));
    assert_eq!(hotspots.lines().count(), 1 + 1200);
    let hottest = hotspots
        .lines()
        .skip(1)
        .flat_map(|l| l.split(',').skip(1).map(|x| x.parse::<f64>().unwrap()).collect::<Vec<_>>())
        .fold(f64::NEG_INFINITY, f64::max);
    assert_eq!(hottest, number(&written, "/max_surface_temp_k"));
    let leftovers: Vec<_> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|n| n.starts_with('.') && n != ".lock")
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
    assert!(out.join("manifest.json").exists());
}

#[test]
fn human_summary_compares_with_the_linear_analysis() {
    let out = judder(&["simulate", "--speed-hz", "41.39", "--duration", "3"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8_lossy(&out.stdout);
    for needle in
        ["growth rate 1/s", "frequency Hz", "hot spots", "linear (rightmost root, N = 1..30)", "10 µm"]
    {
        assert!(text.contains(needle), "{needle}: {text}");
    }
    assert!(text.contains("fixes only the shape"), "{text}");
}

#[test]
fn bad_input_exits_2_with_one_line() {
    let sim = |extra: &[&str]| {
        let mut args = vec!["simulate", "--speed-hz", "41.39"];
        args.extend_from_slice(extra);
        args.into_iter().map(String::from).collect::<Vec<_>>()
    };
    let check = |extra: &[&str], needle: &str| {
        let args = sim(extra);
        let refs: Vec<&str> = args.iter().map(String::as_str).collect();
        assert_input_error(&refs, needle);
    };
    assert_input_error(&["simulate", "--speed-hz", "0"], "rotation speed");
    assert_input_error(&["simulate", "--speed-hz", "-41.39"], "rotation speed");
    assert_input_error(&["simulate"], "--speed-hz");
    check(&["--duration", "0"], "duration");
    check(&["--duration", "-2"], "duration");
    check(&["--steps-per-rev", "0"], "steps per revolution");
    check(&["--steps-per-rev", "-10"], "steps per revolution");
    // M too small for the 2.3 kHz mode: the message names the minimum M.
    check(&["--steps-per-rev", "500"], "at least 1110 steps per revolution");
    check(&["--beta", "-1"], "beta");
    check(&["--alpha", "0"], "alpha");
    check(&["--initial-x1", "inf"], "x1");
    check(&["--dtv-um", "0"], "--dtv-um");
    check(&["--initial-x1", "0", "--duration", "1"], "identically zero");
    check(&["--hot-spots-max", "0"], "hot-spot number");
    assert_input_error(&["simulate", "--speed-hz", "fast"], "invalid value");
    // Shorter than one revolution: no hot-spot profile.
    check(&["--duration", "0.01"], "too short");
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.json");
    std::fs::write(&bad, r#"{"mechanical": {"k2": -1}}"#).unwrap();
    check(&["--params", bad.to_str().unwrap()], "k2");
}

#[test]
fn simulate_has_help() {
    let out = judder(&["--help"]);
    assert!(String::from_utf8_lossy(&out.stdout).contains("simulate"));
    let help = judder(&["simulate", "--help"]);
    assert!(help.status.success());
    let text = String::from_utf8_lossy(&help.stdout);
    for flag in ["--speed-hz", "--steps-per-rev", "--dtv-um", "--out", "--json", "waveform.csv"] {
        assert!(text.contains(flag), "{flag}");
    }
}
