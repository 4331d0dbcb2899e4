//! The disc temperature model of Section 2 (docs/model.md §4): an explicit
//! finite-difference solution of the 1-D heat equation through the disc
//! thickness, heated under the pads for 1/6 of every revolution and cooled by
//! rotating-disc convection and radiation for the other 5/6; from it the mean
//! temperature (Eq. 7), the thickness (Eq. 8) and the expansion and
//! shrinkage rates α, β (Eq. 9) that enter the delay model.
//!
//! # The scheme
//! Nodes i = 0..=n (n = [`ThermalParams::n_elements`]); 0 and n are ghost
//! nodes, 1 (inner face) and n−1 (outer face) the surfaces, Δz = H/(n−2).
//! Every step applies Eq. 5, T_i ← T_i + κΔt/Δz²·(T_{i+1} − 2T_i + T_{i−1}),
//! at i = 1..n−1, after setting the ghosts from the face flux q (Eq. 1 by a
//! central difference): T_0 = T_2 + 2Δz q/λ, T_n = T_{n−2} + 2Δz q/λ. Under
//! the pad q = q_in = μFrω/A (Eq. 2, times a per-face factor); in air
//! q = −q_out(T_s), q_out = h(T_s − T∞) + εσ_SB(T_s⁴ − T∞⁴),
//! h = f(Pr)·λ0·√(ω/ν0), evaluated at the face temperature at the start of
//! the step. T = T∞ everywhere at t = 0. Δt = T/M with M a multiple of 6, so
//! each revolution is M/6 heating steps followed by 5M/6 cooling steps; Eq. 6
//! (Δt ≤ Δz²/(2κ)) is enforced.
//!
//! # The thickness u of Eq. 9
//! By default ([`ThicknessMeasure::Eq8`]) u is the disc thickness H' of
//! Eq. 8, H' = (T_ave − T∞)·H·a + H, with T_ave the plain node mean of Eq. 7
//! over nodes 1..n−1: the paper's chain Eq. 7 → 8 → 9 (T∞ = 293 K is the
//! reference temperature of Eq. 8). Revolution k enters the pad at step kM:
//! u_in is sampled there, before the first heating step is applied; u_out
//! right after the last heating step (step kM + M/6); u'_in is the next
//! revolution's u_in (step (k+1)M). α = u_out/u_in, β = u'_in/u_out.
//!
//! Eq. 7 gives the two face nodes full weight although each holds only half
//! a cell, so the swing of the surface temperature (hotter at pad exit than
//! at entry, by tens of K) adds to α − 1 and, as the heat soaks inwards in
//! the air, to 1 − β: at ω = 251 rad/s α − 1 ≈ 9.4e-6 (of which 6.7e-6 is the
//! heat of the pad pass) and β − 1 ≈ −2.8e-6 (of which only −6.5e-8 is heat
//! lost to the air); β < 1 even with no cooling at all. The alternative
//! [`ThicknessMeasure::HeatContent`] measures u by the stored heat
//! (trapezoidal weights), which makes α − 1 exactly the heat of a pad pass
//! and 1 − β exactly the cooling loss, both independent of Δt to ~0.2 %.
//!
//! # Energy bookkeeping
//! With the ghost-node boundary, Eq. 5 conserves the trapezoidal sum
//! ρcΔz·Σ_{i=1}^{n−1} w_i (T_i − T∞), w_1 = w_{n−1} = ½, w_i = 1 otherwise,
//! exactly (the interior fluxes telescope): it equals the heat in minus the
//! heat lost, Σ_steps Δt (q_inner + q_outer), up to rounding. The relative
//! residual is reported as [`ThermalHistory::energy_error`] and is below
//! [`ENERGY_TOLERANCE`].
//!
//! # Speed
//! The stencil runs over contiguous `Vec<f64>` buffers swapped each step, as
//! equal-length slice zips (no bounds checks, vectorised), with no allocation
//! per step. When both faces are heated alike the field is mirror-symmetric
//! and only half the grid is stepped; because Eq. 5 is evaluated as
//! T_i + r((T_{i−1} + T_{i+1}) − 2T_i) and IEEE addition commutes, the full
//! grid is symmetric bit for bit, so the half grid gives identical
//! temperatures. [`rates_at`] keeps no per-step series.
//!
//! This crate does no I/O.

mod error;
mod rates;
mod run;
mod solver;

use judder_model::{ThermalParams, ThermalRates};

pub use error::ThermalError;
pub use rates::{rates_at, rates_for_speeds};
pub use run::{MAX_TOTAL_STEPS, StepPlan, ThermalRun, convection_coefficient, heat_flux_in, loss_ratio};

use run::Fluxes;
use solver::{Observer, Problem};

/// Bound on |[`ThermalHistory::energy_error`]|: rounding of Eq. 5 accumulates
/// at most about ε·T per node and step, and the runs this crate is for
/// (≤ 1e6 steps) stay orders of magnitude below 1e-9 (a 10 s run at
/// ω = 251 rad/s: ~1e-15).
pub const ENERGY_TOLERANCE: f64 = 1e-9;

/// The state of the disc at one time step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Time t, s.
    pub t_s: f64,
    /// Inner face temperature T_1, K (Fig. 2).
    pub surface_inner_k: f64,
    /// Outer face temperature T_{n−1}, K.
    pub surface_outer_k: f64,
    /// Mean temperature T_ave = Σ_{i=1}^{n−1} T_i/(n−1), K (Eq. 7, Fig. 3).
    pub mean_k: f64,
    /// Thickness H' = (T_ave − T∞)·H·a + H, m (Eq. 8, Fig. 4).
    pub thickness_m: f64,
}

/// One complete revolution: the thicknesses at pad entry and exit and the
/// rates of Eq. 9.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Revolution {
    /// Revolution index k, from 0.
    pub index: u64,
    /// Time of pad entry t = kT, s.
    pub t_entry_s: f64,
    /// Thickness u just before the pad, before the first heating step, m
    /// (H' of Eq. 8 unless the run asks for another [`ThicknessMeasure`]).
    pub u_in_m: f64,
    /// Thickness u just after the last heating step, m.
    pub u_out_m: f64,
    /// Expansion rate α = u_out/u_in (Eq. 9), dimensionless, > 1.
    pub alpha: f64,
    /// Shrinkage rate β = u'_in/u_out (Eq. 9), u'_in the next revolution's
    /// u_in, dimensionless, < 1.
    pub beta: f64,
}

impl Revolution {
    /// α and β of this revolution.
    pub fn rates(&self) -> ThermalRates {
        ThermalRates { alpha: self.alpha, beta: self.beta }
    }
}

/// The result of [`simulate`]: the step used, the fluxes, the per-step
/// series, the per-revolution rates and the energy balance.
#[derive(Debug, Clone, PartialEq)]
pub struct ThermalHistory {
    /// Angular speed ω, rad/s.
    pub omega_rad_s: f64,
    /// Node spacing Δz = H/(n−2), m.
    pub dz_m: f64,
    /// Time step Δt = T/M, s.
    pub dt_s: f64,
    /// Stability bound of Eq. 6, Δz²/(2κ), s.
    pub dt_max_s: f64,
    /// Steps per revolution M (a multiple of 6).
    pub steps_per_rev: u64,
    /// The smallest multiple of 6 meeting Eq. 6.
    pub min_steps_per_rev: u64,
    /// Time steps taken.
    pub total_steps: u64,
    /// Pad heat flux q_in = μFrω/A of Eq. 2 for the unscaled pad, W/m²
    /// (each face gets its heating factor times this).
    pub q_in_w_m2: f64,
    /// Convection coefficient h = f(Pr)·λ0·√(ω/ν0), W/(m²·K).
    pub h_w_m2k: f64,
    /// Cooling-loss ratio q_out(T_w)/q_in, dimensionless fraction
    /// (0.00395 at ω = 251 rad/s; see [`loss_ratio`]).
    pub loss_ratio: f64,
    /// Heat that entered through both faces, Σ Δt·q_in, J/m².
    pub heat_in_j_m2: f64,
    /// Heat lost by cooling through both faces, Σ Δt·q_out, J/m².
    pub heat_lost_j_m2: f64,
    /// Heat stored at the end, ρcΔz·Σ w_i (T_i − T∞) with trapezoidal
    /// weights (½ at the two faces, 1 inside), J/m².
    pub stored_j_m2: f64,
    /// (stored − (in − lost)) / (in + lost), dimensionless; its magnitude is
    /// below [`ENERGY_TOLERANCE`] (0 when no heat moved).
    pub energy_error: f64,
    /// Every complete revolution, in order.
    pub revolutions: Vec<Revolution>,
    /// The per-step series, decimated to a fixed stride within
    /// [`ThermalRun::max_samples`]; always holds t = 0 and the last step.
    pub samples: Vec<Sample>,
}

impl ThermalHistory {
    /// The state after the last step.
    pub fn final_sample(&self) -> &Sample {
        self.samples.last().expect("the series always holds the last step")
    }

    /// The last complete revolution, if the run holds one.
    pub fn last_revolution(&self) -> Option<&Revolution> {
        self.revolutions.last()
    }

    /// α and β of the last complete revolution; an error if the run is
    /// shorter than one revolution.
    pub fn last_rates(&self) -> Result<ThermalRates, ThermalError> {
        self.last_revolution().map(Revolution::rates).ok_or(ThermalError::NoCompleteRevolution {
            duration_s: self.total_steps as f64 * self.dt_s,
            period_s: self.steps_per_rev as f64 * self.dt_s,
        })
    }
}

/// Runs the Section 2 model for one [`ThermalRun`], keeping the decimated
/// per-step series and every revolution.
pub fn simulate(params: &ThermalParams, run: &ThermalRun) -> Result<ThermalHistory, ThermalError> {
    let problem = Problem::new(params, run)?;
    let plan = problem.plan;
    let total = plan.total_steps;
    let budget = (run.max_samples as u64 - 2).max(1);
    let mut recorder = Recorder {
        stride: total.div_ceil(budget),
        end: total,
        next: 0,
        samples: Vec::with_capacity(run.max_samples.min(total as usize + 1)),
        revolutions: Vec::with_capacity(plan.complete_revolutions() as usize),
    };
    let outcome = problem.solve(total, &mut recorder)?;
    let residual = outcome.stored_j_m2 - (outcome.heat_in_j_m2 - outcome.heat_lost_j_m2);
    let scale = outcome.heat_in_j_m2 + outcome.heat_lost_j_m2;
    Ok(ThermalHistory {
        omega_rad_s: run.omega_rad_s,
        dz_m: plan.dz_m,
        dt_s: plan.dt_s,
        dt_max_s: plan.dt_max_s,
        steps_per_rev: plan.steps_per_rev,
        min_steps_per_rev: plan.min_steps_per_rev,
        total_steps: total,
        q_in_w_m2: heat_flux_in(params, run.omega_rad_s),
        h_w_m2k: problem.fluxes.h,
        loss_ratio: loss_ratio(params, run.omega_rad_s),
        heat_in_j_m2: outcome.heat_in_j_m2,
        heat_lost_j_m2: outcome.heat_lost_j_m2,
        stored_j_m2: outcome.stored_j_m2,
        energy_error: if scale > 0.0 { residual / scale } else { residual },
        revolutions: recorder.revolutions,
        samples: recorder.samples,
    })
}

impl<'a> Problem<'a> {
    /// Validates and resolves a run.
    pub(crate) fn new(params: &'a ThermalParams, run: &ThermalRun) -> Result<Self, ThermalError> {
        let plan = run.plan(params)?;
        Ok(Self {
            params,
            plan,
            fluxes: Fluxes::new(params, run),
            symmetric: run.heating_inner == run.heating_outer,
            measure: run.thickness,
        })
    }
}

/// Keeps every `stride`-th sample, the last step, and every revolution.
struct Recorder {
    stride: u64,
    end: u64,
    next: u64,
    samples: Vec<Sample>,
    revolutions: Vec<Revolution>,
}

impl Observer for Recorder {
    fn next_sample(&self) -> u64 {
        self.next
    }

    fn sample(&mut self, sample: Sample) {
        self.samples.push(sample);
        self.next = if self.next >= self.end { u64::MAX } else { (self.next + self.stride).min(self.end) };
    }

    fn revolution(&mut self, revolution: Revolution) {
        self.revolutions.push(revolution);
    }
}

/// How the disc thickness u of Eq. 9 is measured from the node temperatures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ThicknessMeasure {
    /// H' of Eq. 8, (T_ave − T∞)·H·a + H, with T_ave the node mean of Eq. 7
    /// (faces at full weight): the paper's chain Eq. 7 → 8 → 9.
    #[default]
    Eq8,
    /// H + a·Δz·Σ_{i=1}^{n−1} w_i (T_i − T∞) with trapezoidal weights
    /// (½ at the faces): the thickness implied by the stored heat, which the
    /// scheme conserves exactly. α − 1 is then the heat of one pad pass and
    /// 1 − β the heat lost to the air, with no share of the face swing.
    HeatContent,
}
