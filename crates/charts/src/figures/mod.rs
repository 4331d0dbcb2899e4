//! Every chart: a table of its name, what it draws from which results, and
//! the templates of its title and caption; and the dispatch from a
//! [`Figure`] to its drawing function.

mod common;
mod sim;
mod sweep;
mod thermal;

use common::Area;
use judder_model::Branch;
use plotters::prelude::DrawingBackend;
use sweep::Shown;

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
    Growth(Shown<'a>),
    Map(Shown<'a>),
    Campbell(Shown<'a>),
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
    pub(crate) fn draw<DB: DrawingBackend>(&self, root: &Area<DB>, title: &str) -> DrawResult {
        match *self {
            Kind::Growth(shown) => sweep::growth(root, title, shown),
            Kind::Map(shown) => sweep::map(root, title, shown),
            Kind::Campbell(shown) => sweep::campbell(root, title, shown),
            Kind::SweepRates(d) => {
                let points: Vec<_> =
                    d.rates.iter().flatten().map(|r| (r.speed_hz, r.alpha - 1.0, 1.0 - r.beta)).collect();
                common::rates(root, title, "rotation speed f (Hz)", &points)
            }
            Kind::Surface(d) => thermal::surface(root, title, d),
            Kind::Mean(d) => thermal::time_series(root, title, d, "mean temperature T_ave (K)", |r| r.mean_k),
            Kind::Thickness(d) => {
                thermal::time_series(root, title, d, "disc thickness H′ (mm)", |r| 1e3 * r.thickness_m)
            }
            Kind::ThermalRates(d) => {
                let revolutions = d.revolutions.iter().flatten();
                let points: Vec<_> =
                    revolutions.map(|r| (r.t_entry_s, r.alpha - 1.0, 1.0 - r.beta)).collect();
                common::rates(root, title, "time the revolution enters the pads (s)", &points)
            }
            Kind::Waveform(d) => sim::waveform(root, title, d),
            Kind::Spectrum(d) => sim::spectrum(root, title, d),
            Kind::Expansion(d) => sim::expansion(root, title, d),
            Kind::HotSpots(d) => sim::hot_spots(root, title, d),
        }
    }

    /// The values the title and caption templates name, as text.
    fn vars(&self) -> Vec<(&'static str, String)> {
        match *self {
            Kind::Growth(shown) | Kind::Map(shown) | Kind::Campbell(shown) => {
                let ((lo, hi), b) = (shown.data.hot_spot_range(), shown.branches);
                let (lo, hi) = (lo.to_string(), hi.to_string());
                vec![("branches", b.suffix().into()), ("roots", b.describe().into()), ("lo", lo), ("hi", hi)]
            }
            Kind::SweepRates(_) => Vec::new(),
            Kind::Surface(d) | Kind::Mean(d) | Kind::Thickness(d) | Kind::ThermalRates(d) => {
                vec![("at", thermal::speed_note(d))]
            }
            Kind::Waveform(d) | Kind::Spectrum(d) | Kind::Expansion(d) | Kind::HotSpots(d) => {
                let s = &d.summary;
                let (from, to) = (s.spectrum.start_s, s.spectrum.end_s);
                vec![
                    ("speed", s.speed_hz.to_string()),
                    ("growth", format!("{:.4}", s.growth_per_s)),
                    ("linear_growth", format!("{:.4}", s.linear.growth_per_s)),
                    ("linear_n", s.linear.hot_spots.to_string()),
                    ("window", format!("{from:.0}–{to:.0}")),
                    ("window_exact", format!("{from:.2}–{to:.2}")),
                    ("peak", format!("{:.1}", s.peak_frequency_hz)),
                    ("linear_peak", format!("{:.1}", s.linear.frequency_hz)),
                    ("hot_spots", s.hot_spots.to_string()),
                ]
            }
        }
    }
}

/// One chart of the report: its file name, what it draws from which
/// results, and the templates of its title and caption, whose `{name}`s are
/// filled from [`Kind::vars`].
struct Entry {
    name: &'static str,
    /// The chart drawn from the results with the branches asked for; None
    /// when the results lack what it needs.
    draws: for<'a> fn(&'a Results, Branches) -> Option<Kind<'a>>,
    title: &'static str,
    caption: &'static str,
}

/// Every chart, in report order: the sweep charts (Fig. 6, stability maps,
/// Campbell diagram, and the thermal rates of a thermal-rates sweep), the
/// thermal run (Figs. 2–4 and the rates per revolution), the simulation
/// (Figs. 7–10).
const FIGURES: &[Entry] = &[
    Entry {
        name: "fig6-growth",
        draws: |r, b| Some(Kind::Growth(Shown { data: r.sweep.as_ref()?, branches: b })),
        title: "Growth rate σω of the thermal roots vs rotation speed (Fig. 6){branches}",
        caption: "Growth rate σω of the {roots} for n = {lo}..{hi} hot spots against the rotation speed. Above \
                  the zero line the root is unstable (hot judder grows). The shading is the unstable region, \
                  up to the largest growth at each speed, in the colour of the hot-spot number that grows \
                  fastest there. Dots mark the growth peaks above zero (bands.json); the highest of each n is \
                  labelled with n and its judder frequency where the label fits.",
    },
    Entry {
        name: "stability-map",
        draws: |r, b| Some(Kind::Map(Shown { data: r.sweep.as_ref()?, branches: b })),
        title: MAP_TITLE,
        caption: MAP_CAPTION,
    },
    // With α = β = 1 the in-phase roots grow slowly at almost every speed,
    // so the map of both is unstable nearly everywhere; the anti-phase map
    // shows the bands of Fig. 6 and their edges.
    Entry {
        name: "stability-map-anti-phase",
        draws: |r, b| {
            let data = r.sweep.as_ref().filter(|_| b == Branches::Both)?;
            Some(Kind::Map(Shown { data, branches: Branches::AntiPhase }))
        },
        title: MAP_TITLE,
        caption: MAP_CAPTION,
    },
    Entry {
        name: "campbell",
        draws: |r, b| Some(Kind::Campbell(Shown { data: r.sweep.as_ref()?, branches: b })),
        title: "Campbell diagram: judder frequency vs rotation speed{branches}",
        caption: "Judder frequency of the unstable {roots} (σ > 0, coloured by growth rate) against the \
                  rotation speed, with the orders n·f (grey lines) and the undamped natural frequencies of \
                  Table 3 (dashed). Hot judder sits where an order crosses the 400 Hz mode.",
    },
    Entry {
        name: "sweep-rates",
        draws: |r, _| r.sweep.as_ref().filter(|d| d.rates.is_some()).map(Kind::SweepRates),
        title: "Thermal rates α, β of the sweep (Eq. 9)",
        caption: "Expansion rate α and shrinkage rate β of the Section 2 thermal model at each speed of the \
                  sweep, as deviations from 1 in parts per million.",
    },
    Entry {
        name: "fig2-surface-temperature",
        draws: |r, _| r.thermal.as_ref().map(Kind::Surface),
        title: "Disc surface temperature (Fig. 2){at}",
        caption: "Temperature of the inner and outer disc faces T₁ against time: heated for 1/6 of every \
                  revolution under the pads, cooled in air for the rest. Right: the last three revolutions.",
    },
    Entry {
        name: "fig3-mean-temperature",
        draws: |r, _| r.thermal.as_ref().map(Kind::Mean),
        title: "Mean disc temperature (Fig. 3){at}",
        caption: "Mean temperature through the disc thickness (Eq. 7) against time.",
    },
    Entry {
        name: "fig4-thickness",
        draws: |r, _| r.thermal.as_ref().map(Kind::Thickness),
        title: "Disc thickness with thermal expansion (Fig. 4){at}",
        caption: "Disc thickness H′ = (T_ave − 293 K)·H·a + H (Eq. 8) against time.",
    },
    Entry {
        name: "thermal-rates",
        draws: |r, _| {
            let complete = |d: &&ThermalData| d.revolutions.as_ref().is_some_and(|revs| !revs.is_empty());
            r.thermal.as_ref().filter(complete).map(Kind::ThermalRates)
        },
        title: "Expansion and shrinkage rates per revolution (Eq. 9){at}",
        caption: "Expansion rate α = u_out/u_in and shrinkage rate β = u′_in/u_out of every complete \
                  revolution, as deviations from 1 in parts per million.",
    },
    Entry {
        name: "fig7-waveform",
        draws: |r, _| r.sim.as_ref().map(Kind::Waveform),
        title: "Inner caliper displacement x1 at f = {speed} Hz (Fig. 7)",
        caption: "Top: the waveform x1(t) of the Runge–Kutta–Gill simulation at {speed} Hz with its envelope \
                  (the largest |x1| of each revolution). Bottom: the envelope on a log axis with the fitted \
                  growth rate {growth} 1/s (linear analysis: {linear_growth} 1/s for n = {linear_n}).",
    },
    Entry {
        name: "fig8-spectrum",
        draws: |r, _| r.sim.as_ref().map(Kind::Spectrum),
        title: "Spectrum of x1, {window} s (Fig. 8)",
        caption: "Amplitude spectrum of x1 over {window_exact} s (Hann window). The peak at {peak} Hz is the \
                  judder frequency; the dashed line is the linear analysis' {linear_peak} Hz.",
    },
    Entry {
        name: "fig9-expansion",
        draws: |r, _| r.sim.as_ref().map(Kind::Expansion),
        title: "Face expansions over the last revolution (Fig. 9)",
        caption: "Thermal expansion of the inner face u_i and the outer face u_o just after the pad exit, \
                  around the disc over the last revolution: {hot_spots} hot spots, the faces out of phase.",
    },
    Entry {
        name: "fig10-hot-spots",
        draws: |r, _| r.sim.as_ref().map(Kind::HotSpots),
        title: "Face temperatures around the disc (Fig. 10)",
        caption: "Temperature of the inner and outer disc faces around the circumference at the end of the \
                  run (the expansion pattern scaled to the thickness variation in simulation.json, on the \
                  Section 2 face temperature). Left unrolled, right as seen on the disc (outer ring: inner \
                  face).",
    },
];

const MAP_TITLE: &str = "Stability map: growth rate of the rightmost thermal root{branches}";
const MAP_CAPTION: &str = "Growth rate σω of the rightmost of the {roots} at each rotation speed and hot-spot \
                           number: red is unstable, blue stable, on a colour scale symmetric about zero; the \
                           black line is σ = 0, the edge of the unstable region.";

/// `template` with every `{name}` of `vars` replaced by its value.
fn fill(template: &str, vars: &[(&str, String)]) -> String {
    vars.iter().fold(template.to_owned(), |text, (name, value)| text.replace(&format!("{{{name}}}"), value))
}

/// Every chart the results allow, in report order (see [`FIGURES`]).
pub fn figures<'a>(results: &'a Results, options: &PlotOptions) -> Vec<Figure<'a>> {
    FIGURES
        .iter()
        .filter_map(|entry| {
            let kind = (entry.draws)(results, options.branches)?;
            let vars = kind.vars();
            let (title, caption) = (fill(entry.title, &vars), fill(entry.caption, &vars));
            Some(Figure { name: entry.name, title, caption, size: options.size, kind })
        })
        .collect()
}
