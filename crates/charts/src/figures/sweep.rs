//! The charts of a sweep: Fig. 6, the stability map, the Campbell diagram,
//! the root locus and the thermal rates of a thermal-rates sweep.
//!
//! A cell whose strip could not be certified (`certified = false` in
//! roots.csv) is drawn as such: grey in the map, a hollow grey marker (and
//! a gap in the curve) in Fig. 6, the Campbell diagram and the root locus,
//! with a key entry "not certified"; it never sets a colour scale, a σ = 0
//! line or the shading of the unstable region.
//!
//! Each chart is first laid out as a model (what is highlighted, which
//! scale, which lines exist); the drawing and the caption both read it.

use std::collections::BTreeMap;

use judder_model::Branch;
use judder_results::format::engineering;
use judder_results::{Peak, RootRow};
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::common::{Area, LinearChart, Panel, blank, boxed_text, colour_bar, column, dash, extent, padded};
use super::{Branches, Ctx, growth_text, sweep_vars};
use crate::figure::{DrawError, DrawResult};
use crate::layout::{Placer, Rect, rings, thin};
use crate::style::{
    GrowthScale, INK, MISSING, MUTED, OTHER, THRESHOLD, Theme, UNCERTIFIED, branch_colour, highlight,
    sequential_colour,
};
use crate::tips::Tips;
use crate::{Series, SweepData};

/// A sweep as a chart shows it: its results, the branches drawn, the unit
/// of speeds and the growth threshold.
#[derive(Clone, Copy)]
pub(crate) struct Shown<'a> {
    pub data: &'a SweepData,
    pub branches: Branches,
    pub ctx: Ctx,
}

impl<'a> Shown<'a> {
    /// The labelled series shown.
    fn series(self) -> Vec<&'a Series> {
        self.data.series.iter().filter(|s| self.branches.includes(s.branch)).collect()
    }

    /// Whether a speed (Hz) is the first or last of the grid.
    fn at_grid_edge(self, speed_hz: f64) -> bool {
        let [a, b] = self.data.summary.sweep.speed_range_hz;
        speed_hz == a || speed_hz == b
    }
}

/// Width of the key column to the right of the sweep charts, px at the
/// report size.
const SIDE_PX: f64 = 150.0;

/// Clears `root`; returns the theme, the chart area and the key column on
/// its right.
fn with_key<DB: DrawingBackend>(root: &Area<DB>) -> Result<(Theme, Area<DB>, Area<DB>), DrawError> {
    let theme = blank(root)?;
    let (main, side) = root.split_horizontally(root.dim_in_pixel().0 - theme.upx(SIDE_PX));
    Ok((theme, main, side))
}

/// The hollow grey marker of a root whose strip is not certified, at (x, y)
/// px or data coordinates.
fn uncertified_marker<C>(at: C, theme: Theme) -> Circle<C, i32> {
    Circle::new(at, theme.ipx(4.0), UNCERTIFIED.stroke_width(theme.upx(1.5)))
}

/// Text anchored at its left end, vertically centred.
fn left_centred(style: &TextStyle<'static>) -> TextStyle<'static> {
    style.pos(Pos::new(HPos::Left, VPos::Center))
}

/// "the grid's edge" note of a peak at the first or last grid speed.
const EDGE_NOTE: &str = "at the grid's edge: may grow further";

/// A peak of a band with the text of its tooltip.
fn peak_tip(ctx: Ctx, n: u32, series: &str, p: &Peak, edge: bool) -> String {
    let edge = if edge { format!(" — {EDGE_NOTE}") } else { String::new() };
    format!(
        "n = {n} {series}: peak σω = {} at {} (judder {} Hz){edge}",
        growth_text(p.growth_per_s),
        ctx.speed_text(p.speed_hz),
        engineering(p.frequency_hz, 5)
    )
}

// ---------------------------------------------------------------------------
// Fig. 6

/// A growth peak marked in Fig. 6.
#[derive(Debug, Clone, Copy)]
struct PeakMark {
    n: u32,
    branch: Branch,
    peak: Peak,
    edge: bool,
}

/// Fig. 6 laid out: which hot-spot numbers are highlighted and how, the
/// peaks marked, and what else is drawn.
pub(crate) struct GrowthModel<'a> {
    shown: Shown<'a>,
    /// Highlighted hot-spot numbers, most dangerous first (largest peak
    /// growth of the shown series), with their colours.
    highlighted: Vec<(u32, RGBColor, f64)>,
    /// Hot-spot numbers shown.
    count: usize,
    /// Every peak marked: the interior maxima above zero and the global
    /// maximum (above zero) of each shown series.
    marks: Vec<PeakMark>,
    /// Some shown root is uncertified.
    uncertified: bool,
    /// Some shown certified root is unstable.
    unstable: bool,
}

impl<'a> GrowthModel<'a> {
    pub(crate) fn new(shown: Shown<'a>) -> Self {
        let data = shown.data;
        let series = shown.series();
        let mut best: BTreeMap<u32, f64> = BTreeMap::new();
        let mut marks = Vec::new();
        for s in &series {
            best.entry(s.hot_spots).or_insert(f64::NEG_INFINITY);
            let Some(band) = data.band_of(s) else { continue };
            if let Some(p) = band.peak {
                let b = best.entry(s.hot_spots).or_insert(f64::NEG_INFINITY);
                *b = b.max(p.growth_per_s);
            }
            let mut peaks: Vec<Peak> = band.peaks.iter().copied().filter(|p| p.growth_per_s > 0.0).collect();
            if let Some(p) = band.peak.filter(|p| p.growth_per_s > 0.0 && !band.peaks.contains(p)) {
                peaks.push(p);
            }
            marks.extend(peaks.into_iter().map(|peak| PeakMark {
                n: s.hot_spots,
                branch: s.branch,
                peak,
                edge: shown.at_grid_edge(peak.speed_hz),
            }));
        }
        let mut ranked: Vec<(u32, f64)> = best.iter().map(|(&n, &g)| (n, g)).collect();
        ranked.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
        let order: Vec<u32> = ranked.iter().map(|r| r.0).collect();
        let highlighted = highlight(&order).into_iter().map(|(n, c)| (n, c, best[&n])).collect();
        let points = || series.iter().flat_map(|s| &s.points);
        Self {
            shown,
            highlighted,
            count: best.len(),
            marks,
            uncertified: points().any(|p| !p.certified),
            unstable: points().any(|p| p.certified && p.growth_per_s > 0.0),
        }
    }

    /// The colour of hot-spot number `n` and whether it is highlighted.
    fn colour(&self, n: u32) -> (RGBColor, bool) {
        self.highlighted.iter().find(|h| h.0 == n).map_or((OTHER, false), |h| (h.1, true))
    }

    fn all_highlighted(&self) -> bool {
        self.highlighted.len() == self.count
    }

    pub(crate) fn vars(&self) -> Vec<(&'static str, String)> {
        let mut vars = sweep_vars(self.shown);
        let names: Vec<String> = self.highlighted.iter().map(|h| h.0.to_string()).collect();
        let highlight = if self.all_highlighted() {
            "One colour per hot-spot number, each labelled at its highest peak with n and the judder \
             frequency; the key ranks them by peak growth."
                .to_owned()
        } else {
            format!(
                "The {} most dangerous hot-spot numbers (largest peak growth: n = {}) in colour, each \
                 labelled at its own highest peak with n and the judder frequency; the other {} are grey.",
                self.highlighted.len(),
                names.join(", "),
                self.count - self.highlighted.len()
            )
        };
        let t = self.shown.ctx.threshold;
        let threshold = if t > 0.0 {
            format!(
                "; the dashed red line is the growth threshold {} above which a band counts as dangerous",
                growth_text(t)
            )
        } else {
            String::new()
        };
        let shading = if self.unstable {
            "The shading is the unstable region, up to the largest growth at each speed, in the colour of \
             the hot-spot number that grows fastest there. "
        } else {
            "No certified root is unstable: nothing is shaded. "
        };
        let peaks = if self.marks.is_empty() {
            "No growth peak is above zero."
        } else if self.marks.iter().any(|m| m.edge) {
            "Dots mark the growth peaks above zero (bands.json); a peak at the grid's first or last speed \
             may grow further outside the grid."
        } else {
            "Dots mark the growth peaks above zero (bands.json)."
        };
        let uncertified = if self.uncertified {
            " Hollow grey markers: roots of strips that could not be certified (the curves break there)."
        } else {
            ""
        };
        vars.extend([
            ("highlight", highlight),
            ("threshold", threshold),
            ("shading", shading.to_owned()),
            ("peaks", peaks.to_owned()),
            ("uncertified", uncertified.to_owned()),
        ]);
        vars
    }
}

/// Fig. 6: growth rate against speed, one curve per (n, branch).
pub(crate) fn growth<DB: DrawingBackend>(
    root: &Area<DB>,
    title: &str,
    model: &GrowthModel,
    tips: &mut Tips,
) -> DrawResult {
    let Shown { data, branches, ctx } = model.shown;
    let (theme, main, side) = with_key(root)?;
    let series = model.shown.series();
    let (f0, f1) = data.speed_range();
    let t = ctx.threshold;
    let growth = extent(
        series
            .iter()
            .flat_map(|s| s.points.iter().filter(|p| p.certified).map(|p| p.growth_per_s))
            .chain([0.0, if t > 0.0 { t } else { 0.0 }]),
    )
    .unwrap_or((-1.0, 1.0));
    let panel = Panel::new(theme, ctx.speed_axis(), "growth rate σω (1/s)").title(title).y_labels_px(76.0);
    let mut chart = panel.draw(&main, ctx.speed(f0)..ctx.speed(f1), padded(growth, 0.05, 0.12))?;

    // Each curve in runs of certified roots, thinned to the pixel columns.
    let column_of = |x: f64| column(&chart, x);
    let runs: Vec<Vec<Vec<(f64, f64)>>> = series
        .iter()
        .map(|s| {
            let runs = s.points.split(|p| !p.certified).filter(|run| !run.is_empty());
            runs.map(|run| {
                let points: Vec<(f64, f64)> =
                    run.iter().map(|p| (ctx.speed(p.speed_hz), p.growth_per_s)).collect();
                thin(&points, column_of)
            })
            .collect()
        })
        .collect();
    shade_unstable(&mut chart, model)?;
    chart.draw_series(LineSeries::new(
        [(ctx.speed(f0), 0.0), (ctx.speed(f1), 0.0)],
        INK.stroke_width(theme.upx(1.5)),
    ))?;
    let (dash_len, gap) = dash(theme);
    if t > 0.0 {
        let style = THRESHOLD.stroke_width(theme.upx(1.5));
        chart.draw_series(DashedLineSeries::new(
            [(ctx.speed(f0), t), (ctx.speed(f1), t)],
            dash_len,
            gap,
            style,
        ))?;
    }

    // Grey curves first, then the highlighted ones, the most dangerous on top.
    let mut order: Vec<usize> = (0..series.len()).collect();
    let rank = |n: u32| model.highlighted.iter().position(|h| h.0 == n).map_or(usize::MAX, |k| k);
    order.sort_by_key(|&k| std::cmp::Reverse(rank(series[k].hot_spots)));
    for k in order {
        let s = series[k];
        let (colour, lit) = model.colour(s.hot_spots);
        for points in &runs[k] {
            let points = points.clone();
            if s.branch == Branch::InPhase {
                // The in-phase roots stay close to zero: thinner, so the
                // anti-phase curves read through them.
                let style = colour.stroke_width(theme.upx(if lit { 1.5 } else { 1.0 }));
                chart.draw_series(DashedLineSeries::new(points, dash_len, gap, style))?;
            } else {
                let style = colour.stroke_width(theme.upx(if lit { 2.0 } else { 1.0 }));
                chart.draw_series(LineSeries::new(points, style))?;
            }
        }
    }
    let uncertified: Vec<&RootRow> = series.iter().flat_map(|s| &s.points).filter(|p| !p.certified).collect();
    chart.draw_series(
        uncertified.iter().map(|p| uncertified_marker((ctx.speed(p.speed_hz), p.growth_per_s), theme)),
    )?;

    // Peaks: grey ones small, highlighted ones large with an ink ring; each
    // with its tooltip.
    let (xs, ys) = chart.plotting_area().get_pixel_range();
    let mut placer =
        Placer::new(Rect { x: xs.start, y: ys.start, w: xs.end - xs.start, h: ys.end - ys.start });
    let mut marks: Vec<&PeakMark> = model.marks.iter().collect();
    marks.sort_by_key(|m| std::cmp::Reverse(rank(m.n)));
    let mut pixels: Vec<(u32, (i32, i32))> = Vec::new();
    for m in &marks {
        let (colour, lit) = model.colour(m.n);
        let radius = theme.ipx(if lit { 5.0 } else { 3.5 });
        let at = (ctx.speed(m.peak.speed_hz), m.peak.growth_per_s);
        chart.draw_series([Circle::new(at, radius, colour.filled())])?;
        if lit {
            chart.draw_series([Circle::new(at, radius, INK.stroke_width(1))])?;
        }
        let px = chart.backend_coord(&at);
        placer.block(Rect { x: px.0 - radius, y: px.1 - radius, w: 2 * radius, h: 2 * radius });
        pixels.push((m.n, px));
        tips.circle(px, radius + 2, peak_tip(ctx, m.n, m.branch.name(), &m.peak, m.edge));
    }

    // Labels: each highlighted n at its own highest peak, in its colour,
    // where its own peak is nearer than any other n's; a leader line when
    // the label had to move away.
    let style = theme.note();
    for &(n, colour, _) in &model.highlighted {
        let Some(anchor) = model
            .marks
            .iter()
            .filter(|m| m.n == n)
            .max_by(|a, b| a.peak.growth_per_s.total_cmp(&b.peak.growth_per_s))
        else {
            continue;
        };
        let text = format!("n = {n} · {:.1} Hz", anchor.peak.frequency_hz);
        let (w, h) = root.estimate_text_size(&text, &style)?;
        let own = chart.backend_coord(&(ctx.speed(anchor.peak.speed_hz), anchor.peak.growth_per_s));
        let others: Vec<(i32, i32)> = pixels.iter().filter(|p| p.0 != n).map(|p| p.1).collect();
        let nearest_is_own = |r: &Rect| others.iter().all(|&o| r.distance2(own) < r.distance2(o));
        let gap = theme.ipx(7.0);
        if let Some(r) = placer.place_if(rings(own.0, own.1, w as i32, h as i32, gap), nearest_is_own) {
            if r.distance2(own) > i64::from(2 * gap) * i64::from(2 * gap) {
                let end = r.nearest(own);
                root.draw(&PathElement::new(vec![own, end], colour.stroke_width(1)))?;
            }
            boxed_text(root, &text, &theme.note_in(colour), (r.x, r.y), (r.w, r.h))?;
        }
    }

    // Key: line styles and markers, then the highlighted n, ranked.
    let mut y = theme.ipx(60.0);
    let x = theme.ipx(10.0);
    let sample = theme.ipx(30.0);
    let line_style = INK.stroke_width(theme.upx(2.0));
    let note = left_centred(&theme.note());
    let key_text = |text: &str, y: i32| side.draw_text(text, &note, (x + sample + theme.ipx(6.0), y));
    let step = theme.ipx(22.0);
    if branches.includes(Branch::AntiPhase) {
        side.draw(&PathElement::new(vec![(x, y), (x + sample, y)], line_style))?;
        key_text("anti-phase", y)?;
        y += step;
    }
    if branches.includes(Branch::InPhase) {
        side.draw(&DashedPathElement::new(vec![(x, y), (x + sample, y)], dash_len, gap, line_style))?;
        key_text("in-phase", y)?;
        y += step;
    }
    side.draw(&Circle::new((x + sample / 2, y), theme.ipx(5.0), INK.stroke_width(1)))?;
    key_text("peak", y)?;
    if t > 0.0 {
        y += step;
        let style = THRESHOLD.stroke_width(theme.upx(1.5));
        side.draw(&DashedPathElement::new(vec![(x, y), (x + sample, y)], dash_len, gap, style))?;
        key_text(&format!("{} threshold", growth_text(t)), y)?;
    }
    if !uncertified.is_empty() {
        y += step;
        side.draw(&uncertified_marker((x + sample / 2, y), theme))?;
        key_text("not certified", y)?;
    }
    y += theme.ipx(34.0);
    let heading = if model.all_highlighted() { "n, by peak σω" } else { "most dangerous n" };
    side.draw_text(heading, &note, (x, y))?;
    for &(n, colour, g) in &model.highlighted {
        y += step;
        side.draw(&Rectangle::new(
            [(x, y - theme.ipx(6.0)), (x + sample, y + theme.ipx(6.0))],
            colour.filled(),
        ))?;
        let g = if g.is_finite() { format!(" ({})", engineering(g, 3)) } else { String::new() };
        key_text(&format!("n = {n}{g}"), y)?;
    }
    if !model.all_highlighted() {
        y += step;
        side.draw(&Rectangle::new(
            [(x, y - theme.ipx(6.0)), (x + sample, y + theme.ipx(6.0))],
            OTHER.filled(),
        ))?;
        key_text("other n", y)?;
    }
    Ok(())
}

/// Shades the unstable region, the area between zero and the largest
/// positive growth at each speed, in the colour of the hot-spot number that
/// grows fastest there (grey when it is not highlighted). Overlapping
/// bands of many n would stack into an opaque block; the upper envelope
/// stays light and tells which n dominates at each speed.
fn shade_unstable<'a, DB: DrawingBackend + 'a>(
    chart: &mut LinearChart<'a, DB>,
    model: &GrowthModel,
) -> DrawResult {
    let ctx = model.shown.ctx;
    let grid = Grid::of_series(&model.shown.series());
    // The fastest-growing unstable root at each grid speed, then the
    // highest of each pixel column.
    let mut columns: Vec<(i32, Option<Top>)> = Vec::new();
    for (k, &speed) in grid.speeds.iter().enumerate() {
        let top = (0..grid.rows.len())
            .filter_map(|r| grid.trusted(r, k).filter(|v| *v > 0.0).map(|v| (r, v)))
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(r, growth)| Top { x: ctx.speed(speed), growth, n: grid.rows[r] });
        let column = column(chart, ctx.speed(speed));
        match columns.last_mut() {
            Some((c, best)) if *c == column => {
                if top.is_some_and(|t| best.is_none_or(|b| t.growth > b.growth)) {
                    *best = top;
                }
            }
            _ => columns.push((column, top)),
        }
    }
    let tops: Vec<Option<Top>> = columns.into_iter().map(|(_, top)| top).collect();
    let mut c = 0;
    while c < tops.len() {
        let Some(Top { n, .. }) = tops[c] else {
            c += 1;
            continue;
        };
        let start = c;
        while c < tops.len() && tops[c].is_some_and(|t| t.n == n) {
            c += 1;
        }
        let run: Vec<(f64, f64)> = tops[start..c].iter().flatten().map(|t| (t.x, t.growth)).collect();
        let mut outline = vec![(run[0].0, 0.0)];
        outline.extend(&run);
        // Up to the next run's first point, so that neighbouring runs meet.
        let end = match tops.get(c).copied().flatten() {
            Some(next) => {
                outline.push((next.x, next.growth));
                next.x
            }
            None => run[run.len() - 1].0,
        };
        outline.push((end, 0.0));
        chart.draw_series([Polygon::new(outline, model.colour(n).0.mix(0.16).filled())])?;
    }
    Ok(())
}

/// The fastest-growing unstable root at one speed (x in the speed unit).
#[derive(Clone, Copy)]
struct Top {
    x: f64,
    growth: f64,
    n: u32,
}

// ---------------------------------------------------------------------------
// The grid of the stability map

/// The growth of one root per (row, speed), NaN where roots.csv has none,
/// with the grid's speeds (Hz) and hot-spot numbers, whether each cell is
/// certified and the family of its root.
struct Grid {
    speeds: Vec<f64>,
    rows: Vec<u32>,
    values: Vec<Vec<f64>>,
    certified: Vec<Vec<bool>>,
    branch: Vec<Vec<Option<Branch>>>,
}

impl Grid {
    /// The grid of the rightmost shown root of each cell, from rows of
    /// (hot-spot number, roots by speed).
    fn of<'r>(lines: impl IntoIterator<Item = (u32, &'r [RootRow])> + Clone) -> Grid {
        let mut speeds: Vec<f64> =
            lines.clone().into_iter().flat_map(|(_, p)| p.iter().map(|p| p.speed_hz)).collect();
        speeds.sort_by(f64::total_cmp);
        speeds.dedup();
        let mut rows: Vec<u32> = lines.clone().into_iter().map(|(n, _)| n).collect();
        rows.sort_unstable();
        rows.dedup();
        let mut values = vec![vec![f64::NAN; speeds.len()]; rows.len()];
        let mut certified = vec![vec![true; speeds.len()]; rows.len()];
        let mut branch = vec![vec![None; speeds.len()]; rows.len()];
        for (n, points) in lines {
            let r = rows.binary_search(&n).expect("every row is listed");
            let mut k = 0;
            for p in points {
                while speeds[k] < p.speed_hz {
                    k += 1;
                }
                let v = &mut values[r][k];
                if v.is_nan() || p.growth_per_s > *v {
                    *v = p.growth_per_s;
                    branch[r][k] = Some(p.branch);
                }
                certified[r][k] &= p.certified;
            }
        }
        Grid { speeds, rows, values, certified, branch }
    }

    fn of_series(series: &[&Series]) -> Grid {
        Grid::of(series.iter().map(|s| (s.hot_spots, s.points.as_slice())))
    }

    /// The growth of a cell, 1/s, if roots.csv has it and it is certified.
    fn trusted(&self, r: usize, k: usize) -> Option<f64> {
        let v = self.values[r][k];
        (v.is_finite() && self.certified[r][k]).then_some(v)
    }

    fn cells(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        (0..self.rows.len()).flat_map(move |r| (0..self.speeds.len()).map(move |k| (r, k)))
    }

    /// The boundaries between certified cells where `side` differs, in
    /// cell-edge indices: (edge k, row r) vertical from row r's bottom to
    /// top, or (edges k0..k1, row r) horizontal along row r's top.
    fn boundaries(&self, side: impl Fn(f64) -> bool) -> Vec<Segment> {
        let class = |r: usize, k: usize| self.trusted(r, k).map(&side);
        let mut segments = Vec::new();
        for (r, &n) in self.rows.iter().enumerate() {
            for k in 1..self.speeds.len() {
                if let (Some(a), Some(b)) = (class(r, k - 1), class(r, k))
                    && a != b
                {
                    segments.push(Segment::Vertical { k, r });
                }
            }
            if r + 1 < self.rows.len() && self.rows[r + 1] == n + 1 {
                let differs =
                    |k: usize| matches!((class(r, k), class(r + 1, k)), (Some(a), Some(b)) if a != b);
                let mut k = 0;
                while k < self.speeds.len() {
                    if !differs(k) {
                        k += 1;
                        continue;
                    }
                    let start = k;
                    while k < self.speeds.len() && differs(k) {
                        k += 1;
                    }
                    segments.push(Segment::Horizontal { k0: start, k1: k, r });
                }
            }
        }
        segments
    }
}

/// A piece of a contour of the map, in cell-edge indices.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Segment {
    Vertical { k: usize, r: usize },
    Horizontal { k0: usize, k1: usize, r: usize },
}

/// Cell edges of a sorted grid: midpoints, and half a step beyond the ends.
pub(crate) fn cell_edges(values: &[f64]) -> Vec<f64> {
    let n = values.len();
    if n == 1 {
        return vec![values[0] - 0.5, values[0] + 0.5];
    }
    let mut edges = Vec::with_capacity(n + 1);
    edges.push(values[0] - 0.5 * (values[1] - values[0]));
    edges.extend(values.windows(2).map(|w| 0.5 * (w[0] + w[1])));
    edges.push(values[n - 1] + 0.5 * (values[n - 1] - values[n - 2]));
    edges
}

/// How a cell of the stability map is filled.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Fill {
    /// No root in roots.csv.
    Missing,
    /// The strip's count is not certified.
    Uncertified,
    /// A step of the growth scale.
    Level(crate::style::Level),
}

/// A tick label of the hot-spot axis: whole numbers only.
fn integer_tick(v: &f64) -> String {
    if (v - v.round()).abs() < 1e-9 { format!("{}", v.round()) } else { String::new() }
}

/// The stability map laid out: its grid, colour scale and contours.
pub(crate) struct MapModel<'a> {
    shown: Shown<'a>,
    /// The verdict (each strip's rightmost root) rather than one label.
    verdict: bool,
    grid: Grid,
    scale: GrowthScale,
    /// σ = 0: between stable and unstable certified cells.
    zero: Vec<Segment>,
    /// σω = threshold (with a positive threshold).
    over: Vec<Segment>,
    uncertified: bool,
    missing: bool,
}

impl<'a> MapModel<'a> {
    pub(crate) fn new(shown: Shown<'a>) -> Self {
        let verdict = shown.branches == Branches::Both;
        let grid = if verdict {
            Grid::of(shown.data.rightmost.iter().map(|v| (v.hot_spots, v.points.as_slice())))
        } else {
            Grid::of_series(&shown.series())
        };
        let t = shown.ctx.threshold;
        let scale = GrowthScale::of(grid.cells().filter_map(|(r, k)| grid.trusted(r, k)), t);
        let zero = grid.boundaries(|v| v > 0.0);
        let over = if t > 0.0 { grid.boundaries(|v| v > t) } else { Vec::new() };
        let uncertified = grid.cells().any(|(r, k)| grid.values[r][k].is_finite() && !grid.certified[r][k]);
        let missing = grid.cells().any(|(r, k)| !grid.values[r][k].is_finite());
        Self { shown, verdict, grid, scale, zero, over, uncertified, missing }
    }

    fn fill(&self, r: usize, k: usize) -> Fill {
        match self.grid.values[r][k] {
            v if !v.is_finite() => Fill::Missing,
            _ if !self.grid.certified[r][k] => Fill::Uncertified,
            v => Fill::Level(self.scale.level(v)),
        }
    }

    pub(crate) fn vars(&self) -> Vec<(&'static str, String)> {
        let mut vars = sweep_vars(self.shown);
        let s = &self.scale;
        let t = self.shown.ctx.threshold;
        let (what, of) = if self.verdict {
            (
                "growth rate of each strip's rightmost root (the verdict)",
                "each strip's rightmost root (any family: the stability verdict, which never depends on a \
                 label)",
            )
        } else {
            let b = if self.shown.branches == Branches::InPhase { "in-phase" } else { "anti-phase" };
            if b == "in-phase" {
                ("growth rate of the in-phase roots", "the in-phase thermal root")
            } else {
                ("growth rate of the anti-phase roots", "the anti-phase thermal root")
            }
        };
        let above = format!("from pale yellow to dark red at {}", growth_text(s.max));
        let scale = if !s.has_above() && !s.has_below() {
            format!(
                "Every certified cell is stable (σω ≤ 0): the colour scale is one-sided, blue down to {}.",
                growth_text(s.min)
            )
        } else if s.one_sided() && !s.has_below() {
            format!("Every certified cell is unstable (σω > 0): the colour scale is one-sided, {above}.")
        } else {
            let stable = if s.has_stable() {
                format!("Blue is stable (σω ≤ 0, down to {}); ", growth_text(s.min))
            } else {
                "No certified cell is stable; ".to_owned()
            };
            let below = if t > 0.0 {
                format!(
                    "off-white is unstable but at most the {} threshold; above it the cells go ",
                    growth_text(t)
                )
            } else {
                "unstable cells go ".to_owned()
            };
            format!("{stable}{below}{above}. Each side has its own range.")
        };
        let contour = if !self.zero.is_empty() {
            "The black line is σ = 0, the edge of the unstable region.".to_owned()
        } else if s.has_above() || s.has_below() {
            "There is no σ = 0 line: every certified cell is unstable.".to_owned()
        } else {
            "There is no σ = 0 line: every certified cell is stable.".to_owned()
        };
        let over = if !self.over.is_empty() {
            format!(" The dashed red line is σω = {}, the threshold.", growth_text(t))
        } else {
            String::new()
        };
        let mut grey = String::new();
        if self.uncertified {
            grey.push_str(" Dark grey cells: strips that could not be certified.");
        }
        if self.missing {
            grey.push_str(" Light grey cells: no root in roots.csv.");
        }
        vars.extend([
            ("what", what.to_owned()),
            ("of", of.to_owned()),
            ("speed_name", self.shown.ctx.speed_axis().split(" (").next().unwrap_or("speed").to_owned()),
            ("scale", scale),
            ("contour", contour + &over),
            ("uncertified", grey),
        ]);
        vars
    }
}

/// The stability map: speed × hot-spot number, coloured by growth.
pub(crate) fn map<DB: DrawingBackend>(
    root: &Area<DB>,
    title: &str,
    model: &MapModel,
    tips: &mut Tips,
) -> DrawResult {
    let (theme, main, side) = with_key(root)?;
    let ctx = model.shown.ctx;
    let grid = &model.grid;
    if grid.speeds.is_empty() {
        return Ok(());
    }
    let edges: Vec<f64> = cell_edges(&grid.speeds).into_iter().map(|e| ctx.speed(e)).collect();
    let (lo, hi) = (grid.rows[0], grid.rows[grid.rows.len() - 1]);
    let rows = grid.rows.len();
    let panel = Panel::new(theme, ctx.speed_axis(), "hot spots n").title(title).y_labels_px(64.0);
    let y_ticks = if rows <= 16 { rows + 1 } else { rows / 2 + 1 };
    let mut chart = panel.no_grid().y_ticks(y_ticks).y_format(integer_tick).draw(
        &main,
        edges[0]..edges[edges.len() - 1],
        (f64::from(lo) - 0.5)..(f64::from(hi) + 0.5),
    )?;

    // Runs of cells of one fill, one rectangle each.
    for (r, &n) in grid.rows.iter().enumerate() {
        let (y0, y1) = (f64::from(n) - 0.5, f64::from(n) + 0.5);
        let mut start = 0;
        while start < grid.speeds.len() {
            let step = model.fill(r, start);
            let mut end = start + 1;
            while end < grid.speeds.len() && model.fill(r, end) == step {
                end += 1;
            }
            let colour = match step {
                Fill::Missing => MISSING,
                Fill::Uncertified => UNCERTIFIED,
                Fill::Level(level) => GrowthScale::colour(level),
            };
            chart.draw_series([Rectangle::new([(edges[start], y0), (edges[end], y1)], colour.filled())])?;
            start = end;
        }
    }

    // Tooltips: per row, each run of stable, unstable or uncertified cells.
    for (r, &n) in grid.rows.iter().enumerate() {
        let class = |k: usize| match model.fill(r, k) {
            Fill::Missing => 0,
            Fill::Uncertified => 1,
            Fill::Level(_) if grid.values[r][k] > 0.0 => 2,
            Fill::Level(_) => 3,
        };
        let mut start = 0;
        while start < grid.speeds.len() {
            let c = class(start);
            let mut end = start + 1;
            while end < grid.speeds.len() && class(end) == c {
                end += 1;
            }
            let top = chart.backend_coord(&(edges[start], f64::from(n) + 0.5));
            let bottom = chart.backend_coord(&(edges[end], f64::from(n) - 0.5));
            let span =
                format!("{}–{}", ctx.speed_text(grid.speeds[start]), ctx.speed_text(grid.speeds[end - 1]));
            let text = match c {
                0 => format!("n = {n}, {span}: no root in roots.csv"),
                1 => format!("n = {n}, {span}: not certified"),
                _ => {
                    let (k, g) = (start..end)
                        .map(|k| (k, grid.values[r][k]))
                        .max_by(|a, b| a.1.total_cmp(&b.1))
                        .expect("a run has a cell");
                    let family = grid.branch[r][k].map_or(String::new(), |b| format!(" ({} root)", b.name()));
                    let verdict = if c == 2 { "unstable" } else { "stable" };
                    format!(
                        "n = {n}, {span}: {verdict}, σω up to {} at {}{family}",
                        growth_text(g),
                        ctx.speed_text(grid.speeds[k])
                    )
                }
            };
            tips.rect(top, bottom, text);
            start = end;
        }
    }

    // The contours: σ = 0 solid black, the threshold dashed red.
    let to_path = |s: &Segment| -> Vec<(f64, f64)> {
        match *s {
            Segment::Vertical { k, r } => {
                let n = f64::from(grid.rows[r]);
                vec![(edges[k], n - 0.5), (edges[k], n + 0.5)]
            }
            Segment::Horizontal { k0, k1, r } => {
                let y = f64::from(grid.rows[r]) + 0.5;
                vec![(edges[k0], y), (edges[k1], y)]
            }
        }
    };
    let contour = INK.stroke_width(theme.upx(2.0));
    chart.draw_series(model.zero.iter().map(|s| PathElement::new(to_path(s), contour)))?;
    let (dash_len, gap) = dash(theme);
    let over = THRESHOLD.stroke_width(theme.upx(2.0));
    chart.draw_series(model.over.iter().map(|s| DashedPathElement::new(to_path(s), dash_len, gap, over)))?;

    let (_, side_height) = side.dim_in_pixel();
    let (bar, key) = side.split_vertically(side_height as i32 - theme.ipx(100.0));
    let scale = model.scale;
    colour_bar(&bar, theme, "σω (1/s)", scale.bar_range(), 96, |v| scale.colour_of(v))?;
    let x = theme.ipx(14.0);
    let note = left_centred(&theme.note());
    let mut y = theme.ipx(10.0);
    let step = theme.ipx(20.0);
    if !model.zero.is_empty() {
        key.draw(&PathElement::new(vec![(x, y), (x + theme.ipx(28.0), y)], contour))?;
        key.draw_text("σ = 0", &note, (x + theme.ipx(34.0), y))?;
    } else {
        let all = if scale.has_above() || scale.has_below() { "unstable" } else { "stable" };
        key.draw_text(&format!("all {all}: no σ = 0"), &note, (x, y))?;
    }
    if !model.over.is_empty() {
        y += step;
        key.draw(&DashedPathElement::new(vec![(x, y), (x + theme.ipx(28.0), y)], dash_len, gap, over))?;
        key.draw_text(&format!("σω = {}", engineering(ctx.threshold, 3)), &note, (x + theme.ipx(34.0), y))?;
    }
    let swatch = |y: i32, colour: RGBColor| {
        Rectangle::new([(x, y - theme.ipx(7.0)), (x + theme.ipx(28.0), y + theme.ipx(7.0))], colour.filled())
    };
    if model.uncertified {
        y += step;
        key.draw(&swatch(y, UNCERTIFIED))?;
        key.draw_text("not certified", &note, (x + theme.ipx(34.0), y))?;
    }
    if model.missing {
        y += step;
        key.draw(&swatch(y, MISSING))?;
        key.draw_text("no root", &note, (x + theme.ipx(34.0), y))?;
    }
    Ok(())
}

// ---------------------------------------------------------------------------
// The Campbell diagram

/// The Campbell diagram laid out: the unstable roots it shows.
pub(crate) struct CampbellModel<'a> {
    shown: Shown<'a>,
    /// Largest growth of a certified unstable root, 1/s.
    g_max: f64,
    /// Some unstable root is at or below the threshold.
    below: bool,
    uncertified: bool,
    /// The bands' peaks ringed: inside the grid, above the threshold (and 0).
    rings: Vec<(u32, Branch, Peak)>,
}

impl<'a> CampbellModel<'a> {
    pub(crate) fn new(shown: Shown<'a>) -> Self {
        let t = shown.ctx.threshold;
        let series = shown.series();
        let unstable = || series.iter().flat_map(|s| &s.points).filter(|p| p.growth_per_s > 0.0);
        let g_max = unstable().filter(|p| p.certified).map(|p| p.growth_per_s).fold(0.0, f64::max);
        let below = t > 0.0 && unstable().any(|p| p.certified && p.growth_per_s <= t);
        let uncertified = unstable().any(|p| !p.certified);
        // Rings on the peaks that matter: inside the grid, above the
        // threshold and at least a tenth of the largest growth.
        let floor = t.max(0.1 * g_max);
        let rings = series
            .iter()
            .filter_map(|s| {
                let p = shown.data.band_of(s)?.peak?;
                (p.growth_per_s > floor && !shown.at_grid_edge(p.speed_hz)).then_some((
                    s.hot_spots,
                    s.branch,
                    p,
                ))
            })
            .collect();
        Self { shown, g_max, below, uncertified, rings }
    }

    pub(crate) fn vars(&self) -> Vec<(&'static str, String)> {
        let mut vars = sweep_vars(self.shown);
        let t = self.shown.ctx.threshold;
        let dots = if self.g_max <= 0.0 {
            "none is unstable over this grid.".to_owned()
        } else if t > 0.0 {
            let below = if self.below { ", those at or below it light grey" } else { "" };
            format!(
                "the dots above the {} threshold are coloured by growth rate from pale yellow to dark red \
                 ({}){below}.",
                growth_text(t),
                growth_text(self.g_max)
            )
        } else {
            format!(
                "the dots are coloured by growth rate from pale yellow (0) to dark red ({}).",
                growth_text(self.g_max)
            )
        };
        let uncertified =
            if self.uncertified { " Hollow grey markers: unstable roots of uncertified strips." } else { "" };
        let rings = match (self.rings.is_empty(), t > 0.0) {
            (true, _) => String::new(),
            (false, true) => format!(
                "Rings mark the growth peaks inside the grid above the {} threshold (and at least a tenth of \
                 the largest).",
                growth_text(t)
            ),
            (false, false) => {
                "Rings mark the growth peaks inside the grid of at least a tenth of the largest.".to_owned()
            }
        };
        vars.extend([("dots", dots), ("uncertified", uncertified.to_owned()), ("rings", rings)]);
        vars
    }
}

/// The Campbell diagram: judder frequency against speed.
pub(crate) fn campbell<DB: DrawingBackend>(
    root: &Area<DB>,
    title: &str,
    model: &CampbellModel,
    tips: &mut Tips,
) -> DrawResult {
    let Shown { data, ctx, .. } = model.shown;
    let t = ctx.threshold;
    let (theme, main, side) = with_key(root)?;
    let series = model.shown.series();
    let (f0, f1) = data.speed_range();
    let modes = &data.summary.natural_modes;
    let top = extent(
        series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.frequency_hz))
            .chain(modes.iter().map(|m| m.frequency_hz)),
    )
    .map_or(1000.0, |(_, hi)| hi * 1.05);
    let gutter = 30.0;
    let panel = Panel::new(theme, ctx.speed_axis(), "judder frequency (Hz)").title(title);
    let (x0, x1) = (ctx.speed(f0), ctx.speed(f1));
    let mut chart = panel.y_labels_px(76.0).right_margin_px(gutter).draw(&main, x0..x1, 0.0..top)?;
    let (xs, ys) = chart.plotting_area().get_pixel_range();

    // Orders n·f, thin grey lines.
    let mut rows: Vec<u32> = series.iter().map(|s| s.hot_spots).collect();
    rows.dedup();
    let order_style = MUTED.mix(0.7).stroke_width(1);
    let ends: Vec<(u32, f64)> =
        rows.iter().map(|&n| (n, f1.min(top / f64::from(n)))).filter(|&(_, end)| end > f0).collect();
    for &(n, end) in &ends {
        let n_f = f64::from(n);
        chart.draw_series([PathElement::new(
            vec![(x0, n_f * f0), (ctx.speed(end), n_f * end)],
            order_style,
        )])?;
    }

    // Unstable roots, one dot per 2 × 2 pixels (the fastest-growing root
    // there), drawn slowest first so the fastest stay on top; those of
    // uncertified strips as hollow grey markers over them.
    let mut dots: BTreeMap<(i32, i32), (f64, f64, f64)> = BTreeMap::new();
    let mut uncertified: BTreeMap<(i32, i32), (f64, f64)> = BTreeMap::new();
    let cell = theme.ipx(2.0).max(1);
    for s in &series {
        for p in s.points.iter().filter(|p| p.growth_per_s > 0.0 && p.frequency_hz <= top) {
            let at = (ctx.speed(p.speed_hz), p.frequency_hz);
            let (x, y) = chart.backend_coord(&at);
            let key = (x.div_euclid(cell), y.div_euclid(cell));
            if !p.certified {
                uncertified.entry(key).or_insert(at);
                continue;
            }
            let dot = dots.entry(key).or_insert((at.0, at.1, p.growth_per_s));
            if p.growth_per_s > dot.2 {
                *dot = (at.0, at.1, p.growth_per_s);
            }
        }
    }
    let mut dots: Vec<(f64, f64, f64)> = dots.into_values().collect();
    dots.sort_by(|a, b| a.2.total_cmp(&b.2));
    let g_max = model.g_max.max(f64::MIN_POSITIVE);
    let colour = |g: f64| {
        if g <= t {
            crate::style::BELOW_THRESHOLD
        } else {
            let span = (g_max - t).max(f64::MIN_POSITIVE);
            sequential_colour((g - t) / span)
        }
    };
    let radius = theme.ipx(1.6).max(1);
    chart.draw_series(dots.iter().map(|&(x, fr, g)| Circle::new((x, fr), radius, colour(g).filled())))?;
    chart.draw_series(uncertified.values().map(|&at| uncertified_marker(at, theme)))?;

    // Each band's growth peak inside the grid, above the threshold: a ring
    // with its tooltip (a peak at the grid's edge is no resonance).
    for &(n, branch, p) in model.rings.iter().filter(|r| r.2.frequency_hz <= top) {
        let at = (ctx.speed(p.speed_hz), p.frequency_hz);
        let r = theme.ipx(4.5);
        chart.draw_series([Circle::new(at, r, INK.stroke_width(1))])?;
        tips.circle(chart.backend_coord(&at), r + 2, peak_tip(ctx, n, branch.name(), &p, false));
    }

    // Natural frequencies of Table 3, over the dots.
    let mut placer = Placer::new(Rect {
        x: xs.start,
        y: ys.start,
        w: xs.end - xs.start + theme.ipx(gutter),
        h: ys.end - ys.start,
    });
    let (dash_len, gap) = dash(theme);
    let mode_style = INK.stroke_width(theme.upx(1.5));
    let note = theme.note();
    for (k, mode) in modes.iter().enumerate().filter(|(_, m)| m.frequency_hz < top) {
        let fm = mode.frequency_hz;
        chart.draw_series(DashedLineSeries::new([(x0, fm), (x1, fm)], dash_len, gap, mode_style))?;
        let text = format!("mode {}: {:.1} Hz", k + 1, fm);
        let (w, h) = root.estimate_text_size(&text, &note)?;
        let (x, y) = chart.backend_coord(&(x0, fm));
        let (w, h, g) = (w as i32, h as i32, theme.ipx(6.0));
        let candidates = [Rect { x: x + g, y: y - h - g, w, h }, Rect { x: x + g, y: y + g, w, h }];
        if let Some(r) = placer.place(candidates) {
            boxed_text(root, &text, &note, (r.x, r.y), (r.w, r.h))?;
        }
    }

    // Order numbers where the orders leave the plot: in the gutter on the
    // right, or above the top edge.
    let small = theme.note_in(MUTED);
    for &(n, end) in ends.iter().rev() {
        let text = n.to_string();
        let (w, h) = root.estimate_text_size(&text, &small)?;
        let (x, y) = chart.backend_coord(&(ctx.speed(end), f64::from(n) * end));
        let (w, h) = (w as i32, h as i32);
        let candidate = if end < f1 {
            Rect { x: x - w / 2, y: y - h - 2, w, h }
        } else {
            Rect { x: x + 4, y: y - h / 2, w, h }
        };
        if let Some(r) = placer.place([candidate]) {
            root.draw_text(&text, &small, (r.x, r.y))?;
        }
    }
    let (gx, gy) = (xs.end + 4, ys.start - theme.ipx(22.0));
    root.draw_text("n", &small, (gx, gy))?;

    let (_, side_height) = side.dim_in_pixel();
    let (bar, key) = side.split_vertically(side_height as i32 - theme.ipx(80.0));
    let lo = if t > 0.0 { t.min(g_max) } else { 0.0 };
    let bar_title = if t > 0.0 { "σω (1/s) > threshold" } else { "σω (1/s), σ > 0" };
    colour_bar(&bar, theme, bar_title, (lo, g_max.max(lo + f64::EPSILON)), 48, |v| {
        sequential_colour((v - lo) / (g_max - lo).max(f64::MIN_POSITIVE))
    })?;
    let x = theme.ipx(14.0);
    let note = left_centred(&theme.note());
    let mut y = theme.ipx(12.0);
    if model.below {
        key.draw(&Circle::new(
            (x + theme.ipx(14.0), y),
            theme.ipx(4.0),
            crate::style::BELOW_THRESHOLD.filled(),
        ))?;
        key.draw_text("≤ threshold", &note, (x + theme.ipx(34.0), y))?;
        y += theme.ipx(22.0);
    }
    if !uncertified.is_empty() {
        key.draw(&uncertified_marker((x + theme.ipx(14.0), y), theme))?;
        key.draw_text("not certified", &note, (x + theme.ipx(34.0), y))?;
    }
    Ok(())
}

// ---------------------------------------------------------------------------
// The root locus

/// Families in the order the root locus draws and keys them.
/// The in-phase roots come after the anti-phase ones: they sit at one σ
/// per strip, which the anti-phase roots sweep through.
const LOCUS_ORDER: [Branch; 4] = [Branch::Mechanical, Branch::Unlabelled, Branch::AntiPhase, Branch::InPhase];

/// The root locus laid out: the families present and whether a zoom on the
/// thermal roots is drawn.
pub(crate) struct LocusModel<'a> {
    data: &'a SweepData,
    ctx: Ctx,
    /// Roots of each family in roots.csv, in [`LOCUS_ORDER`].
    counts: [usize; 4],
    /// σ range of all roots, and of the thermal roots when a zoom on them
    /// is drawn.
    sigma: (f64, f64),
    zoom: Option<(f64, f64)>,
    uncertified: bool,
}

impl<'a> LocusModel<'a> {
    pub(crate) fn new(data: &'a SweepData, ctx: Ctx) -> Self {
        let mut counts = [0; 4];
        for p in data.every_root() {
            counts[LOCUS_ORDER.iter().position(|&b| b == p.branch).unwrap_or(0)] += 1;
        }
        let sigma = extent(data.every_root().map(|p| p.sigma).chain([0.0])).unwrap_or((-1.0, 1.0));
        let thermal =
            extent(data.every_root().filter(|p| p.branch.is_thermal()).map(|p| p.sigma).chain([0.0]));
        // A zoom when the thermal roots would sit within an eighth of the
        // full σ range.
        let zoom = thermal.filter(|t| (t.1 - t.0) * 8.0 < sigma.1 - sigma.0 && t.1 > t.0);
        let uncertified = data.every_root().any(|p| !p.certified);
        Self { data, ctx, counts, sigma, zoom, uncertified }
    }

    pub(crate) fn vars(&self) -> Vec<(&'static str, String)> {
        let (f0, f1) = self.data.speed_range();
        let (lo, hi) = self.data.hot_spot_range();
        let hues = ["green", "purple", "red", "blue"];
        let drawn: Vec<String> = LOCUS_ORDER
            .iter()
            .zip(hues)
            .zip(self.counts)
            .filter(|(_, count)| *count > 0)
            .map(|((b, hue), count)| format!("{} roots in {hue} ({count})", b.name()))
            .collect();
        let zoom = match self.zoom {
            Some((a, b)) => format!(
                " Bottom: the thermal roots near σ = 0 (σ from {} to {}), which the full range (top) squeezes \
                 into a line.",
                engineering(a, 3),
                engineering(b, 3)
            ),
            None => String::new(),
        };
        let uncertified = if self.uncertified {
            " Hollow grey markers: roots of strips that could not be certified."
        } else {
            ""
        };
        vec![
            ("f0", self.ctx.speed_text(f0)),
            ("f1", self.ctx.speed_text(f1)),
            ("lo", lo.to_string()),
            ("hi", hi.to_string()),
            ("branches_drawn", drawn.join(", ")),
            ("zoom", zoom),
            ("uncertified", uncertified.to_owned()),
        ]
    }
}

/// A panel of the root locus: its area, its σ range and its caption.
type LocusPanel<DB> = (Area<DB>, (f64, f64), Option<String>);

/// The root locus: σ against Im s of every root of the strips, each family
/// in its hue, lighter at low speed and darker at high speed.
pub(crate) fn root_locus<DB: DrawingBackend>(
    root: &Area<DB>,
    title: &str,
    model: &LocusModel,
    tips: &mut Tips,
) -> DrawResult {
    let (theme, main, side) = with_key(root)?;
    let data = model.data;
    let ctx = model.ctx;
    let (f0, f1) = data.speed_range();
    let (lo, hi) = data.hot_spot_range();
    let area = main.titled(title, theme.title())?;
    let (_, height) = area.dim_in_pixel();
    let panels: Vec<LocusPanel<DB>> = match model.zoom {
        Some(zoom) => {
            let (top, bottom) = area.split_vertically((f64::from(height) * 0.5) as i32);
            let caption = "zoom: the thermal roots near σ = 0".to_owned();
            vec![(top, model.sigma, None), (bottom, zoom, Some(caption))]
        }
        None => vec![(area, model.sigma, None)],
    };
    let speed_t = |f: f64| if f1 > f0 { (f - f0) / (f1 - f0) } else { 1.0 };
    let x = (f64::from(lo) - 0.5)..(f64::from(hi) + 0.5);
    for (area, range, caption) in &panels {
        let panel =
            Panel::new(theme, "Im s (oscillations per revolution)", "σ (real part of s)").y_labels_px(92.0);
        let panel = match caption {
            Some(text) => panel.caption(text, theme.note()),
            None => panel,
        };
        let mut chart = panel.draw(area, x.clone(), padded(*range, 0.06, 0.06))?;
        let y_range = padded(*range, 0.06, 0.06);
        chart
            .draw_series(LineSeries::new([(x.start, 0.0), (x.end, 0.0)], INK.stroke_width(theme.upx(1.5))))?;
        // One dot per family per 2 × 2 pixels: the root at the highest
        // speed there, drawn from the lowest speed up.
        let cell = theme.ipx(2.0).max(1);
        let tip_cell = theme.ipx(14.0).max(4);
        let mut dots: BTreeMap<(usize, i32, i32), RootRow> = BTreeMap::new();
        let mut grey: BTreeMap<(i32, i32), RootRow> = BTreeMap::new();
        let mut tipped: BTreeMap<(usize, i32, i32), RootRow> = BTreeMap::new();
        for p in data.every_root().filter(|p| y_range.contains(&p.sigma)) {
            let (px, py) = chart.backend_coord(&(p.im, p.sigma));
            if !p.certified {
                grey.entry((px.div_euclid(3 * cell), py.div_euclid(3 * cell))).or_insert(*p);
                continue;
            }
            let family = LOCUS_ORDER.iter().position(|&b| b == p.branch).unwrap_or(0);
            let keep = |slot: &mut RootRow| {
                if p.speed_hz > slot.speed_hz {
                    *slot = *p;
                }
            };
            keep(dots.entry((family, px.div_euclid(cell), py.div_euclid(cell))).or_insert(*p));
            keep(tipped.entry((family, px.div_euclid(tip_cell), py.div_euclid(tip_cell))).or_insert(*p));
        }
        let mut dots: Vec<(usize, RootRow)> = dots.into_iter().map(|((f, ..), p)| (f, p)).collect();
        dots.sort_by(|a, b| a.0.cmp(&b.0).then(a.1.speed_hz.total_cmp(&b.1.speed_hz)));
        let radius = theme.ipx(1.8).max(1);
        chart.draw_series(dots.iter().map(|(_, p)| {
            Circle::new((p.im, p.sigma), radius, branch_colour(p.branch, speed_t(p.speed_hz)).filled())
        }))?;
        chart.draw_series(grey.values().map(|p| uncertified_marker((p.im, p.sigma), theme)))?;
        for p in tipped.values() {
            let text = format!(
                "n = {} {} at {}: σ = {}, Im s = {}; σω = {}, judder {} Hz",
                p.hot_spots,
                p.branch.name(),
                ctx.speed_text(p.speed_hz),
                engineering(p.sigma, 4),
                engineering(p.im, 6),
                growth_text(p.growth_per_s),
                engineering(p.frequency_hz, 5)
            );
            tips.circle(chart.backend_coord(&(p.im, p.sigma)), tip_cell / 2, text);
        }
    }

    // Key: each family's hue from the lowest to the highest speed.
    let note = left_centred(&theme.note());
    let x = theme.ipx(10.0);
    let mut y = theme.ipx(56.0);
    side.draw_text("family, by speed", &note, (x, y))?;
    let width = theme.ipx(120.0);
    for (k, &b) in LOCUS_ORDER.iter().enumerate().rev() {
        if model.counts[k] == 0 {
            continue;
        }
        y += theme.ipx(28.0);
        side.draw_text(b.name(), &note, (x, y))?;
        y += theme.ipx(16.0);
        let steps = 12;
        for s in 0..steps {
            let (a, c) = (x + width * s / steps, x + width * (s + 1) / steps);
            let colour = branch_colour(b, (f64::from(s) + 0.5) / f64::from(steps));
            side.draw(&Rectangle::new([(a, y - theme.ipx(6.0)), (c, y + theme.ipx(6.0))], colour.filled()))?;
        }
    }
    y += theme.ipx(26.0);
    side.draw_text(&format!("light: {}", ctx.speed_text(f0)), &note, (x, y))?;
    y += theme.ipx(18.0);
    side.draw_text(&format!("dark: {}", ctx.speed_text(f1)), &note, (x, y))?;
    y += theme.ipx(30.0);
    side.draw(&PathElement::new(vec![(x, y), (x + theme.ipx(28.0), y)], INK.stroke_width(theme.upx(1.5))))?;
    side.draw_text("σ = 0", &note, (x + theme.ipx(34.0), y))?;
    if model.uncertified {
        y += theme.ipx(24.0);
        side.draw(&uncertified_marker((x + theme.ipx(14.0), y), theme))?;
        side.draw_text("not certified", &note, (x + theme.ipx(34.0), y))?;
    }
    Ok(())
}
