//! The page of `judder diff --html FILE`: the differences between two runs
//! as tables and, for each changed hot-spot number, its growth curves
//! (Fig. 6) of the old and the new run overlaid, as inline SVG.
//!
//! The page is a maud template (every spliced value escaped, as the
//! report); its only markup taken as is are the report's style sheet and
//! the charts' own SVG. The curves are read from each run's roots.csv
//! ([`SweepData::load`], verified against the manifest).

use std::path::Path;

use judder_model::Branch;
use judder_results::format::engineering;
use judder_results::{DiffReport, Run, SweepDiff, SweepRun};
use maud::{DOCTYPE, Markup, PreEscaped, html};
use plotters::prelude::*;

use crate::figure::DrawError;
use crate::figures::common::{Line, Panel, blank, extent, legend, padded};
use crate::style::{INK, PAIR};
use crate::{ChartError, SweepData};

/// Most charts on one page; the rest are named in a note.
pub const MAX_DIFF_CHARTS: usize = 24;

/// Size of one chart, px.
const SIZE: (u32, u32) = (1000, 560);

/// Writes the page of `report` (the comparison of `old` with `new`) to
/// `path`, atomically.
pub fn write_diff_page(
    path: &Path,
    old: &Run,
    new: &Run,
    report: &DiffReport,
    program: &str,
) -> Result<(), ChartError> {
    let page = render_diff_page(old, new, report, program)?;
    judder_io::atomic_write(path, page.as_bytes())?;
    Ok(())
}

/// The page of `report` as one self-contained HTML document.
pub fn render_diff_page(
    old: &Run,
    new: &Run,
    report: &DiffReport,
    program: &str,
) -> Result<String, ChartError> {
    let mut budget = MAX_DIFF_CHARTS;
    let mut sections = Vec::new();
    match (old, new, &report.sweep, &report.study) {
        (Run::Sweep(a), Run::Sweep(b), Some(d), _) => {
            sections.push(sweep_section(None, a, b, d, report.tolerances.hz, &mut budget)?);
        }
        (Run::Study(a), Run::Study(b), _, Some(d)) => {
            let values = |v: &[f64]| -> String {
                let pairs: Vec<String> =
                    d.keys.iter().zip(v).map(|(k, x)| format!("{k} = {}", engineering(*x, 6))).collect();
                pairs.join(", ")
            };
            sections.push(html! {
                h2 { "Sets" }
                p { (d.matched) " sets matched by " (d.keys.join(", ")) "; " (d.sets.len()) " of them differ." }
                @if !(d.added.is_empty() && d.removed.is_empty()) {
                    table { tr { th { "set" } th { "in" } th { "values" } }
                        @for s in &d.removed { tr { td { (s.index) } td { "old only (removed)" } td { (values(&s.values)) } } }
                        @for s in &d.added { tr { td { (s.index) } td { "new only (added)" } td { (values(&s.values)) } } }
                    }
                }
            });
            for set in &d.sets {
                let find = |run: &judder_results::StudyRun, index: usize| {
                    run.sets.iter().find(|(s, _)| s.index == index).map(|(_, r)| r.clone())
                };
                let (Some(x), Some(y)) = (find(a, set.old_index), find(b, set.new_index)) else { continue };
                let heading =
                    format!("Set {} → set {} ({})", set.old_index, set.new_index, values(&set.values));
                sections.push(sweep_section(
                    Some(heading),
                    &x,
                    &y,
                    &set.diff,
                    report.tolerances.hz,
                    &mut budget,
                )?);
            }
        }
        _ => {}
    }
    let title = format!("judder diff: {} → {}", report.old, report.new);
    let verdict = if report.changed {
        "Something changed beyond the tolerances."
    } else {
        "Nothing changed beyond the tolerances."
    };
    let tolerances = format!(
        "{} Hz for critical speeds and peak speeds, {} 1/s for peak growth",
        engineering(report.tolerances.hz, 3),
        engineering(report.tolerances.growth_per_s, 3)
    );
    let page = html! {
        (DOCTYPE)
        html lang="en" {
            head { meta charset="utf-8"; title { (title) } style { (PreEscaped(STYLE)) } }
            body { main {
                h1 { (title) }
                p.answer { b { (verdict) } }
                table.facts {
                    tr { th { "old" } td { (report.old) " (" (report.kind) ")" } }
                    tr { th { "new" } td { (report.new) } }
                    tr { th { "tolerances" } td { (tolerances) } }
                    tr { th { "made by" } td { (program) } }
                }
                @for s in &sections { (s) }
                @if budget == 0 {
                    p.note { "At most " (MAX_DIFF_CHARTS) " charts are drawn; the tables list every difference." }
                }
            } }
        }
    };
    Ok(page.into_string())
}

const STYLE: &str = include_str!("report.css");

/// The tables of one pair of sweeps and the charts of their changed
/// hot-spot numbers (as many as `budget` allows, which it spends).
fn sweep_section(
    heading: Option<String>,
    old: &SweepRun,
    new: &SweepRun,
    d: &SweepDiff,
    tol_hz: f64,
    budget: &mut usize,
) -> Result<Markup, ChartError> {
    let changed = d.changed_hot_spots();
    let mut charts = Vec::new();
    if !changed.is_empty() && *budget > 0 {
        let (a, b) = (SweepData::load(&old.dir)?, SweepData::load(&new.dir)?);
        for &n in changed.iter().take(*budget) {
            charts.push((n, growth_chart(n, &a, &b)?));
        }
        *budget -= charts.len();
    }
    let rows = d.band_rows(tol_hz);
    let value = |x: Option<f64>| x.map_or("-".to_owned(), |v| engineering(v, 7));
    Ok(html! {
        @if let Some(h) = &heading { h2 { (h) } }
        @if !d.changed() { p { "No differences beyond the tolerances." } }
        @if !d.parameters.is_empty() {
            h3 { "Parameters" }
            table.critical { tr { th { "key" } th { "old" } th { "new" } th { "change" } }
                @for p in &d.parameters {
                    tr { td { code { (p.key) } } td.num { (value(p.old)) } td.num { (value(p.new)) } td.num { (p.change_text()) } }
                }
            }
        }
        @if !(d.grid.is_empty() && d.settings.is_empty()) {
            h3 { "Grid and settings" }
            table.critical { tr { th { "what" } th { "old" } th { "new" } }
                @for g in d.grid.iter().chain(&d.settings) {
                    tr { td { (g.what) } td { (g.old_text()) } td { (g.new_text()) } }
                }
            }
        }
        @if !rows.is_empty() {
            h3 { "Bands and peaks" }
            table { tr { th { "N" } th { "branch" } th { "difference" } th { "old" } th { "new" } th { "change" } }
                @for r in &rows {
                    tr { td { (r.hot_spots) } td { (r.branch) } td { (r.what) } td { (r.old) } td { (r.new) } td.num { (r.change) } }
                }
            }
        }
        @for (n, svg) in &charts {
            figure id={ "n" (n) } {
                (PreEscaped(&svg[svg.find("<svg").unwrap_or(0)..]))
                figcaption {
                    b { "n = " (n) ": growth rate σω vs rotation speed, old vs new." }
                    " Anti-phase roots solid, in-phase dashed; the old run in blue, the new in orange. \
                      Gaps are cells whose strip could not be certified."
                }
            }
        }
    })
}

/// The growth curves of hot-spot number `n`, old and new overlaid, as SVG.
fn growth_chart(n: u32, old: &SweepData, new: &SweepData) -> Result<String, ChartError> {
    let name = format!("diff-n{n}");
    let error = |e: DrawError| ChartError::Draw { chart: name.clone(), message: e.0 };
    if !crate::font::register() {
        return Err(error(DrawError("the embedded font cannot be parsed".to_owned())));
    }
    let mut lines = Vec::new();
    for branch in [Branch::AntiPhase, Branch::InPhase] {
        for (data, colour, run) in [(old, PAIR[0], "old"), (new, PAIR[1], "new")] {
            let Some(series) = data.series.iter().find(|s| s.hot_spots == n && s.branch == branch) else {
                continue;
            };
            // One line per run of certified points.
            let mut label = format!("{run}, {}", branch.name());
            for run in series.points.split(|p| !p.certified).filter(|r| !r.is_empty()) {
                let points = run.iter().map(|p| (p.speed_hz, p.growth_per_s)).collect();
                lines.push(Line {
                    label: std::mem::take(&mut label),
                    points,
                    colour,
                    dashed: branch == Branch::InPhase,
                });
            }
        }
    }
    let x = extent(lines.iter().flat_map(|l| l.points.iter().map(|p| p.0))).unwrap_or((0.0, 1.0));
    let y =
        extent(lines.iter().flat_map(|l| l.points.iter().map(|p| p.1)).chain([0.0])).unwrap_or((0.0, 1.0));
    let title = format!("n = {n}: growth rate σω, old vs new");
    let mut text = String::new();
    {
        let root = SVGBackend::with_string(&mut text, SIZE).into_drawing_area();
        let draw = || -> Result<(), DrawError> {
            let theme = blank(&root)?;
            let panel = Panel::new(theme, "rotation speed f (Hz)", "growth rate σω (1/s)").title(&title);
            let (x, y) = (padded(x, 0.0, 0.0), padded(y, 0.05, 0.25));
            let mut chart = panel.lines(&root, x.clone(), y, &lines)?;
            chart.draw_series(LineSeries::new([(x.start, 0.0), (x.end, 0.0)], INK.stroke_width(1)))?;
            legend(&mut chart, theme, SeriesLabelPosition::UpperLeft)?;
            root.present()?;
            Ok(())
        };
        draw().map_err(&error)?;
    }
    Ok(text)
}
