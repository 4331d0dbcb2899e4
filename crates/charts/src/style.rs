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
/// Curves, peaks and labels of the hot-spot numbers that are not
/// highlighted.
pub(crate) const OTHER: RGBColor = RGBColor(0xbd, 0xbd, 0xbd);
/// The unstable side of a stability boundary.
pub(crate) const UNSTABLE_REGION: RGBColor = RGBColor(0xfc, 0xbb, 0xa1);
/// The growth threshold line.
pub(crate) const THRESHOLD: RGBColor = RGBColor(0xb2, 0x18, 0x2b);
/// Cells and dots that are unstable but below the growth threshold: an
/// off-white apart from both the stable blues and the unstable yellows.
pub(crate) const BELOW_THRESHOLD: RGBColor = RGBColor(0xec, 0xe7, 0xdc);

/// The colours of the highlighted hot-spot numbers, most dangerous first:
/// Okabe–Ito's colour-blind-safe set (without its yellow, too pale on
/// white), then two dark extras.
pub(crate) const CATEGORICAL: [RGBColor; 8] = [
    RGBColor(0xd5, 0x5e, 0x00),
    RGBColor(0x00, 0x72, 0xb2),
    RGBColor(0x00, 0x9e, 0x73),
    RGBColor(0xcc, 0x79, 0xa7),
    RGBColor(0xe6, 0x9f, 0x00),
    RGBColor(0x56, 0xb4, 0xe9),
    RGBColor(0x6a, 0x3d, 0x9a),
    RGBColor(0x20, 0x20, 0x20),
];

/// Most hot-spot numbers drawn each in its own colour; above, only the
/// [`HIGHLIGHTED`] most dangerous are, the rest grey.
pub(crate) const ALL_COLOURED: usize = 8;
/// Hot-spot numbers highlighted when there are more than [`ALL_COLOURED`].
pub(crate) const HIGHLIGHTED: usize = 6;

/// The highlighted hot-spot numbers of `ranked` (most dangerous first) with
/// their colours: every one when they are few, else the first
/// [`HIGHLIGHTED`].
pub(crate) fn highlight(ranked: &[u32]) -> Vec<(u32, RGBColor)> {
    let count = if ranked.len() <= ALL_COLOURED { ranked.len() } else { HIGHLIGHTED };
    ranked.iter().take(count).zip(CATEGORICAL).map(|(&n, c)| (n, c)).collect()
}

/// The colour of a root family at speed fraction `t` in [0, 1]: its hue
/// (anti-phase red, in-phase blue, mechanical green, unlabelled purple),
/// light at the lowest speed and dark at the highest.
pub(crate) fn branch_colour(branch: judder_model::Branch, t: f64) -> RGBColor {
    use judder_model::Branch;
    const REDS: [u32; 4] = [0xfcbba1, 0xfb6a4a, 0xcb181d, 0x67000d];
    const BLUES: [u32; 4] = [0xc6dbef, 0x6baed6, 0x2171b5, 0x08306b];
    const GREENS: [u32; 4] = [0xc7e9c0, 0x74c476, 0x238b45, 0x00441b];
    const PURPLES: [u32; 4] = [0xdadaeb, 0x9e9ac8, 0x6a51a3, 0x3f007d];
    let stops = match branch {
        Branch::AntiPhase => &REDS,
        Branch::InPhase => &BLUES,
        Branch::Mechanical => &GREENS,
        Branch::Unlabelled => &PURPLES,
    };
    ramp(stops, t)
}

/// The first and second series of a two-line chart (inner and outer face).
pub(crate) const PAIR: [RGBColor; 2] = [RGBColor(0x1f, 0x5f, 0xa8), RGBColor(0xd6, 0x45, 0x1b)];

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

/// Sequential scale for stable values, t in [0, 1] (0: σ = 0, 1: the most
/// stable): ColorBrewer blues, visibly blue at 0.
pub(crate) fn stable_colour(t: f64) -> RGBColor {
    const BLUES: [u32; 5] = [0xd1e5f0, 0x92c5de, 0x4393c3, 0x2166ac, 0x053061];
    ramp(&BLUES, t)
}

/// Steps of each side of a [`GrowthScale`].
pub(crate) const GROWTH_STEPS: i32 = 32;

/// The colour scale of a growth map: stable cells (σω ≤ 0) in blues down
/// to the most stable value, unstable cells above the threshold from pale
/// yellow to dark red up to the largest value, and (with a positive
/// threshold) unstable cells at or below it off-white. Each side has its
/// own range, so a map whose values are all positive is one-sided and a
/// few strongly stable cells do not wash the unstable ones out.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct GrowthScale {
    /// Smallest value, 1/s.
    pub min: f64,
    /// Largest value, 1/s.
    pub max: f64,
    /// Growth threshold, 1/s (0: none).
    pub threshold: f64,
}

/// A step of a [`GrowthScale`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Level {
    /// σω ≤ 0: step 0..=[`GROWTH_STEPS`] towards the most stable value.
    Stable(i32),
    /// 0 < σω ≤ threshold.
    Below,
    /// σω > threshold: step 1..=[`GROWTH_STEPS`] towards the largest value.
    Above(i32),
}

impl GrowthScale {
    /// The scale of `values` (finite ones) with `threshold` (1/s, negative
    /// taken as 0).
    pub fn of(values: impl IntoIterator<Item = f64>, threshold: f64) -> Self {
        let (min, max) = values
            .into_iter()
            .filter(|v| v.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)));
        let (min, max) = if min <= max { (min, max) } else { (0.0, 0.0) };
        Self { min, max, threshold: threshold.max(0.0) }
    }

    /// Whether every value is unstable: no stable side.
    pub fn one_sided(&self) -> bool {
        self.min > 0.0
    }

    /// Whether some value is at or below 0.
    pub fn has_stable(&self) -> bool {
        self.min <= 0.0
    }

    /// Whether some value is above 0 but not above the threshold.
    pub fn has_below(&self) -> bool {
        self.threshold > 0.0 && self.max > 0.0 && self.min <= self.threshold
    }

    /// Whether some value is above the threshold.
    pub fn has_above(&self) -> bool {
        self.max > self.threshold
    }

    /// The step of `value`.
    pub fn level(&self, value: f64) -> Level {
        let steps = f64::from(GROWTH_STEPS);
        if value <= 0.0 {
            let t = if self.min < 0.0 { value / self.min } else { 0.0 };
            Level::Stable(((t * steps).ceil() as i32).clamp(0, GROWTH_STEPS))
        } else if value <= self.threshold {
            Level::Below
        } else {
            let span = self.max - self.threshold;
            let t = if span > 0.0 { (value - self.threshold) / span } else { 1.0 };
            Level::Above(((t * steps).ceil() as i32).clamp(1, GROWTH_STEPS))
        }
    }

    /// The colour of a step.
    pub fn colour(level: Level) -> RGBColor {
        let steps = f64::from(GROWTH_STEPS);
        match level {
            Level::Stable(k) => stable_colour(f64::from(k) / steps),
            Level::Below => BELOW_THRESHOLD,
            Level::Above(k) => sequential_colour(f64::from(k) / steps),
        }
    }

    /// The colour of `value`.
    pub fn colour_of(&self, value: f64) -> RGBColor {
        Self::colour(self.level(value))
    }

    /// The range its colour bar covers, 1/s: from the smallest value (at
    /// most 0) to the largest (at least the threshold); a one-sided scale
    /// starts at 0.
    pub fn bar_range(&self) -> (f64, f64) {
        let lo = self.min.min(0.0);
        let hi = self.max.max(self.threshold);
        if hi > lo { (lo, hi) } else { (lo - 1.0, hi + 1.0) }
    }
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
    fn growth_scales_are_one_sided_when_every_value_is_unstable() {
        let scale = GrowthScale::of([0.05, 0.3, 0.6], 0.0);
        assert!(scale.one_sided() && !scale.has_stable() && !scale.has_below());
        assert_eq!(scale.bar_range(), (0.0, 0.6));
        assert_eq!(scale.level(0.6), Level::Above(GROWTH_STEPS));
        assert_eq!(scale.level(0.05), Level::Above(3));
        // Each side its own range: −8 does not pale +0.6.
        let mixed = GrowthScale::of([-8.0, 0.6], 0.0);
        assert_eq!(mixed.level(0.6), Level::Above(GROWTH_STEPS));
        assert_eq!(mixed.level(-8.0), Level::Stable(GROWTH_STEPS));
        assert_eq!(mixed.level(-1e-9), Level::Stable(1));
        // Below the threshold: neither side.
        let t = GrowthScale::of([-1.0, 0.2, 3.0], 0.7);
        assert_eq!(t.level(0.2), Level::Below);
        assert_eq!(t.level(0.7), Level::Below);
        assert_eq!(t.level(3.0), Level::Above(GROWTH_STEPS));
        assert!(t.has_below() && t.has_above() && t.has_stable());
    }

    #[test]
    fn highlighted_hot_spot_numbers() {
        let few: Vec<u32> = (1..=8).collect();
        assert_eq!(highlight(&few).len(), 8);
        let many: Vec<u32> = (1..=30).collect();
        let chosen = highlight(&many);
        assert_eq!(chosen.iter().map(|c| c.0).collect::<Vec<_>>(), [1, 2, 3, 4, 5, 6]);
        assert_eq!(chosen[0].1, CATEGORICAL[0]);
    }
}
