//! Units of work: a block of consecutive speeds × every hot-spot number.
//!
//! A unit depends on nothing but its map and its own index: it starts every
//! strip with a cold certified solve at its first speed and continues along
//! speed from there. Units can therefore run in any order, on any thread or
//! machine, and their results are assembled by index.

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
/// time). In the thermal-rates mode the model runs exactly at a few speeds
/// of a unit and the others are interpolated with checks
/// ([`interpolate_rates`]); every speed is within about
/// [`RATE_CHECK_TOLERANCE`] of the model (2.0e-4 at worst on the paper
/// grid, inside the 0.1 % asked of it).
pub fn rates_at_speeds(def: &SweepDefinition, speeds: &[f64]) -> Result<Vec<ThermalRates>, SweepError> {
    match def.rates() {
        RatesSpec::Fixed { alpha, beta } => Ok(vec![ThermalRates { alpha, beta }; speeds.len()]),
        RatesSpec::Thermal { braking_time_s, refine } => {
            let thermal = &def.params().thermal;
            let run = |f: f64| {
                judder_thermal::ThermalRun::new(std::f64::consts::TAU * f, braking_time_s).with_refine(refine)
            };
            let failed =
                |f: f64, e: judder_thermal::ThermalError| SweepError::Thermal(format!("at {f} Hz: {e}"));
            interpolate_rates(
                speeds,
                |f| {
                    judder_thermal::rates_at(thermal, std::f64::consts::TAU * f, braking_time_s, refine)
                        .map_err(|e| failed(f, e))
                },
                |f| {
                    let plan = run(f).plan(thermal).map_err(|e| failed(f, e))?;
                    Ok(RateRegime {
                        complete_revolutions: plan.complete_revolutions(),
                        steps_per_rev: plan.steps_per_rev,
                    })
                },
            )
        }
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

/// Speeds between two exact nodes of the interpolated thermal rates: 63,
/// so that a unit of 64 speeds has its two ends as nodes and its middle as
/// the check point (the paper grid: 660 model runs for 9001 speeds, the
/// rates within 0.022 % of the model; 32 took 895 runs, within 0.02 %).
pub const RATE_NODE_SPACING: usize = 63;

/// Fewest consecutive speeds whose thermal rates are interpolated as one
/// run; fewer are split by regime straight away.
pub const MIN_INTERPOLATED_SPEEDS: usize = RATE_NODE_SPACING + 1;

/// Fewest consecutive speeds of one [`RateRegime`] that are interpolated
/// (the two ends exact, checked at the middle); fewer are all exact.
pub const MIN_INTERPOLATED_REGIME: usize = 5;

/// Largest relative error of α − 1 and of 1 − β accepted at a check point
/// (the midpoints between nodes), 0.01 %.
pub const RATE_CHECK_TOLERANCE: f64 = 1e-4;

/// The rates at `speeds` (ascending) from `exact`, the thermal model at one
/// speed, with `regime` telling where it kinks ([`RateRegime`]).
///
/// First the whole run: the model at every [`RATE_NODE_SPACING`]-th speed
/// and the last (the nodes), the polynomial through the nodes elsewhere,
/// checked against the model at the midpoint of every interval between
/// nodes. Over a few hundred revolutions the kinks are small and this
/// passes. Where a check point is off by more than [`RATE_CHECK_TOLERANCE`]
/// (at low speed, where a revolution more is relatively a bigger change),
/// the speeds are split into runs of one regime and each is interpolated
/// the same way on its own (nodes at most [`RATE_NODE_SPACING`] apart and
/// at both ends), or computed exactly when it is shorter than
/// [`MIN_INTERPOLATED_REGIME`] or fails its checks. Runs shorter than
/// [`MIN_INTERPOLATED_SPEEDS`] go to the split at once. Every speed the
/// model ran at keeps its exact rates.
pub fn interpolate_rates(
    speeds: &[f64],
    exact: impl Fn(f64) -> Result<ThermalRates, SweepError>,
    regime: impl Fn(f64) -> Result<RateRegime, SweepError>,
) -> Result<Vec<ThermalRates>, SweepError> {
    // The split reuses what the whole run computed before it failed.
    let computed: std::cell::RefCell<Vec<(f64, ThermalRates)>> = std::cell::RefCell::default();
    let exact = |f: f64| {
        let known = computed.borrow().iter().find(|(g, _)| g.to_bits() == f.to_bits()).map(|&(_, r)| r);
        match known {
            Some(rates) => Ok(rates),
            None => {
                let rates = exact(f)?;
                computed.borrow_mut().push((f, rates));
                Ok(rates)
            }
        }
    };
    if speeds.len() >= MIN_INTERPOLATED_SPEEDS
        && let Some(rates) = interpolated_run(speeds, &exact, RATE_NODE_SPACING)?
    {
        return Ok(rates);
    }
    let regimes = speeds.iter().map(|&f| regime(f)).collect::<Result<Vec<_>, _>>()?;
    let mut rates = Vec::with_capacity(speeds.len());
    let mut start = 0;
    while start < speeds.len() {
        let end = start + regimes[start..].iter().take_while(|&&r| r == regimes[start]).count();
        let run = &speeds[start..end];
        let interpolated = if run.len() >= MIN_INTERPOLATED_REGIME {
            interpolated_run(run, &exact, RATE_NODE_SPACING.min(run.len() - 1))?
        } else {
            None
        };
        match interpolated {
            Some(run_rates) => rates.extend(run_rates),
            None => {
                for &f in run {
                    rates.push(exact(f)?);
                }
            }
        }
        start = end;
    }
    // A speed the model ran at (a node or check point of the whole run, or
    // of a piece that failed) keeps its exact rates.
    for (rate, &f) in rates.iter_mut().zip(speeds) {
        if let Some(&(_, exact)) = computed.borrow().iter().find(|(g, _)| g.to_bits() == f.to_bits()) {
            *rate = exact;
        }
    }
    Ok(rates)
}

/// The rates at `speeds` (at least 3) from `exact` at every `spacing`-th
/// speed and the last, interpolated by the polynomial through those nodes
/// elsewhere (Lagrange form in α − 1 and 1 − β, on f − f₀), with `exact`
/// also at the midpoint of every interval between nodes; None when a
/// midpoint is off by more than [`RATE_CHECK_TOLERANCE`].
fn interpolated_run(
    speeds: &[f64],
    exact: &impl Fn(f64) -> Result<ThermalRates, SweepError>,
    spacing: usize,
) -> Result<Option<Vec<ThermalRates>>, SweepError> {
    let n = speeds.len();
    let mut nodes: Vec<usize> = (0..n).step_by(spacing).collect();
    if nodes.last() != Some(&(n - 1)) {
        nodes.push(n - 1);
    }
    let mut known: Vec<Option<ThermalRates>> = vec![None; n];
    for &k in &nodes {
        known[k] = Some(exact(speeds[k])?);
    }
    let xs: Vec<f64> = nodes.iter().map(|&k| speeds[k] - speeds[0]).collect();
    let deviations: Vec<[f64; 2]> = nodes
        .iter()
        .map(|&k| known[k].map(|r| [r.alpha - 1.0, 1.0 - r.beta]).expect("nodes are computed"))
        .collect();
    let interpolate = |f: f64| {
        let x = f - speeds[0];
        let mut sum = [0.0; 2];
        for (i, (&xi, d)) in xs.iter().zip(&deviations).enumerate() {
            let weight: f64 =
                xs.iter().enumerate().filter(|&(j, _)| j != i).map(|(_, &xj)| (x - xj) / (xi - xj)).product();
            sum[0] += weight * d[0];
            sum[1] += weight * d[1];
        }
        ThermalRates { alpha: 1.0 + sum[0], beta: 1.0 - sum[1] }
    };
    for pair in nodes.windows(2) {
        let k = (pair[0] + pair[1]) / 2;
        if k == pair[0] {
            continue;
        }
        let want = exact(speeds[k])?;
        let got = interpolate(speeds[k]);
        let off = |got: f64, want: f64| (got - want).abs() > RATE_CHECK_TOLERANCE * want.abs() + f64::EPSILON;
        if off(got.alpha - 1.0, want.alpha - 1.0) || off(1.0 - got.beta, 1.0 - want.beta) {
            return Ok(None);
        }
        known[k] = Some(want);
    }
    Ok(Some(known.iter().zip(speeds).map(|(known, &f)| known.unwrap_or_else(|| interpolate(f))).collect()))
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
    let rates = rates_at_speeds(def, &speeds)?;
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
                    Some(s) => {
                        history.push((speed, s));
                        if history.len() > 2 {
                            history.remove(0);
                        }
                    }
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
    Ok(UnitResult { index: map.first_unit() + unit.index, cells: per_strip.concat(), rates, stats })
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

    /// Units of the thermal-rates paper sweep at its slowest, a middle and
    /// its fastest speeds: α − 1 and 1 − β within 0.1 % of the model at
    /// every speed, exact where the model ran, which is at a fraction of
    /// the speeds (at 10 Hz, where the whole unit fails its checks, in
    /// runs of one regime).
    #[test]
    fn interpolated_rates_follow_the_thermal_model() {
        for (first, most_calls) in [(10.0, 24), (41.0, 5), (99.37, 5)] {
            let speeds: Vec<f64> = (0..64).map(|k| first + 0.01 * f64::from(k)).collect();
            let called = std::cell::RefCell::new(Vec::new());
            let counted = |f: f64| {
                called.borrow_mut().push(f);
                paper_rates(f)
            };
            let rates = interpolate_rates(&speeds, counted, paper_regime).unwrap();
            let called = called.into_inner();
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
        // A jump the regimes do not know of: exact everywhere.
        let calls = std::cell::Cell::new(0);
        let counted = |f: f64| {
            calls.set(calls.get() + 1);
            jumpy(f)
        };
        let rates = interpolate_rates(&speeds, counted, one_regime).unwrap();
        for (&f, got) in speeds.iter().zip(&rates) {
            assert_eq!(*got, jumpy(f).unwrap(), "{f} Hz");
        }
        assert_eq!(calls.get(), speeds.len());
        let short = &speeds[..MIN_INTERPOLATED_REGIME - 1];
        calls.set(0);
        interpolate_rates(short, counted, one_regime).unwrap();
        assert_eq!(calls.get(), short.len());
    }
}
