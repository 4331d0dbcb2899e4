//! Pieces shared by the charts: ranges, unit prefixes, line charts, colour
//! bars.

use std::ops::Range;

use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::element::DashedPathElement;
use plotters::prelude::*;

use crate::figure::{DrawError, DrawResult};
use crate::style::{GRID, INK, Theme};

/// Width of the key column to the right of the sweep charts, px at the
/// report size.
pub(crate) const SIDE_PX: f64 = 150.0;

/// A 2-D chart on linear axes.
pub(crate) type LinearChart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// The smallest and largest finite value, or None.
pub(crate) fn extent(values: impl IntoIterator<Item = f64>) -> Option<(f64, f64)> {
    values.into_iter().filter(|v| v.is_finite()).fold(None, |acc, v| match acc {
        None => Some((v, v)),
        Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
    })
}

/// `lo..hi` widened by `below` and `above` (fractions of its width); a
/// range of zero width becomes ±1 % (or ±1) around its value.
pub(crate) fn padded((lo, hi): (f64, f64), below: f64, above: f64) -> Range<f64> {
    let width = hi - lo;
    if width > 0.0 {
        (lo - below * width)..(hi + above * width)
    } else {
        let d = if lo != 0.0 { 0.01 * lo.abs() } else { 1.0 };
        (lo - d)..(hi + d)
    }
}

/// Factor and unit name to show lengths of magnitude up to `max_m` metres
/// with at most three integer digits: (1e6, "µm") for 2.5e-5 m.
pub(crate) fn length_unit(max_m: f64) -> (f64, &'static str) {
    const UNITS: [(f64, &str); 6] =
        [(1.0, "m"), (1e3, "mm"), (1e6, "µm"), (1e9, "nm"), (1e12, "pm"), (1e15, "fm")];
    for (factor, name) in UNITS {
        if max_m * factor >= 1.0 {
            return (factor, name);
        }
    }
    UNITS[UNITS.len() - 1]
}

/// One line of a line chart, in data coordinates.
pub(crate) struct Line {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub colour: RGBColor,
    pub dashed: bool,
}

/// Axes of a line chart.
pub(crate) struct Axes<'s> {
    pub x_desc: &'s str,
    pub y_desc: &'s str,
    pub x: Range<f64>,
    pub y: Range<f64>,
}

/// Draws a line chart: caption, axes with their descriptions, the lines
/// (thinned to the pixel columns) with a legend entry each. Returns the
/// chart for annotations; draw the legend with [`legend`] at the end.
pub(crate) fn line_chart<'a, DB: DrawingBackend + 'a>(
    area: &'a DrawingArea<DB, Shift>,
    theme: Theme,
    caption: Option<(&str, TextStyle)>,
    axes: &Axes,
    lines: &[Line],
) -> Result<LinearChart<'a, DB>, DrawError> {
    let mut builder = ChartBuilder::on(area);
    builder.margin(theme.ipx(12.0)).x_label_area_size(theme.ipx(56.0)).y_label_area_size(theme.ipx(84.0));
    if let Some((text, style)) = caption {
        builder.caption(text, style);
    }
    let mut chart = builder.build_cartesian_2d(axes.x.clone(), axes.y.clone())?;
    mesh(&mut chart, theme, axes.x_desc, axes.y_desc)?;
    for line in lines {
        draw_line(&mut chart, line, theme)?;
    }
    Ok(chart)
}

/// The grid, axes, tick labels and axis descriptions of a linear chart.
pub(crate) fn mesh<'a, DB: DrawingBackend + 'a>(
    chart: &mut LinearChart<'a, DB>,
    theme: Theme,
    x_desc: &str,
    y_desc: &str,
) -> DrawResult {
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .label_style(theme.tick())
        .axis_desc_style(theme.axis())
        .x_label_formatter(&tick)
        .y_label_formatter(&tick)
        .bold_line_style(GRID)
        .light_line_style(TRANSPARENT)
        .axis_style(INK)
        .draw()?;
    Ok(())
}

/// A tick label: the shortest decimal of the value to 6 places ("10", "0.5",
/// "−1.25"), with a true minus sign.
pub(crate) fn tick(v: &f64) -> String {
    let text = format!("{:.6}", v);
    let text = if text.contains('.') { text.trim_end_matches('0').trim_end_matches('.') } else { &text };
    match text {
        "-0" => "0".to_owned(),
        t => t.replace('-', "−"),
    }
}

/// A log-axis tick label: 10⁻⁷, or 2·10⁻⁷ between the powers.
pub(crate) fn power_of_ten(v: &f64) -> String {
    if !(v.is_finite() && *v > 0.0) {
        return String::new();
    }
    let exponent = v.log10().floor() as i32;
    let exponent = if (v / 10f64.powi(exponent + 1) - 1.0).abs() < 1e-9 { exponent + 1 } else { exponent };
    let mantissa = v / 10f64.powi(exponent);
    let superscript: String = exponent
        .to_string()
        .chars()
        .map(|c| match c {
            '-' => '⁻',
            d => ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'][d.to_digit(10).unwrap_or(0) as usize],
        })
        .collect();
    if (mantissa - 1.0).abs() < 1e-9 {
        format!("10{superscript}")
    } else {
        format!("{}·10{superscript}", tick(&mantissa))
    }
}

/// `x` rounded up to a whole number when that is within 0.1 % (a run of
/// 9.9999 s ends an axis at 10 s).
pub(crate) fn nice_end(x: f64) -> f64 {
    if x > 0.0 && x.ceil() - x < 1e-3 * x { x.ceil() } else { x }
}

/// Draws `text` at (x, y) (top left, px of `area`) on a white box.
pub(crate) fn boxed_text<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    text: &str,
    style: &TextStyle,
    (x, y): (i32, i32),
    (w, h): (i32, i32),
) -> DrawResult {
    area.draw(&Rectangle::new([(x - 2, y - 1), (x + w + 2, y + h + 2)], WHITE.mix(0.85).filled()))?;
    area.draw_text(text, style, (x, y))?;
    Ok(())
}

/// Draws one line, thinned, with its legend entry.
pub(crate) fn draw_line<'a, DB: DrawingBackend + 'a>(
    chart: &mut LinearChart<'a, DB>,
    line: &Line,
    theme: Theme,
) -> DrawResult {
    let thinned = crate::layout::thin(&line.points, |x| chart.backend_coord(&(x, 0.0)).0);
    let style = line.colour.stroke_width(theme.upx(2.0));
    let sample = theme.ipx(26.0);
    let label = line.label.clone();
    if line.dashed {
        let (dash, gap) = dash(theme);
        let drawn = chart.draw_series(DashedLineSeries::new(thinned, dash, gap, style))?;
        if !label.is_empty() {
            drawn.label(label).legend(move |(x, y)| {
                DashedPathElement::new(vec![(x, y), (x + sample, y)], dash, gap, style)
            });
        }
    } else {
        let drawn = chart.draw_series(LineSeries::new(thinned, style))?;
        if !label.is_empty() {
            drawn.label(label).legend(move |(x, y)| PathElement::new(vec![(x, y), (x + sample, y)], style));
        }
    }
    Ok(())
}

/// Dash and gap lengths of dashed lines, px.
pub(crate) fn dash(theme: Theme) -> (i32, i32) {
    (theme.ipx(9.0), theme.ipx(6.0))
}

/// Draws the legend of the labelled lines at `position`.
pub(crate) fn legend<'a, DB: DrawingBackend + 'a, CT: CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
    theme: Theme,
    position: SeriesLabelPosition,
) -> DrawResult {
    chart
        .configure_series_labels()
        .position(position)
        .margin(theme.ipx(10.0))
        .legend_area_size(theme.ipx(34.0))
        .background_style(WHITE.mix(0.92))
        .border_style(GRID)
        .label_font(theme.note())
        .draw()?;
    Ok(())
}

/// A vertical colour bar in `area`: `colour(v)` for v from `lo` (bottom) to
/// `hi` (top) in `steps` bands, with tick labels on its right and `title`
/// above it.
pub(crate) fn colour_bar<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    theme: Theme,
    title: &str,
    (lo, hi): (f64, f64),
    steps: usize,
    colour: impl Fn(f64) -> RGBColor,
) -> DrawResult {
    let mut chart = ChartBuilder::on(area)
        .margin_top(theme.ipx(8.0))
        .margin_bottom(theme.ipx(30.0))
        .margin_left(theme.ipx(14.0))
        .margin_right(theme.ipx(4.0))
        .caption(title, theme.note())
        .right_y_label_area_size(theme.ipx(64.0))
        .build_cartesian_2d(0.0..1.0, lo..hi)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_labels(7)
        .y_label_formatter(&tick)
        .set_all_tick_mark_size(theme.ipx(5.0))
        .label_style(theme.tick())
        .axis_style(INK)
        .draw()?;
    let bands = (0..steps).map(|k| {
        let v0 = lo + (hi - lo) * k as f64 / steps as f64;
        let v1 = lo + (hi - lo) * (k + 1) as f64 / steps as f64;
        Rectangle::new([(0.0, v0), (1.0, v1)], colour(0.5 * (v0 + v1)).filled())
    });
    chart.draw_series(bands)?;
    chart.draw_series([Rectangle::new([(0.0, lo), (1.0, hi)], INK.stroke_width(1))])?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels() {
        assert_eq!(tick(&10.0), "10");
        assert_eq!(tick(&0.5), "0.5");
        assert_eq!(tick(&-1.25), "−1.25");
        assert_eq!(tick(&-0.0), "0");
        assert_eq!(tick(&28.010000000001), "28.01");
        assert_eq!(power_of_ten(&1e-7), "10⁻⁷");
        assert_eq!(power_of_ten(&1000.0), "10³");
        assert_eq!(power_of_ten(&2e-7), "2·10⁻⁷");
        assert_eq!(nice_end(9.99999), 10.0);
        assert_eq!(nice_end(9.5), 9.5);
    }

    #[test]
    fn length_units() {
        assert_eq!(length_unit(2.5e-5), (1e6, "µm"));
        assert_eq!(length_unit(0.3), (1e3, "mm"));
        assert_eq!(length_unit(3.0), (1.0, "m"));
    }
}
