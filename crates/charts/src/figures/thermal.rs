//! The charts of a thermal run: Figs. 2–4 and the rates per revolution.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::common::{Axes, Line, extent, legend, line_chart, padded};
use crate::figure::DrawResult;
use crate::style::{PAIR, Theme};
use crate::{ThermalData, ThermalRow};

/// The rotation period of the run from revolutions.csv, s.
fn period_s(data: &ThermalData) -> Option<f64> {
    let revs = data.revolutions.as_deref()?;
    let (first, last) = (revs.first()?, revs.last()?);
    (revs.len() >= 2).then(|| (last.t_entry_s - first.t_entry_s) / (revs.len() - 1) as f64)
}

/// ", f = 39.95 Hz (ω = 251.0 rad/s)" when the period is known, for titles.
pub(crate) fn speed_note(data: &ThermalData) -> String {
    period_s(data).filter(|t| *t > 0.0).map_or(String::new(), |t| {
        format!(", f = {:.2} Hz (ω = {:.1} rad/s)", 1.0 / t, std::f64::consts::TAU / t)
    })
}

fn time_range(data: &ThermalData) -> std::ops::Range<f64> {
    let (a, b) = (data.samples[0].t_s, super::common::nice_end(data.samples[data.samples.len() - 1].t_s));
    padded((a, b), 0.0, 0.0)
}

/// Fig. 2: both face temperatures, the whole run and its last revolutions.
pub(crate) fn surface<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    data: &ThermalData,
) -> DrawResult {
    let (width, _) = root.dim_in_pixel();
    let theme = Theme::for_width(width);
    root.fill(&WHITE)?;
    let area = root.titled(title, theme.title())?;
    let (left, right) = area.split_horizontally((f64::from(width) * 0.64) as i32);
    let faces = |from_s: f64| {
        let rows = data.samples.iter().filter(move |r| r.t_s >= from_s);
        [
            Line {
                label: "inner face".into(),
                points: rows.clone().map(|r| (r.t_s, r.surface_inner_k)).collect(),
                colour: PAIR[0],
                dashed: false,
            },
            Line {
                label: "outer face".into(),
                points: rows.map(|r| (r.t_s, r.surface_outer_k)).collect(),
                colour: PAIR[1],
                dashed: true,
            },
        ]
    };
    let t = extent(data.samples.iter().flat_map(|r| [r.surface_inner_k, r.surface_outer_k]))
        .unwrap_or((0.0, 1.0));
    let axes = Axes {
        x_desc: "time t (s)",
        y_desc: "surface temperature (K)",
        x: time_range(data),
        y: padded(t, 0.04, 0.1),
    };
    let mut chart = line_chart(&left, theme, None, &axes, &faces(f64::NEG_INFINITY))?;
    legend(&mut chart, theme, SeriesLabelPosition::UpperLeft)?;

    let end = data.samples[data.samples.len() - 1].t_s;
    let (window, caption) = match period_s(data) {
        Some(p) if p > 0.0 && 3.0 * p < end => (3.0 * p, "last 3 revolutions"),
        _ => (0.05 * end, "last 5 % of the run"),
    };
    let lines = faces(end - window);
    let t = extent(lines.iter().flat_map(|l| l.points.iter().map(|p| p.1))).unwrap_or((0.0, 1.0));
    let x = extent(lines[0].points.iter().map(|p| p.0)).unwrap_or((0.0, 1.0));
    let axes = Axes { x_desc: "time t (s)", y_desc: "", x: padded(x, 0.0, 0.0), y: padded(t, 0.05, 0.05) };
    line_chart(&right, theme, Some((caption, theme.note())), &axes, &lines)?;
    Ok(())
}

/// Fig. 3: the mean temperature through the thickness.
pub(crate) fn mean<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    data: &ThermalData,
) -> DrawResult {
    time_series(root, title, data, "mean temperature T_ave (K)", |r| r.mean_k)
}

/// Fig. 4: the disc thickness.
pub(crate) fn thickness<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    data: &ThermalData,
) -> DrawResult {
    time_series(root, title, data, "disc thickness H′ (mm)", |r| 1e3 * r.thickness_m)
}

/// One quantity of thermal.csv against time, as a single line.
fn time_series<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    data: &ThermalData,
    y_desc: &'static str,
    value: impl Fn(&ThermalRow) -> f64,
) -> DrawResult {
    let theme = Theme::for_width(root.dim_in_pixel().0);
    root.fill(&WHITE)?;
    let points: Vec<(f64, f64)> = data.samples.iter().map(|r| (r.t_s, value(r))).collect();
    let y = extent(points.iter().map(|p| p.1)).unwrap_or((0.0, 1.0));
    let axes = Axes { x_desc: "time t (s)", y_desc, x: time_range(data), y: padded(y, 0.04, 0.08) };
    let lines = [Line { label: String::new(), points, colour: PAIR[0], dashed: false }];
    line_chart(root, theme, Some((title, theme.title())), &axes, &lines)?;
    Ok(())
}

/// α − 1 and 1 − β of every complete revolution.
pub(crate) fn rates<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    data: &ThermalData,
) -> DrawResult {
    let theme = Theme::for_width(root.dim_in_pixel().0);
    root.fill(&WHITE)?;
    let revs = data.revolutions.as_deref().unwrap_or_default();
    let alpha: Vec<(f64, f64)> = revs.iter().map(|r| (r.t_entry_s, 1e6 * (r.alpha - 1.0))).collect();
    let beta: Vec<(f64, f64)> = revs.iter().map(|r| (r.t_entry_s, 1e6 * (1.0 - r.beta))).collect();
    let x = extent(revs.iter().map(|r| r.t_entry_s)).unwrap_or((0.0, 1.0));
    let y = extent(alpha.iter().chain(&beta).map(|p| p.1).chain([0.0])).unwrap_or((0.0, 1.0));
    let lines = [
        Line { label: "α − 1 (expansion)".into(), points: alpha, colour: PAIR[1], dashed: false },
        Line { label: "1 − β (shrinkage)".into(), points: beta, colour: PAIR[0], dashed: true },
    ];
    let axes = Axes {
        x_desc: "time the revolution enters the pads (s)",
        y_desc: "deviation from 1 (ppm)",
        x: padded(x, 0.0, 0.0),
        y: padded(y, 0.05, 0.2),
    };
    let mut chart = line_chart(root, theme, Some((title, theme.title())), &axes, &lines)?;
    legend(&mut chart, theme, SeriesLabelPosition::UpperRight)
}
