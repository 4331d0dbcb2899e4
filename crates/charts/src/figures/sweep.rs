//! The charts of a sweep: Fig. 6, the stability map, the Campbell diagram
//! and the thermal rates of a thermal-rates sweep.
//!
//! A cell whose strip could not be certified (`certified = false` in
//! roots.csv) is drawn as such: grey in the map, a hollow grey marker (and
//! a gap in the curve) in Fig. 6 and the Campbell diagram, with a key entry
//! "not certified"; it never sets a colour scale, a σ = 0 line or the
//! shading of the unstable region.

use std::collections::BTreeMap;

use judder_model::Branch;
use judder_results::RootRow;
use plotters::element::DashedPathElement;
use plotters::prelude::*;

use super::Branches;
use super::common::{Area, LinearChart, Panel, blank, boxed_text, colour_bar, dash, extent, padded};
use crate::figure::{DrawError, DrawResult};
use crate::layout::{Placer, Rect, around, thin};
use crate::style::{
    DIVERGING_STEPS, INK, MISSING, MUTED, Theme, UNCERTIFIED, diverging_colour, diverging_level,
    hot_spot_colour, sequential_colour,
};
use crate::{Series, SweepData};

/// A sweep as a chart shows it: its results and the branches drawn.
#[derive(Clone, Copy)]
pub(crate) struct Shown<'a> {
    pub data: &'a SweepData,
    pub branches: Branches,
}

impl<'a> Shown<'a> {
    /// The series shown.
    fn series(self) -> Vec<&'a Series> {
        self.data.series.iter().filter(|s| self.branches.includes(s.branch)).collect()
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

/// Fig. 6: growth rate against speed, one curve per (n, branch).
pub(crate) fn growth<DB: DrawingBackend>(root: &Area<DB>, title: &str, shown: Shown) -> DrawResult {
    let Shown { data, branches } = shown;
    let (theme, main, side) = with_key(root)?;
    let series = shown.series();
    let range = data.hot_spot_range();
    let (f0, f1) = data.speed_range();
    let growth = extent(series.iter().flat_map(|s| s.points.iter().map(|p| p.growth_per_s)).chain([0.0]))
        .unwrap_or((-1.0, 1.0));
    let panel =
        Panel::new(theme, "rotation speed f (Hz)", "growth rate σω (1/s)").title(title).y_labels_px(76.0);
    let mut chart = panel.draw(&main, f0..f1, padded(growth, 0.05, 0.12))?;

    // Each curve in runs of certified roots, thinned to the pixel columns.
    let column = |x: f64| chart.backend_coord(&(x, 0.0)).0;
    let runs: Vec<Vec<Vec<(f64, f64)>>> = series
        .iter()
        .map(|s| {
            let runs = s.points.split(|p| !p.certified).filter(|run| !run.is_empty());
            runs.map(|run| {
                thin(&run.iter().map(|p| (p.speed_hz, p.growth_per_s)).collect::<Vec<_>>(), column)
            })
            .collect()
        })
        .collect();
    shade_unstable(&mut chart, shown, range)?;
    chart.draw_series(LineSeries::new([(f0, 0.0), (f1, 0.0)], INK.stroke_width(theme.upx(1.5))))?;

    let (dash_len, gap) = dash(theme);
    for (s, runs) in series.iter().zip(runs) {
        let colour = hot_spot_colour(s.hot_spots, range);
        for points in runs {
            if s.branch == Branch::InPhase {
                // The in-phase roots stay close to zero: thinner, so the
                // anti-phase curves read through them.
                let style = colour.stroke_width(theme.upx(1.5));
                chart.draw_series(DashedLineSeries::new(points, dash_len, gap, style))?;
            } else {
                chart.draw_series(LineSeries::new(points, colour.stroke_width(theme.upx(2.0))))?;
            }
        }
    }
    let uncertified: Vec<&RootRow> = series.iter().flat_map(|s| &s.points).filter(|p| !p.certified).collect();
    chart.draw_series(uncertified.iter().map(|p| uncertified_marker((p.speed_hz, p.growth_per_s), theme)))?;

    // Peaks: every interior maximum above zero is marked; the highest of
    // each n is labelled, the tallest first, where a label fits.
    let (xs, ys) = chart.plotting_area().get_pixel_range();
    let mut placer =
        Placer::new(Rect { x: xs.start, y: ys.start, w: xs.end - xs.start, h: ys.end - ys.start });
    let radius = theme.ipx(5.0);
    let mut best: BTreeMap<u32, (f64, f64, f64)> = BTreeMap::new();
    for s in &series {
        let colour = hot_spot_colour(s.hot_spots, range);
        let Some(band) = data.band_of(s) else { continue };
        for peak in band.peaks.iter().filter(|p| p.growth_per_s > 0.0) {
            let at = (peak.speed_hz, peak.growth_per_s);
            chart.draw_series([Circle::new(at, radius, colour.filled())])?;
            chart.draw_series([Circle::new(at, radius, INK.stroke_width(1))])?;
            let (x, y) = chart.backend_coord(&at);
            placer.block(Rect { x: x - radius, y: y - radius, w: 2 * radius, h: 2 * radius });
            let entry = best.entry(s.hot_spots).or_insert((at.0, at.1, peak.frequency_hz));
            if at.1 > entry.1 {
                *entry = (at.0, at.1, peak.frequency_hz);
            }
        }
    }
    let mut labels: Vec<(u32, (f64, f64, f64))> = best.into_iter().collect();
    labels.sort_by(|a, b| b.1.1.total_cmp(&a.1.1).then(a.0.cmp(&b.0)));
    let style = theme.note();
    for (n, (f, g, judder)) in labels {
        let text = format!("n={n} · {judder:.1} Hz");
        let (w, h) = root.estimate_text_size(&text, &style)?;
        let (x, y) = chart.backend_coord(&(f, g));
        if let Some(r) = placer.place(around(x, y, w as i32, h as i32, theme.ipx(7.0))) {
            boxed_text(root, &text, &style, (r.x, r.y), (r.w, r.h))?;
        }
    }

    // Key: line styles and markers, then the colour of each hot-spot number.
    let mut y = theme.ipx(60.0);
    let x = theme.ipx(10.0);
    let sample = theme.ipx(30.0);
    let line_style = INK.stroke_width(theme.upx(2.0));
    let key_text = |text: &str, y: i32| {
        side.draw_text(text, &theme.note(), (x + sample + theme.ipx(6.0), y - theme.ipx(8.0)))
    };
    if branches.includes(Branch::AntiPhase) {
        side.draw(&PathElement::new(vec![(x, y), (x + sample, y)], line_style))?;
        key_text("anti-phase", y)?;
        y += theme.ipx(24.0);
    }
    if branches.includes(Branch::InPhase) {
        side.draw(&DashedPathElement::new(vec![(x, y), (x + sample, y)], dash_len, gap, line_style))?;
        key_text("in-phase", y)?;
        y += theme.ipx(24.0);
    }
    side.draw(&Circle::new((x + sample / 2, y), radius, INK.stroke_width(1)))?;
    key_text("peak", y)?;
    if !uncertified.is_empty() {
        y += theme.ipx(24.0);
        side.draw(&uncertified_marker((x + sample / 2, y), theme))?;
        key_text("not certified", y)?;
    }
    y += theme.ipx(40.0);
    let (_, side_height) = side.dim_in_pixel();
    hot_spot_key(&side, theme, range, y, side_height as i32 - theme.ipx(60.0))?;
    Ok(())
}

/// Shades the unstable region, the area between zero and the largest
/// positive growth at each speed, in the colour of the hot-spot number that
/// grows fastest there. Overlapping bands of many n would stack into an
/// opaque block; the upper envelope stays light and tells which n dominates
/// at each speed.
fn shade_unstable<'a, DB: DrawingBackend + 'a>(
    chart: &mut LinearChart<'a, DB>,
    shown: Shown,
    range: (u32, u32),
) -> DrawResult {
    let grid = grid(shown);
    // The fastest-growing unstable root at each grid speed, then the
    // highest of each pixel column.
    let mut columns: Vec<(i32, Option<Top>)> = Vec::new();
    for (k, &speed) in grid.speeds.iter().enumerate() {
        let top = (0..grid.rows.len())
            .filter_map(|r| grid.trusted(r, k).filter(|v| *v > 0.0).map(|v| (r, v)))
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(r, growth)| Top { speed_hz: speed, growth, n: grid.rows[r] });
        let column = chart.backend_coord(&(speed, 0.0)).0;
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
        let run: Vec<(f64, f64)> = tops[start..c].iter().flatten().map(|t| (t.speed_hz, t.growth)).collect();
        let mut outline = vec![(run[0].0, 0.0)];
        outline.extend(&run);
        // Up to the next run's first point, so that neighbouring runs meet.
        let end = match tops.get(c).copied().flatten() {
            Some(next) => {
                outline.push((next.speed_hz, next.growth));
                next.speed_hz
            }
            None => run[run.len() - 1].0,
        };
        outline.push((end, 0.0));
        chart.draw_series([Polygon::new(outline, hot_spot_colour(n, range).mix(0.16).filled())])?;
    }
    Ok(())
}

/// The fastest-growing unstable root at one speed.
#[derive(Clone, Copy)]
struct Top {
    speed_hz: f64,
    growth: f64,
    n: u32,
}

/// The colour key of the hot-spot numbers: one swatch per n from `top` to
/// `bottom` (px in `area`), n labelled as often as the space allows.
fn hot_spot_key<DB: DrawingBackend>(
    area: &Area<DB>,
    theme: Theme,
    (lo, hi): (u32, u32),
    top: i32,
    bottom: i32,
) -> DrawResult {
    let note = theme.note();
    let x = theme.ipx(10.0);
    area.draw_text("hot spots n", &note, (x, top))?;
    let top = top + theme.ipx(26.0);
    let count = (hi - lo + 1) as i32;
    let cell = ((bottom - top) / count).clamp(1, theme.ipx(22.0));
    let label_every = ((theme.px(16.0) / f64::from(cell)).ceil() as u32).max(1);
    let label_every =
        [1, 2, 5, 10, 20, 50, 100].into_iter().find(|&k| k >= label_every).unwrap_or(label_every);
    for (k, n) in (lo..=hi).enumerate() {
        let y0 = top + k as i32 * cell;
        area.draw(&Rectangle::new(
            [(x, y0), (x + theme.ipx(26.0), y0 + cell)],
            hot_spot_colour(n, (lo, hi)).filled(),
        ))?;
        let spaced = n % label_every == 0 && n - lo >= label_every && hi - n >= label_every;
        if spaced || n == lo || n == hi {
            let style = note.pos(plotters::style::text_anchor::Pos::new(
                plotters::style::text_anchor::HPos::Left,
                plotters::style::text_anchor::VPos::Center,
            ));
            area.draw_text(&n.to_string(), &style, (x + theme.ipx(32.0), y0 + cell / 2))?;
        }
    }
    Ok(())
}

/// The growth of the rightmost shown root per (row, speed), NaN where
/// roots.csv has none, with the grid's speeds and hot-spot numbers, and
/// whether each cell is certified.
struct Grid {
    speeds: Vec<f64>,
    rows: Vec<u32>,
    values: Vec<Vec<f64>>,
    certified: Vec<Vec<bool>>,
}

impl Grid {
    /// The growth of a cell, 1/s, if roots.csv has it and it is certified.
    fn trusted(&self, r: usize, k: usize) -> Option<f64> {
        let v = self.values[r][k];
        (v.is_finite() && self.certified[r][k]).then_some(v)
    }
}

fn grid(shown: Shown) -> Grid {
    let series = shown.series();
    let mut speeds: Vec<f64> = series.iter().flat_map(|s| s.points.iter().map(|p| p.speed_hz)).collect();
    speeds.sort_by(f64::total_cmp);
    speeds.dedup();
    let mut rows: Vec<u32> = series.iter().map(|s| s.hot_spots).collect();
    rows.dedup();
    let mut values = vec![vec![f64::NAN; speeds.len()]; rows.len()];
    let mut certified = vec![vec![true; speeds.len()]; rows.len()];
    for s in series {
        let r = rows.binary_search(&s.hot_spots).expect("every row is listed");
        let mut k = 0;
        for p in &s.points {
            while speeds[k] < p.speed_hz {
                k += 1;
            }
            let v = &mut values[r][k];
            *v = if v.is_nan() { p.growth_per_s } else { v.max(p.growth_per_s) };
            certified[r][k] &= p.certified;
        }
    }
    Grid { speeds, rows, values, certified }
}

/// Cell edges of a sorted grid: midpoints, and half a step beyond the ends.
fn cell_edges(speeds: &[f64]) -> Vec<f64> {
    let n = speeds.len();
    if n == 1 {
        return vec![speeds[0] - 0.5, speeds[0] + 0.5];
    }
    let mut edges = Vec::with_capacity(n + 1);
    edges.push(speeds[0] - 0.5 * (speeds[1] - speeds[0]));
    edges.extend(speeds.windows(2).map(|w| 0.5 * (w[0] + w[1])));
    edges.push(speeds[n - 1] + 0.5 * (speeds[n - 1] - speeds[n - 2]));
    edges
}

/// How a cell of the stability map is filled.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Fill {
    /// No root in roots.csv.
    Missing,
    /// The strip's count is not certified.
    Uncertified,
    /// A step of the diverging scale.
    Level(i32),
}

/// A tick label of the hot-spot axis: whole numbers only.
fn integer_tick(v: &f64) -> String {
    if (v - v.round()).abs() < 1e-9 { format!("{}", v.round()) } else { String::new() }
}

/// The stability map: speed × hot-spot number, coloured by growth.
pub(crate) fn map<DB: DrawingBackend>(root: &Area<DB>, title: &str, shown: Shown) -> DrawResult {
    let (theme, main, side) = with_key(root)?;
    let grid = grid(shown);
    if grid.speeds.is_empty() {
        return Ok(());
    }
    let edges = cell_edges(&grid.speeds);
    let (lo, hi) = (grid.rows[0], grid.rows[grid.rows.len() - 1]);
    let rows = grid.rows.len();
    let cells = || (0..rows).flat_map(|r| (0..grid.speeds.len()).map(move |k| (r, k)));
    let limit = cells().filter_map(|(r, k)| grid.trusted(r, k)).fold(0.0_f64, |m, v| m.max(v.abs()));
    let limit = if limit > 0.0 { limit } else { 1.0 };
    let panel = Panel::new(theme, "rotation speed f (Hz)", "hot spots n").title(title).y_labels_px(64.0);
    let y_ticks = if rows <= 16 { rows + 1 } else { rows / 2 + 1 };
    let mut chart = panel.no_grid().y_ticks(y_ticks).y_format(integer_tick).draw(
        &main,
        edges[0]..edges[edges.len() - 1],
        (f64::from(lo) - 0.5)..(f64::from(hi) + 0.5),
    )?;

    // Runs of cells of one fill, one rectangle each.
    let fill = |r: usize, k: usize| match grid.values[r][k] {
        v if !v.is_finite() => Fill::Missing,
        _ if !grid.certified[r][k] => Fill::Uncertified,
        v => Fill::Level(diverging_level(v, limit)),
    };
    for (r, &n) in grid.rows.iter().enumerate() {
        let (y0, y1) = (f64::from(n) - 0.5, f64::from(n) + 0.5);
        let mut start = 0;
        while start < grid.speeds.len() {
            let step = fill(r, start);
            let mut end = start + 1;
            while end < grid.speeds.len() && fill(r, end) == step {
                end += 1;
            }
            let colour = match step {
                Fill::Missing => MISSING,
                Fill::Uncertified => UNCERTIFIED,
                Fill::Level(level) => diverging_colour(level),
            };
            chart.draw_series([Rectangle::new([(edges[start], y0), (edges[end], y1)], colour.filled())])?;
            start = end;
        }
    }

    // σ = 0: the boundaries between stable and unstable certified cells.
    let unstable = |r: usize, k: usize| grid.trusted(r, k).map(|v| v > 0.0);
    let contour = INK.stroke_width(theme.upx(2.0));
    let mut segments: Vec<[(f64, f64); 2]> = Vec::new();
    for (r, &n) in grid.rows.iter().enumerate() {
        let (y0, y1) = (f64::from(n) - 0.5, f64::from(n) + 0.5);
        for k in 1..grid.speeds.len() {
            if let (Some(a), Some(b)) = (unstable(r, k - 1), unstable(r, k))
                && a != b
            {
                segments.push([(edges[k], y0), (edges[k], y1)]);
            }
        }
        if r + 1 < rows && grid.rows[r + 1] == n + 1 {
            let mut k = 0;
            while k < grid.speeds.len() {
                let differs =
                    |k: usize| matches!((unstable(r, k), unstable(r + 1, k)), (Some(a), Some(b)) if a != b);
                if !differs(k) {
                    k += 1;
                    continue;
                }
                let start = k;
                while k < grid.speeds.len() && differs(k) {
                    k += 1;
                }
                segments.push([(edges[start], y1), (edges[k], y1)]);
            }
        }
    }
    let boundary = !segments.is_empty();
    chart.draw_series(segments.into_iter().map(|s| PathElement::new(s.to_vec(), contour)))?;

    let (_, side_height) = side.dim_in_pixel();
    let (bar, key) = side.split_vertically(side_height as i32 - theme.ipx(80.0));
    colour_bar(&bar, theme, "σω (1/s)", (-limit, limit), 2 * DIVERGING_STEPS as usize, |v| {
        diverging_colour(diverging_level(v, limit))
    })?;
    let x = theme.ipx(14.0);
    let note = theme.note();
    if boundary {
        key.draw(&PathElement::new(
            vec![(x, theme.ipx(12.0)), (x + theme.ipx(28.0), theme.ipx(12.0))],
            contour,
        ))?;
        key.draw_text("σ = 0", &note, (x + theme.ipx(34.0), theme.ipx(4.0)))?;
    } else {
        let any_unstable = cells().any(|(r, k)| unstable(r, k) == Some(true));
        let all = if any_unstable { "unstable" } else { "stable" };
        key.draw_text(&format!("every cell {all}:"), &note, (x, theme.ipx(4.0)))?;
        key.draw_text("no σ = 0 line", &note, (x, theme.ipx(22.0)))?;
    }
    if cells().any(|(r, k)| fill(r, k) == Fill::Uncertified) {
        let (y0, y1) = (theme.ipx(44.0), theme.ipx(58.0));
        key.draw(&Rectangle::new([(x, y0), (x + theme.ipx(28.0), y1)], UNCERTIFIED.filled()))?;
        key.draw_text("not certified", &note, (x + theme.ipx(34.0), theme.ipx(42.0)))?;
    }
    Ok(())
}

/// The Campbell diagram: judder frequency against speed.
pub(crate) fn campbell<DB: DrawingBackend>(root: &Area<DB>, title: &str, shown: Shown) -> DrawResult {
    let data = shown.data;
    let (theme, main, side) = with_key(root)?;
    let series = shown.series();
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
    let panel = Panel::new(theme, "rotation speed f (Hz)", "judder frequency (Hz)").title(title);
    let mut chart = panel.y_labels_px(76.0).right_margin_px(gutter).draw(&main, f0..f1, 0.0..top)?;
    let (xs, ys) = chart.plotting_area().get_pixel_range();

    // Orders n·f, thin grey lines.
    let mut rows: Vec<u32> = series.iter().map(|s| s.hot_spots).collect();
    rows.dedup();
    let order_style = MUTED.mix(0.7).stroke_width(1);
    let ends: Vec<(u32, f64)> =
        rows.iter().map(|&n| (n, f1.min(top / f64::from(n)))).filter(|&(_, end)| end > f0).collect();
    for &(n, end) in &ends {
        let n_f = f64::from(n);
        chart.draw_series([PathElement::new(vec![(f0, n_f * f0), (end, n_f * end)], order_style)])?;
    }

    // Unstable roots, one dot per 2 × 2 pixels (the fastest-growing root
    // there), drawn slowest first so the fastest stay on top; those of
    // uncertified strips as hollow grey markers over them.
    let mut dots: BTreeMap<(i32, i32), (f64, f64, f64)> = BTreeMap::new();
    let mut uncertified: BTreeMap<(i32, i32), (f64, f64)> = BTreeMap::new();
    let cell = theme.ipx(2.0).max(1);
    for s in &series {
        for p in s.points.iter().filter(|p| p.growth_per_s > 0.0 && p.frequency_hz <= top) {
            let (x, y) = chart.backend_coord(&(p.speed_hz, p.frequency_hz));
            let key = (x.div_euclid(cell), y.div_euclid(cell));
            if !p.certified {
                uncertified.entry(key).or_insert((p.speed_hz, p.frequency_hz));
                continue;
            }
            let dot = dots.entry(key).or_insert((p.speed_hz, p.frequency_hz, p.growth_per_s));
            if p.growth_per_s > dot.2 {
                *dot = (p.speed_hz, p.frequency_hz, p.growth_per_s);
            }
        }
    }
    let mut dots: Vec<(f64, f64, f64)> = dots.into_values().collect();
    dots.sort_by(|a, b| a.2.total_cmp(&b.2));
    let g_max = dots.last().map_or(1.0, |d| d.2);
    let radius = theme.ipx(1.6).max(1);
    chart.draw_series(
        dots.iter().map(|&(f, fr, g)| Circle::new((f, fr), radius, sequential_colour(g / g_max).filled())),
    )?;
    chart.draw_series(uncertified.values().map(|&at| uncertified_marker(at, theme)))?;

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
        chart.draw_series(DashedLineSeries::new([(f0, fm), (f1, fm)], dash_len, gap, mode_style))?;
        let text = format!("mode {}: {:.1} Hz", k + 1, fm);
        let (w, h) = root.estimate_text_size(&text, &note)?;
        let (x, y) = chart.backend_coord(&(f0, fm));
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
        let (x, y) = chart.backend_coord(&(end, f64::from(n) * end));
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
    colour_bar(&bar, theme, "σω (1/s), σ > 0", (0.0, g_max), 48, |v| sequential_colour(v / g_max))?;
    if !uncertified.is_empty() {
        let x = theme.ipx(14.0);
        key.draw(&uncertified_marker((x + theme.ipx(14.0), theme.ipx(12.0)), theme))?;
        key.draw_text("not certified", &note, (x + theme.ipx(34.0), theme.ipx(4.0)))?;
    }
    Ok(())
}
