//! `judder report`: one self-contained HTML file of a results directory.
//!
//! The page is a maud template: every value spliced into it is escaped, the
//! only markup taken as is being the style sheet and the charts' own SVG.
//! It opens with the answer (the most dangerous bands, ranked, and the
//! critical speeds), then the provenance, the parameters and every table,
//! then the charts; a study report adds its axes, its worst-case table and
//! a section per set.

use std::path::{Path, PathBuf};
use std::time::SystemTime;

use base64::Engine as _;
use base64::engine::general_purpose::STANDARD as BASE64;
use judder_io::ParamsDocument;
use judder_model::{DIFFUSIVITY, Group, ParamInfo, ParamKey, Params};
use judder_results::format::engineering;
use judder_results::{
    BandsFile, CRITICAL_SPEEDS_CSV, GROWTH_MAP_CSV, HeadlineRow, Interval, PEAKS_CSV, Peak, RatesSpec,
    StudyRow, headline,
};
use maud::{DOCTYPE, Markup, PreEscaped, html};

use crate::figures::{Ctx, growth_text};
use crate::plot::{results_dir, run_parallel};
use crate::tips::{Shape, Tip};
use crate::{
    ChartError, Figure, Format, PlotOptions, Results, SimData, StudyData, SweepData, ThermalData, figures,
};

/// How the charts are inlined in the report.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ImageFormat {
    /// Base64 PNG images: look the same in every browser and in print;
    /// their marks' tooltips come as image maps.
    #[default]
    Png,
    /// Inline SVG: scalable, with `<title>` tooltips; text in the viewer's
    /// DejaVu Sans, Verdana or sans-serif.
    Svg,
}

/// What goes into a report.
#[derive(Debug, Clone, PartialEq)]
pub struct ReportOptions {
    /// Branches, size, speed unit, growth threshold and study set of the
    /// charts and tables (`formats` is not used).
    pub plot: PlotOptions,
    /// How the charts are inlined.
    pub images: ImageFormat,
    /// The program making the report, e.g. `judder 0.1.0`.
    pub program: String,
}

impl Default for ReportOptions {
    fn default() -> Self {
        Self { plot: PlotOptions::default(), images: ImageFormat::Png, program: "judder".to_owned() }
    }
}

/// Most rows of the headline table; the rest are in the bands table.
const HEADLINE_ROWS: usize = 10;
/// Headline rows of each set of a study.
const SET_ROWS: usize = 3;

/// Reads the results in `dir` and writes `dir/report.html` atomically;
/// returns its path. With `options.plot.set = Some(k)`, `dir` must be a
/// study and the report is that of its set k, written into the set's
/// directory.
pub fn write_report(dir: &Path, options: &ReportOptions) -> Result<PathBuf, ChartError> {
    let dir = results_dir(dir, options.plot.set)?;
    let results = Results::load(&dir)?;
    let html = render_report(&results, options, SystemTime::now())?;
    let path = dir.join("report.html");
    judder_io::atomic_write(&path, html.as_bytes())?;
    Ok(path)
}

/// The report of `results` as one HTML document with every chart inlined
/// and no external resource (its only links go to the directory's own
/// files and its own sections); `now` is the time it states it was made
/// (RFC 3339, UTC, to the second).
pub fn render_report(
    results: &Results,
    options: &ReportOptions,
    now: SystemTime,
) -> Result<String, ChartError> {
    let ctx = Ctx::of(results, &options.plot)?;
    let figures = figures(results, &options.plot)?;
    let format = match options.images {
        ImageFormat::Png => Format::Png,
        ImageFormat::Svg => Format::Svg,
    };
    let images = run_parallel(&figures, |f| f.render_with_tips(format))?;
    let threshold_source = match options.plot.threshold_growth_per_s {
        Some(_) => "set for this report",
        None => "the sweep's, from bands.json",
    };

    let title = run_title(results, &ctx);
    let mut facts = vec![
        ("report", format!("{} on {}", options.program, utc(now))),
        ("results directory", results.dir.display().to_string()),
        ("speeds shown in", format!("{} (every file stays in Hz)", ctx.scale.symbol())),
    ];
    if results.sweep.is_some() || results.study.is_some() {
        facts.push(("growth threshold", format!("{} ({threshold_source})", growth_text(ctx.threshold))));
    }
    if let Some(s) = &results.study {
        facts.extend(study_facts(s));
    }
    if let Some(s) = &results.sweep {
        facts.extend(sweep_facts(s, &results.dir));
    }
    if let Some(t) = &results.thermal {
        facts.extend(thermal_facts(t, &results.dir, &ctx));
    }
    if let Some(s) = &results.sim {
        facts.extend(sim_facts(s, &results.dir, &ctx));
    }
    let mut params: Vec<(&str, &ParamsDocument)> = Vec::new();
    if let Some(s) = &results.sweep {
        params.push(("the sweep", &s.summary.params));
    }
    if let Some(doc) = results.thermal.as_ref().and_then(|t| t.doc.as_ref()) {
        params.push(("the thermal run", &doc.params));
    }
    if let Some(s) = &results.sim {
        params.push(("the simulation", &s.summary.params));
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
                @if let Some(s) = &results.sweep {
                    (headline_section(s, &ctx))
                    (critical_speeds_section(s, &ctx))
                }
                @if let Some(s) = &results.study {
                    (study_headline(s, &ctx))
                    (axes_section(s))
                    (worst_section(s, &ctx))
                }
                @if let Some(t) = &results.thermal { (thermal_section(t, &ctx)) }
                @if let Some(s) = &results.sim { (sim_table(s, &ctx)) }
                @if !figures.is_empty() {
                    section id="charts" {
                        h2 { "Charts" }
                        @for (figure, (image, tips)) in figures.iter().zip(&images) {
                            (chart(figure, image, tips, options.images))
                        }
                    }
                }
                @if let Some(s) = &results.sweep { (bands_table(s, &ctx)) }
                @if let Some(s) = &results.study { (sets_section(s, &ctx)) }
                section id="provenance" {
                    h2 { "Provenance" }
                    table.facts {
                        @for (name, value) in &facts { tr { th { (name) } td { (value) } } }
                    }
                }
                @if !params.is_empty() { (params_section(&params)) }
            } }
        }
    };
    let mut text = page.into_string();
    text.push('\n');
    Ok(text)
}

/// The report's style sheet, inlined.
const STYLE: &str = include_str!("report.css");

/// The report's title: what ran (not the directory).
fn run_title(results: &Results, ctx: &Ctx) -> String {
    let thermal = |t: &ThermalData| {
        let at = crate::figures::thermal_speed_note(t, ctx);
        let duration = t.doc.as_ref().map_or(t.samples[t.samples.len() - 1].t_s, |d| d.duration_s);
        format!("thermal run{}, {} s", at.trim_start_matches(','), engineering(duration, 4))
    };
    let sim = |s: &SimData| {
        let m = &s.summary;
        format!("simulation at {}, {} s", ctx.speed_with_hz(m.speed_hz), engineering(m.duration_s, 4))
    };
    let main = if let Some(s) = &results.study {
        format!("study {}", s.doc.name)
    } else if let Some(s) = &results.sweep {
        let mut with = Vec::new();
        if results.thermal.is_some() {
            with.push("a thermal run");
        }
        if results.sim.is_some() {
            with.push("a simulation");
        }
        let with = if with.is_empty() { String::new() } else { format!(" (with {})", with.join(" and ")) };
        format!("sweep {}{with}", s.summary.sweep.name)
    } else {
        match (&results.sim, &results.thermal) {
            (Some(s), Some(t)) => format!("{} and {}", sim(s), thermal(t)),
            (Some(s), None) => sim(s),
            (None, Some(t)) => thermal(t),
            (None, None) => results.dir.display().to_string(),
        }
    };
    format!("Hot-judder report: {main}")
}

/// One chart: the image (base64 PNG with an image map of its tooltips, or
/// the SVG itself with its `<title>`s) and its caption.
fn chart(figure: &Figure, image: &[u8], tips: &[Tip], images: ImageFormat) -> Markup {
    let map = format!("tips-{}", figure.name());
    html! {
        figure id=(figure.name()) {
            @match images {
                ImageFormat::Png => {
                    @let src = format!("data:image/png;base64,{}", BASE64.encode(image));
                    @let usemap = (!tips.is_empty()).then(|| format!("#{map}"));
                    img alt=(figure.title()) width=(figure.size().width) height=(figure.size().height)
                        usemap=[usemap] src=(src);
                    @if !tips.is_empty() {
                        map name=(map) {
                            @for tip in tips {
                                @let (shape, coords) = area(tip.shape);
                                area shape=(shape) coords=(coords) href={ "#" (figure.name()) }
                                    title=(tip.text) alt=(tip.text);
                            }
                        }
                    }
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

/// The shape and coordinates of an image-map area.
fn area(shape: Shape) -> (&'static str, String) {
    match shape {
        Shape::Circle { x, y, r } => ("circle", format!("{x},{y},{r}")),
        Shape::Rect { x0, y0, x1, y1 } => ("rect", format!("{x0},{y0},{x1},{y1}")),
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

/// A speed for tables, in the unit, without it: `79.7664`.
fn speed_cell(ctx: &Ctx, hz: f64) -> String {
    engineering(ctx.speed(hz), 6)
}

/// An interval of speeds in the unit, for people: `79.766–end`.
fn interval_text(ctx: &Ctx, i: &Interval) -> String {
    let end = |v: Option<f64>, edge: &str| v.map_or(edge.to_owned(), |f| engineering(ctx.speed(f), 5));
    format!("{}–{}", end(i.from_hz, "start"), end(i.to_hz, "end"))
}

fn intervals_text(ctx: &Ctx, intervals: &[Interval]) -> String {
    if intervals.is_empty() {
        "stable".to_owned()
    } else {
        intervals.iter().map(|i| interval_text(ctx, i)).collect::<Vec<_>>().join(", ")
    }
}

fn peak_text(ctx: &Ctx, p: &Peak) -> String {
    format!(
        "{} at {} ({} Hz)",
        growth_text(p.growth_per_s),
        ctx.speed_text(p.speed_hz),
        engineering(p.frequency_hz, 4)
    )
}

/// `n = 1–30 in-phase, n = 1–4 rightmost`: band names grouped by series,
/// consecutive hot-spot numbers as ranges.
fn compact_bands(bands: &[String]) -> String {
    let mut by_series: Vec<(String, Vec<u32>)> = Vec::new();
    for b in bands {
        let Some((n, series)) = b.trim_start_matches("n = ").split_once(' ') else { continue };
        let Ok(n) = n.parse::<u32>() else { continue };
        match by_series.iter_mut().find(|(s, _)| s == series) {
            Some((_, ns)) => ns.push(n),
            None => by_series.push((series.to_owned(), vec![n])),
        }
    }
    by_series
        .into_iter()
        .map(|(series, mut ns)| {
            ns.sort_unstable();
            let mut ranges: Vec<String> = Vec::new();
            let mut k = 0;
            while k < ns.len() {
                let start = k;
                while k + 1 < ns.len() && ns[k + 1] == ns[k] + 1 {
                    k += 1;
                }
                ranges.push(if k > start { format!("{}–{}", ns[start], ns[k]) } else { ns[k].to_string() });
                k += 1;
            }
            format!("n = {} {series}", ranges.join(", "))
        })
        .collect::<Vec<_>>()
        .join("; ")
}

/// The headline rows of a sweep's bands, `grid` its first and last speed.
fn headline_rows(bands: &BandsFile, grid: [f64; 2], ctx: &Ctx) -> Vec<HeadlineRow> {
    headline(bands, grid, ctx.threshold)
}

/// One sentence naming the most dangerous band.
fn answer_sentence(rows: &[HeadlineRow], ctx: &Ctx, grid: [f64; 2]) -> String {
    let span = format!("{}–{}", ctx.speed_text(grid[0]), ctx.speed_text(grid[1]));
    let Some(top) = rows.first() else {
        return format!("No band has a growth peak over {span}.");
    };
    let edge = if top.peak_at_grid_edge { format!(" ({EDGE})") } else { String::new() };
    let what = format!(
        "n = {} {}, growing at up to {} at {} {} (judder {} Hz){edge}; unstable over {} ({})",
        top.hot_spots,
        top.branch,
        growth_text(top.peak.growth_per_s),
        engineering(ctx.speed(top.peak.speed_hz), 4),
        ctx.scale.symbol(),
        engineering(top.peak.frequency_hz, 4),
        intervals_text(ctx, &top.unstable),
        ctx.scale.symbol()
    );
    let dangerous = rows.iter().filter(|r| r.dangerous).count();
    if top.dangerous && ctx.threshold <= 0.0 {
        let others = match dangerous - 1 {
            0 => "no other band grows".to_owned(),
            1 => "1 other band grows too".to_owned(),
            k => format!("{k} other bands grow too"),
        };
        format!("Most dangerous over {span}: {what}; {others}.")
    } else if top.dangerous {
        let others = match dangerous - 1 {
            0 => "no other band exceeds it".to_owned(),
            1 => "1 other band exceeds it".to_owned(),
            k => format!("{k} other bands exceed it"),
        };
        format!(
            "Most dangerous over {span}: {what}. Its growth is above the {} threshold; {others}.",
            growth_text(ctx.threshold)
        )
    } else {
        format!(
            "No band grows faster than the {} threshold over {span}. The fastest: {what}.",
            growth_text(ctx.threshold)
        )
    }
}

const EDGE: &str = "at the grid's edge: may grow further";

/// The headline table of `rows` (at most `limit`), `id` of its table.
fn headline_table(rows: &[HeadlineRow], ctx: &Ctx, limit: usize) -> Markup {
    let unit = ctx.scale.symbol();
    html! {
        table.headline {
            tr {
                th { "rank" } th { "n" } th { "series" } th { "peak growth σω (1/s)" }
                th { "at speed (" (unit) ")" } th { "judder frequency (Hz)" }
                th { "unstable (σ > 0), " (unit) } th { "note" }
            }
            @for (k, row) in rows.iter().take(limit).enumerate() {
                @let class = if row.dangerous { "headline dangerous" } else { "headline" };
                tr class=(class) data-hot-spots=(row.hot_spots) data-branch=(row.branch) {
                    td.num { (k + 1) }
                    td.num { (row.hot_spots) }
                    td.nowrap { (row.branch) }
                    td.num { (engineering(row.peak.growth_per_s, 3)) }
                    td.num { (engineering(ctx.speed(row.peak.speed_hz), 4)) }
                    td.num { (engineering(row.peak.frequency_hz, 4)) }
                    td {
                        (intervals_text(ctx, &row.unstable))
                        @if ctx.threshold > 0.0 && let Some(above) = &row.above_threshold {
                            br; span.note { "above the threshold: " (intervals_text(ctx, above)) }
                        }
                    }
                    td {
                        @if row.dangerous { b { "dangerous" } } @else { "below the threshold" }
                        @if row.peak_at_grid_edge { "; " span.edge { (EDGE) } }
                    }
                }
            }
        }
    }
}

fn headline_section(s: &SweepData, ctx: &Ctx) -> Markup {
    let grid = s.summary.sweep.speed_range_hz;
    let rows = headline_rows(&s.bands, grid, ctx);
    let more = rows.len().saturating_sub(HEADLINE_ROWS);
    html! {
        section id="headline" {
            h2 { "The answer: the most dangerous bands" }
            p.answer { (answer_sentence(&rows, ctx, grid)) }
            (headline_table(&rows, ctx, HEADLINE_ROWS))
            p.note {
                "Bands (hot-spot number n and series) ranked by their largest growth rate σω over the speed grid; \
                 a band is dangerous when that peak exceeds the growth threshold " (growth_text(ctx.threshold)) ". \
                 The rightmost series (the strip's rightmost root, whatever its label) is listed only where it is \
                 not one of the labelled roots. Judder frequency: n × speed at the peak, in Hz."
                @if more > 0 { " " (more) " more bands are in the table of every band below." }
            }
        }
    }
}

fn critical_speeds_section(s: &SweepData, ctx: &Ctx) -> Markup {
    let unit = ctx.scale.symbol();
    let [first, last] = s.summary.sweep.speed_range_hz;
    // Intervals with a critical speed: one that spans the whole grid has none.
    let rows: Vec<_> = s
        .bands
        .critical_speed_rows()
        .into_iter()
        .filter(|r| r.from_hz.is_some() || r.to_hz.is_some())
        .collect();
    let everywhere: Vec<String> = s
        .bands
        .bands
        .iter()
        .filter(|b| b.unstable.iter().any(|i| i.from_hz.is_none() && i.to_hz.is_none()))
        .map(|b| format!("n = {} {}", b.hot_spots, b.branch))
        .collect();
    let files: Vec<&str> = [CRITICAL_SPEEDS_CSV, PEAKS_CSV, GROWTH_MAP_CSV]
        .into_iter()
        .filter(|f| s.exports.contains(f))
        .collect();
    html! {
        section id="critical-speeds" {
            h2 { "Critical speeds" }
            p.note {
                "Every unstable interval (σ > 0) of every band that has a critical speed, in " (unit) ", ready to \
                 paste into a spreadsheet: from and to are the critical speeds where σ crosses zero; an empty cell \
                 means the interval reaches the grid's first (" (ctx.speed_text(first)) ") or last ("
                (ctx.speed_text(last)) ") speed."
                @if !everywhere.is_empty() {
                    " Unstable over the whole grid, so without a critical speed: " (compact_bands(&everywhere)) "."
                }
                @if !files.is_empty() {
                    " The same in Hz, and every growth peak, in the files of this directory: "
                    @for (k, f) in files.iter().enumerate() {
                        @if k > 0 { ", " }
                        a href=(f) { (f) }
                    }
                    "."
                }
            }
            table.critical {
                tr { th { "hot_spots" } th { "series" } th { "from (" (unit) ")" } th { "to (" (unit) ")" } }
                @for row in &rows {
                    tr {
                        td.num { (row.hot_spots) }
                        td { (row.branch) }
                        td.num { (row.from_hz.map_or(String::new(), |f| speed_cell(ctx, f))) }
                        td.num { (row.to_hz.map_or(String::new(), |f| speed_cell(ctx, f))) }
                    }
                }
            }
        }
    }
}

fn sweep_facts(s: &SweepData, dir: &Path) -> Vec<(&'static str, String)> {
    let m = &s.summary;
    let sw = &m.sweep;
    let work = &m.counts.work;
    let rates = match RatesSpec::of_definition(&sw.definition).unwrap_or_default() {
        RatesSpec::Fixed { alpha, beta } => format!("fixed: α = {alpha}, β = {beta}"),
        RatesSpec::Thermal { braking_time_s, refine } => {
            format!(
                "Section 2 thermal model at each speed (braking time {} s, refinement {refine})",
                engineering(braking_time_s, 4)
            )
        }
    };
    let threads = if m.run.threads == 1 { "thread" } else { "threads" };
    let resumed = match m.run.resumed_units {
        0 => String::new(),
        units => format!(", {units} units resumed"),
    };
    let vehicle = s.vehicle.map_or("none given (no road speeds)".to_owned(), |v| {
        format!("rolling radius {} m", engineering(v.rolling_radius_m, 4))
    });
    vec![
        ("sweep", format!("{} (results of {})", sw.name, m.program)),
        ("sweep file SHA-256", sw.file_sha256.clone()),
        ("results fingerprint", sw.fingerprint.clone()),
        (
            "grid",
            format!(
                "{} speeds, {}–{} Hz × {} hot-spot numbers = {} cells",
                sw.speeds,
                engineering(sw.speed_range_hz[0], 6),
                engineering(sw.speed_range_hz[1], 6),
                sw.hot_spot_numbers,
                work.cells
            ),
        ),
        ("thermal rates", rates),
        ("vehicle", vehicle),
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
        (
            "wall time",
            format!("{} s on {} {threads}{resumed}", engineering(m.run.wall_time_s, 3), m.run.threads),
        ),
    ]
}

fn thermal_facts(t: &ThermalData, dir: &Path, ctx: &Ctx) -> Vec<(&'static str, String)> {
    let at = crate::figures::thermal_speed_note(t, ctx);
    let duration = t.doc.as_ref().map_or(t.samples[t.samples.len() - 1].t_s, |d| d.duration_s);
    vec![
        ("thermal run", format!("{} s{at} (Section 2)", engineering(duration, 4))),
        ("thermal run written", modified(&dir.join("thermal.csv"))),
    ]
}

/// The facts of a thermal run: thermal.json's when present, else the last
/// row of thermal.csv.
fn thermal_section(t: &ThermalData, ctx: &Ctx) -> Markup {
    let last = t.samples[t.samples.len() - 1];
    let mut rows: Vec<(&str, String)> = Vec::new();
    if let Some(d) = &t.doc {
        rows.extend([
            (
                "rotation speed",
                format!("{} (ω = {} rad/s)", ctx.speed_with_hz(d.speed_hz), engineering(d.omega_rad_s, 5)),
            ),
            ("braking time", format!("{} s", engineering(d.duration_s, 4))),
            ("pad heat flux q_in = μFrω/A (Eq. 2)", format!("{} W/m²", engineering(d.q_in_w_m2, 5))),
            ("convection coefficient h", format!("{} W/(m² K)", engineering(d.h_w_m2k, 4))),
            ("cooling loss at T_w", format!("{} % of q_in", engineering(100.0 * d.loss_ratio, 4))),
            (
                "time step (Eq. 6)",
                format!(
                    "Δt = {} s, M = {} steps per revolution (stable up to Δt = {} s)",
                    engineering(d.dt_s, 4),
                    d.steps_per_rev,
                    engineering(d.dt_max_s, 4)
                ),
            ),
            (
                "α, β of the last complete revolution (Eq. 9)",
                match (d.alpha, d.beta) {
                    (Some(a), Some(b)) => format!("α = {}, β = {}", engineering(a, 8), engineering(b, 8)),
                    _ => "the run is shorter than a revolution".to_owned(),
                },
            ),
            (
                "at the end",
                format!(
                    "inner face {} K, outer face {} K, mean {} K (Eq. 7), thickness {} mm (Eq. 8)",
                    engineering(d.last.surface_inner_k, 5),
                    engineering(d.last.surface_outer_k, 5),
                    engineering(d.last.mean_k, 5),
                    engineering(1e3 * d.last.thickness_m, 6)
                ),
            ),
            ("energy balance, relative error", engineering(d.energy_error, 2)),
        ]);
    } else {
        rows.push((
            "at the end",
            format!(
                "{} s: inner face {} K, outer face {} K, mean {} K, thickness {} mm (thermal.json missing: an \
                 older run)",
                engineering(last.t_s, 4),
                engineering(last.surface_inner_k, 5),
                engineering(last.surface_outer_k, 5),
                engineering(last.mean_k, 5),
                engineering(1e3 * last.thickness_m, 6)
            ),
        ));
    }
    html! {
        section id="thermal-run" {
            h2 { "The thermal run" }
            table.facts { @for (name, value) in &rows { tr { th { (name) } td { (value) } } } }
        }
    }
}

fn sim_facts(s: &SimData, dir: &Path, ctx: &Ctx) -> Vec<(&'static str, String)> {
    let m = &s.summary;
    vec![
        (
            "simulation",
            format!(
                "{} for {} s (Runge–Kutta–Gill, M = {} steps per revolution, Δt = {} s), α = {}, β = {}, \
                 x1(0) = {} m",
                ctx.speed_with_hz(m.speed_hz),
                engineering(m.duration_s, 4),
                m.steps_per_rev,
                engineering(m.step_s, 4),
                engineering(m.alpha, 8),
                engineering(m.beta, 8),
                engineering(m.initial_x1_m, 4)
            ),
        ),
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

/// The parameter tables of the runs, one per distinct parameter set.
fn params_section(runs: &[(&str, &ParamsDocument)]) -> Markup {
    let mut groups: Vec<(Vec<&str>, &ParamsDocument)> = Vec::new();
    for &(run, doc) in runs {
        match groups.iter_mut().find(|(_, d)| *d == doc) {
            Some((names, _)) => names.push(run),
            None => groups.push((vec![run], doc)),
        }
    }
    html! {
        section id="parameters" {
            h2 { "Parameters" }
            @for (names, doc) in &groups {
                @if groups.len() > 1 || runs.len() > 1 { h3 { "Parameters of " (names.join(" and ")) } }
                (params_table(doc))
            }
        }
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

/// A parameter value for people: engineering notation, seven significant
/// digits (`6.62e6`, `6.29246e-6`, `934e-12`), enough to tell a changed
/// value from the paper's.
fn number(x: f64) -> String {
    engineering(x, 7)
}

fn bands_table(s: &SweepData, ctx: &Ctx) -> Markup {
    let unit = ctx.scale.symbol();
    let grid = s.summary.sweep.speed_range_hz;
    let num = |v: Option<f64>, digits: usize| v.map_or("–".to_owned(), |x| engineering(x, digits));
    html! {
        section id="bands" {
            h2 { "Every band: unstable speeds and growth peaks" }
            p.note {
                "Every row of bands.json: for each hot-spot number n and series (anti-phase and in-phase thermal \
                 roots; rightmost: the strip's rightmost root, the verdict), the speed intervals where the root is \
                 unstable (critical speeds in " (unit) "; start/end: the interval reaches the edge of the speed \
                 grid), the largest growth rate σω over the grid with its speed and judder frequency, and every \
                 interior growth maximum."
            }
            table.bands {
                tr {
                    th { "n" } th { "series" } th { "unstable speed bands (" (unit) ")" } th { "peak growth σω (1/s)" }
                    th { "at speed (" (unit) ")" } th { "judder frequency (Hz)" }
                    th { "interior peaks: σω at speed (judder frequency)" }
                }
                @for band in &s.bands.bands {
                    @let peaks: Vec<String> = band.peaks.iter().map(|p| peak_text(ctx, p)).collect();
                    @let dangerous = band.peak.is_some_and(|p| p.growth_per_s > ctx.threshold);
                    @let class = match (band.unstable.is_empty(), dangerous) {
                        (true, _) => "band",
                        (false, false) => "band unstable",
                        (false, true) => "band unstable dangerous",
                    };
                    tr class=(class) data-hot-spots=(band.hot_spots) data-branch=(band.branch) {
                        td.num { (band.hot_spots) }
                        td.nowrap { (band.branch) }
                        td { (intervals_text(ctx, &band.unstable)) }
                        td.num {
                            (num(band.peak.map(|p| p.growth_per_s), 4))
                            @if band.peak.is_some_and(|p| p.speed_hz == grid[0] || p.speed_hz == grid[1]) {
                                br; span.edge { "at the grid's edge" }
                            }
                        }
                        td.num { (num(band.peak.map(|p| ctx.speed(p.speed_hz)), 6)) }
                        td.num { (num(band.peak.map(|p| p.frequency_hz), 5)) }
                        td { (peaks.join("; ")) }
                    }
                }
            }
        }
    }
}

fn sim_table(s: &SimData, ctx: &Ctx) -> Markup {
    let m = &s.summary;
    let map = &m.hot_spot_map;
    html! {
        section id="simulation" {
            h2 { "Simulation against the linear analysis" }
            table.sim {
                tr { th {} th { "simulation" } th { "linear analysis (rightmost root)" } }
                tr {
                    th { "growth rate σω (1/s)" }
                    td.num { (engineering(m.growth_per_s, 6)) } td.num { (engineering(m.linear.growth_per_s, 6)) }
                }
                tr {
                    th { "judder frequency (Hz)" }
                    td.num { (engineering(m.peak_frequency_hz, 7)) }
                    td.num { (engineering(m.linear.frequency_hz, 7)) }
                }
                tr { th { "hot spots" } td.num { (m.hot_spots) } td.num { (m.linear.hot_spots) } }
                tr {
                    th { "phase of u_o against u_i (°)" }
                    td.num { (m.u_phase_deg.map_or("–".to_owned(), |p| engineering(p, 5))) }
                    td.num { (engineering(m.linear.u_phase_deg, 5)) }
                }
            }
            p.note {
                "Growth fitted over " (engineering(m.growth_fit.start_s, 3)) "–" (engineering(m.growth_fit.end_s, 3))
                " s, spectrum over " (engineering(m.spectrum.start_s, 3)) "–" (engineering(m.spectrum.end_s, 3))
                " s at " (ctx.speed_with_hz(m.speed_hz)) ". The hot-spot map (Fig. 10) scales the pattern to a "
                (engineering(map.dtv_um, 3)) " µm disc-thickness variation: up to "
                (engineering(map.max_inner_k, 5)) " K on the inner face, " (engineering(map.max_outer_k, 5))
                " K on the outer."
            }
        }
    }
}

// ---------------------------------------------------------------------------
// Studies

/// `ki = ko = 6.71e6 N/m, v = 1e-9 m/(N rev)`: a set's values.
fn set_values(s: &StudyData, values: &[f64]) -> String {
    s.axes
        .iter()
        .zip(values)
        .map(|(a, &v)| {
            let unit = a.unit();
            if unit.is_empty() {
                format!("{} = {}", a.symbols(), engineering(v, 4))
            } else {
                format!("{} = {} {unit}", a.symbols(), engineering(v, 4))
            }
        })
        .collect::<Vec<_>>()
        .join(", ")
}

fn set_anchor(index: usize) -> String {
    format!("set-{index:04}")
}

fn study_facts(s: &StudyData) -> Vec<(&'static str, String)> {
    let d = &s.doc;
    let mut facts = vec![
        ("study", format!("{} (results of {})", d.name, d.program)),
        ("study file SHA-256", d.file_sha256.clone()),
        ("study fingerprint", d.fingerprint.clone()),
        ("sets", format!("{} sets, {} cells in all", d.sets.len(), d.cells)),
    ];
    if let Some(first) = s.sets.first() {
        let sw = &first.summary.sweep;
        facts.push((
            "grid of each set",
            format!(
                "{} speeds, {}–{} Hz × {} hot-spot numbers",
                sw.speeds,
                engineering(sw.speed_range_hz[0], 6),
                engineering(sw.speed_range_hz[1], 6),
                sw.hot_spot_numbers
            ),
        ));
    }
    facts
}

fn study_headline(s: &StudyData, ctx: &Ctx) -> Markup {
    let worst = s.worst.iter().filter(|r| r.peak_growth_per_s.is_some()).max_by(|a, b| {
        a.peak_growth_per_s
            .unwrap_or(f64::NEG_INFINITY)
            .total_cmp(&b.peak_growth_per_s.unwrap_or(f64::NEG_INFINITY))
    });
    let best = s.worst.iter().filter(|r| r.peak_growth_per_s.is_some()).min_by(|a, b| {
        a.peak_growth_per_s.unwrap_or(f64::INFINITY).total_cmp(&b.peak_growth_per_s.unwrap_or(f64::INFINITY))
    });
    let dangerous = s.worst.iter().filter(|r| r.peak_growth_per_s.is_some_and(|g| g > ctx.threshold)).count();
    let describe = |r: &StudyRow| {
        let values = s.values_of(r.set).map(|v| set_values(s, v)).unwrap_or_default();
        let peak = match (r.peak_growth_per_s, r.peak_speed_hz) {
            (Some(g), Some(f)) => format!("{} at {}", growth_text(g), ctx.speed_text(f)),
            _ => "no peak".to_owned(),
        };
        format!("set {} ({values}): n = {} {}, {peak}", r.set, r.hot_spots, r.branch)
    };
    html! {
        section id="headline" {
            h2 { "The answer: the most dangerous set" }
            @if let Some(w) = worst {
                p.answer { "Most dangerous: " (describe(w)) "." }
            }
            @if let Some(b) = best.filter(|b| worst.is_some_and(|w| w.set != b.set)) {
                p { "Least dangerous: " (describe(b)) "." }
            }
            p.note {
                (dangerous) " of " (s.worst.len()) " sets have a band above the " (growth_text(ctx.threshold))
                " threshold. Each set's worst band is in the worst-case table; each set's own ranking is in its \
                 section at the end."
            }
        }
    }
}

fn axes_section(s: &StudyData) -> Markup {
    html! {
        section id="axes" {
            h2 { "What the study varies" }
            table.axes {
                tr { th { "axis" } th { "parameters" } th { "meaning" } th { "unit" } th { "values" } th { "spacing" } }
                @for (k, axis) in s.axes.iter().enumerate() {
                    @let keys: Vec<ParamKey> = axis.params.iter().filter_map(|p| ParamKey::parse(p).ok()).collect();
                    tr {
                        td.num { (k + 1) }
                        td { (axis.params.join(", ")) " (" (axis.symbols()) ")" }
                        td { (keys.iter().map(|k| k.info().meaning).collect::<Vec<_>>().join("; ")) }
                        td { (axis.unit()) }
                        td { (axis.values.iter().map(|&v| engineering(v, 4)).collect::<Vec<_>>().join(", ")) }
                        td { (if axis.log { "logarithmic" } else { "linear" }) }
                    }
                }
            }
        }
    }
}

fn worst_section(s: &StudyData, ctx: &Ctx) -> Markup {
    let unit = ctx.scale.symbol();
    html! {
        section id="worst" {
            h2 { "Worst case of each set" }
            p.note {
                "The rows of worst.csv: each set's most dangerous band (largest peak growth, any hot-spot number and \
                 series), speeds in " (unit) ". The set links to its section below."
            }
            table.worst {
                tr {
                    th { "set" }
                    @for axis in &s.axes { th { (axis.label()) } }
                    th { "n" } th { "series" } th { "peak growth σω (1/s)" } th { "at speed (" (unit) ")" }
                    th { "judder frequency (Hz)" } th { "first onset (" (unit) ")" }
                }
                @for row in &s.worst {
                    @let dangerous = row.peak_growth_per_s.is_some_and(|g| g > ctx.threshold);
                    tr class=(if dangerous { "worst dangerous" } else { "worst" }) data-set=(row.set) {
                        td.num { a href={ "#" (set_anchor(row.set)) } { (row.set) } }
                        @for v in s.values_of(row.set).unwrap_or(&[]) { td.num { (engineering(*v, 4)) } }
                        td.num { (row.hot_spots) }
                        td { (row.branch) }
                        td.num { (row.peak_growth_per_s.map_or("–".to_owned(), |g| engineering(g, 4))) }
                        td.num { (row.peak_speed_hz.map_or("–".to_owned(), |f| speed_cell(ctx, f))) }
                        td.num { (row.peak_frequency_hz.map_or("–".to_owned(), |f| engineering(f, 5))) }
                        td.num { (row.first_onset_hz.map_or("–".to_owned(), |f| speed_cell(ctx, f))) }
                    }
                }
            }
        }
    }
}

fn sets_section(s: &StudyData, ctx: &Ctx) -> Markup {
    html! {
        section id="sets" {
            h2 { "Each set" }
            p.note {
                "Each set is a sweep directory of its own (" code { "sets/NNNN/" } "): " code { "judder plot DIR --set N" }
                " draws its charts and " code { "judder report DIR --set N" } " writes its report there. Here: its "
                (SET_ROWS) " most dangerous bands."
            }
            @for set in &s.sets {
                @let grid = set.summary.sweep.speed_range_hz;
                @let rows = headline_rows(&set.bands, grid, ctx);
                div.set id=(set_anchor(set.set.index)) {
                    h3 { "Set " (set.set.index) ": " (set_values(s, &set.set.values)) }
                    p { code { (set.set.dir) } ": " (answer_sentence(&rows, ctx, grid)) }
                    (headline_table(&rows, ctx, SET_ROWS))
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bands_are_grouped_into_ranges() {
        let bands: Vec<String> =
            ["n = 1 in-phase", "n = 2 in-phase", "n = 3 in-phase", "n = 5 in-phase", "n = 1 rightmost"]
                .map(String::from)
                .to_vec();
        assert_eq!(compact_bands(&bands), "n = 1–3, 5 in-phase; n = 1 rightmost");
    }

    #[test]
    fn parameter_numbers() {
        assert_eq!(number(1.9e6), "1.9e6");
        assert_eq!(number(9.34e-10), "934e-12");
        assert_eq!(number(2830.0), "2830");
        assert_eq!(number(0.22), "0.22");
        assert_eq!(number(221.0), "221");
        assert_eq!(number(6.292459068956534e-6), "6.292459e-6");
        assert_eq!(number(6.620001e6), "6.620001e6");
    }
}
