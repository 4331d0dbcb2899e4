//! `judder report`: one self-contained HTML file of a results directory.
//!
//! The page is a maud template: every value spliced into it is escaped, the
//! only markup taken as is being the style sheet and the charts' own SVG.

use std::path::{Path, PathBuf};
use std::time::SystemTime;

use base64::Engine as _;
use base64::engine::general_purpose::STANDARD as BASE64;
use judder_io::ParamsDocument;
use judder_model::{DIFFUSIVITY, Group, ParamInfo, ParamKey, Params};
use judder_results::{Interval, Peak, RatesSpec};
use maud::{DOCTYPE, Markup, PreEscaped, html};

use crate::plot::run_parallel;
use crate::{ChartError, Figure, Format, PlotOptions, Results, SimData, SweepData, ThermalData, figures};

/// How the charts are inlined in the report.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ImageFormat {
    /// Base64 PNG images: look the same in every browser and in print.
    #[default]
    Png,
    /// Inline SVG: scalable; text in the viewer's DejaVu Sans, Verdana or
    /// sans-serif.
    Svg,
}

/// What goes into a report.
#[derive(Debug, Clone, PartialEq)]
pub struct ReportOptions {
    /// Branches and size of the charts (`formats` is not used).
    pub plot: PlotOptions,
    /// How the charts are inlined.
    pub images: ImageFormat,
    /// The program making the report, e.g. `judder 0.1.0`.
    pub program: String,
}

/// Reads the results in `dir` and writes `dir/report.html` atomically;
/// returns its path.
pub fn write_report(dir: &Path, options: &ReportOptions) -> Result<PathBuf, ChartError> {
    let results = Results::load(dir)?;
    let html = render_report(&results, options, SystemTime::now())?;
    let path = dir.join("report.html");
    judder_io::atomic_write(&path, html.as_bytes())?;
    Ok(path)
}

/// The report of `results` as one HTML document with every chart inlined
/// and no external reference; `now` is the time it states it was made
/// (RFC 3339, UTC, to the second).
pub fn render_report(
    results: &Results,
    options: &ReportOptions,
    now: SystemTime,
) -> Result<String, ChartError> {
    let figures = figures(results, &options.plot);
    let format = match options.images {
        ImageFormat::Png => Format::Png,
        ImageFormat::Svg => Format::Svg,
    };
    let images = run_parallel(&figures, |f| f.render(format))?;

    let title = match (&results.sweep, &results.sim) {
        (Some(s), _) => format!("Hot-judder report: sweep {}", s.summary.sweep.name),
        (None, Some(s)) => format!("Hot-judder report: simulation at {} Hz", s.summary.speed_hz),
        (None, None) => format!("Hot-judder report: {}", results.dir.display()),
    };
    let mut facts = vec![
        ("report", format!("{} on {}", options.program, utc(now))),
        ("results directory", results.dir.display().to_string()),
    ];
    if let Some(s) = &results.sweep {
        facts.extend(sweep_facts(s, &results.dir));
    }
    if let Some(t) = &results.thermal {
        facts.extend(thermal_facts(t, &results.dir));
    }
    if let Some(s) = &results.sim {
        facts.extend(sim_facts(s, &results.dir));
    }
    let page = html! {
        (DOCTYPE)
        html lang="en" {
            head {
                meta charset="utf-8";
                title { (title) }
                style { (PreEscaped(STYLE)) }
            }
            body { main {
                h1 { (title) }
                section id="provenance" {
                    h2 { "Provenance" }
                    table.facts {
                        @for (name, value) in &facts { tr { th { (name) } td { (value) } } }
                    }
                }
                @if let Some(s) = &results.sweep {
                    (params_table(&s.summary.params))
                    (bands_table(s))
                }
                @if let Some(s) = &results.sim { (sim_table(s)) }
                section id="charts" {
                    h2 { "Charts" }
                    @for (figure, image) in figures.iter().zip(&images) { (chart(figure, image, options.images)) }
                }
            } }
        }
    };
    let mut text = page.into_string();
    text.push('\n');
    Ok(text)
}

/// The report's style sheet, inlined.
const STYLE: &str = include_str!("report.css");

/// One chart: the image (base64 PNG or the SVG itself) and its caption.
fn chart(figure: &Figure, image: &[u8], images: ImageFormat) -> Markup {
    html! {
        figure id=(figure.name()) {
            @match images {
                ImageFormat::Png => {
                    @let src = format!("data:image/png;base64,{}", BASE64.encode(image));
                    img alt=(figure.title()) width=(figure.size().width) height=(figure.size().height) src=(src);
                }
                ImageFormat::Svg => {
                    @let svg = String::from_utf8_lossy(image);
                    (PreEscaped(&svg[svg.find("<svg").unwrap_or(0)..]))
                }
            }
            figcaption { b { (figure.title()) "." } " " (figure.caption()) }
        }
    }
}

/// `time` as RFC 3339 in UTC, to the second: `2025-12-13T11:11:04Z`.
fn utc(time: SystemTime) -> String {
    humantime::format_rfc3339_seconds(time).to_string()
}

/// When `path` was last modified, or "unknown".
fn modified(path: &Path) -> String {
    std::fs::metadata(path).and_then(|m| m.modified()).map_or_else(|_| "unknown".to_owned(), utc)
}

fn sweep_facts(s: &SweepData, dir: &Path) -> Vec<(&'static str, String)> {
    let m = &s.summary;
    let sw = &m.sweep;
    let work = &m.counts.work;
    let rates = match RatesSpec::of_definition(&sw.definition).unwrap_or_default() {
        RatesSpec::Fixed { alpha, beta } => format!("fixed: α = {alpha}, β = {beta}"),
        RatesSpec::Thermal { braking_time_s, refine } => {
            format!(
                "Section 2 thermal model at each speed (braking time {braking_time_s} s, refinement {refine})"
            )
        }
    };
    let threads = if m.run.threads == 1 { "thread" } else { "threads" };
    let resumed = match m.run.resumed_units {
        0 => String::new(),
        units => format!(", {units} units resumed"),
    };
    vec![
        ("sweep", format!("{} (results of {})", sw.name, m.program)),
        ("sweep file SHA-256", sw.file_sha256.clone()),
        ("results fingerprint", sw.fingerprint.clone()),
        (
            "grid",
            format!(
                "{} speeds, {}–{} Hz × {} hot-spot numbers = {} cells",
                sw.speeds, sw.speed_range_hz[0], sw.speed_range_hz[1], sw.hot_spot_numbers, work.cells
            ),
        ),
        ("thermal rates", rates),
        (
            "roots",
            format!(
                "{} written; {} of {} cells certified; {} thermal roots missing from the σ region; {} branch \
                 discontinuities",
                m.counts.roots,
                work.cells - work.uncertified_cells,
                work.cells,
                work.missing_thermal_roots,
                m.counts.bands.branch_discontinuities
            ),
        ),
        ("sweep finished", modified(&dir.join("summary.json"))),
        ("wall time", format!("{:.2} s on {} {threads}{resumed}", m.run.wall_time_s, m.run.threads)),
    ]
}

fn thermal_facts(t: &ThermalData, dir: &Path) -> Vec<(&'static str, String)> {
    let last = t.samples[t.samples.len() - 1];
    let run = format!(
        "{:.3} s{}; at the end: inner face {:.1} K, outer face {:.1} K, mean {:.1} K, thickness {:.6} mm",
        last.t_s,
        crate::figures::thermal_speed_note(t),
        last.surface_inner_k,
        last.surface_outer_k,
        last.mean_k,
        1e3 * last.thickness_m
    );
    vec![("thermal run", run), ("thermal run written", modified(&dir.join("thermal.csv")))]
}

fn sim_facts(s: &SimData, dir: &Path) -> Vec<(&'static str, String)> {
    let m = &s.summary;
    vec![
        ("simulation", format!("{} Hz for {} s (Runge–Kutta–Gill)", m.speed_hz, m.duration_s)),
        ("simulation written", modified(&dir.join("simulation.json"))),
    ]
}

/// One row of the parameters table: a value given and the paper's.
struct ParamRow {
    info: &'static ParamInfo,
    value: f64,
    paper: f64,
}

impl ParamRow {
    fn changed(&self) -> bool {
        (self.value - self.paper).abs() > 1e-12 * self.paper.abs().max(f64::MIN_POSITIVE)
    }
}

fn params_table(params: &ParamsDocument) -> Markup {
    let paper_kappa = Params::paper().thermal.diffusivity();
    let groups: Vec<(Group, Vec<ParamRow>)> = [Group::Mechanical, Group::Thermal]
        .into_iter()
        .map(|group| {
            let mut rows: Vec<ParamRow> = ParamKey::in_group(group)
                .filter_map(|k| {
                    Some(ParamRow { info: k.info(), value: params.get(k)?, paper: k.info().paper })
                })
                .collect();
            if group == Group::Thermal
                && let Some(value) = params.kappa()
            {
                rows.push(ParamRow { info: &DIFFUSIVITY, value, paper: paper_kappa });
            }
            (group, rows)
        })
        .collect();
    let changed = groups.iter().flat_map(|(_, rows)| rows).filter(|row| row.changed()).count();
    let note = match changed {
        0 => "Every value is the paper's (Tables 1 and 2).".to_owned(),
        1 => "1 value differs from the paper's (highlighted).".to_owned(),
        n => format!("{n} values differ from the paper's (highlighted)."),
    };
    html! {
        section id="parameters" {
            h2 { "Parameters" }
            p.note { (note) }
            table.params {
                tr { th { "symbol" } th { "meaning" } th { "unit" } th { "value" } th { "paper" } th { "vs paper" } }
                @for (group, rows) in &groups {
                    tr { th colspan="6" { (group.name()) " (" (group.source()) ")" } }
                    @for row in rows {
                        tr class=[row.changed().then_some("changed")] {
                            td { (row.info.symbol) } td { (row.info.meaning) } td { (row.info.unit) }
                            td.num { (number(row.value)) } td.num { (number(row.paper)) }
                            td { @if row.changed() { "changed" } }
                        }
                    }
                }
            }
        }
    }
}

/// A parameter value: plain between 0.001 and 100 000 (and for whole
/// numbers), else in scientific notation, always the shortest text that
/// reads back as the same number.
fn number(x: f64) -> String {
    if x == 0.0 || (1e-3..1e5).contains(&x.abs()) || (x.fract() == 0.0 && x.abs() < 1e5) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

fn interval_text(i: &Interval) -> String {
    let end = |v: Option<f64>, edge: &str| v.map_or(edge.to_owned(), |f| format!("{f:.4}"));
    format!("{}–{}", end(i.from_hz, "start"), end(i.to_hz, "end"))
}

fn peak_text(p: &Peak) -> String {
    format!("{:.4} 1/s at {:.4} Hz ({:.1} Hz)", p.growth_per_s, p.speed_hz, p.frequency_hz)
}

fn bands_table(s: &SweepData) -> Markup {
    let num = |v: Option<f64>, digits: usize| v.map_or("–".to_owned(), |x| format!("{x:.digits$}"));
    html! {
        section id="bands" {
            h2 { "Unstable bands and growth peaks" }
            p.note {
                "Every row of bands.json: for each hot-spot number n and thermal branch, the speed intervals \
                 where the root is unstable (critical speeds in Hz; start/end: the interval reaches the edge of \
                 the speed grid), the largest growth rate σω over the grid with its speed and judder frequency, \
                 and every interior growth maximum."
            }
            table.bands {
                tr {
                    th { "n" } th { "branch" } th { "unstable speed bands (Hz)" } th { "peak growth σω (1/s)" }
                    th { "at speed (Hz)" } th { "judder frequency (Hz)" }
                    th { "interior peaks: σω at speed (judder frequency)" }
                }
                @for band in &s.bands.bands {
                    @let intervals: Vec<String> = band.unstable.iter().map(interval_text).collect();
                    @let peaks: Vec<String> = band.peaks.iter().map(peak_text).collect();
                    tr class=(if band.unstable.is_empty() { "band" } else { "band unstable" })
                        data-hot-spots=(band.hot_spots) data-branch=(band.branch) {
                        td.num { (band.hot_spots) }
                        td.nowrap { (band.branch) }
                        td { @if intervals.is_empty() { "stable" } @else { (intervals.join(", ")) } }
                        td.num { (num(band.peak.map(|p| p.growth_per_s), 4)) }
                        td.num { (num(band.peak.map(|p| p.speed_hz), 4)) }
                        td.num { (num(band.peak.map(|p| p.frequency_hz), 1)) }
                        td { (peaks.join("; ")) }
                    }
                }
            }
        }
    }
}

fn sim_table(s: &SimData) -> Markup {
    let m = &s.summary;
    html! {
        section id="simulation" {
            h2 { "Simulation against the linear analysis" }
            table.sim {
                tr { th {} th { "simulation" } th { "linear analysis (rightmost root)" } }
                tr {
                    th { "growth rate σω (1/s)" }
                    td.num { (format!("{:.6}", m.growth_per_s)) } td.num { (format!("{:.6}", m.linear.growth_per_s)) }
                }
                tr {
                    th { "judder frequency (Hz)" }
                    td.num { (format!("{:.4}", m.peak_frequency_hz)) }
                    td.num { (format!("{:.4}", m.linear.frequency_hz)) }
                }
                tr { th { "hot spots" } td.num { (m.hot_spots) } td.num { (m.linear.hot_spots) } }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parameter_numbers() {
        assert_eq!(number(1.9e6), "1.9e6");
        assert_eq!(number(9.34e-10), "9.34e-10");
        assert_eq!(number(2830.0), "2830");
        assert_eq!(number(0.22), "0.22");
        assert_eq!(number(221.0), "221");
    }
}
