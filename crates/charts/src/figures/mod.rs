//! Every chart: a table of its name, what it draws from which results, and
//! the templates of its title and caption; and the dispatch from a
//! [`Figure`] to its drawing function.
//!
//! Captions say what was drawn: each sweep and study chart is first laid
//! out as a model (which hot-spot numbers are highlighted, which colour
//! scale, whether a σ = 0 line or a threshold line exists, whether any cell
//! is uncertified), and both the drawing and the caption's sentences come
//! from that model.

mod boundary;
pub(crate) mod common;
mod sim;
mod study;
mod sweep;
mod thermal;

use common::Area;
use judder_model::Branch;
use judder_results::format::engineering;
use judder_results::{SpeedScale, SpeedUnit};
use plotters::prelude::DrawingBackend;
use sweep::Shown;

pub(crate) use thermal::speed_note as thermal_speed_note;

use crate::figure::DrawResult;
use crate::tips::Tips;
use crate::{ChartError, Figure, Format, Results, SimData, Size, SweepData, ThermalData};

/// Which thermal branches the sweep charts show.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Branches {
    /// Anti-phase (solid) and in-phase (dashed); the stability map shows
    /// the verdict (each strip's rightmost root, whatever its label).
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

    /// The file-name suffix of a selection: `""`, `"-anti-phase"`, `"-in-phase"`.
    pub fn file_suffix(self) -> &'static str {
        match self {
            Branches::Both => "",
            Branches::AntiPhase => "-anti-phase",
            Branches::InPhase => "-in-phase",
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
    /// Branches of the sweep charts; a single branch suffixes their file
    /// names (`fig6-growth-anti-phase`).
    pub branches: Branches,
    /// Size of every chart.
    pub size: Size,
    /// Formats [`crate::plot_directory`] writes.
    pub formats: Vec<Format>,
    /// Growth rate σω above which a band counts as dangerous, 1/s: drawn
    /// as the threshold line of Fig. 6 and the study charts, the start of
    /// the red scale of the maps and the Campbell diagram, and the
    /// report's "dangerous" mark. None: the threshold bands.json was
    /// analysed with (`threshold_growth_per_s`, 0 unless the sweep file
    /// gives one).
    pub threshold_growth_per_s: Option<f64>,
    /// Unit of every speed axis, title and table: Hz (default), rpm, or
    /// km/h (needs the vehicle's rolling radius in the results). Files
    /// always stay in Hz.
    pub speed_unit: SpeedUnit,
    /// Of a study directory: draw (or report) set `k`, i.e. the sweep in
    /// `sets/NNNN/`, into that set's directory instead of the study's
    /// charts. An input error for a directory that is not a study or a set
    /// the study lacks.
    pub set: Option<usize>,
}

impl Default for PlotOptions {
    fn default() -> Self {
        Self {
            branches: Branches::Both,
            size: Size::REPORT,
            formats: vec![Format::Svg, Format::Png],
            threshold_growth_per_s: None,
            speed_unit: SpeedUnit::Hz,
            set: None,
        }
    }
}

/// How speeds are shown and where danger starts, for every chart of one
/// directory.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Ctx {
    /// Unit of speeds.
    pub scale: SpeedScale,
    /// Growth threshold, 1/s.
    pub threshold: f64,
}

impl Ctx {
    /// The options applied to `results`: the speed scale (an error for
    /// km/h without a vehicle) and the threshold.
    pub fn of(results: &Results, options: &PlotOptions) -> Result<Self, ChartError> {
        let scale = results.speed_scale(options.speed_unit)?;
        let from_files = results
            .sweep
            .as_ref()
            .map(|s| s.bands.threshold_growth_per_s)
            .or_else(|| {
                results.study.as_ref().and_then(|s| s.sets.first()).map(|s| s.bands.threshold_growth_per_s)
            })
            .unwrap_or(0.0);
        let threshold = options.threshold_growth_per_s.unwrap_or(from_files);
        if !threshold.is_finite() {
            let message = format!("the growth threshold {threshold} 1/s is not a number");
            return Err(ChartError::Options { dir: results.dir.clone(), message });
        }
        Ok(Self { scale, threshold })
    }

    /// A speed in Hz in the chosen unit.
    pub fn speed(&self, hz: f64) -> f64 {
        self.scale.of_hz(hz)
    }

    /// The speed axis' description: `rotation speed f (Hz)`.
    pub fn speed_axis(&self) -> &'static str {
        self.scale.axis_name()
    }

    /// A speed for people in the chosen unit: `41.389 Hz`, `2483.4 rpm`.
    pub fn speed_text(&self, hz: f64) -> String {
        format!("{} {}", engineering(self.speed(hz), 5), self.scale.symbol())
    }

    /// A speed in the chosen unit and, when that is not Hz, in Hz:
    /// `2483.4 rpm (41.39 Hz)`.
    pub fn speed_with_hz(&self, hz: f64) -> String {
        if self.scale.unit() == SpeedUnit::Hz {
            self.speed_text(hz)
        } else {
            format!("{} ({} Hz)", self.speed_text(hz), engineering(hz, 5))
        }
    }
}

/// A growth rate for people: `3.33 1/s`.
pub(crate) fn growth_text(g: f64) -> String {
    format!("{} 1/s", engineering(g, 3))
}

/// What a figure draws, with the data it draws from.
pub(crate) enum Kind<'a> {
    Growth(Box<sweep::GrowthModel<'a>>),
    Map(Box<sweep::MapModel<'a>>),
    Campbell(Box<sweep::CampbellModel<'a>>),
    RootLocus(Box<sweep::LocusModel<'a>>),
    SweepRates(&'a SweepData, Ctx),
    Surface(&'a ThermalData, Ctx),
    Mean(&'a ThermalData, Ctx),
    Thickness(&'a ThermalData, Ctx),
    ThermalRates(&'a ThermalData, Ctx),
    Waveform(&'a SimData, Ctx),
    Spectrum(&'a SimData, Ctx),
    Expansion(&'a SimData, Ctx),
    HotSpots(&'a SimData, Ctx),
    StudyLines(Box<study::LinesModel<'a>>),
    StudyMap(Box<study::MapModel<'a>>),
    Boundary(Box<boundary::BoundaryModel<'a>>),
}

impl Kind<'_> {
    pub(crate) fn draw<DB: DrawingBackend>(
        &self,
        root: &Area<DB>,
        title: &str,
        tips: &mut Tips,
    ) -> DrawResult {
        match self {
            Kind::Growth(model) => sweep::growth(root, title, model, tips),
            Kind::Map(model) => sweep::map(root, title, model, tips),
            Kind::Campbell(model) => sweep::campbell(root, title, model, tips),
            Kind::RootLocus(model) => sweep::root_locus(root, title, model, tips),
            Kind::SweepRates(d, ctx) => {
                let points: Vec<_> = d
                    .rates
                    .iter()
                    .flatten()
                    .map(|r| (ctx.speed(r.speed_hz), r.alpha - 1.0, 1.0 - r.beta))
                    .collect();
                common::rates(root, title, ctx.speed_axis(), &points)
            }
            Kind::Surface(d, _) => thermal::surface(root, title, d),
            Kind::Mean(d, _) => {
                thermal::time_series(root, title, d, "mean temperature T_ave (K)", |r| r.mean_k)
            }
            Kind::Thickness(d, _) => {
                thermal::time_series(root, title, d, "disc thickness H′ (mm)", |r| 1e3 * r.thickness_m)
            }
            Kind::ThermalRates(d, _) => {
                let revolutions = d.revolutions.iter().flatten();
                let points: Vec<_> =
                    revolutions.map(|r| (r.t_entry_s, r.alpha - 1.0, 1.0 - r.beta)).collect();
                common::rates(root, title, "time the revolution enters the pads (s)", &points)
            }
            Kind::Waveform(d, _) => sim::waveform(root, title, d),
            Kind::Spectrum(d, _) => sim::spectrum(root, title, d, tips),
            Kind::Expansion(d, _) => sim::expansion(root, title, d),
            Kind::HotSpots(d, _) => sim::hot_spots(root, title, d),
            Kind::StudyLines(model) => study::lines(root, title, model, tips),
            Kind::StudyMap(model) => study::map(root, title, model, tips),
            Kind::Boundary(model) => boundary::boundary(root, title, model, tips),
        }
    }

    /// The values the title and caption templates name, as text.
    fn vars(&self) -> Vec<(&'static str, String)> {
        match self {
            Kind::Growth(model) => model.vars(),
            Kind::Map(model) => model.vars(),
            Kind::Campbell(model) => model.vars(),
            Kind::RootLocus(model) => model.vars(),
            Kind::SweepRates(_, ctx) => vec![("speed_axis", ctx.speed_axis().to_owned())],
            Kind::Surface(d, ctx)
            | Kind::Mean(d, ctx)
            | Kind::Thickness(d, ctx)
            | Kind::ThermalRates(d, ctx) => {
                let coincide = if thermal::faces_coincide(d) {
                    "Both faces are heated alike, so their temperatures coincide: one line, labelled for both."
                } else {
                    "The outer face is drawn dashed over the inner face's solid line."
                };
                vec![("at", thermal::speed_note(d, ctx)), ("faces", coincide.to_owned())]
            }
            Kind::Waveform(d, ctx)
            | Kind::Spectrum(d, ctx)
            | Kind::Expansion(d, ctx)
            | Kind::HotSpots(d, ctx) => {
                let s = &d.summary;
                let (from, to) = (s.spectrum.start_s, s.spectrum.end_s);
                vec![
                    ("speed", ctx.speed_with_hz(s.speed_hz)),
                    ("duration", engineering(s.duration_s, 4)),
                    ("x0", sim::initial_text(d)),
                    ("growth", format!("{:.4}", s.growth_per_s)),
                    ("linear_growth", format!("{:.4}", s.linear.growth_per_s)),
                    ("linear_n", s.linear.hot_spots.to_string()),
                    ("window", format!("{}–{}", engineering(from, 3), engineering(to, 3))),
                    ("peak", format!("{:.1}", s.peak_frequency_hz)),
                    ("linear_peak", format!("{:.1}", s.linear.frequency_hz)),
                    ("hot_spots", s.hot_spots.to_string()),
                    ("dtv", engineering(s.hot_spot_map.dtv_um, 3)),
                ]
            }
            Kind::StudyLines(model) => model.vars(),
            Kind::StudyMap(model) => model.vars(),
            Kind::Boundary(model) => model.vars(),
        }
    }
}

/// What a table entry gets to lay out its chart: the branches asked for and
/// the context of the directory.
#[derive(Clone, Copy)]
struct Setup {
    branches: Branches,
    ctx: Ctx,
}

/// One chart of the report: its file name, what it draws from which
/// results, and the templates of its title and caption, whose `{name}`s are
/// filled from [`Kind::vars`].
struct Entry {
    name: &'static str,
    /// Whether the name takes the branch selection's suffix
    /// ([`Branches::file_suffix`]).
    per_branch: bool,
    /// The chart laid out from the results; None when the results lack
    /// what it needs.
    draws: for<'a> fn(&'a Results, Setup) -> Option<Kind<'a>>,
    title: &'static str,
    caption: &'static str,
}

fn shown(r: &Results, setup: Setup) -> Option<Shown<'_>> {
    Some(Shown { data: r.sweep.as_ref()?, branches: setup.branches, ctx: setup.ctx })
}

/// Every chart, in report order: the sweep charts (Fig. 6, stability maps,
/// Campbell diagram, root locus, and the thermal rates of a thermal-rates
/// sweep), the thermal run (Figs. 2–4 and the rates per revolution), the
/// simulation (Figs. 7–10), the study charts, the stability boundary.
const FIGURES: &[Entry] = &[
    Entry {
        name: "fig6-growth",
        per_branch: true,
        draws: |r, s| Some(Kind::Growth(Box::new(sweep::GrowthModel::new(shown(r, s)?)))),
        title: "Growth rate σω vs rotation speed (Fig. 6){branches}",
        caption: "Growth rate σω of the {roots} for n = {lo}..{hi} hot spots against the {speed_axis}. \
                  {highlight} Above the zero line the root is unstable (hot judder grows){threshold}. \
                  {shading}{peaks}{uncertified}",
    },
    Entry {
        name: "stability-map",
        per_branch: true,
        draws: |r, s| Some(Kind::Map(Box::new(sweep::MapModel::new(shown(r, s)?)))),
        title: "Stability map: {what}",
        caption: "Heat map of the growth rate σω of {of} at each {speed_name} and hot-spot number n. \
                  {scale} {contour}{uncertified}",
    },
    // The anti-phase roots alone show the bands of Fig. 6 and their edges
    // (with α = β = 1 the in-phase roots grow slowly almost everywhere, so
    // the verdict is unstable nearly everywhere).
    Entry {
        name: "stability-map-anti-phase",
        per_branch: false,
        draws: |r, s| {
            let shown = shown(r, s).filter(|_| s.branches == Branches::Both)?;
            let shown = Shown { branches: Branches::AntiPhase, ..shown };
            Some(Kind::Map(Box::new(sweep::MapModel::new(shown))))
        },
        title: "Stability map: {what}",
        caption: "Heat map of the growth rate σω of {of} at each {speed_name} and hot-spot number n. \
                  {scale} {contour}{uncertified}",
    },
    Entry {
        name: "campbell",
        per_branch: true,
        draws: |r, s| Some(Kind::Campbell(Box::new(sweep::CampbellModel::new(shown(r, s)?)))),
        title: "Campbell diagram: judder frequency vs rotation speed{branches}",
        caption: "Judder frequency of the unstable {roots} (σ > 0) against the {speed_axis}: {dots} The \
                  grey lines are the orders n·f, the dashed lines the undamped natural frequencies of \
                  Table 3; hot judder sits where an order crosses a mode. {rings}{uncertified}",
    },
    Entry {
        name: "root-locus",
        per_branch: false,
        draws: |r, s| {
            let data = r.sweep.as_ref().filter(|_| s.branches == Branches::Both)?;
            Some(Kind::RootLocus(Box::new(sweep::LocusModel::new(data, s.ctx))))
        },
        title: "Root locus: every root of the strips in the s-plane, {f0}–{f1}",
        caption: "Every root of the strips n − ½ ≤ Im s < n + ½ (n = {lo}..{hi}) that roots.csv holds, \
                  plotted as σ against Im s (both dimensionless, time scaled by ω) while the speed runs \
                  from {f0} to {f1}: {branches_drawn}, each light at the lowest speed and dark at the \
                  highest. Thermal roots stay at Im s ≈ n; a mechanical root moves as Im s = \
                  f_mode/f. Above the black line σ = 0 a root grows.{zoom}{uncertified}",
    },
    Entry {
        name: "sweep-rates",
        per_branch: false,
        draws: |r, s| r.sweep.as_ref().filter(|d| d.rates.is_some()).map(|d| Kind::SweepRates(d, s.ctx)),
        title: "Thermal rates α, β of the sweep (Eq. 9)",
        caption: "Expansion rate α and shrinkage rate β of the Section 2 thermal model at each speed of the \
                  sweep, as deviations from 1 in parts per million, against the {speed_axis}.",
    },
    Entry {
        name: "fig2-surface-temperature",
        per_branch: false,
        draws: |r, s| r.thermal.as_ref().map(|d| Kind::Surface(d, s.ctx)),
        title: "Disc surface temperature (Fig. 2){at}",
        caption: "Temperature of the inner and outer disc faces T₁ against time: heated for 1/6 of every \
                  revolution under the pads, cooled in air for the rest. {faces} Right: the last three \
                  revolutions.",
    },
    Entry {
        name: "fig3-mean-temperature",
        per_branch: false,
        draws: |r, s| r.thermal.as_ref().map(|d| Kind::Mean(d, s.ctx)),
        title: "Mean disc temperature (Fig. 3){at}",
        caption: "Mean temperature through the disc thickness (Eq. 7) against time.",
    },
    Entry {
        name: "fig4-thickness",
        per_branch: false,
        draws: |r, s| r.thermal.as_ref().map(|d| Kind::Thickness(d, s.ctx)),
        title: "Disc thickness with thermal expansion (Fig. 4){at}",
        caption: "Disc thickness H′ = (T_ave − 293 K)·H·a + H (Eq. 8) against time.",
    },
    Entry {
        name: "thermal-rates",
        per_branch: false,
        draws: |r, s| {
            let complete = |d: &&ThermalData| d.revolutions.as_ref().is_some_and(|revs| !revs.is_empty());
            r.thermal.as_ref().filter(complete).map(|d| Kind::ThermalRates(d, s.ctx))
        },
        title: "Expansion and shrinkage rates per revolution (Eq. 9){at}",
        caption: "Expansion rate α = u_out/u_in and shrinkage rate β = u′_in/u_out of every complete \
                  revolution, as deviations from 1 in parts per million.",
    },
    Entry {
        name: "fig7-waveform",
        per_branch: false,
        draws: |r, s| r.sim.as_ref().map(|d| Kind::Waveform(d, s.ctx)),
        title: "Inner caliper displacement x1 at {speed}, relative to x1(0) (Fig. 7)",
        caption: "Top: the waveform x1(t) of the Runge–Kutta–Gill simulation at {speed} over {duration} s \
                  with its envelope (the largest |x1| of each revolution). Bottom: the envelope on a log \
                  axis with the fitted growth rate {growth} 1/s (linear analysis: {linear_growth} 1/s for n \
                  = {linear_n}). Both panels in units of the initial knock x1(0) = {x0}: the linear model \
                  fixes the growth and the shape, not the amplitude.",
    },
    Entry {
        name: "fig8-spectrum",
        per_branch: false,
        draws: |r, s| r.sim.as_ref().map(|d| Kind::Spectrum(d, s.ctx)),
        title: "Spectrum of x1 at {speed}, {window} s (Fig. 8)",
        caption: "Amplitude spectrum of x1 over {window} s (Hann window), relative to the initial knock \
                  x1(0) = {x0}. The peak at {peak} Hz is the judder frequency; the dashed line is the \
                  linear analysis' {linear_peak} Hz.",
    },
    Entry {
        name: "fig9-expansion",
        per_branch: false,
        draws: |r, s| r.sim.as_ref().map(|d| Kind::Expansion(d, s.ctx)),
        title: "Face expansions over the last revolution at {speed}, scaled to a {dtv} µm DTV (Fig. 9)",
        caption: "Thermal expansion of the inner face u_i and the outer face u_o just after the pad exit, \
                  around the disc over the last revolution: {hot_spots} hot spots, the faces out of phase. \
                  Scaled, as Fig. 10, so that the disc-thickness variation (peak-to-peak of u_i + u_o) is \
                  {dtv} µm: the linear model fixes the shape, not the size.",
    },
    Entry {
        name: "fig10-hot-spots",
        per_branch: false,
        draws: |r, s| r.sim.as_ref().map(|d| Kind::HotSpots(d, s.ctx)),
        title: "Face temperatures around the disc at {speed}, {dtv} µm DTV (Fig. 10)",
        caption: "Temperature of the inner and outer disc faces around the circumference at the end of the \
                  run: the expansion pattern scaled to a {dtv} µm thickness variation, on the Section 2 \
                  face temperature. Left unrolled, right as seen on the disc (outer ring: inner face).",
    },
    Entry {
        name: "study-peak-growth",
        per_branch: false,
        draws: |r, s| {
            let data = r.study.as_ref().filter(|d| d.axes.len() == 1)?;
            Some(Kind::StudyLines(Box::new(study::LinesModel::new(data, s.ctx, study::Quantity::PeakGrowth))))
        },
        title: "Peak growth vs {axis}: study {study}",
        caption: "Peak growth rate σω of the strip's rightmost root (the verdict, whatever its label) of \
                  every hot-spot number that is unstable in some set, against {axis_name}{log}. {highlight} \
                  {threshold}The black dashed line is each set's most dangerous band (worst.csv).",
    },
    Entry {
        name: "study-onset",
        per_branch: false,
        draws: |r, s| {
            let data = r.study.as_ref().filter(|d| d.axes.len() == 1)?;
            Some(Kind::StudyLines(Box::new(study::LinesModel::new(data, s.ctx, study::Quantity::Onset))))
        },
        title: "First onset speed vs {axis}: study {study}",
        caption: "First onset speed (the lowest critical speed where σ turns positive, study.csv's \
                  first_onset_hz) of the anti-phase root of every hot-spot number that has one, against \
                  {axis_name}{log}. The anti-phase series is used because the strip's rightmost root is \
                  often unstable from the grid's first speed (the in-phase root grows slowly at α = β = 1) \
                  and then has no onset. A set where n has no onset (stable throughout, or unstable from the \
                  first speed) has no point. {highlight}",
    },
    Entry {
        name: "study-map",
        per_branch: false,
        draws: |r, s| {
            let data = r.study.as_ref().filter(|d| d.axes.len() == 2)?;
            Some(Kind::StudyMap(Box::new(study::MapModel::new(data, s.ctx))))
        },
        title: "Worst peak growth over {x_axis} × {y_axis}: study {study}",
        caption: "Heat map of each set's worst peak growth σω (worst.csv: the most dangerous band of the \
                  set, any hot-spot number and series) over {x_name} and {y_name}{log}; each cell names its \
                  band where it fits. {scale} {contour}",
    },
    Entry {
        name: "boundary",
        per_branch: false,
        draws: |r, s| {
            Some(Kind::Boundary(Box::new(boundary::BoundaryModel::new(r.boundary.as_ref()?, s.ctx))))
        },
        title: "Stability boundary of n = {n}, {branch} root: {param} vs speed",
        caption: "Where the {branch} root of n = {n} hot spots is unstable (shaded) in the plane of the \
                  {speed_axis} and {key} from {from} to {to}. The black {curves} of σ = 0, traced by \
                  pseudo-arclength continuation, are the critical speeds at every value. {folds}{base}\
                  {unknown}",
    },
];

/// `template` with every `{name}` of `vars` replaced by its value.
fn fill(template: &str, vars: &[(&str, String)]) -> String {
    let text = vars
        .iter()
        .fold(template.to_owned(), |text, (name, value)| text.replace(&format!("{{{name}}}"), value));
    // A sentence left empty leaves a double space or a space before a stop.
    let mut text = text.replace("  ", " ");
    while text.contains("  ") {
        text = text.replace("  ", " ");
    }
    text.replace(" .", ".").trim().to_owned()
}

/// The variables every sweep chart's templates share.
pub(crate) fn sweep_vars(shown: Shown) -> Vec<(&'static str, String)> {
    let ((lo, hi), b) = (shown.data.hot_spot_range(), shown.branches);
    vec![
        ("branches", b.suffix().into()),
        ("roots", b.describe().into()),
        ("lo", lo.to_string()),
        ("hi", hi.to_string()),
        ("speed_axis", shown.ctx.speed_axis().to_owned()),
    ]
}

/// Every chart the results allow, in report order (see [`FIGURES`]), with
/// the options' speed unit and threshold; an input error when the options
/// do not fit the results (km/h without a vehicle).
pub fn figures<'a>(results: &'a Results, options: &PlotOptions) -> Result<Vec<Figure<'a>>, ChartError> {
    let setup = Setup { branches: options.branches, ctx: Ctx::of(results, options)? };
    Ok(FIGURES
        .iter()
        .filter_map(|entry| {
            let kind = (entry.draws)(results, setup)?;
            let vars = kind.vars();
            let (title, caption) = (fill(entry.title, &vars), fill(entry.caption, &vars));
            let suffix = if entry.per_branch { options.branches.file_suffix() } else { "" };
            let name = format!("{}{suffix}", entry.name);
            Some(Figure { name, title, caption, size: options.size, kind })
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn empty_sentences_leave_no_gaps() {
        let vars = [("a", String::new()), ("b", "Two.".to_owned())];
        assert_eq!(fill("One{a}. {a} {b}", &vars), "One. Two.");
    }
}
