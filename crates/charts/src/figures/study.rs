//! The charts of a parameter study: for one varied axis, the peak growth
//! and the first onset speed of each hot-spot number against the
//! parameter; for two axes, a heat map of each set's worst peak growth
//! with its σ = 0 contour. Log axes where the study spaced an axis
//! logarithmically.

use std::collections::BTreeMap;

use judder_results::format::engineering;
use judder_results::{RIGHTMOST, StudyRow};
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::common::{Area, Panel, blank, boxed_text, colour_bar, dash, eng_tick, extent, padded};
use super::{Ctx, growth_text};
use crate::figure::{DrawError, DrawResult};
use crate::layout::{Placer, Rect, rings};
use crate::style::{GrowthScale, INK, OTHER, THRESHOLD, Theme, highlight};
use crate::tips::Tips;
use crate::{StudyAxis, StudyData};

/// What a study line chart shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Quantity {
    /// Peak growth of the rightmost series, 1/s.
    PeakGrowth,
    /// First onset speed of the anti-phase series (in the speed unit).
    Onset,
}

/// `ki = ko = 6.71e6 N/m`: an axis at a value, for tooltips and cells.
fn at_value(axis: &StudyAxis, v: f64) -> String {
    let unit = axis.unit();
    let unit = if unit.is_empty() { String::new() } else { format!(" {unit}") };
    format!("{} = {}{unit}", axis.symbols(), engineering(v, 4))
}

/// One line of a study line chart: a hot-spot number over the sets.
struct StudyLine {
    n: u32,
    /// (axis value, shown value, row) by increasing axis value.
    points: Vec<(f64, f64, StudyRow)>,
}

/// A study line chart laid out.
pub(crate) struct LinesModel<'a> {
    data: &'a StudyData,
    ctx: Ctx,
    quantity: Quantity,
    lines: Vec<StudyLine>,
    /// Highlighted hot-spot numbers (most dangerous first: the largest
    /// rightmost peak growth over the sets), with their colours.
    highlighted: Vec<(u32, RGBColor)>,
    /// Each set's worst band (worst.csv) against the axis, for the growth chart.
    worst: Vec<(f64, f64, StudyRow)>,
}

impl<'a> LinesModel<'a> {
    pub(crate) fn new(data: &'a StudyData, ctx: Ctx, quantity: Quantity) -> Self {
        let axis = &data.axes[0];
        let x_of = |set: usize| data.values_of(set).and_then(|v| v.first().copied());
        let series = match quantity {
            Quantity::PeakGrowth => RIGHTMOST,
            Quantity::Onset => "anti-phase",
        };
        let value = |r: &StudyRow| match quantity {
            Quantity::PeakGrowth => r.peak_growth_per_s,
            Quantity::Onset => r.first_onset_hz.map(|f| ctx.speed(f)),
        };
        let mut lines: BTreeMap<u32, Vec<(f64, f64, StudyRow)>> = BTreeMap::new();
        for r in data.rows.iter().filter(|r| r.branch == series) {
            if let (Some(x), Some(y)) = (x_of(r.set), value(r)) {
                lines.entry(r.hot_spots).or_default().push((x, y, r.clone()));
            }
        }
        let lines: Vec<StudyLine> = lines
            .into_iter()
            .map(|(n, mut points)| {
                points.sort_by(|a, b| a.0.total_cmp(&b.0));
                StudyLine { n, points }
            })
            // Peak growth: the hot-spot numbers that are ever unstable.
            .filter(|l| quantity == Quantity::Onset || l.points.iter().any(|p| p.1 > 0.0))
            .collect();
        // One ranking for both charts: the largest rightmost peak growth.
        let mut best: BTreeMap<u32, f64> = BTreeMap::new();
        for r in data.rows.iter().filter(|r| r.branch == RIGHTMOST) {
            if let Some(g) = r.peak_growth_per_s.filter(|g| *g > 0.0) {
                let b = best.entry(r.hot_spots).or_insert(f64::NEG_INFINITY);
                *b = b.max(g);
            }
        }
        let present: Vec<u32> = lines.iter().map(|l| l.n).collect();
        // The hot-spot numbers that are some set's worst band come first.
        let worst_n: Vec<u32> = data.worst.iter().map(|r| r.hot_spots).collect();
        let mut ranked: Vec<(u32, f64)> = best.into_iter().filter(|(n, _)| present.contains(n)).collect();
        ranked.sort_by(|a, b| {
            (!worst_n.contains(&a.0))
                .cmp(&!worst_n.contains(&b.0))
                .then(b.1.total_cmp(&a.1))
                .then(a.0.cmp(&b.0))
        });
        let mut order: Vec<u32> = ranked.iter().map(|r| r.0).collect();
        let rest: Vec<u32> = present.iter().copied().filter(|n| !order.contains(n)).collect();
        order.extend(rest);
        let highlighted = highlight(&order);
        let mut worst: Vec<(f64, f64, StudyRow)> =
            data.worst.iter().filter_map(|r| Some((x_of(r.set)?, r.peak_growth_per_s?, r.clone()))).collect();
        worst.sort_by(|a, b| a.0.total_cmp(&b.0));
        let _ = axis;
        Self { data, ctx, quantity, lines, highlighted, worst }
    }

    fn colour(&self, n: u32) -> (RGBColor, bool) {
        self.highlighted.iter().find(|h| h.0 == n).map_or((OTHER, false), |h| (h.1, true))
    }

    pub(crate) fn vars(&self) -> Vec<(&'static str, String)> {
        let axis = &self.data.axes[0];
        let highlight = if self.lines.is_empty() {
            match self.quantity {
                Quantity::PeakGrowth => "No hot-spot number is unstable in any set.".to_owned(),
                Quantity::Onset => "No hot-spot number has an onset in any set.".to_owned(),
            }
        } else if self.highlighted.len() == self.lines.len() {
            "One colour per hot-spot number, labelled at its last point.".to_owned()
        } else {
            let names: Vec<String> = self.highlighted.iter().map(|h| h.0.to_string()).collect();
            format!(
                "The {} most dangerous hot-spot numbers (first those that are some set's worst band, then by \
                 their largest peak growth: n = {}) in colour, labelled at their last point; the other {} grey.",
                self.highlighted.len(),
                names.join(", "),
                self.lines.len() - self.highlighted.len()
            )
        };
        let t = self.ctx.threshold;
        let threshold = if t > 0.0 && self.quantity == Quantity::PeakGrowth {
            format!("The dashed red line is the growth threshold {}. ", growth_text(t))
        } else {
            String::new()
        };
        vec![
            ("axis", axis.symbols()),
            ("axis_name", axis.label()),
            ("study", self.data.doc.name.clone()),
            ("log", if axis.log { " (log axis, as the study spaced it)".into() } else { String::new() }),
            ("highlight", highlight),
            ("threshold", threshold),
        ]
    }
}

/// Labels the study's values on the axes: under the plot at each x value
/// (with a light grid line when `grid`) and, when given, left of it at each y value,
/// at most 10 labels an axis (every k-th value). `x_at`, `y_at`: a value
/// inside the other axis' range, to find pixel positions.
fn value_ticks<DB: DrawingBackend, X: Ranged<ValueType = f64>, Y: Ranged<ValueType = f64>>(
    chart: &ChartContext<'_, DB, Cartesian2d<X, Y>>,
    area: &Area<DB>,
    theme: Theme,
    (xs, y_at): (&[f64], f64),
    ys: Option<(&[f64], f64)>,
    grid: bool,
) -> DrawResult {
    let (px, py) = chart.plotting_area().get_pixel_range();
    let every = |n: usize| n.div_ceil(10).max(1);
    let tick = theme.tick();
    let below = tick.pos(Pos::new(HPos::Center, VPos::Top));
    let k = every(xs.len());
    for (i, &v) in xs.iter().enumerate() {
        let (x, _) = chart.backend_coord(&(v, y_at));
        if grid {
            area.draw(&PathElement::new(
                vec![(x, py.start), (x, py.end)],
                crate::style::GRID.stroke_width(1),
            ))?;
        }
        area.draw(&PathElement::new(vec![(x, py.end), (x, py.end + theme.ipx(5.0))], INK.stroke_width(1)))?;
        if i % k == 0 {
            area.draw_text(&eng_tick(&v), &below, (x, py.end + theme.ipx(8.0)))?;
        }
    }
    if let Some((ys, x_at)) = ys {
        let left = tick.pos(Pos::new(HPos::Right, VPos::Center));
        let k = every(ys.len());
        for (i, &v) in ys.iter().enumerate() {
            let (_, y) = chart.backend_coord(&(x_at, v));
            area.draw(&PathElement::new(
                vec![(px.start - theme.ipx(5.0), y), (px.start, y)],
                INK.stroke_width(1),
            ))?;
            if i % k == 0 {
                area.draw_text(&eng_tick(&v), &left, (px.start - theme.ipx(8.0), y))?;
            }
        }
    }
    Ok(())
}

/// The x range of an axis' values, padded (geometrically on a log axis).
fn axis_range(axis: &StudyAxis) -> (f64, f64) {
    let (lo, hi) = extent(axis.values.iter().copied()).unwrap_or((1.0, 2.0));
    if axis.log {
        let r = if hi > lo { (hi / lo).powf(0.04) } else { 1.5 };
        (lo / r, hi * r)
    } else {
        let r = padded((lo, hi), 0.04, 0.04);
        (r.start, r.end)
    }
}

/// A study line chart: peak growth or first onset of each hot-spot number
/// against the (single) varied parameter.
pub(crate) fn lines<DB: DrawingBackend>(
    root: &Area<DB>,
    title: &str,
    model: &LinesModel,
    tips: &mut Tips,
) -> DrawResult {
    let theme = blank(root)?;
    let side_px = 150.0;
    let (main, side) = root.split_horizontally(root.dim_in_pixel().0 - theme.upx(side_px));
    let axis = &model.data.axes[0];
    let (x0, x1) = axis_range(axis);
    if axis.log {
        lines_on(&main, &side, theme, title, model, tips, (x0..x1).log_scale())
    } else {
        lines_on(&main, &side, theme, title, model, tips, x0..x1)
    }
}

#[allow(clippy::too_many_arguments)]
fn lines_on<DB: DrawingBackend, X: AsRangedCoord<Value = f64>>(
    main: &Area<DB>,
    side: &Area<DB>,
    theme: Theme,
    title: &str,
    model: &LinesModel,
    tips: &mut Tips,
    x: X,
) -> DrawResult
where
    X::CoordDescType: ValueFormatter<f64>,
{
    let ctx = model.ctx;
    let axis = &model.data.axes[0];
    let t = ctx.threshold;
    let values = model.lines.iter().flat_map(|l| l.points.iter().map(|p| p.1));
    let (y_desc, y) = match model.quantity {
        Quantity::PeakGrowth => {
            let t_line = if t > 0.0 { t } else { 0.0 };
            let all = values.chain(model.worst.iter().map(|w| w.1)).chain([0.0, t_line]);
            ("peak growth rate σω (1/s)".to_owned(), extent(all).unwrap_or((0.0, 1.0)))
        }
        Quantity::Onset => {
            let name = ctx.speed_axis().replacen("rotation speed", "first onset speed", 1);
            let name = name.replacen("road speed", "first onset road speed", 1);
            (name, extent(values).unwrap_or((0.0, 1.0)))
        }
    };
    let x_desc = axis.label();
    let panel = Panel::new(theme, &x_desc, &y_desc).title(title).no_x_labels().y_labels_px(76.0);
    let y = padded(y, 0.06, 0.12);
    let mut chart = panel.draw(main, x, y.clone())?;
    value_ticks(&chart, main, theme, (&axis.values, y.start), None, true)?;
    let (xr0, xr1) = axis_range(axis);
    let (dash_len, gap) = dash(theme);
    if model.quantity == Quantity::PeakGrowth {
        chart.draw_series(LineSeries::new([(xr0, 0.0), (xr1, 0.0)], INK.stroke_width(theme.upx(1.5))))?;
        if t > 0.0 {
            let style = THRESHOLD.stroke_width(theme.upx(1.5));
            chart.draw_series(DashedLineSeries::new([(xr0, t), (xr1, t)], dash_len, gap, style))?;
        }
    }
    // Grey lines first, highlighted on top, the most dangerous last.
    let rank = |n: u32| model.highlighted.iter().position(|h| h.0 == n).map_or(usize::MAX, |k| k);
    let mut order: Vec<&StudyLine> = model.lines.iter().collect();
    order.sort_by_key(|l| std::cmp::Reverse(rank(l.n)));
    let mut ends: Vec<(u32, (i32, i32))> = Vec::new();
    let mut all_points: Vec<(u32, (i32, i32))> = Vec::new();
    for line in &order {
        let (colour, lit) = model.colour(line.n);
        let style = colour.stroke_width(theme.upx(if lit { 2.0 } else { 1.0 }));
        let points: Vec<(f64, f64)> = line.points.iter().map(|p| (p.0, p.1)).collect();
        chart.draw_series(LineSeries::new(points.clone(), style))?;
        let r = theme.ipx(if lit { 4.0 } else { 2.5 });
        chart.draw_series(points.iter().map(|&p| Circle::new(p, r, colour.filled())))?;
        for p in &line.points {
            let px = chart.backend_coord(&(p.0, p.1));
            all_points.push((line.n, px));
            tips.circle(px, r + 2, point_tip(model, axis, p));
        }
        if lit && let Some(last) = line.points.last() {
            ends.push((line.n, chart.backend_coord(&(last.0, last.1))));
        }
    }
    if model.quantity == Quantity::PeakGrowth && !model.worst.is_empty() {
        let style = INK.stroke_width(theme.upx(2.5));
        let points: Vec<(f64, f64)> = model.worst.iter().map(|w| (w.0, w.1)).collect();
        chart.draw_series(DashedLineSeries::new(points, dash_len, gap, style))?;
    }

    // Labels at each highlighted line's last point, nearer it than any
    // other line's point.
    let (xs, ys) = chart.plotting_area().get_pixel_range();
    let mut placer = Placer::new(Rect {
        x: xs.start,
        y: ys.start,
        w: xs.end - xs.start + theme.ipx(60.0),
        h: ys.end - ys.start,
    });
    for &(_, (x, y)) in &all_points {
        placer.block(Rect { x: x - 3, y: y - 3, w: 6, h: 6 });
    }
    for &(n, colour) in &model.highlighted {
        let Some(&(_, own)) = ends.iter().find(|e| e.0 == n) else { continue };
        let text = format!("n = {n}");
        let style = theme.note_in(colour);
        let (w, h) = main.estimate_text_size(&text, &style)?;
        let others: Vec<(i32, i32)> = all_points.iter().filter(|p| p.0 != n).map(|p| p.1).collect();
        let accept = |r: &Rect| others.iter().all(|&o| r.distance2(own) < r.distance2(o));
        let mut candidates =
            vec![Rect { x: own.0 + theme.ipx(8.0), y: own.1 - h as i32 / 2, w: w as i32, h: h as i32 }];
        candidates.extend(rings(own.0, own.1, w as i32, h as i32, theme.ipx(6.0)));
        if let Some(r) = placer.place_if(candidates, accept) {
            boxed_text(main, &text, &style, (r.x, r.y), (r.w, r.h))?;
        }
    }

    // Key.
    let note = theme.note().pos(Pos::new(HPos::Left, VPos::Center));
    let x = theme.ipx(10.0);
    let sample = theme.ipx(30.0);
    let mut y = theme.ipx(60.0);
    let step = theme.ipx(22.0);
    let series = match model.quantity {
        Quantity::PeakGrowth => "rightmost root",
        Quantity::Onset => "anti-phase root",
    };
    side.draw_text(series, &note, (x, y))?;
    if model.quantity == Quantity::PeakGrowth {
        y += step;
        let style = INK.stroke_width(theme.upx(2.5));
        side.draw(&DashedPathElement::new(vec![(x, y), (x + sample, y)], dash_len, gap, style))?;
        side.draw_text("worst band", &note, (x + sample + theme.ipx(6.0), y))?;
        if t > 0.0 {
            y += step;
            let style = THRESHOLD.stroke_width(theme.upx(1.5));
            side.draw(&DashedPathElement::new(vec![(x, y), (x + sample, y)], dash_len, gap, style))?;
            side.draw_text(
                &format!("{} threshold", growth_text(t)),
                &note,
                (x + sample + theme.ipx(6.0), y),
            )?;
        }
    }
    y += theme.ipx(34.0);
    for &(n, colour) in &model.highlighted {
        side.draw(&Rectangle::new(
            [(x, y - theme.ipx(6.0)), (x + sample, y + theme.ipx(6.0))],
            colour.filled(),
        ))?;
        side.draw_text(&format!("n = {n}"), &note, (x + sample + theme.ipx(6.0), y))?;
        y += step;
    }
    if model.highlighted.len() < model.lines.len() {
        side.draw(&Rectangle::new(
            [(x, y - theme.ipx(6.0)), (x + sample, y + theme.ipx(6.0))],
            OTHER.filled(),
        ))?;
        side.draw_text("other n", &note, (x + sample + theme.ipx(6.0), y))?;
    }
    Ok(())
}

fn point_tip(model: &LinesModel, axis: &StudyAxis, p: &(f64, f64, StudyRow)) -> String {
    let ctx = model.ctx;
    let r = &p.2;
    let peak = match (r.peak_growth_per_s, r.peak_speed_hz) {
        (Some(g), Some(f)) => format!("peak σω {} at {}", growth_text(g), ctx.speed_text(f)),
        _ => "no peak".to_owned(),
    };
    let onset = r.first_onset_hz.map_or(String::new(), |f| format!(", first onset {}", ctx.speed_text(f)));
    format!("{} (set {}): n = {} {}: {peak}{onset}", at_value(axis, p.0), r.set, r.hot_spots, r.branch)
}

// ---------------------------------------------------------------------------
// Two axes: the worst peak growth over the parameter plane

/// The study heat map laid out.
pub(crate) struct MapModel<'a> {
    data: &'a StudyData,
    ctx: Ctx,
    /// Worst row per cell (x index, y index).
    cells: BTreeMap<(usize, usize), StudyRow>,
    scale: GrowthScale,
    /// σ = 0 and threshold boundaries, between cells: ((i, j), (i', j')).
    zero: Vec<((usize, usize), (usize, usize))>,
    over: Vec<((usize, usize), (usize, usize))>,
}

impl<'a> MapModel<'a> {
    pub(crate) fn new(data: &'a StudyData, ctx: Ctx) -> Self {
        let (ax, ay) = (&data.axes[0], &data.axes[1]);
        let mut cells = BTreeMap::new();
        for r in &data.worst {
            let Some(values) = data.values_of(r.set) else { continue };
            let (Some(i), Some(j)) = (
                values.first().and_then(|v| ax.values.iter().position(|a| a == v)),
                values.get(1).and_then(|v| ay.values.iter().position(|a| a == v)),
            ) else {
                continue;
            };
            cells.insert((i, j), r.clone());
        }
        let growth = |c: &(usize, usize)| cells.get(c).and_then(|r: &StudyRow| r.peak_growth_per_s);
        let scale = GrowthScale::of(cells.keys().filter_map(growth), ctx.threshold);
        let boundaries = |side: &dyn Fn(f64) -> bool| {
            let mut out = Vec::new();
            for &(i, j) in cells.keys() {
                for next in [(i + 1, j), (i, j + 1)] {
                    if let (Some(a), Some(b)) = (growth(&(i, j)), growth(&next))
                        && side(a) != side(b)
                    {
                        out.push(((i, j), next));
                    }
                }
            }
            out
        };
        let t = ctx.threshold;
        let zero = boundaries(&|g| g > 0.0);
        let over = if t > 0.0 { boundaries(&|g| g > t) } else { Vec::new() };
        Self { data, ctx, cells, scale, zero, over }
    }

    pub(crate) fn vars(&self) -> Vec<(&'static str, String)> {
        let (ax, ay) = (&self.data.axes[0], &self.data.axes[1]);
        let log = match (ax.log, ay.log) {
            (true, true) => " (both axes logarithmic, as the study spaced them)",
            (true, false) => " (the first axis logarithmic, as the study spaced it)",
            (false, true) => " (the second axis logarithmic, as the study spaced it)",
            (false, false) => "",
        };
        let s = &self.scale;
        let scale = if s.one_sided() && !s.has_below() {
            format!(
                "Every set is unstable somewhere: one-sided colour scale, pale yellow to dark red at {}.",
                growth_text(s.max)
            )
        } else if !s.has_above() && !s.has_below() {
            format!("Every set is stable: one-sided blue scale down to {}.", growth_text(s.min))
        } else {
            let t = self.ctx.threshold;
            let below = if t > 0.0 {
                format!(", off-white unstable up to the {} threshold", growth_text(t))
            } else {
                String::new()
            };
            format!("Blue is stable, red unstable{below}; each side has its own range.")
        };
        let contour = if !self.zero.is_empty() {
            "The black line is σ = 0 between the sets: the edge of the unstable region.".to_owned()
        } else {
            "There is no σ = 0 line: every set has the same verdict.".to_owned()
        };
        let over = if self.over.is_empty() {
            String::new()
        } else {
            format!(" The dashed red line is the {} threshold.", growth_text(self.ctx.threshold))
        };
        vec![
            ("x_axis", ax.symbols()),
            ("y_axis", ay.symbols()),
            ("x_name", ax.label()),
            ("y_name", ay.label()),
            ("study", self.data.doc.name.clone()),
            ("log", log.to_owned()),
            ("scale", scale),
            ("contour", contour + &over),
        ]
    }
}

/// Cell edges of axis values: midpoints (geometric on a log axis), and
/// half a step beyond the ends.
fn edges(axis: &StudyAxis) -> Vec<f64> {
    let v = &axis.values;
    if axis.log {
        let logs: Vec<f64> = v.iter().map(|x| x.ln()).collect();
        super::sweep::cell_edges(&logs).into_iter().map(f64::exp).collect()
    } else {
        super::sweep::cell_edges(v)
    }
}

/// The study heat map: each set's worst peak growth over two parameters.
pub(crate) fn map<DB: DrawingBackend>(
    root: &Area<DB>,
    title: &str,
    model: &MapModel,
    tips: &mut Tips,
) -> DrawResult {
    let theme = blank(root)?;
    let (main, side) = root.split_horizontally(root.dim_in_pixel().0 - theme.upx(150.0));
    let (ax, ay) = (&model.data.axes[0], &model.data.axes[1]);
    let (ex, ey) = (edges(ax), edges(ay));
    let xr = ex[0]..ex[ex.len() - 1];
    let yr = ey[0]..ey[ey.len() - 1];
    match (ax.log, ay.log) {
        (false, false) => map_on(&main, theme, title, model, tips, xr, yr)?,
        (true, false) => map_on(&main, theme, title, model, tips, xr.log_scale(), yr)?,
        (false, true) => map_on(&main, theme, title, model, tips, xr, yr.log_scale())?,
        (true, true) => map_on(&main, theme, title, model, tips, xr.log_scale(), yr.log_scale())?,
    }
    let (_, side_height) = side.dim_in_pixel();
    let (bar, key) = side.split_vertically(side_height as i32 - theme.ipx(90.0));
    let scale = model.scale;
    colour_bar(&bar, theme, "worst σω (1/s)", scale.bar_range(), 96, |v| scale.colour_of(v))?;
    let note = theme.note().pos(Pos::new(HPos::Left, VPos::Center));
    let x = theme.ipx(14.0);
    let mut y = theme.ipx(12.0);
    if !model.zero.is_empty() {
        key.draw(&PathElement::new(
            vec![(x, y), (x + theme.ipx(28.0), y)],
            INK.stroke_width(theme.upx(2.5)),
        ))?;
        key.draw_text("σ = 0", &note, (x + theme.ipx(34.0), y))?;
        y += theme.ipx(22.0);
    }
    if !model.over.is_empty() {
        let (d, g) = dash(theme);
        let style = THRESHOLD.stroke_width(theme.upx(2.5));
        key.draw(&DashedPathElement::new(vec![(x, y), (x + theme.ipx(28.0), y)], d, g, style))?;
        key.draw_text("threshold", &note, (x + theme.ipx(34.0), y))?;
    }
    Ok(())
}

fn map_on<DB: DrawingBackend, X: AsRangedCoord<Value = f64>, Y: AsRangedCoord<Value = f64>>(
    main: &Area<DB>,
    theme: Theme,
    title: &str,
    model: &MapModel,
    tips: &mut Tips,
    x: X,
    y: Y,
) -> Result<(), DrawError>
where
    X::CoordDescType: ValueFormatter<f64>,
    Y::CoordDescType: ValueFormatter<f64>,
{
    let ctx = model.ctx;
    let (ax, ay) = (&model.data.axes[0], &model.data.axes[1]);
    let (ex, ey) = (edges(ax), edges(ay));
    let (x_desc, y_desc) = (ax.label(), ay.label());
    let panel = Panel::new(theme, &x_desc, &y_desc).title(title).no_grid().no_x_labels().no_y_labels();
    let mut chart = panel.y_labels_px(84.0).draw(main, x, y)?;
    let note = theme.note().pos(Pos::new(HPos::Center, VPos::Center));
    for (&(i, j), row) in &model.cells {
        let (a, b) = ((ex[i], ey[j]), (ex[i + 1], ey[j + 1]));
        let colour = row.peak_growth_per_s.map_or(crate::style::MISSING, |g| model.scale.colour_of(g));
        chart.draw_series([Rectangle::new([a, b], colour.filled())])?;
        chart.draw_series([Rectangle::new([a, b], WHITE.stroke_width(1))])?;
        let (pa, pb) = (chart.backend_coord(&a), chart.backend_coord(&b));
        let peak = match (row.peak_growth_per_s, row.peak_speed_hz) {
            (Some(g), Some(f)) => format!("{} at {}", growth_text(g), ctx.speed_text(f)),
            _ => "no peak".to_owned(),
        };
        let text = format!(
            "set {}: {}, {}: worst n = {} {}, {peak}",
            row.set,
            at_value(ax, ax.values[i]),
            at_value(ay, ay.values[j]),
            row.hot_spots,
            row.branch
        );
        tips.rect(pa, pb, text);
        // The worst band's n and growth, where the cell has room.
        let (w, h) = ((pb.0 - pa.0).abs(), (pb.1 - pa.1).abs());
        if w >= theme.ipx(90.0) && h >= theme.ipx(40.0) {
            let centre = ((pa.0 + pb.0) / 2, (pa.1 + pb.1) / 2);
            let dark = row.peak_growth_per_s.is_some_and(|g| {
                let l = model.scale.level(g);
                matches!(l, crate::style::Level::Above(k) if k > 20)
                    || matches!(l, crate::style::Level::Stable(k) if k > 20)
            });
            let style = if dark { note.color(&WHITE) } else { note.clone() };
            let g = row.peak_growth_per_s.map_or("–".to_owned(), |g| engineering(g, 3));
            let line = theme.ipx(9.0);
            main.draw_text(
                &format!("n = {} {}", row.hot_spots, row.branch),
                &style,
                (centre.0, centre.1 - line),
            )?;
            main.draw_text(&format!("{g} 1/s"), &style, (centre.0, centre.1 + line))?;
        }
    }
    // Contours between cells: the shared edge of two neighbours.
    let edge = |(i, j): (usize, usize), (i2, j2): (usize, usize)| -> [(f64, f64); 2] {
        if i2 > i {
            [(ex[i + 1], ey[j]), (ex[i + 1], ey[j + 1])]
        } else {
            debug_assert_eq!(j2, j + 1);
            [(ex[i], ey[j + 1]), (ex[i + 1], ey[j + 1])]
        }
    };
    value_ticks(&chart, main, theme, (&ax.values, ey[0]), Some((&ay.values, ex[0])), false)?;
    let contour = INK.stroke_width(theme.upx(2.5));
    chart.draw_series(model.zero.iter().map(|&(a, b)| PathElement::new(edge(a, b).to_vec(), contour)))?;
    let (d, g) = dash(theme);
    let over = THRESHOLD.stroke_width(theme.upx(2.5));
    chart.draw_series(
        model.over.iter().map(|&(a, b)| DashedPathElement::new(edge(a, b).to_vec(), d, g, over)),
    )?;
    Ok(())
}
