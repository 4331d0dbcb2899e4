//! The HTML report: self-contained, every row of bands.json, changed
//! parameters highlighted, tooltips in SVG and in the PNG image maps.

mod common;

use std::time::{Duration, SystemTime};

use judder_charts::{ImageFormat, PlotOptions, ReportOptions, Results, render_report, write_report};
use judder_results::format::engineering;

use common::{SweepFixture, sim_into};

fn options(images: ImageFormat) -> ReportOptions {
    ReportOptions { plot: PlotOptions::default(), images, program: "judder test".into() }
}

const NOW: Duration = Duration::from_secs(1_765_624_264);

#[test]
fn the_report_has_every_band_row_and_no_external_reference() {
    let dir = tempfile::tempdir().unwrap();
    SweepFixture::small().write(dir.path());
    sim_into(dir.path());
    let results = Results::load(dir.path()).unwrap();
    let html = render_report(&results, &options(ImageFormat::Png), SystemTime::UNIX_EPOCH + NOW).unwrap();
    let bands = &results.sweep.as_ref().unwrap().bands.bands;
    assert_eq!(bands.len(), 9);
    assert_eq!(html.matches("<tr class=\"band").count(), bands.len());
    for band in bands {
        let marker = format!("data-hot-spots=\"{}\" data-branch=\"{}\"", band.hot_spots, band.branch);
        let start = html.find("<tr class=\"band").unwrap();
        let start = start + html[start..].find(&marker).unwrap_or_else(|| panic!("no row for {marker}"));
        let row = &html[start..start + html[start..].find("</tr>").unwrap()];
        let peak = band.peak.unwrap();
        assert!(
            row.contains(&engineering(peak.growth_per_s, 4)) && row.contains(&engineering(peak.speed_hz, 6)),
            "{row}"
        );
        for interval in &band.unstable {
            if let Some(edge) = interval.to_hz {
                assert!(row.contains(&engineering(edge, 5)), "{row}");
            }
        }
    }
    // Provenance.
    let summary = &results.sweep.as_ref().unwrap().summary;
    assert!(html.contains(&summary.sweep.file_sha256));
    assert!(html.contains("judder test on 2025-12-13T11:11:04Z"), "the report's date");
    assert!(html.contains("0.25 s on 1 thread"));
    // Every chart inline, nothing fetched: fig6, two maps, Campbell, root
    // locus, Figs. 7–10.
    assert_eq!(html.matches("<img ").count(), 9);
    assert_eq!(html.matches("src=\"").count(), html.matches("src=\"data:image/png;base64,").count());
    for external in ["http://", "https://", "<link", "<script"] {
        assert!(!html.contains(external), "{external}");
    }
    // Links only to the report's own charts and sections, and to the
    // directory's own files (the spreadsheet exports).
    for (i, _) in html.match_indices("href=\"") {
        let target = &html[i + 6..i + 6 + html[i + 6..].find('"').unwrap()];
        assert!(
            target.starts_with('#') || ["critical_speeds.csv", "peaks.csv"].contains(&target),
            "{target}"
        );
        if let Some(id) = target.strip_prefix('#') {
            assert!(html.contains(&format!("id=\"{id}\"")), "a link to {id}, which is not in the page");
        }
    }
    // The PNG charts' tooltips: image maps of their marks.
    assert!(
        html.contains("usemap=\"#tips-fig6-growth\"") && html.contains("<map name=\"tips-fig6-growth\">")
    );
    assert!(html.contains("<area shape=\"circle\""), "peak areas");
    assert!(html.contains("<area shape=\"rect\""), "map run areas");
    // The simulation against the linear analysis.
    assert!(html.contains("1.69407"));
    // Every value is the paper's.
    assert!(!html.contains("class=\"changed\""));
}

#[test]
fn changed_parameters_are_highlighted() {
    let dir = tempfile::tempdir().unwrap();
    let mut params = judder_model::Params::paper();
    params.mechanical.ki = 5e6;
    let sweep = SweepFixture {
        name: "soft".into(),
        from_hz: 40.0,
        to_hz: 42.0,
        step_hz: 0.5,
        hot_spots: 10..=10,
        params,
        ..SweepFixture::small()
    };
    sweep.write(dir.path());
    let path = write_report(dir.path(), &options(ImageFormat::Svg)).unwrap();
    assert_eq!(path, dir.path().join("report.html"));
    let html = std::fs::read_to_string(path).unwrap();
    let changed: Vec<&str> =
        html.match_indices("<tr class=\"changed\">").map(|(i, _)| &html[i..i + 120]).collect();
    assert_eq!(changed.len(), 1, "{changed:?}");
    assert!(changed[0].contains("<td>ki</td>"), "{}", changed[0]);
    assert!(html.contains("1 value differs from the paper's (highlighted)."));
    // Inline SVG charts, each well-formed, with their tooltips.
    let svgs: Vec<&str> = html.split("<svg ").skip(1).map(|s| &s[..s.find("</svg>").unwrap()]).collect();
    assert_eq!(svgs.len(), 5);
    for svg in svgs {
        let text = format!("<svg {svg}</svg>");
        let doc = roxmltree::Document::parse(&text).unwrap();
        assert!(doc.descendants().any(|n| n.has_tag_name("title")), "no tooltip");
    }
}

#[test]
fn the_report_escapes_what_it_quotes() {
    let dir = tempfile::tempdir().unwrap();
    SweepFixture { name: r#"a<b & "c""#.into(), ..SweepFixture::small() }.write(dir.path());
    let results = Results::load(dir.path()).unwrap();
    let html = render_report(&results, &options(ImageFormat::Svg), SystemTime::UNIX_EPOCH + NOW).unwrap();
    assert!(html.contains("<title>Hot-judder report: sweep a&lt;b &amp; &quot;c&quot;</title>"), "title");
    assert!(html.contains("<td>a&lt;b &amp; &quot;c&quot; (results of judder 0.1.0)</td>"), "provenance");
    assert!(!html.contains("a<b"));
    assert!(html.contains("judder test on 2025-12-13T11:11:04Z"), "the report's date");
}
