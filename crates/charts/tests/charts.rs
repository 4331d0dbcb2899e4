//! Every chart renders as well-formed SVG and as a PNG of its size, draws
//! what it says, and is deterministic.

mod common;

use judder_charts::{
    Branches, ChartError, Figure, Format, PlotOptions, Results, Size, figures, plot_directory,
};

use common::{SweepFixture, png_size, rerecord, sim_into, thermal_into};
use judder_results::{ResultsError, SWEEP_RUN, THERMAL_RUN};

/// A directory with a small thermal-rates sweep, a thermal run and a
/// simulation.
fn everything() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    SweepFixture { thermal_rates: true, ..SweepFixture::small() }.write(dir.path());
    thermal_into(dir.path());
    sim_into(dir.path());
    dir
}

fn svg_of(figure: &Figure) -> String {
    String::from_utf8(figure.render(Format::Svg).unwrap()).unwrap()
}

fn all(results: &Results) -> Vec<Figure<'_>> {
    figures(results, &PlotOptions::default()).unwrap()
}

#[test]
fn every_chart_is_well_formed_svg_and_a_png_of_its_size() {
    let dir = everything();
    let results = Results::load(dir.path()).unwrap();
    let figures = all(&results);
    let names: Vec<&str> = figures.iter().map(Figure::name).collect();
    assert_eq!(
        names,
        [
            "fig6-growth",
            "stability-map",
            "stability-map-anti-phase",
            "campbell",
            "root-locus",
            "sweep-rates",
            "fig2-surface-temperature",
            "fig3-mean-temperature",
            "fig4-thickness",
            "thermal-rates",
            "fig7-waveform",
            "fig8-spectrum",
            "fig9-expansion",
            "fig10-hot-spots",
        ]
    );
    for figure in &figures {
        assert_eq!(figure.size(), Size::REPORT);
        let svg = svg_of(figure);
        let doc = roxmltree::Document::parse(&svg).unwrap_or_else(|e| panic!("{}: {e}", figure.name()));
        let root = doc.root_element();
        assert_eq!(root.tag_name().name(), "svg");
        assert_eq!(root.attribute("width"), Some("1000"), "{}", figure.name());
        assert_eq!(root.attribute("height"), Some("640"));
        // Something drawn besides the background, and the title as text.
        assert!(
            root.descendants().filter(|n| n.has_tag_name("polyline") || n.has_tag_name("polygon")).count()
                > 0
        );
        let texts: String =
            root.descendants().filter(|n| n.has_tag_name("text")).filter_map(|n| n.text()).collect();
        assert!(texts.contains(figure.title()), "{}: title missing", figure.name());
        assert!(!figure.caption().is_empty());
        for text in [figure.title(), figure.caption()] {
            assert!(!text.contains(['{', '}']), "{}: template not filled: {text}", figure.name());
            assert!(!text.contains("  "), "{}: a gap in {text}", figure.name());
        }

        let png = figure.render(Format::Png).unwrap();
        assert_eq!(png_size(&png), (1000, 640), "{}", figure.name());
        let small = Figure::with_size(figures_of(&results, figure.name()), Size { width: 640, height: 400 });
        assert_eq!(png_size(&small.render(Format::Png).unwrap()), (640, 400));
    }
}

fn figures_of<'a>(results: &'a Results, name: &str) -> Figure<'a> {
    all(results).into_iter().find(|f| f.name() == name).unwrap_or_else(|| panic!("no figure {name}"))
}

/// The polylines of an SVG, as (stroke colour, stroke width, points).
fn polylines(svg: &str) -> Vec<(String, String, usize)> {
    let doc = roxmltree::Document::parse(svg).unwrap();
    doc.descendants()
        .filter(|n| n.has_tag_name("polyline"))
        .map(|n| {
            let points = n.attribute("points").unwrap_or("").split_whitespace().count();
            (
                n.attribute("stroke").unwrap_or("").to_uppercase(),
                n.attribute("stroke-width").unwrap_or("").to_owned(),
                points,
            )
        })
        .collect()
}

#[test]
fn fig6_draws_one_curve_per_hot_spot_number() {
    let dir = tempfile::tempdir().unwrap();
    SweepFixture::small().write(dir.path());
    let results = Results::load(dir.path()).unwrap();
    assert_eq!(results.sweep.as_ref().unwrap().hot_spot_range(), (9, 11));
    let options = PlotOptions { branches: Branches::AntiPhase, ..PlotOptions::default() };
    let svg = svg_of(&figures(&results, &options).unwrap()[0]);
    // Three hot-spot numbers: each in its own colour, one polyline through
    // all 101 speeds of the grid.
    let lines = polylines(&svg);
    let curves: Vec<&(String, String, usize)> = lines.iter().filter(|l| l.2 == 101).collect();
    assert_eq!(curves.len(), 3, "{curves:?}");
    let mut colours: Vec<&str> = curves.iter().map(|l| l.0.as_str()).collect();
    colours.sort_unstable();
    colours.dedup();
    assert_eq!(colours.len(), 3, "one colour per n");
    // Both branches: the in-phase curves are dashed, many short polylines
    // in the colour of each solid anti-phase curve.
    let svg = svg_of(&figures_of(&results, "fig6-growth"));
    let lines = polylines(&svg);
    for colour in colours {
        let solid = lines.iter().filter(|(c, _, points)| c == colour && *points == 101).count();
        let dashes = lines.iter().filter(|(c, _, points)| c == colour && *points < 10).count();
        assert_eq!(solid, 1, "{colour}");
        assert!(dashes > 10, "{colour}: {dashes} dashes");
    }
    // The n = 10 peak at 41.39 Hz is labelled with its judder frequency.
    assert!(svg.contains("n = 10 · 414.1 Hz"), "peak label");
}

#[test]
fn the_stability_map_draws_the_zero_contour_of_the_anti_phase_roots() {
    let dir = tempfile::tempdir().unwrap();
    SweepFixture::small().write(dir.path());
    let results = Results::load(dir.path()).unwrap();
    let map = figures_of(&results, "stability-map-anti-phase");
    let svg = svg_of(&map);
    // Over 39–44 Hz the anti-phase n = 9 root is stable (its band starts at
    // 44.36 Hz), n = 10 becomes unstable at 39.93 Hz and n = 11 is unstable
    // throughout: the σ = 0 boundary is drawn, black, 2 px.
    let contour = polylines(&svg).iter().filter(|(c, w, _)| c == "#202020" && w == "2").count();
    assert!(contour > 0, "no σ = 0 boundary");
    assert!(svg.contains(">\nσ = 0\n<"), "no legend for the boundary");
    assert!(map.caption().contains("The black line is σ = 0"), "{}", map.caption());
}

#[test]
fn charts_are_deterministic() {
    let dir = everything();
    let a = Results::load(dir.path()).unwrap();
    let b = Results::load(dir.path()).unwrap();
    for (fa, fb) in all(&a).iter().zip(all(&b).iter()) {
        assert_eq!(fa.render(Format::Svg).unwrap(), fb.render(Format::Svg).unwrap(), "{}", fa.name());
        assert_eq!(fa.render(Format::Png).unwrap(), fb.render(Format::Png).unwrap(), "{}", fa.name());
    }
}

#[test]
fn plot_directory_writes_every_chart_in_each_format() {
    let dir = everything();
    let options = PlotOptions { formats: vec![Format::Png], ..PlotOptions::default() };
    let outcome = plot_directory(dir.path(), &options).unwrap();
    assert_eq!(outcome.charts_dir, dir.path().join("charts"));
    assert_eq!(outcome.written.len(), 14);
    assert!(outcome.written.iter().all(|p| p.extension().unwrap() == "png" && p.exists()));
    let first = std::fs::read(&outcome.written[0]).unwrap();
    let again = plot_directory(dir.path(), &PlotOptions::default()).unwrap();
    assert_eq!(again.written.len(), 28);
    assert_eq!(std::fs::read(dir.path().join("charts/fig6-growth.png")).unwrap(), first);
    let leftovers = std::fs::read_dir(&outcome.charts_dir)
        .unwrap()
        .filter(|e| e.as_ref().unwrap().file_name().to_string_lossy().starts_with('.'));
    assert_eq!(leftovers.count(), 0, "temporary files left behind");
}

#[test]
fn missing_and_malformed_results_are_input_errors_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let err = Results::load(dir.path()).unwrap_err();
    assert!(matches!(err, ChartError::NoResults { .. }) && err.is_input(), "{err}");
    assert!(err.to_string().contains(&dir.path().display().to_string()));

    let err = Results::load(&dir.path().join("nowhere")).unwrap_err();
    assert!(matches!(err, ChartError::Results(ResultsError::Read { .. })) && err.is_input(), "{err}");

    SweepFixture::small().write(dir.path());
    let roots = dir.path().join("roots.csv");
    let text = std::fs::read_to_string(&roots).unwrap();
    // Changed after the run wrote it: the manifest refuses it, naming it.
    std::fs::write(&roots, text.replacen("anti-phase", "sideways", 1)).unwrap();
    let message = Results::load(dir.path()).unwrap_err().to_string();
    assert!(message.contains("roots.csv") && message.contains("changed"), "{message}");
    // Malformed as written (recorded by the manifest): the reader names the
    // file, the line and the field.
    rerecord(dir.path(), SWEEP_RUN);
    let err = Results::load(dir.path()).unwrap_err();
    let message = err.to_string();
    assert!(err.is_input() && message.contains("roots.csv") && message.contains("line 2"), "{message}");
    // The σ of the first in-phase row (line 3) is not a number.
    std::fs::write(&roots, text.replace(",in-phase,", ",in-phase,x")).unwrap();
    rerecord(dir.path(), SWEEP_RUN);
    let message = Results::load(dir.path()).unwrap_err().to_string();
    assert!(
        message.contains("roots.csv") && message.contains("line 3") && message.contains("sigma"),
        "{message}"
    );
    std::fs::write(&roots, &text).unwrap();
    rerecord(dir.path(), SWEEP_RUN);

    let summary = dir.path().join("summary.json");
    std::fs::write(&summary, "{\"schema_version\": 1").unwrap();
    rerecord(dir.path(), SWEEP_RUN);
    let err = Results::load(dir.path()).unwrap_err();
    assert!(err.is_input() && err.to_string().contains("summary.json"), "{err}");
    std::fs::remove_file(&summary).unwrap();
    assert_missing(Results::load(dir.path()), "summary.json");

    std::fs::remove_file(&roots).unwrap();
    assert_missing(Results::load(dir.path()), "roots.csv");
}

/// `loaded` failed because the file `name` is missing, and says so.
fn assert_missing(loaded: Result<Results, ChartError>, name: &str) {
    let err = loaded.unwrap_err();
    assert!(matches!(err, ChartError::Results(ResultsError::Missing { .. })), "{err}");
    assert!(err.is_input() && err.to_string().contains(name), "{err}");
}

#[test]
fn malformed_thermal_and_simulation_files_are_named() {
    let dir = tempfile::tempdir().unwrap();
    thermal_into(dir.path());
    std::fs::write(dir.path().join("thermal.csv"), "t_s,mean_k\n0,293\n").unwrap();
    rerecord(dir.path(), THERMAL_RUN);
    let err = Results::load(dir.path()).unwrap_err();
    assert!(err.to_string().contains("thermal.csv") && err.to_string().contains("surface_inner_k"), "{err}");

    let dir = tempfile::tempdir().unwrap();
    sim_into(dir.path());
    std::fs::remove_file(dir.path().join("hotspots.csv")).unwrap();
    assert_missing(Results::load(dir.path()), "hotspots.csv");
}

/// The cells of the small sweep (speed index, n) written uncertified: at
/// 41.0–41.25 Hz for n = 10 (across its growth peak), the first three
/// speeds for n = 11, and 42.0–42.45 Hz for n = 9.
fn uncertified_cells() -> Vec<(usize, u32)> {
    let mut cells: Vec<(usize, u32)> = (40..46).map(|k| (k, 10)).collect();
    cells.extend((0..3).map(|k| (k, 11)));
    cells.extend((60..70).map(|k| (k, 9)));
    cells
}

/// The hollow markers (`<circle fill="none">`) of an SVG in `stroke`.
fn hollow_circles(svg: &str, stroke: &str) -> usize {
    let doc = roxmltree::Document::parse(svg).unwrap();
    doc.descendants()
        .filter(|n| n.has_tag_name("circle") && n.attribute("fill") == Some("none"))
        .filter(|n| n.attribute("stroke").is_some_and(|s| s.eq_ignore_ascii_case(stroke)))
        .count()
}

#[test]
fn uncertified_cells_are_drawn_grey_with_a_key_entry() {
    const GREY: &str = "#737373";
    let dir = tempfile::tempdir().unwrap();
    SweepFixture { uncertified: uncertified_cells(), ..SweepFixture::small() }.write(dir.path());
    let results = Results::load(dir.path()).unwrap();
    let clean = tempfile::tempdir().unwrap();
    SweepFixture::small().write(clean.path());
    let certified = Results::load(clean.path()).unwrap();

    // The map: grey cells and the key entry; none in a certified sweep.
    for name in ["stability-map", "stability-map-anti-phase"] {
        let figure = figures_of(&results, name);
        let svg = svg_of(&figure);
        let grey = format!("fill=\"{GREY}\"");
        assert!(svg.to_uppercase().contains(&grey.to_uppercase()), "{name}: no grey cell");
        assert!(svg.contains(">\nnot certified\n<"), "{name}: no key entry");
        assert!(figure.caption().contains("could not be certified"), "{name}: {}", figure.caption());
        let figure = figures_of(&certified, name);
        let svg = svg_of(&figure);
        assert!(
            !svg.to_uppercase().contains(&grey.to_uppercase()) && !svg.contains("not certified"),
            "{name}"
        );
        assert!(!figure.caption().contains("could not be certified"), "{name}: {}", figure.caption());
    }
    // Fig. 6: a hollow grey marker per uncertified root (both branches of
    // each cell) plus the key's, and the n = 10 curve broken around them.
    let svg = svg_of(&figures_of(&results, "fig6-growth"));
    assert_eq!(hollow_circles(&svg, GREY), 2 * uncertified_cells().len() + 1);
    assert!(svg.contains(">\nnot certified\n<"));
    let anti_phase = PlotOptions { branches: Branches::AntiPhase, ..PlotOptions::default() };
    let anti_phase_svg = svg_of(&figures(&results, &anti_phase).unwrap()[0]);
    let mut runs: Vec<usize> = polylines(&anti_phase_svg).iter().map(|l| l.2).filter(|&p| p > 20).collect();
    runs.sort_unstable();
    // n = 9 and n = 11 around theirs, n = 10 in 40 and 55 speeds.
    assert!(
        runs.contains(&40) && runs.contains(&55),
        "the n = 10 curve around its uncertified cells: {runs:?}"
    );
    let svg = svg_of(&figures_of(&certified, "fig6-growth"));
    assert_eq!(hollow_circles(&svg, GREY), 0);
    assert!(!svg.contains("not certified"));
    // The Campbell diagram: the unstable uncertified roots hollow and grey.
    let svg = svg_of(&figures_of(&results, "campbell"));
    assert!(hollow_circles(&svg, GREY) > 1 && svg.contains(">\nnot certified\n<"));
    let svg = svg_of(&figures_of(&certified, "campbell"));
    assert!(hollow_circles(&svg, GREY) == 0 && !svg.contains("not certified"));
}

#[test]
fn the_sweep_fixtures_are_consistent() {
    // The bands of the fixtures agree with their rows, so the charts' tests
    // check the charts against what a sweep would write.
    for sweep in [SweepFixture::small(), SweepFixture::paper_like()] {
        let rows = sweep.rows();
        for band in sweep.bands().iter().filter(|b| b.branch != "rightmost") {
            let series =
                rows.iter().filter(|r| r.hot_spots == band.hot_spots && r.branch.name() == band.branch);
            for row in series {
                let inside = band.unstable.iter().any(|i| {
                    i.from_hz.is_none_or(|f| row.speed_hz > f) && i.to_hz.is_none_or(|t| row.speed_hz < t)
                });
                assert_eq!(
                    inside,
                    row.growth_per_s > 0.0,
                    "{}: n = {} {} at {} Hz",
                    sweep.name,
                    band.hot_spots,
                    band.branch,
                    row.speed_hz
                );
            }
        }
    }
    let sweep = SweepFixture::small();
    assert_eq!(sweep.rows().len(), 101 * 3 * 2);
    let n10 = sweep.bands().into_iter().find(|b| b.hot_spots == 10 && b.branch == "anti-phase").unwrap();
    let peak = n10.peak.unwrap();
    assert_eq!(n10.peaks, [peak]);
    assert!((peak.speed_hz - 41.39).abs() < 1e-3 && (peak.frequency_hz - 414.14).abs() < 1e-6, "{peak:?}");
    assert!(n10.unstable.len() == 1 && n10.unstable[0].to_hz.is_none());
    // The paper-like sweep: n = 5 anti-phase peaks highest, 3.33 1/s near
    // 82.8 Hz, as the paper sweep does (3.33 1/s at 82.79 Hz).
    let paper = SweepFixture::paper_like();
    let top = paper
        .bands()
        .into_iter()
        .filter(|b| b.branch != "rightmost")
        .max_by(|a, b| a.peak.unwrap().growth_per_s.total_cmp(&b.peak.unwrap().growth_per_s))
        .unwrap();
    let peak = top.peak.unwrap();
    assert_eq!((top.hot_spots, top.branch.as_str()), (5, "anti-phase"));
    assert!((peak.growth_per_s - 3.33).abs() < 0.02 && (peak.speed_hz - 82.8).abs() < 0.5, "{peak:?}");
    assert!(paper.rows().iter().any(|r| r.branch == judder_model::Branch::Mechanical));
}
