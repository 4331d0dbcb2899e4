//! Units of work: a block of consecutive speeds × every hot-spot number.
//!
//! A unit depends on nothing but its map and its own index: it starts every
//! strip with a cold certified solve at its first speed and continues along
//! speed from there. Units can therefore run in any order, on any thread or
//! machine, and their results are assembled by index.

use judder_det::contour::EdgeLayout;
use judder_det::{
    Branch, Certificate, CharacteristicMatrix, RootOptions, SolveStats, StripSolution, StripSolver,
    solve_strip,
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

/// Solves one strip at one speed with optional hints, as `judder roots` does.
pub fn solve_cell(
    def: &SweepDefinition,
    speed_hz: f64,
    rates: ThermalRates,
    hot_spots: u32,
    hints: &[Complex64],
) -> StripSolution {
    let matrix = matrix_at(def, speed_hz, rates);
    solve_strip(&matrix, hot_spots, def.sigma_range(), hints, &RootOptions::default())
        .expect("a SweepDefinition holds hot-spot numbers in range and a valid σ range")
}

/// α, β at the speeds `speeds` of a map: the fixed pair, or those of the
/// Section 2 thermal model (the last complete revolution before the braking
/// time). In the thermal-rates mode a run of at least
/// [`MIN_INTERPOLATED_SPEEDS`] speeds (a unit) computes the model exactly
/// at every [`RATE_NODE_SPACING`]-th speed and the last, interpolates
/// α − 1 and 1 − β between them (one polynomial through those nodes), and
/// checks the interpolation against the exact model at the midpoint of
/// every interval between nodes ([`interpolate_rates`]); the other speeds
/// are within about [`RATE_CHECK_TOLERANCE`] of the model (1.6e-4 at worst
/// on the paper grid, inside the 0.1 % asked of it).
pub fn rates_at_speeds(def: &SweepDefinition, speeds: &[f64]) -> Result<Vec<ThermalRates>, SweepError> {
    match def.rates() {
        RatesSpec::Fixed { alpha, beta } => Ok(vec![ThermalRates { alpha, beta }; speeds.len()]),
        RatesSpec::Thermal { braking_time_s, refine } => interpolate_rates(speeds, |f| {
            judder_thermal::rates_at(&def.params().thermal, std::f64::consts::TAU * f, braking_time_s, refine)
                .map_err(|e| SweepError::Thermal(format!("at {f} Hz: {e}")))
        }),
    }
}

/// Speeds between two exact nodes of the interpolated thermal rates.
pub const RATE_NODE_SPACING: usize = 32;

/// Fewest consecutive speeds whose thermal rates are interpolated; fewer
/// are all computed exactly.
pub const MIN_INTERPOLATED_SPEEDS: usize = RATE_NODE_SPACING + 1;

/// Largest relative error of α − 1 and of 1 − β accepted at a check point
/// (the midpoints between nodes), 0.01 %. On the thermal-rates paper sweep
/// 10 of 141 units fail it (kinks where the count of revolutions up to the
/// braking time changes, relatively largest at low speed) and are computed
/// exactly; elsewhere the interpolated rates are within 1.6e-4 of the model.
pub const RATE_CHECK_TOLERANCE: f64 = 1e-4;

/// The rates at `speeds` (ascending) from `exact` at the nodes (every
/// [`RATE_NODE_SPACING`]-th speed and the last) and check points (the
/// midpoints between nodes), interpolated by the polynomial through the
/// nodes elsewhere; computed exactly everywhere when there are fewer than
/// [`MIN_INTERPOLATED_SPEEDS`] speeds or a check point is off by more than
/// [`RATE_CHECK_TOLERANCE`] (a kink or jump the polynomial cannot follow).
pub fn interpolate_rates(
    speeds: &[f64],
    exact: impl Fn(f64) -> Result<ThermalRates, SweepError>,
) -> Result<Vec<ThermalRates>, SweepError> {
    let all_exact = || speeds.iter().map(|&f| exact(f)).collect();
    let n = speeds.len();
    if n < MIN_INTERPOLATED_SPEEDS {
        return all_exact();
    }
    let mut nodes: Vec<usize> = (0..n).step_by(RATE_NODE_SPACING).collect();
    if nodes.last() != Some(&(n - 1)) {
        nodes.push(n - 1);
    }
    let mut known: Vec<Option<ThermalRates>> = vec![None; n];
    for &k in &nodes {
        known[k] = Some(exact(speeds[k])?);
    }
    // Deviations from 1 (α − 1, 1 − β) at the nodes, interpolated in the
    // Lagrange form on x = f − f₀ (the nodes are few and well spread).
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
            return all_exact();
        }
        known[k] = Some(want);
    }
    Ok(known.iter().zip(speeds).map(|(known, &f)| known.unwrap_or_else(|| interpolate(f))).collect())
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
/// the previous speed ([`StripSolver::solve_from`]).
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
            let hints: Vec<Complex64> =
                [predict(anti, speed), predict(inphase, speed)].into_iter().flatten().collect();
            let solution = solver
                .solve_from(n, &hints, &layouts[strip])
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
            layouts[strip].clone_from(&solution.layouts);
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

    /// Units of the thermal-rates paper sweep at its slowest, a middle and
    /// its fastest speeds: α − 1 and 1 − β within 0.1 % of the model at
    /// every speed, exact at the nodes.
    #[test]
    fn interpolated_rates_follow_the_thermal_model() {
        for first in [10.0, 41.0, 99.37] {
            let speeds: Vec<f64> = (0..64).map(|k| first + 0.01 * f64::from(k)).collect();
            let rates = interpolate_rates(&speeds, paper_rates).unwrap();
            let mut worst: f64 = 0.0;
            for (k, (&f, got)) in speeds.iter().zip(&rates).enumerate() {
                let want = paper_rates(f).unwrap();
                if k % RATE_NODE_SPACING == 0 || k == speeds.len() - 1 {
                    assert_eq!(*got, want, "node {k}");
                }
                worst = worst
                    .max(((got.alpha - 1.0) - (want.alpha - 1.0)).abs() / (want.alpha - 1.0))
                    .max(((1.0 - got.beta) - (1.0 - want.beta)).abs() / (1.0 - want.beta));
            }
            // The revolutions counted up to the braking time change every
            // 0.1 Hz at 10 Hz: kinks the polynomial rounds off, 1.4e-4 there.
            assert!(worst < 1e-3, "{first} Hz: relative error {worst:e}");
        }
    }

    /// A jump between nodes fails a check point: every speed is computed
    /// exactly. Short runs are exact too.
    #[test]
    fn rates_with_a_jump_are_computed_exactly() {
        let jumpy = |f: f64| {
            let step = if f > 40.2 { 2e-6 } else { 0.0 };
            Ok(ThermalRates { alpha: 1.0 + 1e-5 + step, beta: 1.0 - 3e-6 })
        };
        let speeds: Vec<f64> = (0..64).map(|k| 40.0 + 0.01 * f64::from(k)).collect();
        let rates = interpolate_rates(&speeds, jumpy).unwrap();
        for (&f, got) in speeds.iter().zip(&rates) {
            assert_eq!(*got, jumpy(f).unwrap(), "{f} Hz");
        }
        let short = &speeds[..MIN_INTERPOLATED_SPEEDS - 1];
        let calls = std::cell::Cell::new(0);
        let counted = |f: f64| {
            calls.set(calls.get() + 1);
            paper_rates(f)
        };
        interpolate_rates(short, counted).unwrap();
        assert_eq!(calls.get(), short.len());
    }
}
