//! Every chart: which results it needs, its name and caption, and the
//! dispatch from a [`Figure`] to its drawing function.

mod common;
mod sim;
mod sweep;
mod thermal;

use judder_det::Branch;
use plotters::coord::Shift;
use plotters::prelude::{DrawingArea, DrawingBackend};

pub(crate) use thermal::speed_note as thermal_speed_note;

use crate::figure::DrawResult;
use crate::{Figure, Format, Results, SimData, Size, SweepData, ThermalData};

/// Which thermal branches the sweep charts show.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Branches {
    /// Anti-phase (solid) and in-phase (dashed).
    #[default]
    Both,
    /// The anti-phase roots only, the ones the 400 Hz mode drives unstable.
    AntiPhase,
    /// The in-phase roots only.
    InPhase,
}

impl Branches {
    /// Whether `branch` is shown.
    pub fn includes(self, branch: Branch) -> bool {
        match self {
            Branches::Both => branch.is_thermal(),
            Branches::AntiPhase => branch == Branch::AntiPhase,
            Branches::InPhase => branch == Branch::InPhase,
        }
    }

    /// ", anti-phase roots" for a single branch, for titles.
    fn suffix(self) -> &'static str {
        match self {
            Branches::Both => "",
            Branches::AntiPhase => ", anti-phase roots",
            Branches::InPhase => ", in-phase roots",
        }
    }

    fn describe(self) -> &'static str {
        match self {
            Branches::Both => "anti-phase (solid) and in-phase (dashed) thermal roots",
            Branches::AntiPhase => "anti-phase thermal roots",
            Branches::InPhase => "in-phase thermal roots",
        }
    }
}

/// What to draw and how.
#[derive(Debug, Clone, PartialEq)]
pub struct PlotOptions {
    /// Branches of the sweep charts.
    pub branches: Branches,
    /// Size of every chart.
    pub size: Size,
    /// Formats [`crate::plot_directory`] writes.
    pub formats: Vec<Format>,
}

impl Default for PlotOptions {
    fn default() -> Self {
        Self { branches: Branches::Both, size: Size::REPORT, formats: vec![Format::Svg, Format::Png] }
    }
}

/// What a figure draws, with the data it draws from.
pub(crate) enum Kind<'a> {
    Growth(&'a SweepData, Branches),
    Map(&'a SweepData, Branches),
    Campbell(&'a SweepData, Branches),
    SweepRates(&'a SweepData),
    Surface(&'a ThermalData),
    Mean(&'a ThermalData),
    Thickness(&'a ThermalData),
    ThermalRates(&'a ThermalData),
    Waveform(&'a SimData),
    Spectrum(&'a SimData),
    Expansion(&'a SimData),
    HotSpots(&'a SimData),
}

impl Kind<'_> {
    pub(crate) fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, title: &str) -> DrawResult {
        match *self {
            Kind::Growth(d, b) => sweep::growth(root, title, d, b),
            Kind::Map(d, b) => sweep::map(root, title, d, b),
            Kind::Campbell(d, b) => sweep::campbell(root, title, d, b),
            Kind::SweepRates(d) => sweep::rates(root, title, d),
            Kind::Surface(d) => thermal::surface(root, title, d),
            Kind::Mean(d) => thermal::mean(root, title, d),
            Kind::Thickness(d) => thermal::thickness(root, title, d),
            Kind::ThermalRates(d) => thermal::rates(root, title, d),
            Kind::Waveform(d) => sim::waveform(root, title, d),
            Kind::Spectrum(d) => sim::spectrum(root, title, d),
            Kind::Expansion(d) => sim::expansion(root, title, d),
            Kind::HotSpots(d) => sim::hot_spots(root, title, d),
        }
    }
}

fn figure<'a>(name: &'static str, title: String, caption: String, size: Size, kind: Kind<'a>) -> Figure<'a> {
    Figure { name, title, caption, size, kind }
}

/// Every chart the results allow, in report order: the sweep charts (Fig. 6,
/// stability map, Campbell diagram, and the thermal rates of a
/// thermal-rates sweep), the thermal run (Figs. 2–4 and the rates per
/// revolution), the simulation (Figs. 7–10).
pub fn figures<'a>(results: &'a Results, options: &PlotOptions) -> Vec<Figure<'a>> {
    let size = options.size;
    let b = options.branches;
    let mut out = Vec::new();
    if let Some(d) = &results.sweep {
        let (lo, hi) = d.hot_spot_range();
        out.push(figure(
            "fig6-growth",
            format!("Growth rate σω of the thermal roots vs rotation speed (Fig. 6){}", b.suffix()),
            format!(
                "Growth rate σω of the {} for n = {lo}..{hi} hot spots against the rotation speed. Above the \
                 zero line the root is unstable (hot judder grows). The shading is the unstable region, up \
                 to the largest growth at each speed, in the colour of the hot-spot number that grows \
                 fastest there. Dots mark the growth peaks above zero (bands.json); the highest of each n \
                 is labelled with n and its judder frequency where the label fits.",
                b.describe()
            ),
            size,
            Kind::Growth(d, b),
        ));
        let map = |name, b: Branches| {
            figure(
                name,
                format!("Stability map: growth rate of the rightmost thermal root{}", b.suffix()),
                format!(
                    "Growth rate σω of the rightmost of the {} at each rotation speed and hot-spot number: red \
                     is unstable, blue stable, on a colour scale symmetric about zero; the black line is σ = 0, \
                     the edge of the unstable region.",
                    b.describe()
                ),
                size,
                Kind::Map(d, b),
            )
        };
        out.push(map("stability-map", b));
        if b == Branches::Both {
            // With α = β = 1 the in-phase roots grow slowly at almost every
            // speed, so the map of both is unstable nearly everywhere; the
            // anti-phase map shows the bands of Fig. 6 and their edges.
            out.push(map("stability-map-anti-phase", Branches::AntiPhase));
        }
        out.push(figure(
            "campbell",
            format!("Campbell diagram: judder frequency vs rotation speed{}", b.suffix()),
            format!(
                "Judder frequency of the unstable {} (σ > 0, coloured by growth rate) against the rotation \
                 speed, with the orders n·f (grey lines) and the undamped natural frequencies of Table 3 \
                 (dashed). Hot judder sits where an order crosses the 400 Hz mode.",
                b.describe()
            ),
            size,
            Kind::Campbell(d, b),
        ));
        if d.rates.is_some() {
            out.push(figure(
                "sweep-rates",
                "Thermal rates α, β of the sweep (Eq. 9)".into(),
                "Expansion rate α and shrinkage rate β of the Section 2 thermal model at each speed of the \
                 sweep, as deviations from 1 in parts per million."
                    .into(),
                size,
                Kind::SweepRates(d),
            ));
        }
    }
    if let Some(d) = &results.thermal {
        let at = thermal::speed_note(d);
        out.push(figure(
            "fig2-surface-temperature",
            format!("Disc surface temperature (Fig. 2){at}"),
            "Temperature of the inner and outer disc faces T₁ against time: heated for 1/6 of every \
             revolution under the pads, cooled in air for the rest. Right: the last three revolutions."
                .into(),
            size,
            Kind::Surface(d),
        ));
        out.push(figure(
            "fig3-mean-temperature",
            format!("Mean disc temperature (Fig. 3){at}"),
            "Mean temperature through the disc thickness (Eq. 7) against time.".into(),
            size,
            Kind::Mean(d),
        ));
        out.push(figure(
            "fig4-thickness",
            format!("Disc thickness with thermal expansion (Fig. 4){at}"),
            "Disc thickness H′ = (T_ave − 293 K)·H·a + H (Eq. 8) against time.".into(),
            size,
            Kind::Thickness(d),
        ));
        if d.revolutions.as_ref().is_some_and(|r| !r.is_empty()) {
            out.push(figure(
                "thermal-rates",
                format!("Expansion and shrinkage rates per revolution (Eq. 9){at}"),
                "Expansion rate α = u_out/u_in and shrinkage rate β = u′_in/u_out of every complete \
                 revolution, as deviations from 1 in parts per million."
                    .into(),
                size,
                Kind::ThermalRates(d),
            ));
        }
    }
    if let Some(d) = &results.sim {
        let s = &d.summary;
        out.push(figure(
            "fig7-waveform",
            format!("Inner caliper displacement x1 at f = {} Hz (Fig. 7)", s.speed_hz),
            format!(
                "Top: the waveform x1(t) of the Runge–Kutta–Gill simulation at {} Hz with its envelope (the \
                 largest |x1| of each revolution). Bottom: the envelope on a log axis with the fitted growth \
                 rate {:.4} 1/s (linear analysis: {:.4} 1/s for n = {}).",
                s.speed_hz, s.growth_per_s, s.linear.growth_per_s, s.linear.hot_spots
            ),
            size,
            Kind::Waveform(d),
        ));
        out.push(figure(
            "fig8-spectrum",
            format!("Spectrum of x1, {:.0}–{:.0} s (Fig. 8)", s.spectrum.start_s, s.spectrum.end_s),
            format!(
                "Amplitude spectrum of x1 over {:.2}–{:.2} s (Hann window). The peak at {:.1} Hz is the judder \
                 frequency; the dashed line is the linear analysis' {:.1} Hz.",
                s.spectrum.start_s, s.spectrum.end_s, s.peak_frequency_hz, s.linear.frequency_hz
            ),
            size,
            Kind::Spectrum(d),
        ));
        out.push(figure(
            "fig9-expansion",
            "Face expansions over the last revolution (Fig. 9)".into(),
            format!(
                "Thermal expansion of the inner face u_i and the outer face u_o just after the pad exit, \
                 around the disc over the last revolution: {} hot spots, the faces out of phase.",
                s.hot_spots
            ),
            size,
            Kind::Expansion(d),
        ));
        out.push(figure(
            "fig10-hot-spots",
            "Face temperatures around the disc (Fig. 10)".into(),
            "Temperature of the inner and outer disc faces around the circumference at the end of the run \
             (the expansion pattern scaled to the thickness variation in simulation.json, on the Section 2 \
             face temperature). Left unrolled, right as seen on the disc (outer ring: inner face)."
                .into(),
            size,
            Kind::HotSpots(d),
        ));
    }
    out
}
