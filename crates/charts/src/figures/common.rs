//! Pieces shared by the charts: the panel builder, ranges, unit prefixes,
//! lines, legends, colour bars and the α, β chart.

use std::ops::Range;

use plotters::coord::Shift;
use plotters::coord::ranged1d::{AsRangedCoord, Ranged, ValueFormatter};
use plotters::coord::types::RangedCoordf64;
use plotters::element::DashedPathElement;
use plotters::prelude::*;

use crate::figure::{DrawError, DrawResult};
use crate::style::{GRID, INK, PAIR, Theme};

/// A drawing area in pixels.
pub(crate) type Area<DB> = DrawingArea<DB, Shift>;

/// A 2-D chart on the axes `X`, `Y` (linear or log coordinates).
pub(crate) type Chart<'a, DB, X, Y> = ChartContext<'a, DB, Cartesian2d<X, Y>>;

/// A 2-D chart on linear axes.
pub(crate) type LinearChart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// The smallest and largest finite value, or None.
pub(crate) fn extent(values: impl IntoIterator<Item = f64>) -> Option<(f64, f64)> {
    values.into_iter().filter(|v| v.is_finite()).fold(None, |acc, v| match acc {
        None => Some((v, v)),
        Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
    })
}

/// `lo..hi` widened by `below` and `above` (fractions of its width), a
/// range plotters can draw whatever the values: a range narrower than a
/// billionth of its values' magnitude (or than 1e-290) is a constant one
/// and becomes ±1 % (or ±1) around its middle; one wider than f64 holds is
/// cut to ±f64::MAX/2; a range with an end that is not finite is 0..1.
/// (Plotters' tick placement loops forever on a range of infinite width
/// and panics on a NaN end.)
pub(crate) fn padded((lo, hi): (f64, f64), below: f64, above: f64) -> Range<f64> {
    let (lo, hi) = if lo.is_finite() && hi.is_finite() { (lo.min(hi), lo.max(hi)) } else { (0.0, 1.0) };
    let width = hi - lo;
    let (start, end) = if width > (1e-9 * lo.abs().max(hi.abs())).max(1e-290) {
        let pad = if width.is_finite() { width } else { 0.0 };
        (lo - below * pad, hi + above * pad)
    } else {
        let middle = lo / 2.0 + hi / 2.0;
        let d = if middle.abs() > 1e-288 { 0.01 * middle.abs() } else { 1.0 };
        (middle - d, middle + d)
    };
    let (start, end) = (start.max(-f64::MAX), end.min(f64::MAX));
    if (end - start).is_finite() { start..end } else { start.max(-f64::MAX / 2.0)..end.min(f64::MAX / 2.0) }
}

/// The pixel column of `x` on `chart`. Plotters maps a point to pixels in
/// i32 arithmetic that overflows for a value some 10⁷ axis lengths off the
/// axis (y = 0 K on a panel spanning 1.7 µK at 318 K: fuzzing, `report`
/// finding 1), so the column is found at the y axis's start, with x held
/// within one axis length of its range (a point further out is off the
/// plot either way).
pub(crate) fn column<DB: DrawingBackend, Y: Ranged<ValueType = f64>>(
    chart: &Chart<'_, DB, RangedCoordf64, Y>,
    x: f64,
) -> i32 {
    let Range { start, end } = chart.x_range();
    let width = (end - start).abs();
    let x = if width.is_finite() { x.clamp(start.min(end) - width, start.max(end) + width) } else { x };
    chart.backend_coord(&(x, chart.y_range().start)).0
}

/// One line of a line chart, in data coordinates.
pub(crate) struct Line {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub colour: RGBColor,
    pub dashed: bool,
}

impl Line {
    /// Two lines to compare (the inner and outer face): the first solid in
    /// `PAIR[0]`, the second dashed in `PAIR[1]`.
    pub fn pair(labels: [&str; 2], first: Vec<(f64, f64)>, second: Vec<(f64, f64)>) -> [Line; 2] {
        [
            Line { label: labels[0].into(), points: first, colour: PAIR[0], dashed: false },
            Line { label: labels[1].into(), points: second, colour: PAIR[1], dashed: true },
        ]
    }
}

/// The set-up of one chart panel: caption, axis descriptions, label areas,
/// grid and tick labels. A figure states only what differs from the
/// defaults: no caption, a 12 px margin, 56 px for the x and 84 px for the
/// y tick labels, grid lines, every tick labelled by [`tick`] (px at the
/// report size, scaled by the theme).
pub(crate) struct Panel<'s> {
    theme: Theme,
    caption: Option<(&'s str, TextStyle<'static>)>,
    x_desc: &'s str,
    y_desc: &'s str,
    y_label_px: f64,
    right_margin_px: Option<f64>,
    grid: bool,
    y_ticks: Option<usize>,
    x_labels: bool,
    y_labels: bool,
    y_format: fn(&f64) -> String,
}

impl<'s> Panel<'s> {
    /// A panel whose axes are described (quantity and unit) by `x_desc` and
    /// `y_desc`.
    pub fn new(theme: Theme, x_desc: &'s str, y_desc: &'s str) -> Self {
        Self {
            theme,
            caption: None,
            x_desc,
            y_desc,
            y_label_px: 84.0,
            right_margin_px: None,
            grid: true,
            y_ticks: None,
            x_labels: true,
            y_labels: true,
            y_format: tick,
        }
    }

    /// The chart's title above the panel.
    pub fn title(self, text: &'s str) -> Self {
        let style = self.theme.title();
        self.caption(text, style)
    }

    /// A caption above the panel, in `style`.
    pub fn caption(mut self, text: &'s str, style: TextStyle<'static>) -> Self {
        self.caption = Some((text, style));
        self
    }

    /// Width of the y tick-label area, px at the report size.
    pub fn y_labels_px(mut self, px: f64) -> Self {
        self.y_label_px = px;
        self
    }

    /// Margin to the right of the plot, px at the report size (room for
    /// labels beyond its edge).
    pub fn right_margin_px(mut self, px: f64) -> Self {
        self.right_margin_px = Some(px);
        self
    }

    /// No grid lines.
    pub fn no_grid(mut self) -> Self {
        self.grid = false;
        self
    }

    /// About `count` y ticks.
    pub fn y_ticks(mut self, count: usize) -> Self {
        self.y_ticks = Some(count);
        self
    }

    /// Y tick labels by `format` (e.g. [`power_of_ten`] on a log axis).
    pub fn y_format(mut self, format: fn(&f64) -> String) -> Self {
        self.y_format = format;
        self
    }

    /// No x tick labels (the caller labels the values that matter).
    pub fn no_x_labels(mut self) -> Self {
        self.x_labels = false;
        self
    }

    /// No y tick labels (the caller labels the values that matter).
    pub fn no_y_labels(mut self) -> Self {
        self.y_labels = false;
        self
    }

    /// Draws the panel's axes over `x` and `y` (each a range, or a log
    /// range) in `area`; returns the chart to draw on.
    pub fn draw<'a, DB: DrawingBackend + 'a, X: AsRangedCoord<Value = f64>, Y: AsRangedCoord<Value = f64>>(
        &self,
        area: &'a DrawingArea<DB, Shift>,
        x: X,
        y: Y,
    ) -> Result<Chart<'a, DB, X::CoordDescType, Y::CoordDescType>, DrawError>
    where
        X::CoordDescType: ValueFormatter<f64>,
        Y::CoordDescType: ValueFormatter<f64>,
    {
        let theme = self.theme;
        let mut builder = ChartBuilder::on(area);
        builder
            .margin(theme.ipx(12.0))
            .x_label_area_size(theme.ipx(56.0))
            .y_label_area_size(theme.ipx(self.y_label_px));
        if let Some(px) = self.right_margin_px {
            builder.margin_right(theme.ipx(px));
        }
        if let Some((text, style)) = &self.caption {
            builder.caption(*text, style.clone());
        }
        let mut chart = builder.build_cartesian_2d(x, y)?;
        let mut mesh = chart.configure_mesh();
        mesh.x_desc(self.x_desc)
            .y_desc(self.y_desc)
            .label_style(theme.tick())
            .axis_desc_style(theme.axis())
            .x_label_formatter(&tick)
            .y_label_formatter(&self.y_format)
            .bold_line_style(GRID)
            .light_line_style(TRANSPARENT)
            .axis_style(INK);
        if !self.grid {
            mesh.disable_mesh();
        }
        if let Some(count) = self.y_ticks {
            mesh.y_labels(count);
        }
        // A log axis draws its key points whatever the count: blank them.
        if !self.x_labels {
            mesh.x_labels(0).x_label_formatter(&no_tick);
        }
        if !self.y_labels {
            mesh.y_labels(0).y_label_formatter(&no_tick);
        }
        mesh.draw()?;
        Ok(chart)
    }

    /// Draws the panel on linear axes with `lines` (thinned to the pixel
    /// columns, a legend entry each). Returns the chart for annotations;
    /// draw the legend with [`legend`] at the end.
    pub fn lines<'a, DB: DrawingBackend + 'a>(
        &self,
        area: &'a DrawingArea<DB, Shift>,
        x: Range<f64>,
        y: Range<f64>,
        lines: &[Line],
    ) -> Result<LinearChart<'a, DB>, DrawError> {
        let mut chart = self.draw(area, x, y)?;
        for line in lines {
            draw_line(&mut chart, line, self.theme)?;
        }
        Ok(chart)
    }
}

/// Clears `root` to white; returns the theme of its width.
pub(crate) fn blank<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>) -> Result<Theme, DrawError> {
    let theme = Theme::for_width(root.dim_in_pixel().0);
    root.fill(&WHITE)?;
    Ok(theme)
}

/// Clears `root` and draws `title` on top; returns the theme and the area
/// below the title.
pub(crate) fn titled<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
) -> Result<(Theme, DrawingArea<DB, Shift>), DrawError> {
    let theme = blank(root)?;
    let area = root.titled(title, theme.title())?;
    Ok((theme, area))
}

/// The α, β chart (Eq. 9): α − 1 and 1 − β in parts per million against x,
/// from `points` (x, α − 1, 1 − β), the deviations dimensionless; `x_desc`
/// names x and its unit (a rotation speed in Hz, a time in s).
pub(crate) fn rates<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    x_desc: &str,
    points: &[(f64, f64, f64)],
) -> DrawResult {
    let theme = blank(root)?;
    let alpha: Vec<(f64, f64)> = points.iter().map(|p| (p.0, 1e6 * p.1)).collect();
    let beta: Vec<(f64, f64)> = points.iter().map(|p| (p.0, 1e6 * p.2)).collect();
    let x = extent(points.iter().map(|p| p.0)).unwrap_or((0.0, 1.0));
    let y = extent(alpha.iter().chain(&beta).map(|p| p.1).chain([0.0])).unwrap_or((0.0, 1.0));
    let lines = [
        Line { label: "α − 1 (expansion)".into(), points: alpha, colour: PAIR[1], dashed: false },
        Line { label: "1 − β (shrinkage)".into(), points: beta, colour: PAIR[0], dashed: true },
    ];
    let panel = Panel::new(theme, x_desc, "deviation from 1 (ppm)").title(title);
    let mut chart = panel.lines(root, padded(x, 0.0, 0.0), padded(y, 0.05, 0.2), &lines)?;
    legend(&mut chart, theme, SeriesLabelPosition::UpperRight)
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

/// No tick label.
fn no_tick(_: &f64) -> String {
    String::new()
}

/// The factor and axis-label suffix that show values up to `max` with at
/// most four integer digits: (1e-3, " (×10³)") for 3.2e5, (1, "") below 1e4.
pub(crate) fn display_power(max: f64) -> (f64, String) {
    if !(max.is_finite() && max >= 1e4) {
        return (1.0, String::new());
    }
    let e = 3 * (max.log10() / 3.0).floor() as i32;
    (10f64.powi(-e), format!(" (×{})", power_of_ten(&10f64.powi(e))))
}

/// A tick label of a parameter axis: the value in engineering notation,
/// three significant digits (`6.71e6`, `0.5`).
pub(crate) fn eng_tick(v: &f64) -> String {
    judder_results::format::engineering(*v, 3).replace('-', "−")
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
    let thinned = crate::layout::thin(&line.points, |x| column(chart, x));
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

/// Draws a dashed reference line (a fit, the linear analysis) from
/// `ends[0]` to `ends[1]` in the second colour of a pair, `width_px` wide
/// (px at the report size), with its legend entry `label`.
pub(crate) fn reference_line<'a, DB: DrawingBackend + 'a, CT: CoordTranslate<From = (f64, f64)>>(
    chart: &mut ChartContext<'a, DB, CT>,
    theme: Theme,
    ends: [(f64, f64); 2],
    width_px: f64,
    label: String,
) -> DrawResult {
    let style = PAIR[1].stroke_width(theme.upx(width_px));
    let (dash_len, gap) = dash(theme);
    chart
        .draw_series(DashedLineSeries::new(ends, dash_len, gap, style))?
        .label(label)
        .legend(move |(x, y)| DashedPathElement::new(vec![(x, y), (x + 26, y)], 6, 4, style));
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
        assert_eq!(display_power(3.2e5), (1e-3, " (×10³)".to_owned()));
        assert_eq!(display_power(9000.0), (1.0, String::new()));
        assert_eq!(eng_tick(&6.708e6), "6.71e6");
        assert_eq!(nice_end(9.99999), 10.0);
        assert_eq!(nice_end(9.5), 9.5);
    }

    #[test]
    fn padded_ranges_are_finite_and_wide_enough_to_draw() {
        assert_eq!(padded((0.0, 10.0), 0.1, 0.2), -1.0..12.0);
        assert_eq!(padded((5.0, 5.0), 0.1, 0.1), 4.95..5.05);
        assert_eq!(padded((0.0, 0.0), 0.1, 0.1), -1.0..1.0);
        // 1.7 µK at 318 K is data (fuzzing, report finding 1); 3 ulps are not.
        let thin = padded((318.187829160, 318.18783081), 0.0, 0.0);
        assert_eq!(thin, 318.187829160..318.18783081);
        let ulps = padded((300.0, 300.0 + 3.0 * (300f64.next_up() - 300.0)), 0.0, 0.0);
        assert!((ulps.end - ulps.start - 6.0).abs() < 1e-9, "{ulps:?}");
        let max = f64::MAX;
        for (lo, hi) in [
            (-max, max),
            (max, max),
            (-max, -max),
            (5e-324, 1e-323),
            (f64::NAN, 1.0),
            (f64::NEG_INFINITY, 0.0),
            (1.0, -1.0),
        ] {
            let r = padded((lo, hi), 0.05, 0.1);
            assert!(r.start.is_finite() && r.end.is_finite(), "({lo}, {hi}): {r:?}");
            let width = r.end - r.start;
            assert!(width.is_finite() && width > 0.0, "({lo}, {hi}): {r:?}");
        }
    }
}
