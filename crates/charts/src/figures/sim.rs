//! The charts of a simulation: Figs. 7–10.

use std::f64::consts::PI;

use plotters::prelude::*;

use judder_results::WaveformRow;

use judder_results::format::engineering;

use super::common::{
    Area, Line, Panel, blank, colour_bar, column, display_power, draw_line, extent, legend, nice_end, padded,
    power_of_ten, reference_line, titled,
};
use crate::SimData;
use crate::figure::DrawResult;
use crate::layout::thin;
use crate::style::{INK, PAIR, sequential_colour};
use crate::tips::Tips;

/// The unit of Figs. 7 and 8: the initial knock x1(0), m (1 when the run
/// records none), so that amplitudes read as multiples of it.
fn knock(data: &SimData) -> f64 {
    let x0 = data.summary.initial_x1_m;
    if x0.is_finite() && x0 != 0.0 { x0.abs() } else { 1.0 }
}

/// x1(0) for people: `1 µm`.
pub(crate) fn initial_text(data: &SimData) -> String {
    let x0 = data.summary.initial_x1_m.abs();
    if x0 > 0.0 && x0 < 1e-3 {
        format!("{} µm", engineering(1e6 * x0, 4))
    } else {
        format!("{} m", engineering(x0, 4))
    }
}

/// The largest |x1| of each revolution, at the time it occurs: the envelope
/// of the waveform.
fn envelope(rows: &[WaveformRow], speed_hz: f64) -> Vec<(f64, f64)> {
    let mut out: Vec<(f64, f64)> = Vec::new();
    let mut current: Option<(i64, f64, f64)> = None;
    for r in rows {
        let revolution = (r.t_s * speed_hz).floor() as i64;
        let a = r.x1_m.abs();
        match current {
            Some((k, _, m)) if k == revolution => {
                if a > m {
                    current = Some((k, r.t_s, a));
                }
            }
            _ => {
                if let Some((_, t, m)) = current {
                    out.push((t, m));
                }
                current = Some((revolution, r.t_s, a));
            }
        }
    }
    if let Some((_, t, m)) = current {
        out.push((t, m));
    }
    out
}

/// Fig. 7: x1(t) with its envelope, and the envelope on a log axis with the
/// fitted growth.
pub(crate) fn waveform<DB: DrawingBackend>(root: &Area<DB>, title: &str, data: &SimData) -> DrawResult {
    let (theme, area) = titled(root, title)?;
    let (top, bottom) = area.split_vertically((f64::from(root.dim_in_pixel().1) * 0.47) as i32);
    let s = &data.summary;
    let rows = &data.waveform;
    let env = envelope(rows, s.speed_hz);
    let peak = env.iter().map(|p| p.1).fold(0.0, f64::max);
    // Both panels in units of the initial knock x1(0); the linear panel in
    // thousands (or millions) of it when it grows that far.
    let factor = 1.0 / knock(data);
    let (shown, power) = display_power(factor * peak);
    let t = (rows[0].t_s, nice_end(rows[rows.len() - 1].t_s));
    let lines = [
        Line {
            label: "x1".into(),
            points: rows.iter().map(|r| (r.t_s, shown * factor * r.x1_m)).collect(),
            colour: PAIR[0],
            dashed: false,
        },
        Line {
            label: "envelope ±max|x1| per revolution".into(),
            points: env.iter().map(|&(t, m)| (t, shown * factor * m)).collect(),
            colour: INK,
            dashed: false,
        },
        Line {
            label: String::new(),
            points: env.iter().map(|&(t, m)| (t, -shown * factor * m)).collect(),
            colour: INK,
            dashed: false,
        },
    ];
    let y_desc = format!("x1 / x1(0){power}, x1(0) = {}", initial_text(data));
    let y = padded((-shown * factor * peak, shown * factor * peak), 0.05, 0.05);
    let mut chart = Panel::new(theme, "time t (s)", &y_desc).lines(&top, padded(t, 0.0, 0.0), y, &lines)?;
    legend(&mut chart, theme, SeriesLabelPosition::UpperLeft)?;

    // The envelope on a log axis, and the fitted exponential over the fit
    // window as simulation.json gives it: ln|x1| = c + σω t.
    let positive: Vec<(f64, f64)> =
        env.iter().copied().filter(|p| p.1 > 0.0).map(|(t, m)| (t, factor * m)).collect();
    let (lo, hi) = extent(positive.iter().map(|p| p.1)).unwrap_or((1e-3, 1.0));
    let panel = Panel::new(theme, "time t (s)", "max|x1| per revolution / x1(0)").y_format(power_of_ten);
    let mut chart =
        panel.draw(&bottom, padded(t, 0.0, 0.0), (lo / 2.0..(hi * 2.0).min(f64::MAX)).log_scale())?;
    let envelope_style = INK.stroke_width(theme.upx(2.0));
    let thinned = thin(&positive, |x| column(&chart, x));
    chart
        .draw_series(LineSeries::new(thinned, envelope_style))?
        .label("envelope")
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 26, y)], envelope_style));
    let (g, c) = (s.growth_per_s, s.growth_fit.intercept_ln_m);
    let (a, b) = (s.growth_fit.start_s, s.growth_fit.end_s);
    let label = format!("fit: σω = {g:.4} 1/s (linear analysis {:.4} 1/s)", s.linear.growth_per_s);
    let fit = |t: f64| factor * (c + g * t).exp();
    reference_line(&mut chart, theme, [(a, fit(a)), (b, fit(b))], 2.5, label)?;
    legend(&mut chart, theme, SeriesLabelPosition::LowerRight)
}

/// Fig. 8: the amplitude spectrum of x1 up to 2.5 × its peak, and around
/// the peak.
pub(crate) fn spectrum<DB: DrawingBackend>(
    root: &Area<DB>,
    title: &str,
    data: &SimData,
    tips: &mut Tips,
) -> DrawResult {
    let (theme, area) = titled(root, title)?;
    let (left, right) = area.split_horizontally((f64::from(root.dim_in_pixel().0) * 0.62) as i32);
    let s = &data.summary;
    let top_hz = data.spectrum[data.spectrum.len() - 1].frequency_hz;
    let x_max =
        ((2.5 * s.peak_frequency_hz.max(s.linear.frequency_hz) / 100.0).ceil() * 100.0).min(top_hz).max(1.0);
    let peak =
        data.spectrum.iter().filter(|r| r.frequency_hz <= x_max).map(|r| r.amplitude).fold(0.0, f64::max);
    let (shown, power) = display_power(peak / knock(data));
    let factor = shown / knock(data);
    let y_desc = format!("amplitude of x1 / x1(0){power}, x1(0) = {}", initial_text(data));
    let y_top = (factor * peak * 1.15).max(f64::MIN_POSITIVE);
    let f_peak = s.peak_frequency_hz;
    let f_lin = s.linear.frequency_hz;
    // The zoom: ±2 % of the peak frequency, at least ±2 Hz.
    let half = (0.02 * f_peak).max(2.0);
    for (area, (lo, hi), zoomed) in
        [(&left, (0.0, x_max), false), (&right, (f_peak - half, f_peak + half), true)]
    {
        let points: Vec<(f64, f64)> = data
            .spectrum
            .iter()
            .filter(|r| r.frequency_hz >= lo && r.frequency_hz <= hi)
            .map(|r| (r.frequency_hz, factor * r.amplitude))
            .collect();
        let caption = format!("around the peak, ±{half:.1} Hz");
        let panel = Panel::new(theme, "frequency (Hz)", if zoomed { "" } else { &y_desc });
        let panel = if zoomed { panel.caption(&caption, theme.note()) } else { panel };
        let mut chart = panel.lines(area, lo..hi, 0.0..y_top, &[])?;
        let label = format!("linear analysis {f_lin:.1} Hz");
        reference_line(&mut chart, theme, [(f_lin, 0.0), (f_lin, y_top)], 2.0, label)?;
        let line = Line { label: "simulation".into(), points, colour: PAIR[0], dashed: false };
        draw_line(&mut chart, &line, theme)?;
        if let Some(&(f, a)) = line.points.iter().max_by(|a, b| a.1.total_cmp(&b.1)) {
            chart.draw_series([Circle::new((f, a), theme.ipx(5.0), PAIR[0].filled())])?;
            let (x, y) = chart.backend_coord(&(f, a));
            let text = format!("peak {f_peak:.1} Hz");
            root.draw_text(&text, &theme.note(), (x + theme.ipx(10.0), y - theme.ipx(6.0)))?;
            let tip = format!(
                "spectral peak {} Hz, amplitude {} x1(0) (linear analysis {} Hz)",
                engineering(f_peak, 6),
                engineering(a / shown, 4),
                engineering(f_lin, 6)
            );
            tips.circle((x, y), theme.ipx(8.0), tip);
        }
        if !zoomed {
            legend(&mut chart, theme, SeriesLabelPosition::UpperRight)?;
        }
    }
    Ok(())
}

/// Fig. 9: u_i and u_o over the last revolution.
pub(crate) fn expansion<DB: DrawingBackend>(root: &Area<DB>, title: &str, data: &SimData) -> DrawResult {
    let theme = blank(root)?;
    let rows = &data.profile;
    let (lo, hi) = extent(rows.iter().flat_map(|r| [r.u_i_m, r.u_o_m])).unwrap_or((-1.0, 1.0));
    // Scaled as Fig. 10: the thickness variation is the map's DTV, in µm.
    let map = &data.summary.hot_spot_map;
    let factor = if map.scale.is_finite() && map.scale > 0.0 { 1e6 * map.scale } else { 1e6 };
    let lines = Line::pair(
        ["inner face u_i", "outer face u_o"],
        rows.iter().map(|r| (r.angle_deg, factor * r.u_i_m)).collect(),
        rows.iter().map(|r| (r.angle_deg, factor * r.u_o_m)).collect(),
    );
    let y_desc = format!("expansion after the pads, scaled to {} µm DTV (µm)", engineering(map.dtv_um, 3));
    let y = padded((factor * lo, factor * hi), 0.05, 0.25);
    let mut chart =
        Panel::new(theme, "disc angle (°)", &y_desc).title(title).lines(root, 0.0..360.0, y, &lines)?;
    legend(&mut chart, theme, SeriesLabelPosition::UpperRight)
}

/// Fig. 10: face temperatures around the disc, unrolled and on the disc.
pub(crate) fn hot_spots<DB: DrawingBackend>(root: &Area<DB>, title: &str, data: &SimData) -> DrawResult {
    let (theme, area) = titled(root, title)?;
    let (left, right) = area.split_horizontally((f64::from(root.dim_in_pixel().0) * 0.55) as i32);
    let rows = &data.hot_spots;
    let (lo, hi) = extent(rows.iter().flat_map(|r| [r.temperature_inner_k, r.temperature_outer_k]))
        .unwrap_or((0.0, 1.0));
    let lines = Line::pair(
        ["inner face", "outer face"],
        rows.iter().map(|r| (r.angle_deg, r.temperature_inner_k)).collect(),
        rows.iter().map(|r| (r.angle_deg, r.temperature_outer_k)).collect(),
    );
    let panel = Panel::new(theme, "disc angle (°)", "surface temperature (K)");
    let mut chart = panel.lines(&left, 0.0..360.0, padded((lo, hi), 0.05, 0.25), &lines)?;
    legend(&mut chart, theme, SeriesLabelPosition::UpperRight)?;

    // The disc seen from the side: the inner face on the outer ring, the
    // outer face on the inner ring; 0° at the top, angles clockwise.
    let (right_w, right_h) = right.dim_in_pixel();
    let (disc, bar) = right.split_horizontally(right_w as i32 - theme.ipx(100.0));
    let (disc_w, _) = disc.dim_in_pixel();
    let radius = (f64::from(disc_w.min(right_h)) / 2.0 - theme.px(40.0)).max(10.0);
    let centre = (f64::from(disc_w) / 2.0, f64::from(right_h) / 2.0 - theme.px(10.0));
    let colour = |t: f64| sequential_colour(if hi > lo { (t - lo) / (hi - lo) } else { 0.5 });
    let sectors = rows.len().min(360);
    let point = |angle_deg: f64, r: f64| {
        let a = angle_deg * PI / 180.0;
        ((centre.0 + r * a.sin()).round() as i32, (centre.1 - r * a.cos()).round() as i32)
    };
    let rings = [(0.72, 1.0, true), (0.42, 0.70, false)];
    for (r0, r1, inner_face) in rings {
        for k in 0..sectors {
            let a0 = 360.0 * k as f64 / sectors as f64;
            let a1 = 360.0 * (k + 1) as f64 / sectors as f64;
            let t = rows
                .iter()
                .filter(|r| r.angle_deg >= a0 && r.angle_deg < a1)
                .map(|r| if inner_face { r.temperature_inner_k } else { r.temperature_outer_k })
                .fold(f64::NEG_INFINITY, f64::max);
            if !t.is_finite() {
                continue;
            }
            let corners = vec![
                point(a0, r0 * radius),
                point(a0, r1 * radius),
                point(a1, r1 * radius),
                point(a1, r0 * radius),
            ];
            disc.draw(&Polygon::new(corners, colour(t).filled()))?;
        }
    }
    let note = theme.note();
    let centred = note.pos(plotters::style::text_anchor::Pos::new(
        plotters::style::text_anchor::HPos::Center,
        plotters::style::text_anchor::VPos::Center,
    ));
    for angle in [0.0, 90.0, 180.0, 270.0] {
        disc.draw_text(&format!("{angle:.0}°"), &centred, point(angle, radius + theme.px(18.0)))?;
    }
    let below = (centre.1 + radius + theme.px(44.0)) as i32;
    disc.draw_text("outer ring: inner face", &centred, (centre.0 as i32, below))?;
    disc.draw_text("inner ring: outer face", &centred, (centre.0 as i32, below + theme.ipx(20.0)))?;
    let (_, bar_h) = bar.dim_in_pixel();
    let (bar, _) = bar.split_vertically(bar_h as i32 - theme.ipx(40.0));
    colour_bar(&bar, theme, "T (K)", (lo, hi), 48, colour)
}
