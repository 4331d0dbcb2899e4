//! Unstable speed bands, their edges (critical speeds) and growth peaks of
//! each hot-spot number, refined between grid speeds, computed from a stream
//! of grid cells in speed order.
//!
//! Three series per hot-spot number: the anti-phase and in-phase thermal
//! roots (the rightmost root carrying each label), and the strip's
//! **rightmost** root whatever its label, which alone decides stability: a
//! strip is unstable exactly where its rightmost root has σ > 0.
//!
//! The analysis runs in two passes that never hold the grid: a streaming
//! pass ([`BandAnalysis::push`], one grid speed at a time) keeps a few
//! points per series and records the refinement jobs (sign changes of σ,
//! local maxima of the growth, doubtful continuity steps), then
//! [`BandAnalysis::finish`] refines them in parallel and assembles the
//! bands. Between grid speeds a series is probed by a full certified strip
//! solve at the intermediate speed (seeded by interpolating the neighbouring
//! grid roots): exactly what `judder roots` reports at that speed. In the
//! thermal-rates mode α and β are interpolated linearly between grid speeds.

use std::f64::consts::TAU;

use judder_det::{
    Branch, LabelledStrip, NotDifferentiable, Parameter, SpeedLine, level_speed_derivatives, peak_derivatives,
};
use judder_model::ThermalRates;
use judder_results::{
    Band, BandStats, Cell, EdgeDoc, EdgeSensitivity, Interval, ParameterDoc, Peak, PeakDoc, PeakSensitivity,
    SENSITIVITIES_SCHEMA_VERSION, SensitivitiesFile, SensitivityStatus,
};
use num_complex::Complex64;
use rayon::prelude::*;

use crate::SweepDefinition;
use crate::compute::solve_cell;
use crate::onedim::{brent_zero, golden_max};

/// Band edges are refined until the bracket is below this, Hz; σ at an edge
/// is then zero to ~1e-12.
pub const EDGE_TOLERANCE_HZ: f64 = 1e-9;
/// Peaks are refined as zeros of the growth's slope d(σω)/df until the
/// bracket is below this, Hz. The slope is well conditioned where the
/// growth is flat: a search comparing growths would place the maximum only
/// to √(ε_g/|g″|), ~1e-5 Hz for the paper's peaks.
pub const PEAK_TOLERANCE_HZ: f64 = 1e-9;
/// Where the slope gives no bracket (a kink: the rightmost root changes
/// hands, or none in the σ region) peaks are refined by golden-section
/// search on the growth to an interval of this width, Hz.
pub const PEAK_SEARCH_TOLERANCE_HZ: f64 = 1e-6;

/// One series of a hot-spot number in bands.json.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SeriesKind {
    /// The rightmost root carrying a thermal label.
    Labelled(Branch),
    /// The strip's rightmost root, whatever its label: the verdict.
    Rightmost,
}

/// The series of every hot-spot number, in output order.
pub const SERIES: [SeriesKind; 3] =
    [SeriesKind::Labelled(Branch::AntiPhase), SeriesKind::Labelled(Branch::InPhase), SeriesKind::Rightmost];

impl SeriesKind {
    /// The name in bands.json: `anti-phase`, `in-phase`, `rightmost`.
    pub fn name(self) -> &'static str {
        match self {
            SeriesKind::Labelled(b) => b.name(),
            SeriesKind::Rightmost => judder_results::RIGHTMOST,
        }
    }

    /// The series' root in a grid cell: None when the cell is not certified
    /// (its roots may be incomplete) or holds no such root.
    fn pick(self, cell: &Cell) -> Option<Complex64> {
        if !cell.certified {
            return None;
        }
        let root = match self {
            SeriesKind::Labelled(branch) => cell.roots.iter().find(|r| r.branch == branch),
            SeriesKind::Rightmost => cell.roots.first(),
        };
        root.map(|r| Complex64::new(r.sigma, r.im))
    }

    /// The series named `name` in bands.json, if any.
    pub fn from_name(name: &str) -> Option<Self> {
        SERIES.into_iter().find(|s| s.name() == name)
    }

    /// The series' root in a certified strip solution.
    pub fn pick_solution(self, strip: &LabelledStrip) -> Option<Complex64> {
        match self {
            SeriesKind::Labelled(branch) => strip.branch(branch).map(|r| r.s),
            SeriesKind::Rightmost => strip.rightmost().map(|r| r.s),
        }
    }
}

/// A grid point of a series: speed index, speed (Hz), root, thermal rates.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Point {
    k: usize,
    f: f64,
    s: Complex64,
    rates: ThermalRates,
}

/// Growth rate σω of root s at speed f, 1/s.
fn growth(f: f64, s: Complex64) -> f64 {
    s.re * TAU * f
}

/// What an edge is an edge of.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum EdgeKind {
    /// σ = 0: a critical speed.
    Sigma,
    /// σω = the growth threshold.
    Growth,
}

/// Work recorded by the streaming pass, done by [`BandAnalysis::finish`].
#[derive(Debug, Clone, Copy)]
enum Job {
    /// σ (kind Sigma) or the growth minus the threshold (kind Growth)
    /// changes sign between two consecutive present points.
    Edge { series: usize, a: Point, b: Point, kind: EdgeKind },
    /// The growth has a local maximum at the middle point.
    Peak { series: usize, a: Point, b: Point, c: Point },
    /// A labelled root's step from `a` to `b` is not plainly its
    /// continuation; re-track on a finer grid.
    Continuity { series: usize, a: Point, b: Point },
}

/// The streaming state of one series.
#[derive(Debug, Clone)]
struct Track {
    kind: SeriesKind,
    strip: usize,
    /// First and last present points, and the last two.
    first: Option<Point>,
    last: Option<Point>,
    before_last: Option<Point>,
    /// The labelled root at the previous two grid speeds (present or not),
    /// for the continuity check.
    previous: [Option<Point>; 2],
    /// Grid points with σ > 0.
    unstable_points: u64,
}

/// Results of a refinement job.
enum Refined {
    Edge {
        series: usize,
        at: Option<f64>,
        rising: bool,
        after: usize,
        bracket: (f64, f64),
        kind: EdgeKind,
        derivatives: Option<Derivatives>,
    },
    Peak {
        series: usize,
        peak: Option<Peak>,
        at: usize,
        derivatives: Option<Derivatives>,
    },
    Continuity {
        continuous: bool,
    },
}

/// The parameters of sensitivities.json: every parameter of A(s) but the
/// speed.
fn sensitivity_parameters() -> Vec<Parameter> {
    Parameter::all().into_iter().filter(|&p| p != Parameter::SpeedHz).collect()
}

/// The derivatives of a refined edge (d speed/dθ) or peak (d growth/dθ
/// and d speed/dθ) for [`sensitivity_parameters`], or why not.
#[derive(Debug, Clone, PartialEq)]
struct Derivatives {
    status: SensitivityStatus,
    condition: f64,
    d_growth_per_s: Vec<f64>,
    d_speed_hz: Vec<f64>,
}

impl Derivatives {
    fn failed(why: NotDifferentiable) -> Self {
        let (status, condition) = match why {
            NotDifferentiable::IllConditioned { condition } => (SensitivityStatus::IllConditioned, condition),
            NotDifferentiable::Tangent | NotDifferentiable::NotAMaximum => {
                (SensitivityStatus::Degenerate, f64::NAN)
            }
            NotDifferentiable::Lost | NotDifferentiable::Point(_) => {
                (SensitivityStatus::NotRefined, f64::NAN)
            }
        };
        Self { status, condition, d_growth_per_s: Vec::new(), d_speed_hz: Vec::new() }
    }

    fn not_refined() -> Self {
        Self::failed(NotDifferentiable::Lost)
    }
}

/// The line of operating points through speed f between grid points a and
/// b: α, β as the refinement interpolates them.
fn line_between(def: &SweepDefinition, a: &Point, b: &Point, f: f64) -> SpeedLine {
    let width = b.f - a.f;
    SpeedLine {
        params: def.params().mechanical,
        speed_hz: f,
        rates: rates_between(a, b, f),
        rates_per_hz: [(b.rates.alpha - a.rates.alpha) / width, (b.rates.beta - a.rates.beta) / width],
    }
}

/// The band analysis of one map, fed one grid speed at a time.
pub struct BandAnalysis<'a> {
    def: &'a SweepDefinition,
    tracks: Vec<Track>,
    jobs: Vec<Job>,
    speeds: usize,
    /// Growth rate above which a band counts as dangerous, 1/s (≥ 0).
    threshold: f64,
    /// Whether to differentiate every refined edge and peak.
    sensitivity: bool,
}

/// What [`BandAnalysis::finish`] found.
pub struct BandsOutput {
    /// One band per (hot-spot number, series), in bands.json order.
    pub bands: Vec<Band>,
    /// Counts of the analysis.
    pub stats: BandStats,
    /// sensitivities.json, when the sweep asks for it.
    pub sensitivities: Option<SensitivitiesFile>,
}

impl<'a> BandAnalysis<'a> {
    /// An analysis of every hot-spot number of `def` and every [`SERIES`].
    pub fn new(def: &'a SweepDefinition) -> Self {
        let tracks = (0..def.hot_spots().len())
            .flat_map(|strip| {
                SERIES.map(|kind| Track {
                    kind,
                    strip,
                    first: None,
                    last: None,
                    before_last: None,
                    previous: [None; 2],
                    unstable_points: 0,
                })
            })
            .collect();
        Self {
            def,
            tracks,
            jobs: Vec::new(),
            speeds: 0,
            threshold: def.threshold_growth_per_s(),
            sensitivity: def.sensitivity(),
        }
    }

    /// Feeds grid speed `k` (in order, from 0): `cells[strip]` is the cell of
    /// each hot-spot number there, `rates` the thermal rates at that speed.
    pub fn push(&mut self, k: usize, cells: &[&Cell], rates: ThermalRates) {
        debug_assert_eq!(k, self.speeds, "grid speeds are pushed in order");
        self.speeds = k + 1;
        let f = self.def.speeds().at(k);
        for (index, track) in self.tracks.iter_mut().enumerate() {
            let cell = cells[track.strip];
            let point = track.kind.pick(cell).map(|s| Point { k, f, s, rates });
            if let SeriesKind::Labelled(branch) = track.kind {
                let other = match branch {
                    Branch::AntiPhase => Branch::InPhase,
                    _ => Branch::AntiPhase,
                };
                let other_root = SeriesKind::Labelled(other).pick(cell);
                if let (Some(b), Some(a)) = (point, track.previous[1])
                    && !plainly_continuous(track.previous[0], a, b, other_root)
                {
                    self.jobs.push(Job::Continuity { series: index, a, b });
                }
                track.previous = [track.previous[1], point];
            }
            let Some(point) = point else { continue };
            track.unstable_points += u64::from(point.s.re > 0.0);
            if let Some(last) = track.last {
                if (last.s.re > 0.0) != (point.s.re > 0.0) {
                    self.jobs.push(Job::Edge { series: index, a: last, b: point, kind: EdgeKind::Sigma });
                }
                let above = |p: &Point| growth(p.f, p.s) > self.threshold;
                if self.threshold > 0.0 && above(&last) != above(&point) {
                    self.jobs.push(Job::Edge { series: index, a: last, b: point, kind: EdgeKind::Growth });
                }
                if let Some(before) = track.before_last {
                    let (ga, gb, gc) =
                        (growth(before.f, before.s), growth(last.f, last.s), growth(f, point.s));
                    if gb > ga && gb >= gc {
                        self.jobs.push(Job::Peak { series: index, a: before, b: last, c: point });
                    }
                }
            }
            track.first.get_or_insert(point);
            track.before_last = track.last;
            track.last = Some(point);
        }
    }

    /// Refines every recorded job in parallel (on the current rayon pool)
    /// and returns the bands, ordered by hot-spot number then [`SERIES`],
    /// with the counts of the analysis (and the derivatives of every edge
    /// and peak when the sweep asks for them).
    pub fn finish(self) -> BandsOutput {
        let def = self.def;
        let threshold = self.threshold;
        let sensitivity = self.sensitivity;
        let refined: Vec<Refined> = self
            .jobs
            .par_iter()
            .with_max_len(1)
            .map(|job| refine(def, &self.tracks, job, threshold, sensitivity))
            .collect();
        let mut stats = BandStats::default();
        let mut edges: Vec<Vec<Edge>> = vec![Vec::new(); self.tracks.len()];
        let mut peaks: Vec<Vec<PeakFound>> = vec![Vec::new(); self.tracks.len()];
        for r in refined {
            match r {
                Refined::Edge { series, at, rising, after, bracket, kind, derivatives } => {
                    edges[series].push(Edge { after, at, rising, bracket, kind, derivatives });
                }
                Refined::Peak { series, peak, at, derivatives } => {
                    peaks[series].push(PeakFound { at, peak, derivatives })
                }
                Refined::Continuity { continuous } => stats.branch_discontinuities += u64::from(!continuous),
            }
        }
        let mut bands = Vec::with_capacity(self.tracks.len());
        let mut file = sensitivity.then(|| SensitivitiesFile {
            schema_version: SENSITIVITIES_SCHEMA_VERSION,
            parameters: parameter_docs(def),
            edges: Vec::new(),
            peaks: Vec::new(),
        });
        for ((track, mut edges), mut peaks) in self.tracks.iter().zip(edges).zip(peaks) {
            edges.sort_by_key(|e| e.after);
            peaks.sort_by_key(|p| p.at);
            let band = assemble(def, self.speeds, threshold, track, &edges, &peaks, &mut stats);
            if let Some(file) = file.as_mut() {
                record_sensitivities(file, &band, threshold, &edges, &peaks);
            }
            bands.push(band);
        }
        BandsOutput { bands, stats, sensitivities: file }
    }
}

/// Whether the labelled root's step a → b continues the path through
/// `before`, a: within a quarter of the thermal pair's separation of the
/// linear prediction.
fn plainly_continuous(before: Option<Point>, a: Point, b: Point, other: Option<Complex64>) -> bool {
    let predicted = match before {
        Some(p) => a.s + (a.s - p.s) * ((b.f - a.f) / (a.f - p.f)),
        None => a.s,
    };
    // Squared distances (roots are O(100), far from overflow): no hypot
    // for each series at each grid speed.
    let separation_squared = other.map_or(f64::INFINITY, |o| (o - b.s).norm_sqr());
    (b.s - predicted).norm_sqr() <= 0.0625 * separation_squared
}

/// α, β linearly between two grid points.
fn rates_between(a: &Point, b: &Point, f: f64) -> ThermalRates {
    let t = ((f - a.f) / (b.f - a.f)).clamp(0.0, 1.0);
    ThermalRates {
        alpha: a.rates.alpha + t * (b.rates.alpha - a.rates.alpha),
        beta: a.rates.beta + t * (b.rates.beta - a.rates.beta),
    }
}

/// The series' root at speed f in [a.f, b.f], by a certified strip solve
/// seeded from the grid roots; None when the solve is not certified or the
/// strip holds no such root. The rightmost series reads a strip without
/// any root in its σ region as σ = σ_min (stable).
fn probe(def: &SweepDefinition, n: u32, kind: SeriesKind, f: f64, a: &Point, b: &Point) -> Option<Complex64> {
    let t = (f - a.f) / (b.f - a.f);
    let hint = a.s + (b.s - a.s) * t;
    let strip = solve_cell(def, f, rates_between(a, b, f), n, &[hint]);
    if !strip.certified() {
        return None;
    }
    kind.pick_solution(&strip).or(match kind {
        SeriesKind::Rightmost => Some(Complex64::new(def.sigma_range().0, hint.im)),
        SeriesKind::Labelled(_) => None,
    })
}

fn refine(def: &SweepDefinition, tracks: &[Track], job: &Job, threshold: f64, sensitivity: bool) -> Refined {
    match *job {
        Job::Edge { series, a, b, kind } => {
            let track = &tracks[series];
            let n = def.hot_spots()[track.strip];
            // σ, or σω − threshold: both rise where the band begins.
            let value = |f: f64, s: Complex64| match kind {
                EdgeKind::Sigma => s.re,
                EdgeKind::Growth => growth(f, s) - threshold,
            };
            let at = brent_zero(
                |f| probe(def, n, track.kind, f, &a, &b).map(|s| value(f, s)),
                a.f,
                b.f,
                value(a.f, a.s),
                value(b.f, b.s),
                EDGE_TOLERANCE_HZ,
            )
            .ok();
            let rising = value(b.f, b.s) > 0.0;
            let derivatives = sensitivity.then(|| {
                let Some(f) = at else { return Derivatives::not_refined() };
                let Some(s) = probe(def, n, track.kind, f, &a, &b).filter(|s| s.re > def.sigma_range().0)
                else {
                    return Derivatives::not_refined();
                };
                match level_speed_derivatives(&line_between(def, &a, &b, f), s, &sensitivity_parameters()) {
                    Ok(d) => Derivatives {
                        status: SensitivityStatus::Ok,
                        condition: d.condition,
                        d_growth_per_s: Vec::new(),
                        d_speed_hz: d.d_speed_hz,
                    },
                    Err(why) => Derivatives::failed(why),
                }
            });
            Refined::Edge { series, at, rising, after: a.k, bracket: (a.f, b.f), kind, derivatives }
        }
        Job::Peak { series, a, b, c } => {
            let track = &tracks[series];
            let n = def.hot_spots()[track.strip];
            // In the thermal-rates mode the rates, and so the slope, change
            // their line at b.
            let sides = |f: f64| if f <= b.f { (&a, &b) } else { (&b, &c) };
            let probe_at = |f: f64| {
                let (left, right) = sides(f);
                probe(def, n, track.kind, f, left, right)
            };
            // None for the rightmost series' stand-in below the σ region
            // (not a root) and at a nearly double root.
            let slope = |f: f64, s: Complex64| {
                let (left, right) = sides(f);
                (s.re > def.sigma_range().0)
                    .then(|| line_between(def, left, right, f).growth_slope(s).ok())
                    .flatten()
                    .filter(|d| d.is_finite())
            };
            let by_slope = || {
                let (at_a, at_c) = (slope(a.f, a.s)?, slope(c.f, c.s)?);
                if !(at_a > 0.0 && at_c < 0.0) {
                    return None;
                }
                brent_zero(|f| slope(f, probe_at(f)?), a.f, c.f, at_a, at_c, PEAK_TOLERANCE_HZ).ok()
            };
            let gb = growth(b.f, b.s);
            // A zero of the slope between slopes of opposite signs is a
            // maximum, whose growth may fall below the grid point's by
            // round-off only (σ to ~1e-13·|s|, times ω); a maximum by
            // comparisons must not fall below it at all.
            let (at, allowance) = match by_slope() {
                Some(f) => (Ok(f), 1e-13 * b.s.norm() * TAU * b.f),
                None => (
                    golden_max(|f| probe_at(f).map(|s| growth(f, s)), a.f, c.f, PEAK_SEARCH_TOLERANCE_HZ)
                        .map(|(f, _)| f),
                    0.0,
                ),
            };
            let mut root = None;
            let peak = match at.ok().map(|f| (f, probe_at(f))) {
                Some((f, Some(s))) if growth(f, s) >= gb - allowance => {
                    root = Some(s);
                    Some(Peak { speed_hz: f, growth_per_s: growth(f, s), frequency_hz: s.im * f })
                }
                // Not unimodal on the bracket: keep the grid point.
                Some((_, Some(_))) => {
                    Some(Peak { speed_hz: b.f, growth_per_s: gb, frequency_hz: b.s.im * b.f })
                }
                _ => None,
            };
            let derivatives = sensitivity.then(|| {
                let (Some(p), Some(s)) = (peak, root.filter(|s| s.re > def.sigma_range().0)) else {
                    return Derivatives::not_refined();
                };
                let (left, right) = if p.speed_hz <= b.f { (&a, &b) } else { (&b, &c) };
                match peak_derivatives(
                    &line_between(def, left, right, p.speed_hz),
                    s,
                    &sensitivity_parameters(),
                ) {
                    Ok(d) => Derivatives {
                        status: SensitivityStatus::Ok,
                        condition: d.condition,
                        d_growth_per_s: d.d_growth_per_s,
                        d_speed_hz: d.d_speed_hz,
                    },
                    Err(why) => Derivatives::failed(why),
                }
            });
            Refined::Peak { series, peak, at: b.k, derivatives }
        }
        Job::Continuity { series, a, b } => {
            let track = &tracks[series];
            let n = def.hot_spots()[track.strip];
            let SeriesKind::Labelled(branch) = track.kind else {
                return Refined::Continuity { continuous: true };
            };
            Refined::Continuity { continuous: retracks(def, n, branch, &a, &b) }
        }
    }
}

/// Whether a labelled root re-tracked on a grid 8× finer between a and b
/// stays within a quarter of the thermal pair's separation of its linear
/// prediction at every sub-step.
fn retracks(def: &SweepDefinition, n: u32, branch: Branch, a: &Point, b: &Point) -> bool {
    let other = match branch {
        Branch::AntiPhase => Branch::InPhase,
        _ => Branch::AntiPhase,
    };
    let sub_steps = 8;
    let mut history = vec![(a.f, a.s)];
    for j in 1..=sub_steps {
        let f = a.f + (b.f - a.f) * j as f64 / sub_steps as f64;
        let last = history[history.len() - 1].1;
        let solution = solve_cell(def, f, rates_between(a, b, f), n, &[last]);
        let (Some(s), Some(o)) = (solution.branch(branch), solution.branch(other)) else {
            return false;
        };
        let predicted = match history.as_slice() {
            [.., (fa, sa), (fb, sb)] => *sb + (*sb - *sa) * ((f - fb) / (fb - fa)),
            [(_, sb)] => *sb,
            [] => unreachable!("history starts with the grid root"),
        };
        if (s.s - predicted).norm() > 0.25 * (o.s - s.s).norm() {
            return false;
        }
        history.push((f, s.s));
    }
    true
}

/// A refined (or not) sign change of σ (or of σω − threshold) along a
/// series.
#[derive(Debug, Clone)]
struct Edge {
    /// Of σ or of the growth over the threshold.
    kind: EdgeKind,
    /// Speed index of the grid point before it.
    after: usize,
    /// The critical speed, Hz; None when the refinement failed.
    at: Option<f64>,
    /// Whether σ turns positive.
    rising: bool,
    /// The grid speeds around it, Hz.
    bracket: (f64, f64),
    /// How it moves with the parameters, when asked for.
    derivatives: Option<Derivatives>,
}

/// A refined (or not) interior growth maximum of a series.
#[derive(Debug, Clone)]
struct PeakFound {
    /// Speed index of its grid point.
    at: usize,
    /// The peak; None when the refinement failed.
    peak: Option<Peak>,
    /// How it moves with the parameters, when asked for.
    derivatives: Option<Derivatives>,
}

/// The band of one series from its refined edges and peaks (both in speed
/// order). An edge whose
/// refinement failed (a probe not certified, or the series' label moving to
/// another root between grid speeds) is counted as unrefined and placed at
/// the unstable end of its bracket, so that every unstable grid point stays
/// inside an unstable interval.
fn assemble(
    def: &SweepDefinition,
    speeds: usize,
    threshold: f64,
    track: &Track,
    edges: &[Edge],
    peaks: &[PeakFound],
    stats: &mut BandStats,
) -> Band {
    let sigma: Vec<&Edge> = edges.iter().filter(|e| e.kind == EdgeKind::Sigma).collect();
    let unstable = intervals(def, speeds, track, &sigma, |p| p.s.re > 0.0, stats);
    let above_threshold = if threshold > 0.0 {
        let growth_edges: Vec<&Edge> = edges.iter().filter(|e| e.kind == EdgeKind::Growth).collect();
        intervals(def, speeds, track, &growth_edges, |p| growth(p.f, p.s) > threshold, stats)
    } else {
        unstable.clone()
    };
    let mut interior = Vec::with_capacity(peaks.len());
    for found in peaks {
        match found.peak {
            Some(p) => interior.push(p),
            None => stats.unrefined += 1,
        }
    }
    let endpoints = [track.first, track.last].into_iter().flatten().map(|p| Peak {
        speed_hz: p.f,
        growth_per_s: growth(p.f, p.s),
        frequency_hz: p.s.im * p.f,
    });
    let peak =
        interior.iter().copied().chain(endpoints).max_by(|a, b| a.growth_per_s.total_cmp(&b.growth_per_s));
    Band {
        hot_spots: def.hot_spots()[track.strip],
        branch: track.kind.name().to_owned(),
        unstable,
        above_threshold,
        peak,
        peaks: interior,
        unstable_fraction: track.unstable_points as f64 / speeds.max(1) as f64,
    }
}

/// The values of the sweep's parameters in sensitivities.json.
fn parameter_docs(def: &SweepDefinition) -> Vec<ParameterDoc> {
    let mechanical = &def.params().mechanical;
    let rates = match def.rates() {
        crate::RatesSpec::Fixed { alpha, beta } => Some(ThermalRates { alpha, beta }),
        crate::RatesSpec::Thermal { .. } => None,
    };
    sensitivity_parameters()
        .into_iter()
        .map(|p| {
            let Parameter::Key(key) = p else { unreachable!("the speed is not a sensitivity parameter") };
            ParameterDoc {
                param: p.name().to_owned(),
                unit: p.unit().to_owned(),
                // In the thermal-rates mode α, β vary with the speed: the
                // derivatives are per unit added to them at every speed.
                value: key
                    .of_mechanical(mechanical)
                    .or_else(|| rates.and_then(|r| key.of_rates(&r)))
                    .unwrap_or(f64::NAN),
            }
        })
        .collect()
}

/// Appends the sensitivities of one band's edges and interior peaks to
/// `file`: for every refined edge of its `unstable` intervals (and of its
/// `above_threshold` intervals when the threshold is positive) and every
/// refined interior peak, in speed order.
fn record_sensitivities(
    file: &mut SensitivitiesFile,
    band: &Band,
    threshold: f64,
    edges: &[Edge],
    peaks: &[PeakFound],
) {
    let values: Vec<f64> = file.parameters.iter().map(|p| p.value).collect();
    let names: Vec<String> = file.parameters.iter().map(|p| p.param.clone()).collect();
    let percent = |j: usize| 0.01 * values[j];
    for edge in edges {
        if edge.kind == EdgeKind::Growth && threshold <= 0.0 {
            continue;
        }
        let Some(d) = &edge.derivatives else { continue };
        let speed_hz = edge.at.unwrap_or(if edge.rising { edge.bracket.1 } else { edge.bracket.0 });
        file.edges.push(EdgeDoc {
            hot_spots: band.hot_spots,
            branch: band.branch.clone(),
            interval: match edge.kind {
                EdgeKind::Sigma => "unstable",
                EdgeKind::Growth => "above_threshold",
            }
            .to_owned(),
            side: if edge.rising { "onset" } else { "end" }.to_owned(),
            speed_hz,
            status: d.status,
            condition: d.condition,
            sensitivity: d
                .d_speed_hz
                .iter()
                .enumerate()
                .map(|(j, &d_speed_hz)| EdgeSensitivity {
                    param: names[j].clone(),
                    d_speed_hz,
                    speed_change_per_percent: d_speed_hz * percent(j),
                })
                .collect(),
        });
    }
    for found in peaks {
        let (Some(peak), Some(d)) = (found.peak, &found.derivatives) else { continue };
        file.peaks.push(PeakDoc {
            hot_spots: band.hot_spots,
            branch: band.branch.clone(),
            speed_hz: peak.speed_hz,
            growth_per_s: peak.growth_per_s,
            is_global: band.peak == Some(peak),
            status: d.status,
            condition: d.condition,
            sensitivity: d
                .d_growth_per_s
                .iter()
                .zip(&d.d_speed_hz)
                .enumerate()
                .map(|(j, (&d_growth_per_s, &d_speed_hz))| PeakSensitivity {
                    param: names[j].clone(),
                    d_growth_per_s,
                    d_speed_hz,
                    growth_change_per_percent: d_growth_per_s * percent(j),
                    speed_change_per_percent: d_speed_hz * percent(j),
                })
                .collect(),
        });
    }
}

/// The intervals where `inside` holds along a series, from its first point
/// and its refined edges (in order).
fn intervals(
    def: &SweepDefinition,
    speeds: usize,
    track: &Track,
    edges: &[&Edge],
    inside: impl Fn(&Point) -> bool,
    stats: &mut BandStats,
) -> Vec<Interval> {
    let grid = def.speeds();
    let mut out = Vec::new();
    let Some(first) = track.first else { return out };
    let mut open = inside(&first).then_some(if first.k == 0 { None } else { Some(first.f) });
    for e in edges {
        let edge = match e.at {
            Some(at) => {
                stats.edges += 1;
                at
            }
            None => {
                stats.unrefined += 1;
                if e.rising { e.bracket.1 } else { e.bracket.0 }
            }
        };
        if e.rising {
            open = Some(Some(edge));
        } else if let Some(from) = open.take() {
            out.push(Interval { from_hz: from, to_hz: Some(edge) });
        }
    }
    if let Some(from) = open {
        let last = track.last.map_or(0, |p| p.k);
        let to_hz = if last + 1 == speeds { None } else { Some(grid.at(last)) };
        out.push(Interval { from_hz: from, to_hz });
    }
    out
}
