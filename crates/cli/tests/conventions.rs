//! Regression tests of issue 12's CLI conventions: usage without
//! arguments, clap's suggestions, hints naming the subcommand's help,
//! `--threads` limits, completions and manual pages, quiet broken pipes,
//! `bands --csv`, `--threshold` / `--units` on bands, plot and report,
//! `schema_version` everywhere, engineering notation.

mod common;

use std::path::Path;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use common::{assert_input_error, json, judder, ok, read, write};

const SMALL: &str = r#"{"name": "small", "speed_hz": {"from": 39.0, "to": 44.0, "step": 0.05}, "hot_spots": {"from": 9, "to": 11}}"#;

/// The small sweep of tests/sweep.rs, run into `dir/small`.
fn small_sweep(dir: &Path) -> String {
    let file = write(dir, "small.json", SMALL);
    let out = dir.join("small");
    ok(&["sweep", &file, "--out", out.to_str().unwrap(), "--quiet"]);
    out.to_str().unwrap().to_owned()
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

#[test]
fn no_arguments_print_the_usage_and_the_subcommands_exit_2() {
    let out = judder(&[]);
    let text = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{text}");
    assert!(out.stdout.is_empty());
    assert!(!text.contains("error"), "not an error message: {text}");
    assert!(text.contains("Usage: judder <COMMAND>"), "{text}");
    for sub in ["params", "sweep", "bands", "report", "completions", "man"] {
        assert!(text.lines().any(|l| l.trim_start().starts_with(sub)), "{sub} listed: {text}");
    }
}

#[test]
fn typos_get_clap_suggestions_and_the_subcommands_own_help() {
    assert_input_error(&["swep"], "a similar subcommand exists: 'sweep'");
    assert_input_error(&["swep"], "(see judder --help)");
    assert_input_error(&["sweep", "--threds", "2"], "a similar argument exists: '--threads'");
    assert_input_error(&["sweep", "--threds", "2"], "(see judder sweep --help)");
    // An invalid value carries no usage line: the subcommand still is named.
    assert_input_error(&["roots", "--speed-hz", "fast", "--hot-spots", "3"], "(see judder roots --help)");
    assert_input_error(&["completions", "tcsh"], "(see judder completions --help)");
}

/// Runs `judder args`, killing it after `limit`.
fn judder_within(args: &[&str], limit: Duration) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_judder"))
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > limit {
            child.kill().unwrap();
            panic!("judder {args:?} still running after {limit:?}");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    child.wait_with_output().unwrap()
}

#[test]
fn threads_are_capped_with_a_clear_message_and_zero_is_documented() {
    let dir = tempfile::tempdir().unwrap();
    let file = write(dir.path(), "small.json", SMALL);
    let out_dir = dir.path().join("out");
    let out = judder_within(
        &["sweep", &file, "--out", out_dir.to_str().unwrap(), "--threads", "100000"],
        Duration::from_secs(20),
    );
    let text = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{text}");
    assert!(text.contains("at most 1024 worker threads"), "{text}");
    assert_eq!(text.trim_end().lines().count(), 1, "{text}");
    assert!(!out_dir.exists(), "refused before anything is written");
    assert_input_error(&["sweep", &file, "--threads", "many"], "not a whole number of threads");
    // The largest allowed count runs, and gives the same bands.
    let run = judder_within(
        &["sweep", &file, "--out", out_dir.to_str().unwrap(), "--threads", "1024", "--quiet"],
        Duration::from_secs(60),
    );
    assert!(run.status.success(), "{}", stderr(&run));
    let help = ok(&["sweep", "--help"]);
    assert!(help.contains("0 (the default) uses one per core"), "{help}");
}

#[test]
fn completions_for_every_shell() {
    for (shell, marker, threads) in [
        ("bash", "_judder()", "--threads"),
        ("zsh", "#compdef judder", "--threads"),
        ("fish", "complete -c judder", "-l threads"),
        ("elvish", "edit:completion:arg-completer[judder]", "--threads"),
        ("powershell", "Register-ArgumentCompleter", "--threads"),
    ] {
        let script = ok(&["completions", shell]);
        assert!(script.contains(marker), "{shell}: {}", &script[..script.len().min(300)]);
        assert!(script.contains("sweep") && script.contains(threads), "{shell}");
    }
}

#[test]
fn the_manual_page_on_stdout_and_one_page_per_subcommand() {
    let page = ok(&["man"]);
    assert!(page.contains(".TH judder 1"), "{}", &page[..page.len().min(300)]);
    assert!(page.contains("sweep") && page.contains("completions"));
    let dir = tempfile::tempdir().unwrap();
    let man = dir.path().join("man1");
    let said = ok(&["man", "--out", man.to_str().unwrap()]);
    assert!(said.contains("manual pages"), "{said}");
    assert_eq!(read(&man, "judder.1"), page);
    for sub in ["params", "sweep", "bands", "plot", "report", "completions", "man"] {
        let text = read(&man, &format!("judder-{sub}.1"));
        assert!(text.contains(&format!(".TH judder-{sub} 1")), "{sub}");
    }
    assert!(read(&man, "judder-sweep.1").contains("threads"));
}

/// Runs `judder args` with stdout a pipe whose reading end is already
/// closed: every write fails with a broken pipe.
fn judder_into_closed_pipe(args: &[&str]) -> Output {
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader);
    Command::new(env!("CARGO_BIN_EXE_judder"))
        .args(args)
        .stdout(Stdio::from(writer))
        .stderr(Stdio::piped())
        .output()
        .unwrap()
}

#[test]
fn a_closed_pipe_ends_quietly() {
    let dir = tempfile::tempdir().unwrap();
    let results = small_sweep(dir.path());
    let file = write(dir.path(), "again.json", SMALL);
    let again = dir.path().join("again");
    for args in [
        vec!["params", "--json"],
        vec!["params"],
        vec!["modes"],
        vec!["modes", "--json"],
        vec!["roots", "--speed-hz", "41.39", "--hot-spots", "10"],
        vec!["roots", "--speed-hz", "41.39", "--hot-spots", "10", "--json"],
        vec!["thermal", "--speed-hz", "41.39", "--duration", "0.2"],
        vec!["bands", &results],
        vec!["bands", &results, "--csv"],
        vec!["bands", &results, "--json"],
        vec!["completions", "bash"],
        vec!["man"],
        vec!["sweep", &file, "--out", again.to_str().unwrap()],
        vec!["advise", &results, "--top", "1", "--proposals", "1"],
        vec!["boundary", "--hot-spots", "10", "--param", "mechanical.ki", "--from", "6e6", "--to", "7e6"],
        vec!["--help"],
    ] {
        let out = judder_into_closed_pipe(&args);
        let text = stderr(&out);
        assert!(!text.contains("panicked"), "{args:?}: {text}");
        assert_eq!(out.status.code(), Some(0), "{args:?}: {text}");
        assert!(text.is_empty(), "{args:?}: quiet, got {text}");
    }
}

/// One CSV record split into fields (no quoted fields in these tables).
fn fields(line: &str) -> Vec<&str> {
    line.split(',').collect()
}

#[test]
fn bands_csv_is_the_ranked_table() {
    let dir = tempfile::tempdir().unwrap();
    let results = small_sweep(dir.path());
    let text = ok(&["bands", &results, "--csv"]);
    assert!(text.lines().count() > 1);
    assert!(text.split_inclusive('\n').all(|l| l.ends_with("\r\n")), "RFC 4180 line ends");
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(
        lines[0],
        "rank,hot_spots,branch,peak_growth_per_s,peak_speed_hz,peak_frequency_hz,peak_at_grid_edge,\
         dangerous,unstable_speeds_hz"
    );
    let bands = json(&["bands", &results, "--json"]);
    let bands = bands["bands"].as_array().unwrap();
    assert_eq!(lines.len() - 1, bands.len());
    for (k, (line, band)) in lines[1..].iter().zip(bands).enumerate() {
        let f = fields(line);
        assert_eq!(f.len(), 9, "{line}");
        assert_eq!(f[0], (k + 1).to_string());
        assert_eq!(f[1], band["hot_spots"].to_string());
        assert_eq!(f[2], band["branch"].as_str().unwrap());
        assert_eq!(f[3].parse::<f64>().unwrap(), band["peak"]["growth_per_s"].as_f64().unwrap());
        assert_eq!(f[4].parse::<f64>().unwrap(), band["peak"]["speed_hz"].as_f64().unwrap());
    }
    // N = 10 anti-phase first; n = 11 anti-phase peaks at the first speed.
    assert!(lines[1].starts_with("1,10,anti-phase,"), "{text}");
    let n11 = lines.iter().find(|l| l.contains(",11,anti-phase,")).unwrap();
    assert_eq!(fields(n11)[6], "true", "{n11}");
    // An interval running to the grid's end leaves its end empty.
    assert!(fields(lines[1])[8].ends_with(".."), "{}", lines[1]);

    // Speeds in rpm, and a threshold: only n = 10 (1.69 1/s) is dangerous.
    let rpm = ok(&["bands", &results, "--csv", "--units", "rpm", "--threshold", "1.5"]);
    let rows: Vec<&str> = rpm.lines().collect();
    assert!(rows[0].contains("peak_speed_rpm") && rows[0].ends_with("unstable_speeds_rpm"), "{}", rows[0]);
    for (line, hz) in rows[1..].iter().zip(&lines[1..]) {
        let (f, g) = (fields(line), fields(hz));
        let speed_rpm: f64 = f[4].parse().unwrap();
        assert!((speed_rpm - 60.0 * g[4].parse::<f64>().unwrap()).abs() < 1e-9, "{line}");
        assert_eq!(f[7] == "true", f[1] == "10" && f[3].parse::<f64>().unwrap() > 1.5, "{line}");
    }
}

#[test]
fn bands_table_threshold_units_and_the_real_directory() {
    let dir = tempfile::tempdir().unwrap();
    let results = small_sweep(dir.path());
    let table = ok(&["bands", &results, "--top", "3"]);
    assert!(table.contains(&format!("(judder bands {results} lists all)")), "{table}");
    assert!(!table.contains("bands DIR"), "{table}");
    assert!(table.contains("(grid edge)"), "{table}");
    let table = ok(&["bands", &results, "--threshold", "1.5", "--units", "rpm"]);
    let header = table.lines().next().unwrap();
    assert!(header.contains("at speed rpm") && header.contains("dangerous (> 1.5 1/s)"), "{header}");
    let dangerous: Vec<&str> = table.lines().skip(2).filter(|l| l.trim_end().ends_with("yes")).collect();
    assert_eq!(dangerous.len(), 2, "n = 10 anti-phase and its rightmost: {table}");
    assert!(dangerous.iter().all(|l| l.starts_with("10  ")), "{table}");
    assert!(table.contains("2483.37"), "41.389 Hz in rpm: {table}");
    assert_input_error(&["bands", &results, "--units", "kmh"], "rolling_radius_m");
    assert_input_error(&["bands", &results, "--threshold", "-1"], "growth rate");
}

#[test]
fn plot_and_report_take_threshold_and_units() {
    let dir = tempfile::tempdir().unwrap();
    let results = small_sweep(dir.path());
    let said = ok(&["report", &results, "--threshold", "1.5", "--units", "rpm"]);
    assert!(said.contains("report.html"), "{said}");
    let html = read(Path::new(&results), "report.html");
    assert!(html.contains("1.5 1/s"), "threshold stated");
    assert!(html.contains("rpm"), "speeds in rpm");
    let rows: Vec<&str> = html.match_indices("<tr class=\"band").map(|(i, _)| &html[i..i + 120]).collect();
    assert!(!rows.is_empty());
    for row in rows {
        let dangerous = row.contains("dangerous");
        let expected = row.contains("data-hot-spots=\"10\"")
            && (row.contains("data-branch=\"anti-phase\"") || row.contains("data-branch=\"rightmost\""));
        assert_eq!(dangerous, expected, "{row}");
    }
    let said = ok(&["plot", &results, "--threshold", "1.5", "--units", "rpm", "--format", "svg"]);
    assert!(said.contains("charts"), "{said}");
    let fig6 = read(&Path::new(&results).join("charts"), "fig6-growth.svg");
    assert!(fig6.contains("rpm") && fig6.contains("1.5 1/s threshold"), "fig6 in rpm with the threshold");
    assert_input_error(&["plot", &results, "--units", "kmh"], "rolling_radius_m");
    assert_input_error(&["report", &results, "--set", "1"], "study");
}

#[test]
fn every_json_output_has_a_schema_version() {
    for args in [
        vec!["modes", "--json"],
        vec!["roots", "--speed-hz", "41.39", "--hot-spots", "10", "--json"],
        vec!["thermal", "--speed-hz", "41.39", "--duration", "0.2", "--json"],
    ] {
        assert_eq!(json(&args)["schema_version"], 1, "{args:?}");
    }
}

#[test]
fn human_output_uses_engineering_notation() {
    let params = ok(&["params"]);
    for shown in ["1.9e6", "36e6", "181e6", "6.62e6", "934e-12", "6.29246e-6"] {
        assert!(params.contains(&format!(" {shown} ")), "{shown}: {params}");
    }
    for raw in ["1900000.0", "6.292459068956534e-6", "221.0"] {
        assert!(!params.contains(raw), "{raw}: {params}");
    }
    let thermal = ok(&["thermal", "--speed-hz", "41.39", "--duration", "0.2"]);
    assert!(thermal.contains("ω = 260.061 rad/s"), "{thermal}");
    assert!(thermal.contains("M = 96 per revolution") && thermal.contains("10.5819e6 W/m²"), "{thermal}");
    assert!(!thermal.contains("260.0610398641631"), "{thermal}");
    let modes = ok(&["modes"]);
    assert!(modes.contains("400.782"), "{modes}");
}

#[test]
fn sweep_file_errors_speak_the_users_terms() {
    let dir = tempfile::tempdir().unwrap();
    let hot = r#""hot_spots": {"from": 9, "to": 11}"#;
    for (text, needle) in [
        (format!(r#"{{"speed_hz": {{"from": 1}}, {hot}}}"#), "speed_hz needs from, to and step"),
        (
            r#"{"speed_hz": {"values": [40]}, "hot_spots": {"from": 1.5, "to": 3}}"#.to_owned(),
            "hot_spots.from must be a whole number, got 1.5",
        ),
        (
            format!(r#"{{"speed_hz": {{"from": "x", "to": 2, "step": 1}}, {hot}}}"#),
            "`speed_hz.from` must be a number",
        ),
        (
            format!(r#"{{"speed_hz": {{"values": [40, "x"]}}, {hot}}}"#),
            "`speed_hz.values[1]` must be a number",
        ),
        (
            format!(r#"{{"speed_hz": {{"values": [40]}}, {hot}, "threshold_growth_per_s": "x"}}"#),
            "`threshold_growth_per_s`",
        ),
        (
            format!(r#"{{"speed_hz": {{"values": [40]}}, {hot}, "vehicle": {{"rolling_radius_m": true}}}}"#),
            "`vehicle.rolling_radius_m` must be a number",
        ),
        (
            format!(
                r#"{{"speed_hz": {{"values": [40]}}, {hot}, "params": {{"mechanical": {{"m1": "x"}}}}}}"#
            ),
            "`mechanical.m1` must be a number",
        ),
    ] {
        let file = write(dir.path(), "s.json", &text);
        let out = judder(&["sweep", &file, "--out", dir.path().join("out").to_str().unwrap()]);
        let message = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{text}: {message}");
        assert!(message.contains(needle), "{text}: {message}");
        for serde_words in ["untagged", "expected f64", "expected i64", "invalid type"] {
            assert!(!message.contains(serde_words), "{text}: {message}");
        }
    }
    let params = write(dir.path(), "p.json", r#"{"thermal": {"mu": "high"}}"#);
    assert_input_error(
        &["params", "--params", &params],
        "`thermal.mu` must be a number, got the text \"high\"",
    );
}
