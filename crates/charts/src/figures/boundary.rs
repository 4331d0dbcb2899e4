//! The stability boundary chart: σ = 0 of one thermal root in the (speed,
//! parameter) plane, its unstable side shaded.

use judder_model::ParamKey;
use judder_results::format::engineering;
use plotters::prelude::*;

use super::Ctx;
use super::common::{Area, Line, Panel, dash, draw_line, eng_tick, legend, padded};
use crate::BoundaryData;
use crate::figure::DrawResult;
use crate::style::{INK, MISSING, PAIR, UNSTABLE_REGION};
use crate::tips::Tips;

/// What the boundary chart shows.
pub(crate) struct BoundaryModel<'a> {
    pub data: &'a BoundaryData,
    pub ctx: Ctx,
}

impl<'a> BoundaryModel<'a> {
    pub fn new(data: &'a BoundaryData, ctx: Ctx) -> Self {
        Self { data, ctx }
    }

    /// `ki` and `ki (N/m)` for the parameter, its key when the registry
    /// does not know it.
    fn names(&self) -> (String, String) {
        let doc = &self.data.doc;
        match ParamKey::parse(&doc.param) {
            Ok(key) => {
                let info = key.info();
                let axis = if info.unit == "-" {
                    info.symbol.to_owned()
                } else {
                    format!("{} ({})", info.symbol, info.unit)
                };
                (info.symbol.to_owned(), axis)
            }
            Err(_) => (doc.param.clone(), doc.param.clone()),
        }
    }

    /// The parameter set's value, when inside the range.
    fn base(&self) -> Option<f64> {
        let [a, b] = self.data.doc.range;
        self.data.doc.base_value.filter(|v| (a..=b).contains(v))
    }

    fn value_text(&self, v: f64) -> String {
        let unit = &self.data.doc.unit;
        if unit == "-" { engineering(v, 4) } else { format!("{} {unit}", engineering(v, 4)) }
    }

    pub fn vars(&self) -> Vec<(&'static str, String)> {
        let doc = &self.data.doc;
        let (symbol, _) = self.names();
        let folds = match doc.folds.len() {
            0 => "No fold in this range: every value has the same number of critical speeds.".to_owned(),
            1 => "The ring marks the fold where the boundary turns back in the parameter (a band appears \
                  or vanishes there)."
                .to_owned(),
            k => format!(
                "The {k} rings mark the folds where the boundary turns back in the parameter (a band \
                 appears or vanishes there)."
            ),
        };
        let base = self.base().map_or(String::new(), |v| {
            format!(" The dashed line is the parameter set's value {symbol} = {}.", self.value_text(v))
        });
        let unknown = if doc.shading.iter().any(|s| s.unstable_hz.is_none()) {
            " Grey rows: no root of this branch at the lowest speed and no critical speed, so no verdict."
        } else {
            ""
        };
        vec![
            ("n", doc.hot_spots.to_string()),
            ("branch", doc.branch.clone()),
            ("param", symbol),
            ("key", doc.param.clone()),
            ("from", self.value_text(doc.range[0])),
            ("to", self.value_text(doc.range[1])),
            ("speed_axis", self.ctx.speed_axis().to_owned()),
            ("curves", plural(doc.curves.len(), "curve")),
            ("folds", folds),
            ("base", base),
            ("unknown", unknown.to_owned()),
        ]
    }
}

fn plural(k: usize, word: &str) -> String {
    if k == 1 { format!("1 {word}") } else { format!("{k} {word}s") }
}

/// Speed on x, the parameter on y; the unstable side of σ = 0 shaded row by
/// row from boundary.json's shading (computed, not interpolated), the
/// curves of boundary.csv drawn over it, folds ringed, the parameter set's
/// value dashed.
pub(crate) fn boundary<DB: DrawingBackend>(
    root: &Area<DB>,
    title: &str,
    model: &BoundaryModel,
    tips: &mut Tips,
) -> DrawResult {
    let theme = super::common::blank(root)?;
    let (doc, ctx) = (&model.data.doc, model.ctx);
    let (_, y_desc) = model.names();
    let [a, b] = doc.range;
    let x = ctx.speed(doc.speed_range_hz[0])..ctx.speed(doc.speed_range_hz[1]);
    let panel = Panel::new(theme, ctx.speed_axis(), &y_desc).title(title).y_format(eng_tick);
    let mut chart = panel.draw(root, x.clone(), padded((a, b), 0.0, 0.0))?;

    // Shading: each row from halfway to its neighbours.
    let rows = &doc.shading;
    let mut first = true;
    for (j, row) in rows.iter().enumerate() {
        let lower = if j == 0 { a } else { 0.5 * (rows[j - 1].param_value + row.param_value) };
        let upper = if j + 1 == rows.len() { b } else { 0.5 * (row.param_value + rows[j + 1].param_value) };
        let Some(intervals) = &row.unstable_hz else {
            chart.draw_series([Rectangle::new([(x.start, lower), (x.end, upper)], MISSING.filled())])?;
            continue;
        };
        for &[f0, f1] in intervals {
            let corners = [(ctx.speed(f0), lower), (ctx.speed(f1), upper)];
            let drawn = chart.draw_series([Rectangle::new(corners, UNSTABLE_REGION.filled())])?;
            if first {
                first = false;
                let key = theme.ipx(12.0);
                drawn.label("unstable: σ > 0 (hot judder grows)").legend(move |(px, py)| {
                    Rectangle::new(
                        [(px, py - key / 2), (px + 2 * key, py + key / 2)],
                        UNSTABLE_REGION.filled(),
                    )
                });
            }
            let text = format!(
                "{} = {}: unstable {}–{}",
                model.names().0,
                model.value_text(row.param_value),
                ctx.speed_text(f0),
                ctx.speed_text(f1)
            );
            tips.rect(chart.backend_coord(&corners[0]), chart.backend_coord(&corners[1]), text);
        }
    }

    for (k, curve) in model.data.curves.iter().enumerate() {
        let points = curve.iter().map(|r| (ctx.speed(r.speed_hz), r.param_value)).collect();
        let label = if k == 0 { "σ = 0 (critical speeds)".to_owned() } else { String::new() };
        draw_line(&mut chart, &Line { label, points, colour: INK, dashed: false }, theme)?;
    }

    if let Some(v) = model.base() {
        let style = PAIR[0].stroke_width(theme.upx(2.0));
        let (dash_len, gap) = dash(theme);
        let sample = theme.ipx(26.0);
        chart
            .draw_series(DashedLineSeries::new([(x.start, v), (x.end, v)], dash_len, gap, style))?
            .label(format!("parameter set: {} = {}", model.names().0, model.value_text(v)))
            .legend(move |(px, py)| {
                plotters::element::DashedPathElement::new(
                    vec![(px, py), (px + sample, py)],
                    dash_len,
                    gap,
                    style,
                )
            });
    }

    let ring = theme.ipx(7.0);
    for fold in &doc.folds {
        let at = (ctx.speed(fold.speed_hz), fold.param_value);
        chart.draw_series([Circle::new(at, ring, INK.stroke_width(theme.upx(2.0)))])?;
        let text = format!(
            "fold: the boundary turns back at {} = {}, {}",
            model.names().0,
            model.value_text(fold.param_value),
            ctx.speed_text(fold.speed_hz)
        );
        tips.circle(chart.backend_coord(&at), ring, text);
    }
    legend(&mut chart, theme, SeriesLabelPosition::UpperRight)?;
    Ok(())
}
