//! The charts of a thermal run: Figs. 2–4 and the rates per revolution.

use judder_results::ThermalRow;
use judder_results::format::engineering;
use plotters::prelude::*;

use super::Ctx;
use super::common::{Area, Line, Panel, blank, extent, legend, nice_end, padded, titled};
use crate::ThermalData;
use crate::figure::DrawResult;
use crate::style::PAIR;

/// ", at 39.948 Hz (ω = 251 rad/s)" when the speed is known, for titles
/// (the chosen unit first, Hz too when it is another).
pub(crate) fn speed_note(data: &ThermalData, ctx: &Ctx) -> String {
    data.speed_hz().filter(|f| *f > 0.0).map_or(String::new(), |f| {
        let omega = data.doc.as_ref().map_or(std::f64::consts::TAU * f, |d| d.omega_rad_s);
        format!(", at {} (ω = {} rad/s)", ctx.speed_with_hz(f), engineering(omega, 4))
    })
}

/// Whether the two faces' temperatures coincide at every sample (both
/// faces heated alike): then one line stands for both.
pub(crate) fn faces_coincide(data: &ThermalData) -> bool {
    data.samples.iter().all(|r| r.surface_inner_k == r.surface_outer_k)
}

/// The time axis of the whole run, s.
fn time_range(data: &ThermalData) -> std::ops::Range<f64> {
    let (a, b) = (data.samples[0].t_s, nice_end(data.samples[data.samples.len() - 1].t_s));
    padded((a, b), 0.0, 0.0)
}

/// Fig. 2: both face temperatures, the whole run and its last revolutions.
/// When the faces coincide, one line labelled for both; otherwise the
/// inner face solid and thicker, the outer dashed over it, so that neither
/// hides the other.
pub(crate) fn surface<DB: DrawingBackend>(root: &Area<DB>, title: &str, data: &ThermalData) -> DrawResult {
    let (theme, area) = titled(root, title)?;
    let (left, right) = area.split_horizontally((f64::from(root.dim_in_pixel().0) * 0.64) as i32);
    let coincide = faces_coincide(data);
    let faces = |from_s: f64| -> Vec<Line> {
        let rows = data.samples.iter().filter(move |r| r.t_s >= from_s);
        let inner: Vec<(f64, f64)> = rows.clone().map(|r| (r.t_s, r.surface_inner_k)).collect();
        if coincide {
            let label = "inner = outer face (they coincide)".to_owned();
            return vec![Line { label, points: inner, colour: PAIR[0], dashed: false }];
        }
        let outer = rows.map(|r| (r.t_s, r.surface_outer_k)).collect();
        Line::pair(["inner face", "outer face"], inner, outer).into()
    };
    let t = extent(data.samples.iter().flat_map(|r| [r.surface_inner_k, r.surface_outer_k]))
        .unwrap_or((0.0, 1.0));
    let panel = Panel::new(theme, "time t (s)", "surface temperature (K)");
    let mut chart = panel.lines(&left, time_range(data), padded(t, 0.04, 0.1), &faces(f64::NEG_INFINITY))?;
    legend(&mut chart, theme, SeriesLabelPosition::UpperLeft)?;

    let end = data.samples[data.samples.len() - 1].t_s;
    let period = data.speed_hz().filter(|f| *f > 0.0).map(|f| 1.0 / f);
    let (window, caption) = match period {
        Some(p) if 3.0 * p < end => (3.0 * p, "last 3 revolutions"),
        _ => (0.05 * end, "last 5 % of the run"),
    };
    let lines = faces(end - window);
    let t = extent(lines.iter().flat_map(|l| l.points.iter().map(|p| p.1))).unwrap_or((0.0, 1.0));
    let x = extent(lines[0].points.iter().map(|p| p.0)).unwrap_or((0.0, 1.0));
    let panel = Panel::new(theme, "time t (s)", "").caption(caption, theme.note());
    panel.lines(&right, padded(x, 0.0, 0.0), padded(t, 0.05, 0.05), &lines)?;
    Ok(())
}

/// One quantity of thermal.csv against time, as a single line (Figs. 3, 4).
pub(crate) fn time_series<DB: DrawingBackend>(
    root: &Area<DB>,
    title: &str,
    data: &ThermalData,
    y_desc: &'static str,
    value: impl Fn(&ThermalRow) -> f64,
) -> DrawResult {
    let theme = blank(root)?;
    let points: Vec<(f64, f64)> = data.samples.iter().map(|r| (r.t_s, value(r))).collect();
    let y = extent(points.iter().map(|p| p.1)).unwrap_or((0.0, 1.0));
    let lines = [Line { label: String::new(), points, colour: PAIR[0], dashed: false }];
    Panel::new(theme, "time t (s)", y_desc).title(title).lines(
        root,
        time_range(data),
        padded(y, 0.04, 0.08),
        &lines,
    )?;
    Ok(())
}
