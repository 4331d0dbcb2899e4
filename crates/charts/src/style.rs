//! Colours, fonts and the geometry shared by every chart.

use plotters::style::{IntoFont, RGBColor, TextStyle};

use crate::font::FONT_FAMILY;

/// Text sizes in pixels for a chart 1000 px wide (the report size); other
/// sizes scale them with the width.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Theme {
    scale: f64,
}

impl Theme {
    /// The theme of a chart `width` pixels wide.
    pub fn for_width(width: u32) -> Self {
        Self { scale: f64::from(width) / 1000.0 }
    }

    /// `px` pixels at the report size, scaled.
    pub fn px(self, px: f64) -> f64 {
        px * self.scale
    }

    /// `px` pixels, scaled and rounded, for plotters' integer sizes.
    pub fn ipx(self, px: f64) -> i32 {
        (px * self.scale).round() as i32
    }

    /// `px` pixels, scaled and rounded, as an unsigned size.
    pub fn upx(self, px: f64) -> u32 {
        (px * self.scale).round().max(1.0) as u32
    }

    fn text(self, px: f64, colour: RGBColor) -> TextStyle<'static> {
        (FONT_FAMILY, self.px(px)).into_font().color(&colour)
    }

    /// Chart titles.
    pub fn title(self) -> TextStyle<'static> {
        self.text(22.0, INK)
    }

    /// Axis descriptions (quantity and unit).
    pub fn axis(self) -> TextStyle<'static> {
        self.text(18.0, INK)
    }

    /// Tick labels.
    pub fn tick(self) -> TextStyle<'static> {
        self.text(15.0, INK)
    }

    /// Annotations, legends and keys.
    pub fn note(self) -> TextStyle<'static> {
        self.text(14.0, INK)
    }

    /// Annotations in a colour.
    pub fn note_in(self, colour: RGBColor) -> TextStyle<'static> {
        self.text(14.0, colour)
    }
}

/// Text and axes.
pub(crate) const INK: RGBColor = RGBColor(0x20, 0x20, 0x20);
/// Grid lines.
pub(crate) const GRID: RGBColor = RGBColor(0xdd, 0xdd, 0xdd);
/// Reference lines (orders, natural frequencies).
pub(crate) const MUTED: RGBColor = RGBColor(0x8a, 0x8a, 0x8a);
/// Missing data in maps.
pub(crate) const MISSING: RGBColor = RGBColor(0xbb, 0xbb, 0xbb);
/// Cells whose strip could not be certified: a neutral grey darker than
/// [`MISSING`] and apart from every colour of the diverging scale.
pub(crate) const UNCERTIFIED: RGBColor = RGBColor(0x73, 0x73, 0x73);
/// The first and second series of a two-line chart (inner and outer face).
pub(crate) const PAIR: [RGBColor; 2] = [RGBColor(0x1f, 0x5f, 0xa8), RGBColor(0xd6, 0x45, 0x1b)];

/// The colour of hot-spot number `n` in a sweep over `lo..=hi`: a hue ramp
/// from violet (lo) through blue, green and orange to red (hi) at constant
/// saturation and a lightness dark enough to read on white. Every chart of
/// a sweep uses it, so a hot-spot number has one colour throughout a report.
pub fn hot_spot_colour(n: u32, (lo, hi): (u32, u32)) -> RGBColor {
    let t = if hi > lo { f64::from(n.clamp(lo, hi) - lo) / f64::from(hi - lo) } else { 0.5 };
    hsl(275.0 * (1.0 - t), 0.78, 0.40 + 0.04 * (1.0 - (2.0 * t - 1.0).abs()))
}

/// HSL (hue in degrees, saturation and lightness in [0, 1]) to RGB.
fn hsl(hue: f64, s: f64, l: f64) -> RGBColor {
    let c = (1.0 - (2.0 * l - 1.0).abs()) * s;
    let h = hue.rem_euclid(360.0) / 60.0;
    let x = c * (1.0 - (h % 2.0 - 1.0).abs());
    let (r, g, b) = match h as u32 {
        0 => (c, x, 0.0),
        1 => (x, c, 0.0),
        2 => (0.0, c, x),
        3 => (0.0, x, c),
        4 => (x, 0.0, c),
        _ => (c, 0.0, x),
    };
    let m = l - c / 2.0;
    let byte = |v: f64| ((v + m) * 255.0).round().clamp(0.0, 255.0) as u8;
    RGBColor(byte(r), byte(g), byte(b))
}

/// Linear interpolation through evenly spaced colour stops (0xRRGGBB),
/// t in [0, 1].
fn ramp(stops: &[u32], t: f64) -> RGBColor {
    let t = t.clamp(0.0, 1.0) * (stops.len() - 1) as f64;
    let k = (t.floor() as usize).min(stops.len() - 2);
    let u = t - k as f64;
    let (a, b) = (stops[k], stops[k + 1]);
    let mix = |shift: u32| {
        let (x, y) = (f64::from((a >> shift) & 0xff), f64::from((b >> shift) & 0xff));
        (x + u * (y - x)).round() as u8
    };
    RGBColor(mix(16), mix(8), mix(0))
}

/// Steps of the diverging scale on each side of zero.
pub(crate) const DIVERGING_STEPS: i32 = 32;

/// The diverging scale's step of `value` on a scale of ±`limit`: 0 only for
/// exactly 0, otherwise at least ±1, so the colour's side always tells the
/// sign (stable blue, unstable red).
pub(crate) fn diverging_level(value: f64, limit: f64) -> i32 {
    let x = value / limit * f64::from(DIVERGING_STEPS);
    let level = if x > 0.0 { x.ceil() } else { x.floor() };
    level.clamp(-f64::from(DIVERGING_STEPS), f64::from(DIVERGING_STEPS)) as i32
}

/// Colour of a diverging-scale step: ColorBrewer RdBu, blue below zero,
/// near-white at zero, red above.
pub(crate) fn diverging_colour(level: i32) -> RGBColor {
    const RD_BU: [u32; 7] = [0x2166ac, 0x67a9cf, 0xd1e5f0, 0xf7f7f7, 0xfddbc7, 0xef8a62, 0xb2182b];
    ramp(&RD_BU, 0.5 + 0.5 * f64::from(level) / f64::from(DIVERGING_STEPS))
}

/// Sequential scale for positive values, t in [0, 1]: ColorBrewer YlOrRd,
/// pale (but visible on white) at 0, dark red at 1.
pub(crate) fn sequential_colour(t: f64) -> RGBColor {
    const YL_OR_RD: [u32; 7] = [0xfee89a, 0xfed976, 0xfeb24c, 0xfd8d3c, 0xfc4e2a, 0xe31a1c, 0x800026];
    ramp(&YL_OR_RD, t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hot_spot_colours_are_distinct_and_stable() {
        let colours: Vec<RGBColor> = (1..=30).map(|n| hot_spot_colour(n, (1, 30))).collect();
        for (i, a) in colours.iter().enumerate() {
            for b in &colours[i + 1..] {
                assert_ne!(a, b);
            }
        }
        assert_eq!(hot_spot_colour(10, (1, 30)), hot_spot_colour(10, (1, 30)));
    }

    #[test]
    fn diverging_levels_keep_the_sign() {
        assert_eq!(diverging_level(0.0, 1.0), 0);
        assert_eq!(diverging_level(1e-9, 1.0), 1);
        assert_eq!(diverging_level(-1e-9, 1.0), -1);
        assert_eq!(diverging_level(5.0, 1.0), DIVERGING_STEPS);
        assert_eq!(diverging_level(-5.0, 1.0), -DIVERGING_STEPS);
        let red = diverging_colour(DIVERGING_STEPS);
        let blue = diverging_colour(-DIVERGING_STEPS);
        assert!(red.0 > red.2 && blue.2 > blue.0);
    }

    #[test]
    fn hsl_primaries() {
        assert_eq!(hsl(0.0, 1.0, 0.5), RGBColor(255, 0, 0));
        assert_eq!(hsl(120.0, 1.0, 0.5), RGBColor(0, 255, 0));
        assert_eq!(hsl(240.0, 1.0, 0.5), RGBColor(0, 0, 255));
    }
}
