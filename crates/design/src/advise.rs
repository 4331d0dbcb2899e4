//! `judder advise`: the single-parameter changes that help a finished
//! sweep's most dangerous bands most, predicted from the analytic
//! sensitivities and verified by re-solving.

use judder_model::{Group, ParamKey};
use judder_results::{BandsFile, Interval, headline};
use judder_sweep::SweepDefinition;
use rayon::prelude::*;
use serde::Serialize;

use crate::DesignError;
use crate::probe::{BandProbe, Change, value_of};

/// Version of the `judder advise --json` layout.
pub const ADVICE_SCHEMA_VERSION: u32 = 1;

/// A linear prediction is "off" when it misses the actual figure by more
/// than this fraction of it.
pub const PREDICTION_TOLERANCE: f64 = 0.2;

/// Largest factor a proposal may change a parameter by (either way).
pub const MAX_CHANGE_FACTOR: f64 = 10.0;

/// Significant digits of a proposed value (rounded away from the present
/// value, so that the proposal overshoots the boundary slightly).
pub const PROPOSAL_DIGITS: i32 = 3;

/// What to advise on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdviseOptions {
    /// The most dangerous bands to advise on.
    pub top_bands: usize,
    /// Parameters (the most effective) for which the change reaching each
    /// goal is searched and verified.
    pub proposals: usize,
    /// Also search the change that moves the band's onset above this
    /// speed, Hz.
    pub target_onset_hz: Option<f64>,
}

impl Default for AdviseOptions {
    fn default() -> Self {
        Self { top_bands: 3, proposals: 3, target_onset_hz: None }
    }
}

/// The advice for a sweep.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Advice {
    /// [`ADVICE_SCHEMA_VERSION`].
    pub schema_version: u32,
    /// Growth above which a band is dangerous, 1/s (bands.json).
    pub threshold_growth_per_s: f64,
    /// The most dangerous bands, most dangerous first.
    pub bands: Vec<BandAdvice>,
}

/// The advice for one band.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BandAdvice {
    /// Hot-spot number.
    pub hot_spots: u32,
    /// Series of bands.json.
    pub branch: String,
    /// The band's peak speed, Hz.
    pub peak_speed_hz: f64,
    /// The band's peak growth σω, 1/s.
    pub peak_growth_per_s: f64,
    /// Where the unstable interval holding the peak begins, Hz (None: at
    /// or below the grid's first speed).
    pub onset_hz: Option<f64>,
    /// Why no effects could be computed (the root at the peak is not
    /// found or nearly double), if so.
    pub note: Option<String>,
    /// Every parameter's effect, largest |predicted growth change| first.
    pub effects: Vec<Effect>,
    /// The changes that reach each goal, for the most effective
    /// parameters.
    pub proposals: Vec<Proposal>,
}

/// What ±1 % of one parameter does to a band.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Effect {
    /// Registry key.
    pub param: String,
    /// SI unit.
    pub unit: String,
    /// Present value.
    pub value: f64,
    /// +1 % of the value.
    pub plus_one_percent: StepCheck,
    /// −1 % of the value.
    pub minus_one_percent: StepCheck,
}

/// Predicted and re-solved changes for one step of a parameter.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StepCheck {
    /// Linear prediction of the peak growth change, 1/s.
    pub predicted_growth_change_per_s: f64,
    /// The change found by re-solving, 1/s (None: the peak was lost).
    pub actual_growth_change_per_s: Option<f64>,
    /// Whether the prediction misses by more than [`PREDICTION_TOLERANCE`].
    pub growth_prediction_off: bool,
    /// Linear prediction of the onset change, Hz (None without an onset).
    pub predicted_onset_change_hz: Option<f64>,
    /// The onset change found by re-solving, Hz.
    pub actual_onset_change_hz: Option<f64>,
    /// Whether the onset prediction misses by more than
    /// [`PREDICTION_TOLERANCE`].
    pub onset_prediction_off: bool,
}

/// What a proposal aims at.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case", tag = "goal")]
pub enum Goal {
    /// The band's peak growth below zero.
    StablePeak,
    /// The band's onset above a speed.
    OnsetAbove {
        /// The speed, Hz.
        target_hz: f64,
    },
}

/// A single-parameter change that reaches a goal.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Proposal {
    /// Registry key.
    pub param: String,
    /// SI unit.
    pub unit: String,
    /// What it aims at.
    #[serde(flatten)]
    pub goal: Goal,
    /// Present value.
    pub from: f64,
    /// The value the linear prediction gives (None: no first-order effect
    /// in the helpful direction).
    pub linear_value: Option<f64>,
    /// The value where the goal is just reached, by re-solving (None: not
    /// within a factor [`MAX_CHANGE_FACTOR`] or the parameter's rules).
    pub boundary_value: Option<f64>,
    /// Whether the linear prediction misses the change needed by more than
    /// [`PREDICTION_TOLERANCE`].
    pub linear_off: bool,
    /// The proposed value: the boundary value rounded away from `from` to
    /// [`PROPOSAL_DIGITS`] significant digits, verified.
    pub value: Option<f64>,
    /// The change in percent of `from`.
    pub change_percent: Option<f64>,
    /// The band re-solved at the proposed value.
    pub verified: Option<Verification>,
}

/// The band re-solved at a proposed value.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Verification {
    /// The band's peak near the old one (followed), Hz.
    pub peak_speed_hz: f64,
    /// Its growth, 1/s.
    pub peak_growth_per_s: f64,
    /// The followed band's onset, Hz (None: none near).
    pub onset_hz: Option<f64>,
    /// Whether the goal is reached.
    pub reached: bool,
    /// The band's unstable intervals over the whole grid (other bands of
    /// the same series may stay unstable), Hz.
    pub unstable: Vec<Interval>,
}

/// The parameters a design change can touch in this sweep: the mechanical
/// parameters, and α, β when they are fixed.
pub fn design_parameters(def: &SweepDefinition) -> Vec<ParamKey> {
    ParamKey::ALL
        .iter()
        .copied()
        .filter(|&k| k.group() != Group::Thermal && value_of(def, k).is_some())
        .collect()
}

/// Whether `predicted` misses `actual` by more than the tolerance (with an
/// absolute floor for changes that are ~0).
fn off(predicted: f64, actual: Option<f64>, floor: f64) -> bool {
    actual.is_some_and(|a| (predicted - a).abs() > PREDICTION_TOLERANCE * a.abs() + floor)
}

/// `x` rounded to [`PROPOSAL_DIGITS`] significant digits, up (`up`) or
/// down in magnitude-independent terms (towards +∞ or −∞).
pub fn round_away(x: f64, up: bool) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    let unit = 10f64.powi(x.abs().log10().floor() as i32 - (PROPOSAL_DIGITS - 1));
    let scaled = x / unit;
    // A value already on the digits (up to round-off) stays.
    let rounded = if (scaled - scaled.round()).abs() < 1e-9 {
        scaled.round()
    } else if up {
        scaled.ceil()
    } else {
        scaled.floor()
    };
    // Through text, so that the value reads back exactly as printed.
    format!("{:.*e}", (PROPOSAL_DIGITS - 1) as usize, rounded * unit).parse().unwrap_or(x)
}

/// Advice for the most dangerous bands of a finished sweep.
pub fn advise(
    def: &SweepDefinition,
    bands: &BandsFile,
    options: &AdviseOptions,
) -> Result<Advice, DesignError> {
    let grid = [def.speeds().at(0), def.speeds().at(def.speeds().len() - 1)];
    let threshold = bands.threshold_growth_per_s;
    let rows: Vec<_> = headline(bands, grid, threshold)
        .into_iter()
        .filter(|r| r.dangerous)
        .take(options.top_bands)
        .collect();
    let mut out = Vec::with_capacity(rows.len());
    for row in rows {
        let onset = row
            .unstable
            .iter()
            .find(|i| {
                i.from_hz.is_none_or(|f| f <= row.peak.speed_hz)
                    && i.to_hz.is_none_or(|t| row.peak.speed_hz <= t)
            })
            .and_then(|i| i.from_hz);
        let probe = BandProbe::new(def, row.hot_spots, &row.branch)?;
        out.push(advise_band(&probe, &row.branch, row.peak.speed_hz, row.peak.growth_per_s, onset, options)?);
    }
    Ok(Advice { schema_version: ADVICE_SCHEMA_VERSION, threshold_growth_per_s: threshold, bands: out })
}

fn advise_band(
    probe: &BandProbe,
    branch: &str,
    peak_speed: f64,
    peak_growth: f64,
    onset: Option<f64>,
    options: &AdviseOptions,
) -> Result<BandAdvice, DesignError> {
    let def = probe.def();
    let keys = design_parameters(def);
    let mut advice = BandAdvice {
        hot_spots: probe.hot_spots(),
        branch: branch.to_owned(),
        peak_speed_hz: peak_speed,
        peak_growth_per_s: peak_growth,
        onset_hz: onset,
        note: None,
        effects: Vec::new(),
        proposals: Vec::new(),
    };
    let Some(d_growth) = probe.growth_derivatives(peak_speed, &keys)? else {
        advice.note = Some("the root at the peak is not found or is nearly double: no sensitivities".into());
        return Ok(advice);
    };
    let d_onset = match onset {
        Some(f) => probe.onset_derivatives(f, &keys)?,
        None => None,
    };
    let base_peak = probe.local_peak(None, peak_speed)?;
    let base_onset = match onset {
        Some(f) => probe.local_onset(None, f)?,
        None => None,
    };
    let steps: Vec<(usize, f64)> = (0..keys.len()).flat_map(|j| [(j, 0.01), (j, -0.01)]).collect();
    let checks: Vec<StepCheck> = steps
        .par_iter()
        .with_max_len(1)
        .map(|&(j, step)| {
            let value = value_of(def, keys[j]).expect("design parameters have values");
            let change = Change { key: keys[j], value: value * (1.0 + step) };
            let predicted_growth = d_growth[j] * value * step;
            let actual_growth = match (base_peak, probe.local_peak(Some(change), peak_speed)?) {
                (Some(base), Some(peak)) => Some(peak.growth_per_s - base.growth_per_s),
                _ => None,
            };
            let predicted_onset = d_onset.as_ref().map(|d| d[j] * value * step);
            let actual_onset = match base_onset {
                Some(base) => probe.local_onset(Some(change), base)?.map(|f| f - base),
                None => None,
            };
            Ok(StepCheck {
                predicted_growth_change_per_s: predicted_growth,
                actual_growth_change_per_s: actual_growth,
                growth_prediction_off: off(predicted_growth, actual_growth, 1e-6),
                predicted_onset_change_hz: predicted_onset,
                actual_onset_change_hz: actual_onset,
                onset_prediction_off: predicted_onset.is_some_and(|p| off(p, actual_onset, 1e-6)),
            })
        })
        .collect::<Result<_, DesignError>>()?;
    let mut checks = checks.into_iter();
    for &key in &keys {
        let (plus, minus) =
            (checks.next().expect("two checks per key"), checks.next().expect("two checks per key"));
        advice.effects.push(Effect {
            param: key.info().key.to_owned(),
            unit: key.info().unit.to_owned(),
            value: value_of(def, key).expect("design parameters have values"),
            plus_one_percent: plus,
            minus_one_percent: minus,
        });
    }
    advice.effects.sort_by(|a, b| {
        b.plus_one_percent
            .predicted_growth_change_per_s
            .abs()
            .total_cmp(&a.plus_one_percent.predicted_growth_change_per_s.abs())
    });
    let best: Vec<ParamKey> = advice
        .effects
        .iter()
        .filter(|e| e.plus_one_percent.predicted_growth_change_per_s != 0.0)
        .take(options.proposals)
        .map(|e| *keys.iter().find(|k| k.info().key == e.param).expect("effects are of the keys"))
        .collect();
    let mut goals = Vec::new();
    if peak_growth > 0.0 {
        goals.push(Goal::StablePeak);
    }
    if let (Some(target), Some(_)) = (options.target_onset_hz, base_onset) {
        goals.push(Goal::OnsetAbove { target_hz: target });
    }
    let index = |key: ParamKey| keys.iter().position(|&k| k == key).expect("best keys are keys");
    let jobs: Vec<(ParamKey, Goal)> = best.iter().flat_map(|&k| goals.iter().map(move |&g| (k, g))).collect();
    advice.proposals = jobs
        .par_iter()
        .with_max_len(1)
        .map(|&(key, goal)| {
            let j = index(key);
            let slope = match goal {
                Goal::StablePeak => d_growth[j],
                // g = target − onset: positive until reached.
                Goal::OnsetAbove { .. } => -d_onset.as_ref().map_or(0.0, |d| d[j]),
            };
            propose(probe, key, goal, slope, base_peak.map(|p| p.speed_hz).unwrap_or(peak_speed), base_onset)
        })
        .collect::<Result<_, DesignError>>()?;
    Ok(advice)
}

/// The goal function of a proposal along one parameter: positive until the
/// goal is reached. Follows the band's feature (its peak, or its onset)
/// from the nearest value evaluated so far.
struct GoalFunction<'a> {
    probe: &'a BandProbe<'a>,
    key: ParamKey,
    goal: Goal,
    /// (θ, speed of the followed feature) evaluated so far.
    followed: std::sync::Mutex<Vec<(f64, f64)>>,
}

impl GoalFunction<'_> {
    fn start(&self, theta: f64) -> f64 {
        let followed = self.followed.lock().expect("no panics while held");
        followed
            .iter()
            .min_by(|a, b| (a.0 - theta).abs().total_cmp(&(b.0 - theta).abs()))
            .map(|p| p.1)
            .expect("the present value is evaluated first")
    }

    /// g(θ); Err(Invalid) when θ breaks the parameter's rules; Ok(None) when
    /// the feature is lost.
    fn value(&self, theta: f64) -> Result<Option<f64>, DesignError> {
        let change = Some(Change { key: self.key, value: theta });
        let start = self.start(theta);
        let (g, at) = match self.goal {
            Goal::StablePeak => match self.probe.local_peak(change, start)? {
                Some(peak) => (peak.growth_per_s, peak.speed_hz),
                None => return Ok(None),
            },
            Goal::OnsetAbove { target_hz } => match self.probe.local_onset(change, start)? {
                Some(onset) => (target_hz - onset, onset),
                // The band has vanished near the onset: reached.
                None => (-1.0, start),
            },
        };
        self.followed.lock().expect("no panics while held").push((theta, at));
        Ok(Some(g))
    }
}

fn propose(
    probe: &BandProbe,
    key: ParamKey,
    goal: Goal,
    slope: f64,
    peak_speed: f64,
    onset: Option<f64>,
) -> Result<Proposal, DesignError> {
    let def = probe.def();
    let from = value_of(def, key).expect("design parameters have values");
    let start_speed = match goal {
        Goal::StablePeak => peak_speed,
        Goal::OnsetAbove { .. } => onset.unwrap_or(peak_speed),
    };
    let f = GoalFunction { probe, key, goal, followed: std::sync::Mutex::new(vec![(from, start_speed)]) };
    let mut proposal = Proposal {
        param: key.info().key.to_owned(),
        unit: key.info().unit.to_owned(),
        goal,
        from,
        linear_value: None,
        boundary_value: None,
        linear_off: false,
        value: None,
        change_percent: None,
        verified: None,
    };
    let Some(g0) = f.value(from)? else { return Ok(proposal) };
    if g0 <= 0.0 {
        return Ok(proposal);
    }
    let linear = from - g0 / slope;
    if !(linear.is_finite() && slope != 0.0) {
        return Ok(proposal);
    }
    proposal.linear_value = Some(linear);
    let up = linear > from;
    let limit = if up { from * MAX_CHANGE_FACTOR } else { from / MAX_CHANGE_FACTOR };
    let clamp = |x: f64| if up { x.min(limit) } else { x.max(limit) };
    // Bracket: from (g > 0) to a value where g ≤ 0, doubling the step.
    let (mut a, mut ga) = (from, g0);
    let mut b = clamp(linear);
    let gb = loop {
        let g = match f.value(b) {
            Ok(Some(g)) => g,
            Ok(None)
            | Err(DesignError::Param(_))
            | Err(DesignError::Sweep(judder_sweep::SweepError::Invalid { .. })) => {
                return Ok(proposal);
            }
            Err(e) => return Err(e),
        };
        if g <= 0.0 {
            break g;
        }
        if b == limit {
            return Ok(proposal);
        }
        (a, ga) = (b, g);
        b = clamp(from + 2.0 * (b - from));
    };
    // Regula falsi (Illinois) to 1e-4 of the present value.
    let mut gb = gb;
    let mut side = 0;
    for _ in 0..40 {
        if (b - a).abs() <= 1e-4 * from.abs() {
            break;
        }
        let c = b - gb * (b - a) / (gb - ga);
        let c = if c.is_finite() && (c - a) * (c - b) < 0.0 { c } else { 0.5 * (a + b) };
        let Some(gc) = f.value(c)? else { return Ok(proposal) };
        if gc > 0.0 {
            (a, ga) = (c, gc);
            if side == 1 {
                gb *= 0.5;
            }
            side = 1;
        } else {
            (b, gb) = (c, gc);
            if side == -1 {
                ga *= 0.5;
            }
            side = -1;
        }
    }
    proposal.boundary_value = Some(b);
    proposal.linear_off = (linear - b).abs() > PREDICTION_TOLERANCE * (b - from).abs();
    // The proposal: rounded away from the present value, then verified on
    // the whole grid; moved one digit further while the goal is not met.
    let mut value = round_away(b, up);
    for _ in 0..5 {
        let verified = verify(probe, key, goal, value, &f)?;
        let reached = verified.as_ref().is_some_and(|v| v.reached);
        proposal.value = Some(value);
        proposal.change_percent = Some(100.0 * (value - from) / from);
        proposal.verified = verified;
        if reached {
            break;
        }
        let unit = 10f64.powi(value.abs().log10().floor() as i32 - (PROPOSAL_DIGITS - 1));
        value = round_away(if up { value + unit } else { value - unit }, up);
    }
    Ok(proposal)
}

/// The band re-solved at `value` of `key`: the followed feature and the
/// whole grid's unstable intervals.
fn verify(
    probe: &BandProbe,
    key: ParamKey,
    goal: Goal,
    value: f64,
    f: &GoalFunction,
) -> Result<Option<Verification>, DesignError> {
    let change = Some(Change { key, value });
    let start = f.start(value);
    let Some(peak) = probe.local_peak(
        change,
        match goal {
            Goal::StablePeak => start,
            Goal::OnsetAbove { .. } => f.followed.lock().expect("no panics while held")[0].1,
        },
    )?
    else {
        return Ok(None);
    };
    let onset = match goal {
        Goal::OnsetAbove { .. } => probe.local_onset(change, start)?,
        Goal::StablePeak => None,
    };
    let full = probe.full(change)?;
    let reached = match goal {
        Goal::StablePeak => peak.growth_per_s < 0.0,
        // The followed band begins above the target, or has vanished.
        Goal::OnsetAbove { target_hz } => onset.map_or(peak.growth_per_s < 0.0, |o| o > target_hz),
    };
    Ok(Some(Verification {
        peak_speed_hz: peak.speed_hz,
        peak_growth_per_s: peak.growth_per_s,
        onset_hz: onset,
        reached,
        unstable: full.unstable,
    }))
}
