//! Units of work: a block of consecutive speeds × every hot-spot number.
//!
//! A unit depends on nothing but the sweep definition and its own index: it
//! starts every strip with a cold certified solve at its first speed and
//! continues along speed from there. Units can therefore run in any order, on
//! any thread or machine, and their results are assembled by index.

use judder_det::{
    Branch, CharacteristicMatrix, RootOptions, SolveStats, StripSolution, StripSolver, solve_strip,
};
use judder_model::ThermalRates;
use num_complex::Complex64;
use serde::{Deserialize, Serialize};

use crate::SweepDefinition;

/// Consecutive speeds per unit. Part of the result's identity: the first
/// speed of each unit is solved without continuation hints.
pub const SPEEDS_PER_UNIT: usize = 64;

/// One grid cell: the thermal roots of strip N at one speed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Cell {
    /// Index into the sweep's speeds.
    pub speed_index: u32,
    /// Hot-spot number N.
    pub hot_spots: u32,
    /// Whether the strip's root count is certified and all its roots found.
    pub certified: bool,
    /// The anti-phase thermal root s = [σ, Im s], if in the region.
    pub anti_phase: Option<[f64; 2]>,
    /// The in-phase thermal root, if in the region.
    pub in_phase: Option<[f64; 2]>,
    /// σ of the rightmost mechanical root of the strip, if any.
    pub mechanical_sigma: Option<f64>,
}

impl Cell {
    /// The root of a thermal branch.
    pub fn root(&self, branch: Branch) -> Option<Complex64> {
        match branch {
            Branch::AntiPhase => self.anti_phase,
            Branch::InPhase => self.in_phase,
            Branch::Mechanical => None,
        }
        .map(|[re, im]| Complex64::new(re, im))
    }
}

/// Counts of the work a set of cells took.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct WorkStats {
    /// Grid cells solved.
    pub cells: u64,
    /// Cells whose count could not be certified.
    pub uncertified_cells: u64,
    /// Thermal roots expected (two per cell) but not in the σ region.
    pub missing_thermal_roots: u64,
    /// Cells with a mechanical root of σ > 0.
    pub unstable_mechanical_cells: u64,
    /// Newton steps.
    pub newton_iterations: u64,
    /// Evaluations of (det A)'/det A in Newton.
    pub newton_evaluations: u64,
    /// Evaluations of (det A)'/det A on argument-principle contours.
    pub argument_principle_evaluations: u64,
    /// Contours moved off a root.
    pub contour_moves: u64,
    /// Rectangles subdivided.
    pub subdivisions: u64,
}

impl WorkStats {
    /// Adds another set of counts.
    pub fn add(&mut self, o: &WorkStats) {
        self.cells += o.cells;
        self.uncertified_cells += o.uncertified_cells;
        self.missing_thermal_roots += o.missing_thermal_roots;
        self.unstable_mechanical_cells += o.unstable_mechanical_cells;
        self.newton_iterations += o.newton_iterations;
        self.newton_evaluations += o.newton_evaluations;
        self.argument_principle_evaluations += o.argument_principle_evaluations;
        self.contour_moves += o.contour_moves;
        self.subdivisions += o.subdivisions;
    }

    fn add_solve(&mut self, s: &SolveStats) {
        self.newton_iterations += s.newton_iterations as u64;
        self.newton_evaluations += s.newton_evaluations as u64;
        self.argument_principle_evaluations += s.contour_evaluations as u64;
        self.contour_moves += s.contour_moves as u64;
        self.subdivisions += s.subdivisions as u64;
    }
}

/// The results of one unit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct UnitResult {
    /// Unit index.
    pub index: usize,
    /// Cells ordered by hot-spot number, then speed.
    pub cells: Vec<Cell>,
    /// Work done.
    pub stats: WorkStats,
}

/// Number of units of a sweep.
pub fn unit_count(def: &SweepDefinition) -> usize {
    def.speeds.len().div_ceil(SPEEDS_PER_UNIT)
}

/// Speed indices of unit `index`.
pub fn unit_speeds(def: &SweepDefinition, index: usize) -> std::ops::Range<usize> {
    let start = index * SPEEDS_PER_UNIT;
    start..(start + SPEEDS_PER_UNIT).min(def.speeds.len())
}

/// Linear extrapolation in speed of a root from its last two values.
fn predict(history: &[(f64, Complex64)], speed: f64) -> Option<Complex64> {
    match history {
        [] => None,
        [(_, s)] => Some(*s),
        [.., (f0, s0), (f1, s1)] => Some(*s1 + (*s1 - *s0) * ((speed - f1) / (f1 - f0))),
    }
}

/// The matrix of one grid speed.
pub fn matrix_at(def: &SweepDefinition, speed_hz: f64, rates: ThermalRates) -> CharacteristicMatrix {
    CharacteristicMatrix::new(&def.params.mechanical, speed_hz, rates)
        .expect("parameters, speeds and rates were validated when the sweep was resolved")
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
    solve_strip(&matrix, hot_spots, def.sigma_range, hints, &RootOptions::default())
        .expect("hot-spot numbers and the σ range were validated when the sweep was resolved")
}

/// Computes one unit. `rates[k]` are the thermal rates at speed k.
///
/// Speeds are taken in order and, at each speed, the strips N = from..=to in
/// order, so that neighbouring strips share the quadrature of their common
/// edge ([`StripSolver`]); each strip's thermal roots are predicted from its
/// two previous speeds (linear extrapolation) and passed as Newton seeds.
pub fn compute_unit(def: &SweepDefinition, rates: &[ThermalRates], index: usize) -> UnitResult {
    let speeds = unit_speeds(def, index);
    let options = RootOptions::default();
    let strips = def.hot_spots.len();
    let mut per_strip: Vec<Vec<Cell>> = vec![Vec::with_capacity(speeds.len()); strips];
    let mut history: Vec<[Vec<(f64, Complex64)>; 2]> = vec![[Vec::new(), Vec::new()]; strips];
    let mut stats = WorkStats::default();
    for k in speeds {
        let speed = def.speeds.at(k);
        let matrix = matrix_at(def, speed, rates[k]);
        let mut solver = StripSolver::new(&matrix, def.sigma_range, &options);
        for (strip, &n) in def.hot_spots.iter().enumerate() {
            let [anti, inphase] = &mut history[strip];
            let hints: Vec<Complex64> =
                [predict(anti, speed), predict(inphase, speed)].into_iter().flatten().collect();
            let solution = solver
                .solve(n, &hints)
                .expect("hot-spot numbers and the σ range were validated when the sweep was resolved");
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
            let mechanical_sigma = solution
                .roots
                .iter()
                .filter(|r| r.branch == Branch::Mechanical)
                .map(|r| r.s.re)
                .reduce(f64::max);
            stats.cells += 1;
            stats.uncertified_cells += u64::from(!solution.certified);
            stats.missing_thermal_roots += u64::from(a.is_none()) + u64::from(i.is_none());
            stats.unstable_mechanical_cells += u64::from(mechanical_sigma.is_some_and(|s| s > 0.0));
            stats.add_solve(&solution.stats);
            per_strip[strip].push(Cell {
                speed_index: k as u32,
                hot_spots: n,
                certified: solution.certified,
                anti_phase: a.map(|s| [s.re, s.im]),
                in_phase: i.map(|s| [s.re, s.im]),
                mechanical_sigma,
            });
        }
    }
    UnitResult { index, cells: per_strip.concat(), stats }
}
