//! Units of work: a block of consecutive speeds × every hot-spot number.
//!
//! A unit depends on nothing but its map and its own index: it starts every
//! strip with a cold certified solve at its first speed and continues along
//! speed from there. Units can therefore run in any order, on any thread or
//! machine, and their results are assembled by index.

use std::collections::HashMap;
use std::sync::{Arc, Mutex, OnceLock, PoisonError};

use judder_det::contour::EdgeLayout;
use judder_det::{
    Branch, Certificate, CharacteristicMatrix, LabelledStrip, RootOptions, SolveStats, StripSolver,
};
use judder_model::ThermalRates;
use judder_results::{Cell, CellRoot, UnitResult, WorkStats};
use num_complex::Complex64;

use crate::plan::{MapPlan, UnitId};
use crate::{RatesSpec, SweepDefinition, SweepError};

/// Linear extrapolation in speed of a root from its last two values.
fn predict(history: &[(f64, Complex64)], speed: f64) -> Option<Complex64> {
    match history {
        [] => None,
        [(_, s)] => Some(*s),
        [.., (f0, s0), (f1, s1)] => Some(*s1 + (*s1 - *s0) * ((speed - f1) / (f1 - f0))),
    }
}

/// The matrix of one speed of a validated sweep.
pub fn matrix_at(def: &SweepDefinition, speed_hz: f64, rates: ThermalRates) -> CharacteristicMatrix {
    CharacteristicMatrix::new(&def.params().mechanical, speed_hz, rates)
        .expect("a SweepDefinition holds validated parameters, positive speeds and valid rates")
}

/// Solves one strip at one speed with optional hints, as `judder roots` does
/// but without the complex modes (labels and roots only).
pub fn solve_cell(
    def: &SweepDefinition,
    speed_hz: f64,
    rates: ThermalRates,
    hot_spots: u32,
    hints: &[Complex64],
) -> LabelledStrip {
    let matrix = matrix_at(def, speed_hz, rates);
    StripSolver::new(&matrix, def.sigma_range(), &RootOptions::default())
        .solve_labelled_from(hot_spots, hints, Vec::new())
        .expect("a SweepDefinition holds hot-spot numbers in range and a valid σ range")
}

/// α, β at the speeds `speeds` of a map: the fixed pair, or those of the
/// Section 2 thermal model (the last complete revolution before the braking
/// time). In the thermal-rates mode the model runs exactly at a few of the
/// speeds and the others are interpolated with checks
/// ([`interpolate_rates`]); every speed is within about
/// [`RATE_CHECK_TOLERANCE`] of the model. For the speeds of a unit,
/// [`unit_rates`] gives the rates a sweep uses.
pub fn rates_at_speeds(def: &SweepDefinition, speeds: &[f64]) -> Result<Vec<ThermalRates>, SweepError> {
    match def.rates() {
        RatesSpec::Fixed { alpha, beta } => Ok(vec![ThermalRates { alpha, beta }; speeds.len()]),
        RatesSpec::Thermal { braking_time_s, refine } => {
            let model = ThermalModel { params: &def.params().thermal, braking_time_s, refine };
            interpolate_rates(speeds, |f| model.rates(f).map_err(SweepError::Thermal), |f| model.regime(f))
        }
    }
}

/// α, β at the speeds of unit `unit` (local index) of `map`, as the sweep
/// uses them.
///
/// In the thermal-rates mode the rates come from intervals of the map's
/// whole speed grid, not of the unit: interval j holds the speeds
/// j·[`RATE_NODE_SPACING`] ..= (j+1)·[`RATE_NODE_SPACING`] (the last one
/// ends at the last speed), and each is interpolated on its own by
/// [`interpolate_rates`]; a node takes the model's own run (its rates in
/// every interval it ends), and a unit's speeds lie in one interval (four
/// units to an interval). Neighbouring intervals share their end node, and
/// the units of a map share the model's runs through
/// [`MapPlan::thermal_runs`], so the four units of an interval run the
/// model once between them. A speed's rates depend only on its interval,
/// never on which unit, thread or shard asks.
pub fn unit_rates(map: &MapPlan, unit: usize) -> Result<Vec<ThermalRates>, SweepError> {
    let def = map.def();
    let indices = map.unit_speeds(unit);
    let model = match def.rates() {
        RatesSpec::Fixed { alpha, beta } => return Ok(vec![ThermalRates { alpha, beta }; indices.len()]),
        RatesSpec::Thermal { braking_time_s, refine } => {
            ThermalModel { params: &def.params().thermal, braking_time_s, refine }
        }
    };
    let exact = |f: f64| map.thermal_runs().rates(f, |f| model.rates(f)).map_err(SweepError::Thermal);
    let last = def.speeds().len() - 1;
    let mut rates = Vec::with_capacity(indices.len());
    let mut k = indices.start;
    while k < indices.end {
        let start = k / RATE_NODE_SPACING * RATE_NODE_SPACING;
        if k == start {
            // A node: the model's own rates, as every interval ending there has them.
            rates.push(exact(def.speeds().at(k))?);
            k += 1;
            continue;
        }
        let end = (start + RATE_NODE_SPACING).min(last);
        let speeds: Vec<f64> = (start..=end).map(|i| def.speeds().at(i)).collect();
        let interval = interpolate_rates(&speeds, exact, |f| model.regime(f))?;
        let taken = (end + 1).min(indices.end);
        rates.extend_from_slice(&interval[k - start..taken - start]);
        k = taken;
    }
    Ok(rates)
}

/// The rate interval of unit `unit` (local index) of `map` in the
/// thermal-rates mode (the index of its first speed's interval, which holds
/// all its speeds), or `None` for fixed rates.
pub fn rate_interval(map: &MapPlan, unit: usize) -> Option<usize> {
    match map.def().rates() {
        RatesSpec::Fixed { .. } => None,
        RatesSpec::Thermal { .. } => Some(map.unit_speeds(unit).start / RATE_NODE_SPACING),
    }
}

/// The Section 2 thermal model as a thermal-rates sweep runs it.
struct ThermalModel<'a> {
    params: &'a judder_model::ThermalParams,
    braking_time_s: f64,
    refine: u32,
}

impl ThermalModel<'_> {
    /// α, β at `speed_hz`, or the message of the model's failure.
    fn rates(&self, speed_hz: f64) -> Result<ThermalRates, String> {
        judder_thermal::rates_at(
            self.params,
            std::f64::consts::TAU * speed_hz,
            self.braking_time_s,
            self.refine,
        )
        .map_err(|e| format!("at {speed_hz} Hz: {e}"))
    }

    /// The [`RateRegime`] at `speed_hz`.
    fn regime(&self, speed_hz: f64) -> Result<RateRegime, SweepError> {
        let plan = judder_thermal::ThermalRun::new(std::f64::consts::TAU * speed_hz, self.braking_time_s)
            .with_refine(self.refine)
            .plan(self.params)
            .map_err(|e| SweepError::Thermal(format!("at {speed_hz} Hz: {e}")))?;
        Ok(RateRegime {
            complete_revolutions: plan.complete_revolutions(),
            steps_per_rev: plan.steps_per_rev,
        })
    }
}

/// The thermal model's runs of one map, by speed: a cache its units share
/// within a process, so that an interval's end node, which two intervals
/// (and often two units) need, runs once. Each entry depends only on the
/// map and the speed, so a unit computed without it (in another shard)
/// gets the same bits. Two units asking for the same speed at once wait
/// for one run.
#[derive(Default)]
pub struct ThermalRuns(Mutex<HashMap<u64, Arc<ModelRun>>>);

/// One speed's run of the thermal model: its rates or its failure's
/// message, once.
type ModelRun = OnceLock<Result<ThermalRates, String>>;

impl ThermalRuns {
    /// The rates at `speed_hz`: the stored run, or `run(speed_hz)` stored.
    pub fn rates(
        &self,
        speed_hz: f64,
        run: impl FnOnce(f64) -> Result<ThermalRates, String>,
    ) -> Result<ThermalRates, String> {
        let slot = self
            .0
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .entry(speed_hz.to_bits())
            .or_default()
            .clone();
        slot.get_or_init(|| run(speed_hz)).clone()
    }

    /// Number of speeds run (or running).
    pub fn len(&self) -> usize {
        self.0.lock().unwrap_or_else(PoisonError::into_inner).len()
    }

    /// Whether no speed was run yet.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

impl std::fmt::Debug for ThermalRuns {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ThermalRuns").field("speeds", &self.len()).finish()
    }
}

/// The discrete choices behind the thermal rates at one speed: α and β are
/// smooth in the speed while both stay the same, and kink or jump where one
/// changes (the revolutions up to the braking time change every
/// 1/braking time Hz, the steps per revolution where Eq. 6 needs one more
/// multiple of 6).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RateRegime {
    /// Complete revolutions up to the braking time.
    pub complete_revolutions: u64,
    /// Time steps per revolution M.
    pub steps_per_rev: u64,
}

/// Speeds between two exact nodes of the interpolated thermal rates: four
/// units' ([`crate::plan::SPEEDS_PER_UNIT`] speeds each), so that a unit's
/// speeds lie in one interval. The paper grid runs the model 121 times for
/// its 9001 speeds (177 with intervals of two units, 110 with eight; 349
/// with one, before the jumps of [`RateRegime::steps_per_rev`] were split
/// off). A run computes the intervals its units need before the units
/// ([`crate::execute::execute_with`]), so that the units of an interval
/// never wait for each other's runs.
pub const RATE_NODE_SPACING: usize = 4 * crate::plan::SPEEDS_PER_UNIT;

/// Fewest consecutive speeds whose thermal rates are interpolated (the two
/// ends exact, checked at the middle); fewer are all exact.
pub const MIN_INTERPOLATED_REGIME: usize = 5;

/// Largest relative error of α − 1 and of 1 − β accepted at a check point
/// (the midpoints between nodes), 0.02 %: the paper grid's rates are then
/// within 0.016 % of the model at every speed (0.014 % at 0.01 %, with 28
/// more runs of the model: 149 against 121).
pub const RATE_CHECK_TOLERANCE: f64 = 2e-4;

/// Halvings of a stretch of speeds whose check failed before it is split by
/// [`RateRegime`] instead: two, which saves the split where the line missed
/// only because the stretch was long (the paper grid with intervals of 63
/// speeds, a check at 0.01 % and no split at the jumps of the steps per
/// revolution: 383 model runs for 9001 speeds; 519 without halving, 414
/// with one, 381 with three; today's grid runs the model 121 times with
/// one, two or three).
pub const RATE_BISECTIONS: u32 = 2;

/// The rates at `speeds` (ascending) from `exact`, the thermal model at one
/// speed, with `regime` telling where it kinks ([`RateRegime`]).
///
/// The model runs at both ends, and on both sides of every change of the
/// steps per revolution, where the rates jump (a line across the jump
/// would miss by half of it on one side, where the check at the middle
/// cannot see it). Between two speeds it ran at, the rates are the
/// straight line through them (in α − 1 and 1 − β) where the model
/// at the middle speed agrees with that line within
/// [`RATE_CHECK_TOLERANCE`], and then the lines through the middle on
/// either side. Where the check fails, each half is taken the same way
/// ([`RATE_BISECTIONS`] times), and after that the stretch is split into
/// runs of one regime, each checked at its own middle, exact when the
/// check fails or when it is shorter than [`MIN_INTERPOLATED_REGIME`].
/// Every speed the model ran at keeps its exact rates.
pub fn interpolate_rates(
    speeds: &[f64],
    exact: impl Fn(f64) -> Result<ThermalRates, SweepError>,
    regime: impl Fn(f64) -> Result<RateRegime, SweepError>,
) -> Result<Vec<ThermalRates>, SweepError> {
    let mut filling =
        Interpolation { speeds, exact: &exact, regime: &regime, rates: vec![None; speeds.len()] };
    if let Some(last) = speeds.len().checked_sub(1) {
        filling.run_at(0)?;
        filling.run_at(last)?;
        filling.stretch(0, last, RATE_BISECTIONS)?;
    }
    Ok(filling.rates.into_iter().map(|rates| rates.expect("every speed is filled")).collect())
}

/// The state of [`interpolate_rates`]: the rates found so far, by speed.
struct Interpolation<'a, E, R> {
    speeds: &'a [f64],
    exact: &'a E,
    regime: &'a R,
    rates: Vec<Option<ThermalRates>>,
}

impl<E, R> Interpolation<'_, E, R>
where
    E: Fn(f64) -> Result<ThermalRates, SweepError>,
    R: Fn(f64) -> Result<RateRegime, SweepError>,
{
    /// The model at speed `k` (once).
    fn run_at(&mut self, k: usize) -> Result<ThermalRates, SweepError> {
        match self.rates[k] {
            Some(rates) => Ok(rates),
            None => {
                let rates = (self.exact)(self.speeds[k])?;
                self.rates[k] = Some(rates);
                Ok(rates)
            }
        }
    }

    /// Fills the speeds strictly between `lo` and `hi`, where the model ran.
    fn stretch(&mut self, lo: usize, hi: usize, bisections: u32) -> Result<(), SweepError> {
        if let Some(first) = self.steps_change(lo, hi)? {
            // The rates jump where the steps per revolution change: each side
            // on its own, from the model on both sides of the jump.
            self.run_at(first - 1)?;
            self.run_at(first)?;
            self.stretch(lo, first - 1, bisections)?;
            return self.stretch(first, hi, bisections);
        }
        if hi - lo + 1 < MIN_INTERPOLATED_REGIME {
            for k in lo + 1..hi {
                self.run_at(k)?;
            }
            return Ok(());
        }
        if self.line_holds(lo, hi)? {
            return Ok(());
        }
        let mid = (lo + hi) / 2;
        if bisections > 0 {
            self.stretch(lo, mid, bisections - 1)?;
            return self.stretch(mid, hi, bisections - 1);
        }
        let mut start = lo;
        while start <= hi {
            let here = (self.regime)(self.speeds[start])?;
            let mut end = start;
            while end < hi && (self.regime)(self.speeds[end + 1])? == here {
                end += 1;
            }
            self.run_at(start)?;
            self.run_at(end)?;
            if !self.line_holds(start, end)? {
                for k in start..=end {
                    self.run_at(k)?;
                }
            }
            start = end + 1;
        }
        Ok(())
    }

    /// The first speed after `lo` whose steps per revolution differ from
    /// `lo`'s, if one up to `hi` does (the steps per revolution fall as the
    /// speed rises, so equal ends have equal steps between them).
    fn steps_change(&self, lo: usize, hi: usize) -> Result<Option<usize>, SweepError> {
        let steps = |k: usize| (self.regime)(self.speeds[k]).map(|regime| regime.steps_per_rev);
        let at_lo = steps(lo)?;
        if steps(hi)? == at_lo {
            return Ok(None);
        }
        // steps(lo) == at_lo != steps(hi): bisect for the first change.
        let (mut same, mut changed) = (lo, hi);
        while changed - same > 1 {
            let mid = (same + changed) / 2;
            if steps(mid)? == at_lo { same = mid } else { changed = mid }
        }
        Ok(Some(changed))
    }

    /// With the model at `lo` and `hi`: whether the line through them holds
    /// at the middle speed (run exactly), and if so the speeds between
    /// filled by the lines through the middle. Fewer than
    /// [`MIN_INTERPOLATED_REGIME`] speeds never hold (they are all run).
    fn line_holds(&mut self, lo: usize, hi: usize) -> Result<bool, SweepError> {
        if hi - lo < 2 {
            return Ok(true);
        }
        if hi - lo + 1 < MIN_INTERPOLATED_REGIME {
            return Ok(false);
        }
        let mid = (lo + hi) / 2;
        let want = self.run_at(mid)?;
        let got = self.line(lo, hi, self.speeds[mid]);
        let off = |got: f64, want: f64| (got - want).abs() > RATE_CHECK_TOLERANCE * want.abs() + f64::EPSILON;
        if off(got.alpha - 1.0, want.alpha - 1.0) || off(1.0 - got.beta, 1.0 - want.beta) {
            return Ok(false);
        }
        for k in lo + 1..hi {
            let (a, b) = if k < mid { (lo, mid) } else { (mid, hi) };
            if self.rates[k].is_none() {
                self.rates[k] = Some(self.line(a, b, self.speeds[k]));
            }
        }
        Ok(true)
    }

    /// The line through the model's rates at `a` and `b` (in α − 1 and
    /// 1 − β), at speed `f`.
    fn line(&self, a: usize, b: usize, f: f64) -> ThermalRates {
        let ends = [a, b].map(|k| self.rates[k].expect("the model ran at both ends"));
        let t = (f - self.speeds[a]) / (self.speeds[b] - self.speeds[a]);
        let lerp = |x0: f64, x1: f64| x0 + (x1 - x0) * t;
        let alpha = lerp(ends[0].alpha - 1.0, ends[1].alpha - 1.0);
        let beta = lerp(1.0 - ends[0].beta, 1.0 - ends[1].beta);
        ThermalRates { alpha: 1.0 + alpha, beta: 1.0 - beta }
    }
}

/// Counts an uncertified cell under its reason.
fn count_certificate(stats: &mut WorkStats, certificate: &Certificate) {
    let reason = match certificate {
        Certificate::Certified => return,
        Certificate::ContourRefused { .. } => &mut stats.contour_refused_cells,
        Certificate::CountMismatch { .. } => &mut stats.count_mismatch_cells,
        Certificate::DepthExceeded { .. } => &mut stats.depth_exceeded_cells,
    };
    *reason += 1;
    stats.uncertified_cells += 1;
}

fn add_solve(stats: &mut WorkStats, s: &SolveStats) {
    stats.newton_iterations += s.newton_iterations as u64;
    stats.newton_evaluations += s.newton_evaluations as u64;
    stats.argument_principle_evaluations += s.contour_evaluations as u64;
    stats.contour_moves += s.contour_moves as u64;
    stats.subdivisions += s.subdivisions as u64;
}

/// Computes one unit of a map.
///
/// Speeds are taken in order and, at each speed, the strips N = from..=to in
/// order, so that neighbouring strips share the quadrature of their common
/// edge ([`StripSolver`]); each strip's thermal roots are predicted from its
/// two previous speeds (linear extrapolation) and passed as Newton seeds,
/// and its contour's quadrature starts from the division of its edges at
/// the previous speed ([`StripSolver::solve_labelled_from`]; a sweep keeps
/// roots and labels, not modes).
pub fn compute_unit(map: &MapPlan, unit: UnitId) -> Result<UnitResult, SweepError> {
    let def = map.def();
    let speed_indices = map.unit_speeds(unit.index);
    let speeds: Vec<f64> = speed_indices.clone().map(|k| def.speeds().at(k)).collect();
    let rates = unit_rates(map, unit.index)?;
    let options = RootOptions::default();
    let strips = def.hot_spots().len();
    let mut per_strip: Vec<Vec<Cell>> = vec![Vec::with_capacity(speeds.len()); strips];
    let mut history: Vec<[Vec<(f64, Complex64)>; 2]> = vec![[Vec::new(), Vec::new()]; strips];
    let mut layouts: Vec<Vec<EdgeLayout>> = vec![Vec::new(); strips];
    let mut stats = WorkStats::default();
    for ((k, &speed), &rate) in speed_indices.zip(&speeds).zip(&rates) {
        let matrix = matrix_at(def, speed, rate);
        let mut solver = StripSolver::new(&matrix, def.sigma_range(), &options);
        for (strip, &n) in def.hot_spots().iter().enumerate() {
            let [anti, inphase] = &mut history[strip];
            let mut hints = [Complex64::default(); 2];
            let mut hint_count = 0;
            for hint in [predict(anti, speed), predict(inphase, speed)].into_iter().flatten() {
                hints[hint_count] = hint;
                hint_count += 1;
            }
            let solution = solver
                .solve_labelled_from(n, &hints[..hint_count], std::mem::take(&mut layouts[strip]))
                .expect("a SweepDefinition holds hot-spot numbers in range");
            let get = |b| solution.branch(b).map(|r| r.s);
            let (a, i) = (get(Branch::AntiPhase), get(Branch::InPhase));
            for (history, root) in [(anti, a), (inphase, i)] {
                match root {
                    // The last two speeds, oldest first.
                    Some(s) if history.len() == 2 => {
                        history[0] = history[1];
                        history[1] = (speed, s);
                    }
                    Some(s) => history.push((speed, s)),
                    None => history.clear(),
                }
            }
            stats.cells += 1;
            count_certificate(&mut stats, &solution.certificate);
            stats.missing_thermal_roots += u64::from(a.is_none()) + u64::from(i.is_none());
            stats.unlabelled_roots +=
                solution.roots.iter().filter(|r| r.branch == Branch::Unlabelled).count() as u64;
            stats.unstable_mechanical_cells +=
                u64::from(solution.roots.iter().any(|r| r.branch == Branch::Mechanical && r.s.re > 0.0));
            add_solve(&mut stats, &solution.stats);
            per_strip[strip].push(Cell {
                speed_index: k as u32,
                hot_spots: n,
                certified: solution.certified(),
                roots: solution
                    .roots
                    .iter()
                    .map(|r| CellRoot { sigma: r.s.re, im: r.s.im, branch: r.branch })
                    .collect(),
            });
            layouts[strip] = solution.layouts;
        }
    }
    let rates = match def.rates() {
        RatesSpec::Fixed { .. } => Vec::new(),
        RatesSpec::Thermal { .. } => rates.iter().map(|r| [r.alpha, r.beta]).collect(),
    };
    Ok(UnitResult {
        index: map.first_unit() + unit.index,
        cells: per_strip.into_iter().flatten().collect(),
        rates,
        stats,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn paper_rates(f: f64) -> Result<ThermalRates, SweepError> {
        let thermal = judder_model::ThermalParams::paper();
        judder_thermal::rates_at(&thermal, std::f64::consts::TAU * f, 10.0, 4)
            .map_err(|e| SweepError::Thermal(e.to_string()))
    }

    fn paper_regime(f: f64) -> Result<RateRegime, SweepError> {
        let thermal = judder_model::ThermalParams::paper();
        let plan = judder_thermal::ThermalRun::new(std::f64::consts::TAU * f, 10.0)
            .with_refine(4)
            .plan(&thermal)
            .map_err(|e| SweepError::Thermal(e.to_string()))?;
        Ok(RateRegime {
            complete_revolutions: plan.complete_revolutions(),
            steps_per_rev: plan.steps_per_rev,
        })
    }

    /// [`interpolate_rates`] and the speeds it ran `exact` at, in order.
    fn interpolate_recording(
        speeds: &[f64],
        exact: impl Fn(f64) -> Result<ThermalRates, SweepError>,
        regime: impl Fn(f64) -> Result<RateRegime, SweepError>,
    ) -> (Vec<ThermalRates>, Vec<f64>) {
        let called = std::cell::RefCell::new(Vec::new());
        let recorded = |f: f64| {
            called.borrow_mut().push(f);
            exact(f)
        };
        let rates = interpolate_rates(speeds, recorded, regime).unwrap();
        (rates, called.into_inner())
    }

    /// Intervals of 64 speeds of the thermal-rates paper sweep at its
    /// slowest, a middle and its fastest speeds: α − 1 and 1 − β within
    /// 0.1 % of the model at every speed, exact where the model ran, which
    /// is at 3 to 5 of the 64 speeds (at 10 Hz, where the line through the
    /// ends misses, after one halving).
    #[test]
    fn interpolated_rates_follow_the_thermal_model() {
        for (first, most_calls) in [(10.0, 5), (41.0, 3), (99.37, 3)] {
            let speeds: Vec<f64> = (0..64).map(|k| first + 0.01 * f64::from(k)).collect();
            let (rates, called) = interpolate_recording(&speeds, paper_rates, paper_regime);
            assert!(called.len() <= most_calls, "{first} Hz: {} runs of the model", called.len());
            let mut worst: f64 = 0.0;
            for (&f, got) in speeds.iter().zip(&rates) {
                let want = paper_rates(f).unwrap();
                if called.contains(&f) {
                    assert_eq!(*got, want, "{f} Hz");
                }
                worst = worst
                    .max(((got.alpha - 1.0) - (want.alpha - 1.0)).abs() / (want.alpha - 1.0))
                    .max(((1.0 - got.beta) - (1.0 - want.beta)).abs() / (1.0 - want.beta));
            }
            assert!(worst < 1e-3, "{first} Hz: relative error {worst:e}");
        }
    }

    /// The rates of a thermal-rates map's units come from intervals of its
    /// speed grid, so they are the same bits whichever units share a plan
    /// (and its model runs) and in whatever order they are computed; the
    /// units of an interval share its runs; every speed stays within 0.1 %
    /// of the model.
    #[test]
    fn unit_rates_come_from_the_map_s_intervals() {
        let text = r#"{"speed_hz": {"from": 41, "to": 43.99, "step": 0.01}, "hot_spots": {"from": 1, "to": 1},
            "rates": {"mode": "thermal", "braking_time_s": 10, "refine": 4}}"#;
        let def = crate::parse_sweep(text, "t", std::path::Path::new(".")).unwrap();
        let shared = crate::Plan::single(def.clone());
        let map = &shared.maps()[0];
        assert_eq!(map.units(), 5); // 300 speeds: 64, 64, 64, 64 and 44
        assert_eq!((0..5).map(|unit| rate_interval(map, unit).unwrap()).collect::<Vec<_>>(), [0, 0, 0, 0, 1]);
        let mut speeds = Vec::new();
        let mut rates = Vec::new();
        let mut alone_runs = Vec::new();
        for unit in (0..map.units()).rev() {
            let alone = crate::Plan::single(def.clone());
            let own = unit_rates(&alone.maps()[0], unit).unwrap();
            alone_runs.push(alone.maps()[0].thermal_runs().len());
            let with_neighbours = unit_rates(map, unit).unwrap();
            assert_eq!(own, with_neighbours, "unit {unit}");
            speeds.splice(0..0, map.unit_speeds(unit).map(|k| def.speeds().at(k)));
            rates.splice(0..0, own);
        }
        // Intervals 0..=256 and 256..=299: alone, each of the first four
        // units runs the first interval (its two ends, the two sides of the
        // jump of the steps per revolution, 42.77 | 42.78 Hz, and the
        // middles of the two stretches either side), the last unit the
        // second (ends and middle); shared, the node at 256 runs once.
        assert_eq!(map.thermal_runs().len(), 8);
        assert_eq!(alone_runs, [3, 6, 6, 6, 6]);
        assert_ne!(paper_regime(42.77).unwrap().steps_per_rev, paper_regime(42.78).unwrap().steps_per_rev);
        for k in [0, 177, 178, 256, 299] {
            assert_eq!(rates[k], paper_rates(speeds[k]).unwrap(), "{} Hz is exact", speeds[k]);
        }
        for (&f, got) in speeds.iter().zip(&rates).step_by(7) {
            let want = paper_rates(f).unwrap();
            let relative = |got: f64, want: f64| ((got - want) / want).abs();
            assert!(relative(got.alpha - 1.0, want.alpha - 1.0) < 1e-3, "{f} Hz: {got:?} vs {want:?}");
            assert!(relative(1.0 - got.beta, 1.0 - want.beta) < 1e-3, "{f} Hz: {got:?} vs {want:?}");
        }
        let fixed = crate::parse_sweep(
            r#"{"speed_hz": {"from": 41, "to": 41.5, "step": 0.01}, "hot_spots": {"from": 1, "to": 1}}"#,
            "t",
            std::path::Path::new("."),
        )
        .unwrap();
        let plan = crate::Plan::single(fixed);
        let rates = unit_rates(&plan.maps()[0], 0).unwrap();
        assert_eq!(rates.len(), 51);
        assert!(rates.iter().all(|r| *r == ThermalRates { alpha: 1.0, beta: 1.0 }));
        assert!(plan.maps()[0].thermal_runs().is_empty());
    }

    /// Where the steps per revolution change, the rates jump: the model
    /// runs on both sides, and no line crosses the jump, even one that the
    /// check at its middle would accept (a jump of 1e-4 relative, half the
    /// check's tolerance).
    #[test]
    fn rates_split_where_the_steps_per_revolution_change() {
        let speeds: Vec<f64> = (0..64).map(|k| 40.0 + 0.01 * f64::from(k)).collect();
        let after = |f: f64| f >= 40.195;
        let regime =
            |f: f64| Ok(RateRegime { complete_revolutions: 1, steps_per_rev: if after(f) { 6 } else { 12 } });
        let rates_at = |f: f64| {
            let alpha = 1.0 + 1e-5 * (1.0 + 1e-3 * (f - 40.0)) + if after(f) { 1e-9 } else { 0.0 };
            Ok(ThermalRates { alpha, beta: 1.0 - 3e-6 })
        };
        let (rates, called) = interpolate_recording(&speeds, rates_at, regime);
        for (&f, got) in speeds.iter().zip(&rates) {
            let want = rates_at(f).unwrap();
            assert!((got.alpha - want.alpha).abs() <= 1e-15 && got.beta == want.beta, "{f} Hz: {got:?}");
        }
        assert!(called.contains(&speeds[19]) && called.contains(&speeds[20]), "{called:?}");
    }

    /// A jump between nodes fails a check point; the speeds are then taken
    /// by regime, and a jump inside a regime makes that regime exact.
    /// Regimes shorter than [`MIN_INTERPOLATED_REGIME`] are exact.
    #[test]
    fn rates_with_a_jump_follow_it() {
        let tenth = |f: f64| (10.0 * f + 1e-9).floor() as u64;
        let regime = |f: f64| Ok(RateRegime { complete_revolutions: tenth(f), steps_per_rev: 6 });
        let one_regime = |_: f64| Ok(RateRegime { complete_revolutions: 1, steps_per_rev: 6 });
        let jumpy = |f: f64| {
            let step = if tenth(f) >= 402 { 2e-6 } else { 0.0 };
            Ok(ThermalRates { alpha: 1.0 + 1e-5 + step, beta: 1.0 - 3e-6 })
        };
        let speeds: Vec<f64> = (0..64).map(|k| 40.0 + 0.01 * f64::from(k)).collect();
        let close = |got: &ThermalRates, want: ThermalRates| {
            (got.alpha - want.alpha).abs() <= 1e-15 && (got.beta - want.beta).abs() <= 1e-15
        };
        // Split at the jump: every speed right.
        let rates = interpolate_rates(&speeds, jumpy, regime).unwrap();
        for (&f, got) in speeds.iter().zip(&rates) {
            assert!(close(got, jumpy(f).unwrap()), "{f} Hz: {got:?}");
        }
        // A jump the regimes do not know of: two halvings narrow it to
        // 40.15..=40.31 Hz, whose one regime fails its check, so those 17
        // speeds are exact; 40.07, 40.27 and 40.47 Hz check the lines
        // elsewhere. Every speed right.
        let (rates, mut called) = interpolate_recording(&speeds, jumpy, one_regime);
        for (&f, got) in speeds.iter().zip(&rates) {
            assert_eq!(*got, jumpy(f).unwrap(), "{f} Hz");
        }
        called.sort_by(f64::total_cmp);
        let mut want: Vec<f64> = [0, 7, 47, 63].into_iter().chain(15..=31).map(|k| speeds[k]).collect();
        want.sort_by(f64::total_cmp);
        assert_eq!(called, want);
        let short = &speeds[..MIN_INTERPOLATED_REGIME - 1];
        let (_, called) = interpolate_recording(short, jumpy, one_regime);
        assert_eq!(called.len(), short.len());
    }
}
