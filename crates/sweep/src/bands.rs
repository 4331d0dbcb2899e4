//! Unstable speed bands, their edges (critical speeds) and growth peaks of
//! each tracked thermal branch, refined between grid speeds.
//!
//! Between grid speeds a branch is probed by a full certified strip solve at
//! the intermediate speed (seeded by interpolating the neighbouring grid
//! roots) and the root carrying the branch's label is taken: exactly what
//! `judder roots` reports at that speed. In the thermal-rates mode α and β
//! are interpolated linearly between grid speeds.

use std::f64::consts::TAU;

use judder_det::Branch;
use judder_model::ThermalRates;
use judder_results::{Band, BandStats, Cell, Interval, Peak};
use num_complex::Complex64;
use rayon::prelude::*;

use crate::SweepDefinition;
use crate::compute::solve_cell;
use crate::onedim::{brent_zero, golden_max};

/// The root of a cell's thermal branch as a complex number.
fn root(cell: &Cell, branch: Branch) -> Option<Complex64> {
    cell.root(branch).map(|[re, im]| Complex64::new(re, im))
}

/// Band edges are refined until the bracket is below this, Hz; σ at an edge
/// is then zero to ~1e-12.
pub const EDGE_TOLERANCE_HZ: f64 = 1e-9;
/// Peaks are refined to an interval of this width, Hz.
pub const PEAK_TOLERANCE_HZ: f64 = 1e-6;
/// The thermal branches, in output order.
pub const THERMAL_BRANCHES: [Branch; 2] = [Branch::AntiPhase, Branch::InPhase];

/// The grid, assembled: `cells[strip][speed]`, strips in the sweep's order.
pub struct Grid<'a> {
    /// The sweep.
    pub def: &'a SweepDefinition,
    /// α, β per grid speed.
    pub rates: &'a [ThermalRates],
    /// Cells per strip, ordered by speed index.
    pub cells: Vec<Vec<Cell>>,
}

impl Grid<'_> {
    fn rates_at(&self, speed: f64) -> ThermalRates {
        let speeds = self.def.speeds();
        if speeds.len() < 2 {
            return self.rates[0];
        }
        let k = speeds.count_at_or_below(speed).clamp(1, speeds.len() - 1);
        let (f0, f1) = (speeds.at(k - 1), speeds.at(k));
        let t = ((speed - f0) / (f1 - f0)).clamp(0.0, 1.0);
        let (r0, r1) = (self.rates[k - 1], self.rates[k]);
        ThermalRates { alpha: r0.alpha + t * (r1.alpha - r0.alpha), beta: r0.beta + t * (r1.beta - r0.beta) }
    }

    /// The root of `branch` in strip `n` at any speed in [f_k, f_{k+1}],
    /// seeded from the grid roots at k and k + 1.
    fn probe(
        &self,
        n: u32,
        branch: Branch,
        speed: f64,
        (f0, s0): (f64, Complex64),
        (f1, s1): (f64, Complex64),
    ) -> Option<Complex64> {
        let t = (speed - f0) / (f1 - f0);
        let hint = s0 + (s1 - s0) * t;
        let strip = solve_cell(self.def, speed, self.rates_at(speed), n, &[hint]);
        if !strip.certified() {
            return None;
        }
        strip.branch(branch).map(|r| r.s)
    }
}

/// Bands of every (hot-spot number, branch), ordered by N then branch.
pub fn analyse(grid: &Grid) -> (Vec<Band>, BandStats) {
    let jobs: Vec<(usize, Branch)> =
        (0..grid.cells.len()).flat_map(|i| THERMAL_BRANCHES.map(|b| (i, b))).collect();
    let results: Vec<(Band, BandStats)> = jobs.par_iter().map(|&(i, b)| analyse_branch(grid, i, b)).collect();
    let mut stats = BandStats::default();
    let bands = results
        .into_iter()
        .map(|(band, s)| {
            stats.add(&s);
            band
        })
        .collect();
    (bands, stats)
}

fn analyse_branch(grid: &Grid, strip: usize, branch: Branch) -> (Band, BandStats) {
    let n = grid.def.hot_spots()[strip];
    let speeds = grid.def.speeds();
    let series: Vec<Option<Complex64>> = grid.cells[strip].iter().map(|c| root(c, branch)).collect();
    let mut stats = BandStats::default();
    let growth = |f: f64, s: Complex64| s.re * TAU * f;

    // Continuity of the branch along speed.
    let other = match branch {
        Branch::AntiPhase => Branch::InPhase,
        _ => Branch::AntiPhase,
    };
    for k in 1..series.len() {
        if !continuous_step(grid, strip, branch, other, k) {
            stats.branch_discontinuities += 1;
        }
    }

    // Present points (index, speed, root).
    let points: Vec<(usize, f64, Complex64)> =
        series.iter().enumerate().filter_map(|(k, s)| s.map(|s| (k, speeds.at(k), s))).collect();
    let mut unstable = Vec::new();
    if let Some(&(first, _, s)) = points.first() {
        let mut open = (s.re > 0.0).then_some(if first == 0 { None } else { Some(speeds.at(first)) });
        for w in points.windows(2) {
            let ((_, f0, s0), (_, f1, s1)) = (w[0], w[1]);
            if (s0.re > 0.0) == (s1.re > 0.0) {
                continue;
            }
            let edge = brent_zero(
                |f| grid.probe(n, branch, f, (f0, s0), (f1, s1)).map(|s| s.re),
                f0,
                f1,
                s0.re,
                s1.re,
                EDGE_TOLERANCE_HZ,
            );
            let Ok(edge) = edge else {
                stats.unrefined += 1;
                continue;
            };
            stats.edges += 1;
            if s1.re > 0.0 {
                open = Some(Some(edge));
            } else if let Some(from) = open.take() {
                unstable.push(Interval { from_hz: from, to_hz: Some(edge) });
            } else {
                // Became stable without having been seen unstable (a failed
                // edge before): the interval's start is unknown.
                stats.unrefined += 1;
            }
        }
        if let Some(from) = open {
            let last = points.last().map_or(0, |p| p.0);
            let to_hz = if last + 1 == speeds.len() { None } else { Some(speeds.at(last)) };
            unstable.push(Interval { from_hz: from, to_hz });
        }
    }

    // Interior local maxima of the growth, refined by golden section.
    let mut peaks = Vec::new();
    for w in points.windows(3) {
        let ((_, fa, sa), (_, fb, sb), (_, fc, sc)) = (w[0], w[1], w[2]);
        let (ga, gb, gc) = (growth(fa, sa), growth(fb, sb), growth(fc, sc));
        if !(gb > ga && gb >= gc) {
            continue;
        }
        let probe = |f: f64| {
            let (left, right) = if f <= fb { ((fa, sa), (fb, sb)) } else { ((fb, sb), (fc, sc)) };
            grid.probe(n, branch, f, left, right)
        };
        match golden_max(|f| probe(f).map(|s| growth(f, s)), fa, fc, PEAK_TOLERANCE_HZ) {
            Ok((f, g)) if g >= gb => {
                let s = probe(f).expect("the probe succeeded at this speed a moment ago");
                peaks.push(Peak { speed_hz: f, growth_per_s: g, frequency_hz: s.im * f });
            }
            // Not unimodal on the bracket or a failed probe: keep the grid point.
            Ok(_) => peaks.push(Peak { speed_hz: fb, growth_per_s: gb, frequency_hz: sb.im * fb }),
            Err(_) => stats.unrefined += 1,
        }
    }
    let endpoints = [points.first(), points.last()].into_iter().flatten().map(|&(_, f, s)| Peak {
        speed_hz: f,
        growth_per_s: growth(f, s),
        frequency_hz: s.im * f,
    });
    let peak =
        peaks.iter().copied().chain(endpoints).max_by(|a, b| a.growth_per_s.total_cmp(&b.growth_per_s));
    (Band { hot_spots: n, branch: branch.name().to_owned(), unstable, peak, peaks }, stats)
}

/// Whether the branch's root at grid step k continues the one at k − 1:
/// within a quarter of the thermal pair's separation of the linear
/// prediction, checked on a grid 8× finer when the coarse step is in doubt.
fn continuous_step(grid: &Grid, strip: usize, branch: Branch, other: Branch, k: usize) -> bool {
    let cells = &grid.cells[strip];
    let speeds = grid.def.speeds();
    let (Some(s_prev), Some(s_now)) = (root(&cells[k - 1], branch), root(&cells[k], branch)) else {
        return true;
    };
    let predicted = match cells.get(k.wrapping_sub(2)).and_then(|c| root(c, branch)) {
        Some(s_prev2) if k >= 2 => {
            s_prev
                + (s_prev - s_prev2)
                    * ((speeds.at(k) - speeds.at(k - 1)) / (speeds.at(k - 1) - speeds.at(k - 2)))
        }
        _ => s_prev,
    };
    let separation = root(&cells[k], other).map_or(f64::INFINITY, |o| (o - s_now).norm());
    if (s_now - predicted).norm() <= 0.25 * separation {
        return true;
    }
    // Re-track on a finer grid between the two speeds.
    let n = grid.def.hot_spots()[strip];
    let sub_steps = 8;
    let (f0, f1) = (speeds.at(k - 1), speeds.at(k));
    let mut history = vec![(f0, s_prev)];
    for j in 1..=sub_steps {
        let f = f0 + (f1 - f0) * j as f64 / sub_steps as f64;
        let strip_solution = solve_cell(grid.def, f, grid.rates_at(f), n, &[history[history.len() - 1].1]);
        let (Some(s), Some(o)) = (strip_solution.branch(branch), strip_solution.branch(other)) else {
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
