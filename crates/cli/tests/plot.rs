//! End-to-end tests of `judder plot`, `judder sweep --plot` and `judder
//! report` on real results of the binary: the files written, and exit code 2
//! with a one-line message naming the file for bad input.

mod common;

use common::{assert_input_error, ok};

use std::path::Path;

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn names(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

const SMALL: &str = r#"{"name": "small", "speed_hz": {"from": 39.0, "to": 44.0, "step": 0.05}, "hot_spots": {"from": 9, "to": 11}}"#;

fn small_sweep(dir: &Path) -> std::path::PathBuf {
    let file = dir.join("s.json");
    std::fs::write(&file, SMALL).unwrap();
    file
}

#[test]
fn sweep_plot_draws_the_sweep_charts_and_report_assembles_them() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let stdout = ok(&["sweep", s(&small_sweep(dir.path())), "--out", s(&out), "--plot"]);
    assert!(stdout.contains("wrote 5 charts (10 files)"), "{stdout}");
    assert_eq!(
        names(&out.join("charts")),
        [
            "campbell.png",
            "campbell.svg",
            "fig6-growth.png",
            "fig6-growth.svg",
            "root-locus.png",
            "root-locus.svg",
            "stability-map-anti-phase.png",
            "stability-map-anti-phase.svg",
            "stability-map.png",
            "stability-map.svg",
        ]
    );
    // --quiet --plot draws without printing.
    let quiet = dir.path().join("quiet");
    assert_eq!(ok(&["sweep", s(&small_sweep(dir.path())), "--out", s(&quiet), "--plot", "--quiet"]), "");
    assert!(quiet.join("charts/fig6-growth.svg").exists());

    let stdout = ok(&["report", s(&out)]);
    assert!(stdout.contains("report.html"), "{stdout}");
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    let bands: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("bands.json")).unwrap()).unwrap();
    let rows = bands["bands"].as_array().unwrap();
    assert_eq!(html.matches("<tr class=\"band").count(), rows.len());
    for row in rows {
        let marker = format!(
            "data-hot-spots=\"{}\" data-branch=\"{}\"",
            row["hot_spots"],
            row["branch"].as_str().unwrap()
        );
        assert!(html.contains(&marker), "{marker}");
    }
    assert!(html.contains(&format!("judder {}", env!("CARGO_PKG_VERSION"))));
    assert_eq!(html.matches("data:image/png;base64,").count(), 5);
}

#[test]
fn plot_draws_thermal_and_simulation_runs_in_the_formats_asked() {
    let dir = tempfile::tempdir().unwrap();
    let run = dir.path().join("run");
    ok(&["thermal", "--speed-hz", "41.39", "--duration", "1", "--out", s(&run)]);
    ok(&["simulate", "--speed-hz", "41.39", "--duration", "1.5", "--out", s(&run)]);
    let stdout = ok(&["plot", s(&run), "--format", "svg"]);
    assert!(stdout.contains("wrote 8 charts (8 files)"), "{stdout}");
    assert_eq!(
        names(&run.join("charts")),
        [
            "fig10-hot-spots.svg",
            "fig2-surface-temperature.svg",
            "fig3-mean-temperature.svg",
            "fig4-thickness.svg",
            "fig7-waveform.svg",
            "fig8-spectrum.svg",
            "fig9-expansion.svg",
            "thermal-rates.svg",
        ]
    );
    ok(&["plot", s(&run), "--format", "png"]);
    assert_eq!(names(&run.join("charts")).iter().filter(|n| n.ends_with(".png")).count(), 8);
    let html_out = ok(&["report", s(&run), "--images", "svg"]);
    assert!(html_out.contains("report.html"));
    let html = std::fs::read_to_string(run.join("report.html")).unwrap();
    assert_eq!(html.matches("<svg ").count(), 8);
    assert!(html.contains("Simulation against the linear analysis"));
}

#[test]
fn bad_input_is_exit_2_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let empty = dir.path().join("empty");
    std::fs::create_dir(&empty).unwrap();
    assert_input_error(&["plot", s(&empty)], "no results to plot");
    assert_input_error(&["report", s(&empty)], s(&empty));
    assert_input_error(&["plot", s(&dir.path().join("missing"))], "missing");

    let out = dir.path().join("out");
    ok(&["sweep", s(&small_sweep(dir.path())), "--out", s(&out), "--quiet"]);
    let bands = out.join("bands.json");
    let text = std::fs::read_to_string(&bands).unwrap();
    std::fs::write(&bands, &text[..text.len() / 2]).unwrap();
    assert_input_error(&["plot", s(&out)], "bands.json");
    assert_input_error(&["report", s(&out)], "bands.json");
    std::fs::write(&bands, text).unwrap();

    let roots = out.join("roots.csv");
    let text = std::fs::read_to_string(&roots).unwrap();
    std::fs::write(&roots, text.replacen("true", "maybe", 1)).unwrap();
    // Changed after the sweep wrote it: refused by the manifest check.
    assert_input_error(&["plot", s(&out)], "roots.csv");
    assert_input_error(&["plot", s(&out)], "cut short or changed");
    std::fs::remove_file(&roots).unwrap();
    assert_input_error(&["plot", s(&out)], "roots.csv is missing");
    assert_input_error(&["plot", s(&out), "--format", "gif"], "gif");
}
