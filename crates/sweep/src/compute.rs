//! Units of work: a block of consecutive speeds × every hot-spot number.
//!
//! A unit depends on nothing but its map and its own index: it starts every
//! strip with a cold certified solve at its first speed and continues along
//! speed from there. Units can therefore run in any order, on any thread or
//! machine, and their results are assembled by index.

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
/// time), each speed computed in order.
pub fn rates_at_speeds(def: &SweepDefinition, speeds: &[f64]) -> Result<Vec<ThermalRates>, SweepError> {
    match def.rates() {
        RatesSpec::Fixed { alpha, beta } => Ok(vec![ThermalRates { alpha, beta }; speeds.len()]),
        RatesSpec::Thermal { braking_time_s, refine } => speeds
            .iter()
            .map(|&f| {
                judder_thermal::rates_at(
                    &def.params().thermal,
                    std::f64::consts::TAU * f,
                    braking_time_s,
                    refine,
                )
                .map_err(|e| SweepError::Thermal(format!("at {f} Hz: {e}")))
            })
            .collect(),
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
/// two previous speeds (linear extrapolation) and passed as Newton seeds.
pub fn compute_unit(map: &MapPlan, unit: UnitId) -> Result<UnitResult, SweepError> {
    let def = map.def();
    let speed_indices = map.unit_speeds(unit.index);
    let speeds: Vec<f64> = speed_indices.clone().map(|k| def.speeds().at(k)).collect();
    let rates = rates_at_speeds(def, &speeds)?;
    let options = RootOptions::default();
    let strips = def.hot_spots().len();
    let mut per_strip: Vec<Vec<Cell>> = vec![Vec::with_capacity(speeds.len()); strips];
    let mut history: Vec<[Vec<(f64, Complex64)>; 2]> = vec![[Vec::new(), Vec::new()]; strips];
    let mut stats = WorkStats::default();
    for ((k, &speed), &rate) in speed_indices.zip(&speeds).zip(&rates) {
        let matrix = matrix_at(def, speed, rate);
        let mut solver = StripSolver::new(&matrix, def.sigma_range(), &options);
        for (strip, &n) in def.hot_spots().iter().enumerate() {
            let [anti, inphase] = &mut history[strip];
            let hints: Vec<Complex64> =
                [predict(anti, speed), predict(inphase, speed)].into_iter().flatten().collect();
            let solution =
                solver.solve(n, &hints).expect("a SweepDefinition holds hot-spot numbers in range");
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
        }
    }
    let rates = match def.rates() {
        RatesSpec::Fixed { .. } => Vec::new(),
        RatesSpec::Thermal { .. } => rates.iter().map(|r| [r.alpha, r.beta]).collect(),
    };
    Ok(UnitResult { index: map.first_unit() + unit.index, cells: per_strip.concat(), rates, stats })
}
