//! One test per finding of the report and studies issues: each failed
//! before the change that fixed it.

mod common;

use std::time::{Duration, SystemTime};

use judder_charts::{
    Branches, ChartError, Figure, ImageFormat, PlotOptions, ReportOptions, Results, figures, plot_directory,
    render_report,
};
use judder_model::Vehicle;
use judder_results::SpeedUnit;

use common::{StudyFixture, SweepFixture, sim_into, svg, texts, thermal_into, thermal_with, tooltips};

const NOW: Duration = Duration::from_secs(1_765_624_264);

fn report(results: &Results, plot: PlotOptions) -> String {
    let options = ReportOptions { plot, images: ImageFormat::Svg, program: "judder test".into() };
    render_report(results, &options, SystemTime::UNIX_EPOCH + NOW).unwrap()
}

fn figure<'a>(results: &'a Results, options: &PlotOptions, name: &str) -> Figure<'a> {
    figures(results, options)
        .unwrap()
        .into_iter()
        .find(|f| f.name() == name)
        .unwrap_or_else(|| panic!("{name}"))
}

fn paper_like() -> (tempfile::TempDir, Results) {
    let dir = tempfile::tempdir().unwrap();
    SweepFixture::paper_like().write(dir.path());
    let results = Results::load(dir.path()).unwrap();
    (dir, results)
}

/// The rows of the HTML table of class `class`: their `data-hot-spots`,
/// `data-branch` and whole class attribute.
fn rows_of(html: &str, class: &str) -> Vec<(String, String, String)> {
    html.match_indices(&format!("<tr class=\"{class}"))
        .map(|(i, _)| {
            let tag = &html[i..i + html[i..].find('>').unwrap()];
            let attr = |name: &str| {
                let key = format!("{name}=\"");
                tag.find(&key).map_or(String::new(), |k| {
                    let rest = &tag[k + key.len()..];
                    rest[..rest.find('"').unwrap()].to_owned()
                })
            };
            (attr("data-hot-spots"), attr("data-branch"), attr("class"))
        })
        .collect()
}

/// The HTML of section `id`.
fn section<'h>(html: &'h str, id: &str) -> &'h str {
    let start = html.find(&format!("<section id=\"{id}\"")).unwrap_or_else(|| panic!("no section {id}"));
    &html[start..start + html[start..].find("</section>").unwrap()]
}

// Report issue, 1: the answer first.

#[test]
fn the_report_opens_with_the_most_dangerous_bands_n5_anti_phase_first() {
    let (_dir, results) = paper_like();
    let html = report(&results, PlotOptions::default());
    // The first section after the title is the headline.
    let first = html.find("<section id=").unwrap();
    assert!(html[first..].starts_with("<section id=\"headline\""), "{}", &html[first..first + 40]);
    let headline = section(&html, "headline");
    let rows = rows_of(headline, "headline");
    assert_eq!((rows[0].0.as_str(), rows[0].1.as_str()), ("5", "anti-phase"), "{rows:?}");
    assert!(
        headline
            .contains("Most dangerous over 10 Hz–100 Hz: n = 5 anti-phase, growing at up to 3.33 1/s at 83."),
        "{headline}"
    );
    // Ranked by peak growth: n = 5, 6, 7 … anti-phase.
    let order: Vec<&str> = rows.iter().take(4).map(|r| r.0.as_str()).collect();
    assert_eq!(order, ["5", "6", "7", "8"]);
    // With the default threshold 0 every band is dangerous.
    assert!(rows.iter().all(|r| r.2.contains("dangerous")));
    // A peak at the grid's first or last speed is flagged: in the small
    // sweep n = 11 anti-phase peaks at its first speed, 39 Hz.
    let dir = tempfile::tempdir().unwrap();
    SweepFixture::small().write(dir.path());
    let html = report(&Results::load(dir.path()).unwrap(), PlotOptions::default());
    let headline = section(&html, "headline");
    let start = headline.find("data-hot-spots=\"11\" data-branch=\"anti-phase\"").unwrap();
    let row = &headline[start..start + headline[start..].find("</tr>").unwrap()];
    assert!(row.contains("at the grid's edge: may grow further"), "{row}");
    let start = headline.find("data-hot-spots=\"10\" data-branch=\"anti-phase\"").unwrap();
    let row = &headline[start..start + headline[start..].find("</tr>").unwrap()];
    assert!(!row.contains("edge"), "{row}");
}

#[test]
fn rows_below_the_growth_threshold_are_not_dangerous() {
    let (_dir, results) = paper_like();
    let plot = PlotOptions { threshold_growth_per_s: Some(0.7), ..PlotOptions::default() };
    let html = report(&results, plot.clone());
    let headline = section(&html, "headline");
    assert!(headline.contains("above the 0.7 1/s threshold"), "{headline}");
    let bands = rows_of(section(&html, "bands"), "band");
    let in_phase: Vec<_> = bands.iter().filter(|r| r.1 == "in-phase").collect();
    assert_eq!(in_phase.len(), 30);
    assert!(in_phase.iter().all(|r| !r.2.contains("dangerous")), "{in_phase:?}");
    let n5 = bands.iter().find(|r| r.0 == "5" && r.1 == "anti-phase").unwrap();
    assert!(n5.2.contains("dangerous"));
    // Fig. 6 draws the threshold line (dashed: short polylines in its red)
    // and keys it; the maps start their red scale at it.
    let fig6 = figure(&results, &plot, "fig6-growth");
    let text = svg(&fig6);
    assert!(text.contains(">\n0.7 1/s threshold\n<"), "threshold key");
    assert!(fig6.caption().contains("growth threshold 0.7 1/s"), "{}", fig6.caption());
    let map = figure(&results, &plot, "stability-map-anti-phase");
    assert!(map.caption().contains("at most the 0.7 1/s threshold"), "{}", map.caption());
    // Without the option, bands.json's threshold (0 here): no line.
    let fig6 = figure(&results, &PlotOptions::default(), "fig6-growth");
    assert!(!svg(&fig6).contains("threshold"));
}

// Report issue, 2: the critical-speed table.

#[test]
fn the_critical_speed_table_lists_every_interval_next_to_the_files() {
    let (_dir, results) = paper_like();
    let html = report(&results, PlotOptions::default());
    let table = section(&html, "critical-speeds");
    // Every interval of critical_speeds.csv with a critical speed; those
    // over the whole grid (none) are named in the note.
    let all = results.sweep.as_ref().unwrap().bands.critical_speed_rows();
    let expected: Vec<_> = all.iter().filter(|r| r.from_hz.is_some() || r.to_hz.is_some()).collect();
    assert!(expected.len() < all.len());
    assert_eq!(table.matches("<tr>").count(), expected.len() + 1);
    assert!(
        table.contains("Unstable over the whole grid, so without a critical speed: n = 1–30 in-phase"),
        "{table}"
    );
    assert!(table.contains("<th>hot_spots</th><th>series</th><th>from (Hz)</th><th>to (Hz)</th>"), "{table}");
    assert!(table.contains("href=\"critical_speeds.csv\"") && table.contains("href=\"peaks.csv\""));
    // In rpm: the header and the values (× 60).
    let html = report(&results, PlotOptions { speed_unit: SpeedUnit::Rpm, ..PlotOptions::default() });
    let table = section(&html, "critical-speeds");
    assert!(table.contains("<th>from (rpm)</th>"));
    let edge = expected.iter().find_map(|r| r.from_hz).unwrap();
    let rpm = judder_results::format::engineering(60.0 * edge, 6);
    assert!(table.contains(&format!("<td class=\"num\">{rpm}</td>")), "{rpm}");
}

// Report issue, 3: speed units.

#[test]
fn every_speed_axis_and_table_follows_the_speed_unit() {
    let dir = tempfile::tempdir().unwrap();
    let vehicle = Vehicle { rolling_radius_m: 0.31 };
    SweepFixture { vehicle: Some(vehicle), ..SweepFixture::small() }.write(dir.path());
    let results = Results::load(dir.path()).unwrap();
    let rpm = PlotOptions { speed_unit: SpeedUnit::Rpm, ..PlotOptions::default() };
    for name in ["fig6-growth", "stability-map", "campbell"] {
        let text = svg(&figure(&results, &rpm, name));
        assert!(text.contains(">\nrotation speed (rpm)\n<"), "{name}: axis");
        // The axis runs 39–44 Hz = 2340–2640 rpm.
        assert!(text.contains(">\n2400\n<") && !text.contains(">\n41\n<"), "{name}: ticks");
    }
    let kmh = PlotOptions { speed_unit: SpeedUnit::Kmh, ..PlotOptions::default() };
    let text = svg(&figure(&results, &kmh, "fig6-growth"));
    assert!(text.contains(">\nroad speed (km/h)\n<"));
    let html = report(&results, kmh);
    assert!(section(&html, "bands").contains("unstable speed bands (km/h)"));
    // km/h without a vehicle: an input error naming the directory.
    let plain = tempfile::tempdir().unwrap();
    SweepFixture::small().write(plain.path());
    let results = Results::load(plain.path()).unwrap();
    let options = PlotOptions { speed_unit: SpeedUnit::Kmh, ..PlotOptions::default() };
    let err = figures(&results, &options).err().unwrap();
    assert!(matches!(err, ChartError::Options { .. }) && err.is_input(), "{err}");
    assert!(err.to_string().contains("rolling_radius_m"), "{err}");
    // Files stay in Hz.
    let err = plot_directory(plain.path(), &options).unwrap_err();
    assert!(err.is_input());
}

// Report issue, 4: provenance.

#[test]
fn thermal_and_simulation_reports_show_their_parameters_and_facts() {
    let dir = tempfile::tempdir().unwrap();
    let mut params = judder_io::ParamsDocument::full(&judder_model::Params::paper());
    params.set(judder_model::ParamKey::parse("thermal.mu").unwrap(), 0.4);
    thermal_with(dir.path(), params);
    let results = Results::load(dir.path()).unwrap();
    let html = report(&results, PlotOptions::default());
    // The title names the run, not the directory.
    assert!(
        html.contains("<h1>Hot-judder report: thermal run at 41.39 Hz (ω = 260.1 rad/s), 2 s</h1>"),
        "title"
    );
    let params = section(&html, "parameters");
    let changed: Vec<&str> =
        params.match_indices("<tr class=\"changed\">").map(|(i, _)| &params[i..i + 80]).collect();
    assert_eq!(changed.len(), 1, "{changed:?}");
    assert!(changed[0].contains("<td>μ</td>"), "{}", changed[0]);
    let facts = section(&html, "thermal-run");
    for fact in
        ["10.213e6 W/m²", "32.62 W/(m² K)", "0.3954 % of q_in", "α = 1.0000095, β = 0.9999972", "M = 96"]
    {
        assert!(facts.contains(fact), "{fact}: {facts}");
    }
    // Numbers for people: never the round-trip text of 1.9999998911 s.
    assert!(!html.contains("1.9999998911"), "a raw float");

    let dir = tempfile::tempdir().unwrap();
    sim_into(dir.path());
    let results = Results::load(dir.path()).unwrap();
    let html = report(&results, PlotOptions::default());
    assert!(html.contains("<h1>Hot-judder report: simulation at 41.39 Hz, 2 s</h1>"), "title");
    assert!(html.contains("Every value is the paper&#39;s") || html.contains("Every value is the paper's"));
    assert!(section(&html, "provenance").contains("41.39 Hz for 2 s"));
}

// Report issue, 5a: variants never overwrite each other.

#[test]
fn a_branch_selection_suffixes_the_file_names_and_the_readme_names_are_written() {
    let dir = tempfile::tempdir().unwrap();
    SweepFixture::small().write(dir.path());
    thermal_into(dir.path());
    sim_into(dir.path());
    let results = Results::load(dir.path()).unwrap();
    let names = |branches: Branches| -> Vec<String> {
        let options = PlotOptions { branches, ..PlotOptions::default() };
        figures(&results, &options).unwrap().iter().map(|f| f.name().to_owned()).collect()
    };
    let (both, anti, in_phase) =
        (names(Branches::Both), names(Branches::AntiPhase), names(Branches::InPhase));
    assert!(anti.starts_with(&[
        "fig6-growth-anti-phase".into(),
        "stability-map-anti-phase".into(),
        "campbell-anti-phase".into()
    ]));
    assert!(in_phase.starts_with(&[
        "fig6-growth-in-phase".into(),
        "stability-map-in-phase".into(),
        "campbell-in-phase".into()
    ]));
    // No two selections write a file of one name with other content: the
    // shared names are those of charts that do not depend on the branches.
    for name in anti.iter().filter(|n| both.contains(n)) {
        assert!(!name.starts_with("fig6") && !name.starts_with("campbell"), "{name}");
    }
    // Every chart of the README's gallery is a name the tool writes.
    let readme = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../README.md")).unwrap();
    let gallery: Vec<&str> = readme
        .match_indices("docs/figures/")
        .map(|(i, _)| {
            let rest = &readme[i + "docs/figures/".len()..];
            &rest[..rest.find(".png").unwrap()]
        })
        .collect();
    assert!(gallery.len() >= 10, "{gallery:?}");
    // The study and boundary charts of the README come from those runs.
    let mut others = Vec::new();
    for (k, write) in [
        (|d: &std::path::Path| StudyFixture::one_axis().write(d)) as fn(&std::path::Path),
        |d| StudyFixture::two_axes().write(d),
        |d| common::boundary_into(d, None),
    ]
    .into_iter()
    .enumerate()
    {
        let dir = tempfile::tempdir().unwrap();
        write(dir.path());
        let results = Results::load(dir.path()).unwrap();
        let drawn = figures(&results, &PlotOptions::default()).unwrap();
        assert!(!drawn.is_empty(), "fixture {k} draws nothing");
        others.extend(drawn.iter().map(|f| f.name().to_owned()));
    }
    for name in gallery {
        let written = [&both, &anti, &in_phase, &others].iter().any(|names| names.iter().any(|n| n == name));
        assert!(written, "README shows {name}.png, which no selection writes");
    }
}

// Report issue, 5b, 5e, 5h: captions say what was drawn; one-sided scales;
// the default map is the verdict.

#[test]
fn the_verdict_map_is_one_sided_when_every_cell_is_unstable_and_says_so() {
    // In the small sweep the in-phase root is unstable everywhere, so every
    // strip's rightmost root is: one-sided scale, no σ = 0 line.
    let dir = tempfile::tempdir().unwrap();
    SweepFixture::small().write(dir.path());
    let results = Results::load(dir.path()).unwrap();
    let map = figure(&results, &PlotOptions::default(), "stability-map");
    assert!(map.title().contains("rightmost root (the verdict)"), "{}", map.title());
    let caption = map.caption();
    assert!(caption.starts_with("Heat map"), "{caption}");
    assert!(caption.contains("one-sided") && !caption.contains("black line"), "{caption}");
    assert!(caption.contains("There is no σ = 0 line: every certified cell is unstable"), "{caption}");
    let text = svg(&map);
    // No contour drawn, no blue (stable) cell, and the colour bar starts at 0.
    let contour = common_polylines(&text).iter().filter(|(c, w, _)| c == "#202020" && w == "2").count();
    assert_eq!(contour, 0);
    for blue in ["#D1E5F0", "#92C5DE", "#4393C3", "#2166AC", "#053061"] {
        assert!(!text.to_uppercase().contains(&format!("FILL=\"{blue}\"")), "{blue}: a stable colour");
    }
    let ticks: Vec<f64> = texts(&text)
        .iter()
        .filter(|t| t.0 > 900.0)
        .filter_map(|t| t.3.replace('−', "-").parse::<f64>().ok())
        .collect();
    assert!(ticks.iter().cloned().fold(f64::INFINITY, f64::min) == 0.0, "{ticks:?}");
    assert!(ticks.iter().all(|&t| t >= 0.0), "{ticks:?}");
    // The anti-phase map is stable in places: two-sided, with the line.
    let anti = figure(&results, &PlotOptions::default(), "stability-map-anti-phase");
    assert!(anti.caption().contains("Blue is stable") && anti.caption().contains("The black line is σ = 0"));
}

/// The polylines of an SVG, as (stroke colour, stroke width, points).
fn common_polylines(svg: &str) -> Vec<(String, String, usize)> {
    let doc = roxmltree::Document::parse(svg).unwrap();
    doc.descendants()
        .filter(|n| n.has_tag_name("polyline"))
        .map(|n| {
            let points = n.attribute("points").unwrap_or("").split_whitespace().count();
            let stroke = n.attribute("stroke").unwrap_or("").to_uppercase();
            (stroke, n.attribute("stroke-width").unwrap_or("").to_owned(), points)
        })
        .collect()
}

// Report issue, 5c, 5g: Figs. 7–10 say their scale, speed and DTV.

#[test]
fn figs_7_to_10_state_their_amplitude_scale_speed_and_dtv() {
    let dir = tempfile::tempdir().unwrap();
    sim_into(dir.path());
    let results = Results::load(dir.path()).unwrap();
    let options = PlotOptions::default();
    let fig7 = svg(&figure(&results, &options, "fig7-waveform"));
    // One unit in both panels: multiples of the initial knock.
    assert!(fig7.contains(">\nx1 / x1(0), x1(0) = 1 µm\n<"), "Fig. 7 top axis");
    assert!(fig7.contains(">\nmax|x1| per revolution / x1(0)\n<"), "Fig. 7 bottom axis");
    assert!(!fig7.contains("(m)\n<") && !fig7.contains("(µm)\n<"), "Fig. 7 in metres");
    let fig8 = svg(&figure(&results, &options, "fig8-spectrum"));
    assert!(fig8.contains("amplitude of x1 / x1(0)"));
    let fig9 = figure(&results, &options, "fig9-expansion");
    assert!(svg(&fig9).contains("scaled to 10 µm DTV (µm)"));
    for (name, parts) in [
        ("fig7-waveform", &["41.39 Hz"][..]),
        ("fig8-spectrum", &["41.39 Hz"]),
        ("fig9-expansion", &["41.39 Hz", "10 µm DTV"]),
        ("fig10-hot-spots", &["41.39 Hz", "10 µm DTV"]),
    ] {
        let f = figure(&results, &options, name);
        for part in parts {
            assert!(f.title().contains(part), "{name}: {}", f.title());
        }
    }
}

// Report issue, 5d: Fig. 6 readable for 30 n.

#[test]
fn fig6_highlights_the_most_dangerous_n_each_label_by_its_own_peak() {
    let (_dir, results) = paper_like();
    let fig6 = figure(&results, &PlotOptions::default(), "fig6-growth");
    assert!(fig6.caption().contains("The 6 most dangerous hot-spot numbers"), "{}", fig6.caption());
    assert!(fig6.caption().contains("n = 5, 6, 7, 8, 9, 10"), "{}", fig6.caption());
    let text = svg(&fig6);
    // The peaks' tooltips: (x, y) of each n's highest peak.
    let mut best: std::collections::BTreeMap<u32, (f64, f64, f64)> = Default::default();
    for (_, x, y, tip) in tooltips(&text) {
        let n: u32 = tip.strip_prefix("n = ").unwrap().split(' ').next().unwrap().parse().unwrap();
        let g: f64 = tip.split("σω = ").nth(1).unwrap().split(' ').next().unwrap().parse().unwrap();
        let e = best.entry(n).or_insert((x, y, g));
        if g > e.2 {
            *e = (x, y, g);
        }
    }
    let markers: Vec<(u32, f64, f64)> = best.iter().map(|(&n, &(x, y, _))| (n, x, y)).collect();
    let labels: Vec<(f64, f64, String)> = texts(&text)
        .into_iter()
        .filter(|t| t.3.starts_with("n = ") && t.3.contains(" · "))
        .map(|t| (t.0, t.1, t.3))
        .collect();
    assert_eq!(labels.len(), 6, "{labels:?}");
    for (x, y, label) in labels {
        let n: u32 = label.trim_start_matches("n = ").split(' ').next().unwrap().parse().unwrap();
        // The label's box (about 7.6 px a character, 16 px high).
        let (w, h) = (7.6 * label.chars().count() as f64, 16.0);
        let distance = |(px, py): (f64, f64)| {
            let dx = (x - px).max(px - (x + w)).max(0.0);
            let dy = (y - py).max(py - (y + h)).max(0.0);
            (dx * dx + dy * dy).sqrt()
        };
        let own = markers.iter().find(|m| m.0 == n).map(|m| distance((m.1, m.2))).unwrap();
        let nearest_other =
            markers.iter().filter(|m| m.0 != n).map(|m| distance((m.1, m.2))).fold(f64::INFINITY, f64::min);
        assert!(
            own <= nearest_other + 10.0,
            "{label}: own peak {own:.0} px away, another n's {nearest_other:.0} px"
        );
    }
    // The key ranks them with their peak growth.
    assert!(text.contains(">\nn = 5 (3.33)\n<"), "key");
    assert!(text.contains(">\nother n\n<"));
}

// Report issue, 5f: Fig. 2's inner face does not hide under the outer.

#[test]
fn fig2_says_when_the_faces_coincide() {
    let dir = tempfile::tempdir().unwrap();
    thermal_into(dir.path());
    let results = Results::load(dir.path()).unwrap();
    let fig2 = figure(&results, &PlotOptions::default(), "fig2-surface-temperature");
    assert!(svg(&fig2).contains(">\ninner = outer face (they coincide)\n<"));
    assert!(fig2.caption().contains("coincide"), "{}", fig2.caption());
}

// Report issue, 5i: the root locus.

#[test]
fn the_root_locus_draws_every_root_of_every_family() {
    let dir = tempfile::tempdir().unwrap();
    let unlabelled: Vec<(usize, u32)> = (20..30).map(|k| (k, 10)).collect();
    SweepFixture { mechanical: true, unlabelled, ..SweepFixture::small() }.write(dir.path());
    let results = Results::load(dir.path()).unwrap();
    let locus = figure(&results, &PlotOptions::default(), "root-locus");
    let text = svg(&locus);
    let tips = tooltips(&text);
    for family in ["anti-phase", "in-phase", "mechanical", "unlabelled"] {
        assert!(tips.iter().any(|t| t.3.contains(&format!(" {family} at "))), "no {family} point");
        assert!(locus.caption().contains(&format!("{family} roots")), "{}", locus.caption());
    }
    // A mechanical root moves across the strip as Im s = f_mode/f.
    assert!(locus.caption().contains("f_mode/f"));
    // The points are dots (circles) coloured by family and speed.
    assert!(text.matches("<circle").count() > 100);
}

// Report issue, 5j: tooltips on the meaningful marks.

#[test]
fn svg_charts_carry_tooltips_on_their_marks() {
    let (_dir, results) = paper_like();
    let options = PlotOptions::default();
    for (name, at_least) in [
        ("fig6-growth", 30),
        ("stability-map", 30),
        ("stability-map-anti-phase", 60),
        ("root-locus", 100),
        ("campbell", 10),
    ] {
        let text = svg(&figure(&results, &options, name));
        let tips = tooltips(&text);
        assert!(tips.len() >= at_least && tips.len() <= 2500, "{name}: {} tooltips", tips.len());
        assert!(tips.iter().all(|t| t.3.contains("n = ")), "{name}");
    }
    let text = svg(&figure(&results, &options, "stability-map-anti-phase"));
    assert!(
        tooltips(&text)
            .iter()
            .any(|t| t.3.starts_with("n = 5, ") && t.3.contains("unstable, σω up to 3.33 1/s"))
    );
}

// Studies issue, 7: study charts and the study report.

#[test]
fn a_one_axis_study_draws_peak_growth_and_onset_against_the_parameter() {
    let dir = tempfile::tempdir().unwrap();
    StudyFixture::one_axis().write(dir.path());
    let results = Results::load(dir.path()).unwrap();
    let all = figures(&results, &PlotOptions::default()).unwrap();
    let names: Vec<&str> = all.iter().map(Figure::name).collect();
    assert_eq!(names, ["study-peak-growth", "study-onset"]);
    for f in &all {
        assert_eq!(svg(f), svg(f), "{}: not deterministic", f.name());
    }
    let growth = &all[0];
    assert!(growth.caption().contains("rightmost root"), "{}", growth.caption());
    assert!(growth.caption().contains("log axis"), "{}", growth.caption());
    let text = svg(growth);
    // The study's values label the (log) axis.
    assert!(text.contains(">\n3e6\n<") && text.contains(">\n15e6\n<"), "axis values");
    assert!(text.contains(">\nki = ko (N/m)\n<"));
    assert!(all[1].caption().contains("anti-phase root"), "{}", all[1].caption());
    // plot_directory writes them into the study's charts/.
    let outcome = plot_directory(dir.path(), &PlotOptions::default()).unwrap();
    assert_eq!(outcome.written.len(), 4);
    assert!(dir.path().join("charts/study-onset.png").exists());
}

#[test]
fn a_two_axis_study_draws_the_worst_growth_map_with_its_zero_contour() {
    let dir = tempfile::tempdir().unwrap();
    StudyFixture::two_axes().write(dir.path());
    let results = Results::load(dir.path()).unwrap();
    let all = figures(&results, &PlotOptions::default()).unwrap();
    assert_eq!(all.iter().map(Figure::name).collect::<Vec<_>>(), ["study-map"]);
    let map = &all[0];
    assert!(map.caption().contains("The black line is σ = 0"), "{}", map.caption());
    assert!(map.caption().contains("first axis logarithmic"), "{}", map.caption());
    let text = svg(map);
    let contour = common_polylines(&text).iter().filter(|(c, ..)| c == "#202020").count();
    assert!(contour >= 2, "{contour}");
    assert_eq!(tooltips(&text).len(), 9);
}

#[test]
fn a_set_of_a_study_is_plotted_as_a_sweep_into_its_directory() {
    let dir = tempfile::tempdir().unwrap();
    StudyFixture::one_axis().write(dir.path());
    let options =
        PlotOptions { set: Some(2), formats: vec![judder_charts::Format::Svg], ..PlotOptions::default() };
    let outcome = plot_directory(dir.path(), &options).unwrap();
    assert_eq!(outcome.charts_dir, dir.path().join("sets/0002/charts"));
    assert!(outcome.charts_dir.join("fig6-growth.svg").exists());
    let options = ReportOptions { plot: options, ..ReportOptions::default() };
    let path = judder_charts::write_report(dir.path(), &options).unwrap();
    assert_eq!(path, dir.path().join("sets/0002/report.html"));
    // A set the study lacks, a set of a sweep: input errors.
    let err =
        plot_directory(dir.path(), &PlotOptions { set: Some(9), ..PlotOptions::default() }).unwrap_err();
    assert!(err.is_input() && err.to_string().contains("no set 9"), "{err}");
    let sweep = tempfile::tempdir().unwrap();
    SweepFixture::small().write(sweep.path());
    let err =
        plot_directory(sweep.path(), &PlotOptions { set: Some(0), ..PlotOptions::default() }).unwrap_err();
    assert!(err.is_input() && err.to_string().contains("study"), "{err}");
}

#[test]
fn the_study_report_has_its_axes_worst_cases_charts_and_a_section_per_set() {
    let dir = tempfile::tempdir().unwrap();
    let study = StudyFixture::one_axis();
    study.write(dir.path());
    let results = Results::load(dir.path()).unwrap();
    let html = report(&results, PlotOptions::default());
    assert!(html.contains("<h1>Hot-judder report: study pads</h1>"));
    let axes = section(&html, "axes");
    assert!(
        axes.contains("mechanical.ki, mechanical.ko (ki = ko)") && axes.contains("logarithmic"),
        "{axes}"
    );
    let worst = section(&html, "worst");
    assert_eq!(worst.matches("<tr class=\"worst").count(), study.sets().len());
    for k in 0..study.sets().len() {
        assert!(worst.contains(&format!("href=\"#set-{k:04}\"")), "link to set {k}");
        assert!(html.contains(&format!("id=\"set-{k:04}\"")), "section of set {k}");
    }
    let sets = section(&html, "sets");
    assert_eq!(sets.matches("<tr class=\"headline").count(), 3 * study.sets().len());
    assert!(html.contains("id=\"study-peak-growth\"") && html.contains("id=\"study-onset\""));
    // Self-contained: its links go to its own sections and the directory's files.
    for (i, _) in html.match_indices("href=\"") {
        let target = &html[i + 6..i + 6 + html[i + 6..].find('"').unwrap()];
        assert!(target.starts_with('#'), "{target}");
    }
    assert!(!html.contains("<script") && !html.contains("<link"));
}
