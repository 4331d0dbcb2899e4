//! The explicit finite-difference solver of docs/model.md §4: the node buffers,
//! the Eq. 5 stencil, the ghost-node flux boundary, and the revolution loop
//! that samples u_in, u_out.

use judder_model::ThermalParams;

use crate::run::{Fluxes, StepPlan};
use crate::{Revolution, Sample, ThermalError, ThicknessMeasure};

/// Temperatures of the grid, two buffers swapped every step.
///
/// Full layout: nodes 0..=n, ghosts 0 and n, faces 1 and n−1. Half layout
/// (used when both faces are heated alike, so the field is mirror-symmetric,
/// T_i = T_{n−i}): nodes 0..=⌊n/2⌋ plus one mirror node holding the value of
/// the node across the mid-plane. With Eq. 5 written as
/// T_i + r((T_{i−1} + T_{i+1}) − 2T_i), the full-grid field is mirror-symmetric
/// bit for bit (IEEE addition commutes), so the half layout gives exactly the
/// same temperatures for half the work.
#[derive(Debug, Clone)]
pub(crate) struct Slab {
    cur: Vec<f64>,
    next: Vec<f64>,
    /// Number of elements n of Table 1.
    n: usize,
    /// Index of the node copied into the last (mirror) entry, half layout.
    mirror: Option<usize>,
    /// Mesh ratio r = κΔt/Δz².
    r: f64,
    /// 2Δz/λ, m·K/W: ghost-node offset per unit flux (Eq. 1, central difference).
    gain: f64,
    /// T∞, K.
    t_inf: f64,
}

impl Slab {
    /// T = T∞ at every node (assumption (6) of Section 2).
    pub fn new(params: &ThermalParams, plan: &StepPlan, symmetric: bool) -> Self {
        let n = params.n_elements;
        let (len, mirror) = if symmetric {
            if n % 2 == 1 {
                // Mid-plane between nodes (n−1)/2 and (n+1)/2.
                (n.div_ceil(2) + 1, Some((n - 1) / 2))
            } else {
                // Mid-plane at node n/2; node n/2+1 mirrors n/2−1.
                (n / 2 + 2, Some(n / 2 - 1))
            }
        } else {
            (n + 1, None)
        };
        let t_inf = params.ambient_temperature;
        Self {
            cur: vec![t_inf; len],
            next: vec![t_inf; len],
            n,
            mirror,
            r: plan.mesh_ratio,
            gain: 2.0 * plan.dz_m / params.conductivity,
            t_inf,
        }
    }

    /// Inner face temperature T_1, K.
    #[inline]
    pub fn inner(&self) -> f64 {
        self.cur[1]
    }

    /// Outer face temperature T_{n−1}, K.
    #[inline]
    pub fn outer(&self) -> f64 {
        match self.mirror {
            Some(_) => self.cur[1],
            None => self.cur[self.n - 1],
        }
    }

    /// Σ_{i=1}^{n−1} (T_i − T∞), K: the sum of Eq. 7 less its ambient part.
    pub fn excess_sum(&self) -> f64 {
        let t_inf = self.t_inf;
        // Four partial sums: the sum is taken once per sample, and a single
        // accumulator would cost more than the time steps between samples.
        let sum = |nodes: &[f64]| {
            let mut lanes = [0.0; 4];
            let chunks = nodes.chunks_exact(4);
            let tail: f64 = chunks.remainder().iter().map(|&t| t - t_inf).sum();
            for chunk in chunks {
                for (lane, &t) in lanes.iter_mut().zip(chunk) {
                    *lane += t - t_inf;
                }
            }
            (lanes[0] + lanes[1]) + (lanes[2] + lanes[3]) + tail
        };
        match self.mirror {
            None => sum(&self.cur[1..self.n]),
            Some(_) if self.n % 2 == 1 => 2.0 * sum(&self.cur[1..=(self.n - 1) / 2]),
            Some(_) => 2.0 * sum(&self.cur[1..self.n / 2]) + (self.cur[self.n / 2] - t_inf),
        }
    }

    /// Trapezoidal excess Σ_{i=1}^{n−1} w_i (T_i − T∞), w = ½ at the faces
    /// and 1 inside, K: the quantity Eq. 5 with the ghost-node boundary
    /// conserves exactly, ρcΔz times it being the stored heat, J/m².
    pub fn trapezoid_excess(&self) -> f64 {
        self.excess_sum() - 0.5 * ((self.inner() - self.t_inf) + (self.outer() - self.t_inf))
    }

    /// Whether every node (ghosts excepted) is finite.
    pub fn is_finite(&self) -> bool {
        let last = self.cur.len() - 1;
        self.cur[1..last].iter().all(|t| t.is_finite())
    }

    /// `steps` heating steps: the fixed fluxes `q_inner`, `q_outer` (W/m²,
    /// positive into the faces) through the ghost nodes, then Eq. 5.
    pub fn heat(&mut self, steps: u64, q_inner: f64, q_outer: f64) {
        pulp::Arch::new().dispatch(Phase { slab: self, steps, cooling: None, q_inner, q_outer });
    }

    /// `steps` cooling steps: the loss q_out(T_s) of each face (explicit,
    /// at the face temperature of the step's start) through the ghost nodes,
    /// then Eq. 5. Returns Σ over the steps of q_out,inner + q_out,outer, W/m².
    pub fn cool(&mut self, steps: u64, fluxes: &Fluxes) -> f64 {
        pulp::Arch::new().dispatch(Phase {
            slab: self,
            steps,
            cooling: Some(fluxes),
            q_inner: 0.0,
            q_outer: 0.0,
        })
    }

    /// The steps of [`Self::heat`] (`cooling` None) or [`Self::cool`].
    #[inline(always)]
    fn run_phase(&mut self, steps: u64, cooling: Option<&Fluxes>, q_inner: f64, q_outer: f64) -> f64 {
        let mut lost = 0.0;
        match cooling {
            None => {
                let offset_inner = self.gain * q_inner;
                let offset_outer = self.gain * q_outer;
                for _ in 0..steps {
                    self.set_ghosts(offset_inner, offset_outer);
                    self.diffuse();
                }
            }
            Some(fluxes) => {
                for _ in 0..steps {
                    let q_inner = fluxes.cooling(self.inner());
                    let q_outer = match self.mirror {
                        Some(_) => q_inner,
                        None => fluxes.cooling(self.outer()),
                    };
                    self.set_ghosts(-self.gain * q_inner, -self.gain * q_outer);
                    self.diffuse();
                    lost += q_inner + q_outer;
                }
            }
        }
        lost
    }

    /// Ghost nodes from the boundary flux (Eq. 1 by a central difference):
    /// T_0 = T_2 + 2Δz q/λ, T_n = T_{n−2} + 2Δz q/λ; in the half layout the
    /// last entry mirrors the node across the mid-plane.
    #[inline(always)]
    fn set_ghosts(&mut self, offset_inner: f64, offset_outer: f64) {
        let cur = &mut self.cur[..];
        let last = cur.len() - 1;
        cur[0] = cur[2] + offset_inner;
        cur[last] = match self.mirror {
            Some(src) => cur[src],
            None => cur[last - 2] + offset_outer,
        };
    }

    /// One explicit step of Eq. 5 at every non-ghost node, then swap.
    #[inline(always)]
    fn diffuse(&mut self) {
        let r = self.r;
        let cur = &self.cur[..];
        let len = cur.len();
        let out = &mut self.next[1..len - 1];
        let left = &cur[..len - 2];
        let mid = &cur[1..len - 1];
        let right = &cur[2..];
        // Equal lengths, so the zip carries no bounds checks and vectorises.
        for (((o, &a), &b), &c) in out.iter_mut().zip(left).zip(mid).zip(right) {
            *o = b + r * ((a + c) - 2.0 * b);
        }
        std::mem::swap(&mut self.cur, &mut self.next);
    }
}

/// One phase of a revolution's steps, compiled for the instruction set pulp
/// finds at run time (AVX2 where the CPU has it, baseline x86-64 otherwise):
/// the stencil loop of [`Slab::diffuse`] is plain code that the compiler
/// vectorises to the width it is allowed. The operations and their order do
/// not change (no fused multiply-add without fast-math), so the
/// temperatures are the same bits on every CPU.
struct Phase<'a> {
    slab: &'a mut Slab,
    steps: u64,
    /// The losses of a cooling phase; None for heating.
    cooling: Option<&'a Fluxes>,
    /// Heating fluxes into the faces, W/m².
    q_inner: f64,
    q_outer: f64,
}

impl pulp::WithSimd for Phase<'_> {
    type Output = f64;

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _simd: S) -> f64 {
        self.slab.run_phase(self.steps, self.cooling, self.q_inner, self.q_outer)
    }
}

/// What the solver reports while it runs.
pub(crate) trait Observer {
    /// The next step index (> the current one) at which to call
    /// [`Observer::sample`]; `u64::MAX` for never.
    fn next_sample(&self) -> u64;
    /// The state after `step` steps (step 0: the initial state).
    fn sample(&mut self, sample: Sample);
    /// A complete revolution.
    fn revolution(&mut self, revolution: Revolution);
}

/// Heat bookkeeping of a run.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Outcome {
    /// Heat in through both faces, J/m².
    pub heat_in_j_m2: f64,
    /// Heat lost by cooling through both faces, J/m².
    pub heat_lost_j_m2: f64,
    /// ρcΔz Σ w_i (T_i − T∞), trapezoidal weights, J/m².
    pub stored_j_m2: f64,
}

/// Everything the solver needs, resolved.
pub(crate) struct Problem<'a> {
    pub params: &'a ThermalParams,
    pub plan: StepPlan,
    pub fluxes: Fluxes,
    /// Solve on the half grid (both faces heated alike).
    pub symmetric: bool,
    /// How u of Eq. 9 is measured.
    pub measure: ThicknessMeasure,
}

impl Problem<'_> {
    /// Thickness H' of Eq. 8 from the mean of Eq. 7, m.
    fn thickness(&self, slab: &Slab) -> f64 {
        let p = self.params;
        let excess = slab.excess_sum() / (p.n_elements - 1) as f64;
        excess * p.thickness * p.expansion_coefficient + p.thickness
    }

    /// The thickness u of Eq. 9 by the run's measure, m.
    fn u(&self, slab: &Slab) -> f64 {
        match self.measure {
            ThicknessMeasure::Eq8 => self.thickness(slab),
            ThicknessMeasure::HeatContent => {
                let p = self.params;
                let excess = slab.trapezoid_excess() / (p.n_elements - 2) as f64;
                excess * p.thickness * p.expansion_coefficient + p.thickness
            }
        }
    }

    fn sample(&self, slab: &Slab, step: u64) -> Sample {
        let p = self.params;
        Sample {
            t_s: step as f64 * self.plan.dt_s,
            surface_inner_k: slab.inner(),
            surface_outer_k: slab.outer(),
            mean_k: p.ambient_temperature + slab.excess_sum() / (p.n_elements - 1) as f64,
            thickness_m: self.thickness(slab),
        }
    }

    /// Runs `steps` steps (≤ the plan's total) from T = T∞, reporting to
    /// `observer`.
    pub fn solve<O: Observer>(&self, steps: u64, observer: &mut O) -> Result<Outcome, ThermalError> {
        let plan = &self.plan;
        let fluxes = &self.fluxes;
        let m = plan.steps_per_rev;
        let mut slab = Slab::new(self.params, plan, self.symmetric);
        let mut step = 0;
        let mut heating_steps = 0;
        let mut lost_flux = 0.0;
        if observer.next_sample() == 0 {
            observer.sample(self.sample(&slab, 0));
        }
        let diverged = |step: u64| ThermalError::Diverged { t_s: step as f64 * plan.dt_s };
        // Runs `count` steps of one phase, stopping at every sample step.
        let mut advance = |slab: &mut Slab, step: &mut u64, count: u64, heating: bool, observer: &mut O| {
            let end = *step + count;
            while *step < end {
                let chunk = (end - *step).min(observer.next_sample() - *step);
                if heating {
                    slab.heat(chunk, fluxes.q_in_inner, fluxes.q_in_outer);
                    heating_steps += chunk;
                } else {
                    lost_flux += slab.cool(chunk, fluxes);
                }
                *step += chunk;
                if *step == observer.next_sample() {
                    observer.sample(self.sample(slab, *step));
                }
            }
        };
        let mut previous: Option<(u64, f64, f64)> = None;
        for index in 0.. {
            // Entry of revolution `index`: u_in before its first heating step.
            let u_in = self.u(&slab);
            if !u_in.is_finite() || !slab.is_finite() {
                return Err(diverged(step));
            }
            if let Some((k, u_in_k, u_out_k)) = previous.take() {
                observer.revolution(Revolution {
                    index: k,
                    t_entry_s: (k * m) as f64 * plan.dt_s,
                    u_in_m: u_in_k,
                    u_out_m: u_out_k,
                    alpha: u_out_k / u_in_k,
                    beta: u_in / u_out_k,
                });
            }
            let remaining = steps - step;
            if remaining == 0 {
                break;
            }
            advance(&mut slab, &mut step, plan.heating_steps.min(remaining), true, observer);
            if remaining < plan.heating_steps {
                break;
            }
            // u_out right after the last heating step.
            let u_out = self.u(&slab);
            let cooling = (m - plan.heating_steps).min(steps - step);
            advance(&mut slab, &mut step, cooling, false, observer);
            if remaining < m {
                break;
            }
            previous = Some((index, u_in, u_out));
        }
        if !slab.is_finite() {
            return Err(diverged(step));
        }
        let p = self.params;
        let dz = plan.dz_m;
        Ok(Outcome {
            heat_in_j_m2: heating_steps as f64 * (fluxes.q_in_inner + fluxes.q_in_outer) * plan.dt_s,
            heat_lost_j_m2: lost_flux * plan.dt_s,
            stored_j_m2: p.density * p.specific_heat * dz * slab.trapezoid_excess(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{ThermalRun, simulate};

    /// Records every step.
    #[derive(Default)]
    struct Every {
        samples: Vec<Sample>,
        revolutions: Vec<Revolution>,
    }

    impl Observer for Every {
        fn next_sample(&self) -> u64 {
            self.samples.len() as u64
        }
        fn sample(&mut self, sample: Sample) {
            self.samples.push(sample);
        }
        fn revolution(&mut self, revolution: Revolution) {
            self.revolutions.push(revolution);
        }
    }

    fn solve(params: &ThermalParams, run: &ThermalRun, symmetric: bool) -> (Every, Outcome) {
        let problem = Problem { symmetric, ..Problem::new(params, run).unwrap() };
        let mut every = Every::default();
        let outcome = problem.solve(problem.plan.total_steps, &mut every).unwrap();
        (every, outcome)
    }

    /// The half grid gives the full grid's temperatures bit for bit, for odd
    /// and even n; sums (Eq. 7) agree to rounding.
    #[test]
    fn half_grid_equals_full_grid() {
        for n in [221, 220, 5, 4] {
            let params = ThermalParams { n_elements: n, ..ThermalParams::paper() };
            let run = ThermalRun::new(251.0, 0.3);
            let (full, full_outcome) = solve(&params, &run, false);
            let (half, half_outcome) = solve(&params, &run, true);
            assert_eq!(full.samples.len(), half.samples.len());
            for (f, h) in full.samples.iter().zip(&half.samples) {
                assert_eq!(f.surface_inner_k, h.surface_inner_k, "n = {n}, t = {}", f.t_s);
                assert_eq!(f.surface_outer_k, h.surface_outer_k, "n = {n}, t = {}", f.t_s);
                assert_eq!(f.surface_inner_k, f.surface_outer_k);
                assert!((f.mean_k - h.mean_k).abs() < 1e-11 * f.mean_k, "n = {n}");
            }
            for (f, h) in full.revolutions.iter().zip(&half.revolutions) {
                assert!((f.alpha - h.alpha).abs() < 1e-15 && (f.beta - h.beta).abs() < 1e-15, "n = {n}");
            }
            assert_eq!(full_outcome.heat_in_j_m2, half_outcome.heat_in_j_m2);
            assert_eq!(full_outcome.heat_lost_j_m2, half_outcome.heat_lost_j_m2);
            let stored = full_outcome.stored_j_m2;
            assert!((stored - half_outcome.stored_j_m2).abs() < 1e-12 * stored, "n = {n}");
        }
    }

    /// The phases compiled for the CPU (AVX2 where present) give the
    /// temperatures and losses of baseline scalar code bit for bit, on the
    /// full and the half grid.
    #[test]
    fn every_instruction_set_gives_the_same_temperatures() {
        use pulp::Simd as _;
        for (n, symmetric) in [(221, true), (221, false), (220, true), (7, false)] {
            let params = ThermalParams { n_elements: n, ..ThermalParams::paper() };
            let problem =
                Problem { symmetric, ..Problem::new(&params, &ThermalRun::new(251.0, 0.3)).unwrap() };
            let fluxes = &problem.fluxes;
            let mut dispatched = Slab::new(&params, &problem.plan, symmetric);
            let mut scalar = dispatched.clone();
            let (mut lost_dispatched, mut lost_scalar) = (0.0, 0.0);
            for _ in 0..20 {
                dispatched.heat(37, fluxes.q_in_inner, fluxes.q_in_outer);
                lost_dispatched += dispatched.cool(501, fluxes);
                let (q_inner, q_outer) = (fluxes.q_in_inner, fluxes.q_in_outer);
                pulp::Scalar.vectorize(Phase {
                    slab: &mut scalar,
                    steps: 37,
                    cooling: None,
                    q_inner,
                    q_outer,
                });
                lost_scalar += pulp::Scalar.vectorize(Phase {
                    slab: &mut scalar,
                    steps: 501,
                    cooling: Some(fluxes),
                    q_inner: 0.0,
                    q_outer: 0.0,
                });
            }
            let bits = |slab: &Slab| slab.cur.iter().map(|t| t.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&dispatched), bits(&scalar), "n = {n}, symmetric: {symmetric}");
            assert_eq!(lost_dispatched.to_bits(), lost_scalar.to_bits());
            assert!(dispatched.inner() > dispatched.t_inf + 1.0, "the faces were heated");
        }
    }

    /// With no pad heat (μ = 0) T = T∞ is an exact fixed point: nothing
    /// moves, α = β = 1 exactly.
    #[test]
    fn no_heat_no_change() {
        let params = ThermalParams { mu: 0.0, ..ThermalParams::paper() };
        let history = simulate(&params, &ThermalRun::new(251.0, 0.2)).unwrap();
        assert!(history.samples.iter().all(|s| s.mean_k == 293.0 && s.surface_inner_k == 293.0));
        assert!(history.revolutions.iter().all(|r| r.alpha == 1.0 && r.beta == 1.0));
        assert_eq!(history.energy_error, 0.0);
        assert_eq!(history.loss_ratio, f64::INFINITY);
    }

    /// Under a constant flux into one face and none out (no cooling), the
    /// temperature rises by exactly the heat put in, and the heated face
    /// reads hotter than the other. Measured by heat content the thickness
    /// then holds still in the air (β = 1); by Eq. 7/8 it seems to shrink,
    /// because the faces, weighted in full, cool as the heat soaks inwards.
    #[test]
    fn one_sided_heating_without_cooling() {
        let params = ThermalParams { emissivity: 0.0, convection_coefficient: 0.0, ..ThermalParams::paper() };
        let run = ThermalRun { heating_outer: 0.0, ..ThermalRun::new(251.0, 1.0) };
        let (every, outcome) = solve(&params, &run, false);
        assert_eq!(outcome.heat_lost_j_m2, 0.0);
        let plan = run.plan(&params).unwrap();
        let heating = plan.complete_revolutions() * plan.heating_steps
            + (plan.total_steps % plan.steps_per_rev).min(plan.heating_steps);
        let q_in = heat_flux_in_for_test(&params, 251.0);
        assert_eq!(outcome.heat_in_j_m2, heating as f64 * q_in * plan.dt_s);
        let residual = outcome.stored_j_m2 - outcome.heat_in_j_m2;
        assert!(residual.abs() < 1e-12 * outcome.heat_in_j_m2, "{residual}");
        let last = every.samples.last().unwrap();
        assert!(last.surface_inner_k > last.surface_outer_k + 10.0, "{last:?}");
        for r in &every.revolutions {
            assert!(r.alpha > 1.0 && r.beta < 1.0 - 1e-7, "{r:?}");
        }
        let by_heat = ThermalRun { thickness: ThicknessMeasure::HeatContent, ..run };
        let (every, _) = solve(&params, &by_heat, false);
        let rho_c_h = params.density * params.specific_heat * params.thickness;
        let pass = plan.heating_steps as f64 * q_in * plan.dt_s;
        for r in &every.revolutions {
            assert!((r.beta - 1.0).abs() < 1e-15, "{r:?}");
            let expected = params.expansion_coefficient * pass / rho_c_h * params.thickness / r.u_in_m;
            assert!((r.alpha - 1.0 - expected).abs() < 1e-15, "{r:?} vs {expected}");
        }
    }

    fn heat_flux_in_for_test(params: &ThermalParams, omega: f64) -> f64 {
        // Eq. 2 by hand: μFrω/A.
        params.mu * params.pad_force * params.friction_radius * omega / params.pad_area
    }

    /// u_in, u_out are the thicknesses at steps kM and kM + M/6 exactly,
    /// and α − 1 splits into the heat of one pad pass plus the face swing
    /// that Eq. 7's full face weights add (the identity Eq. 5 conserves).
    #[test]
    fn revolution_sampling_and_the_face_weight_of_eq_7() {
        let params = ThermalParams::paper();
        let run = ThermalRun::new(251.0, 0.5);
        let (every, _) = solve(&params, &run, true);
        let plan = run.plan(&params).unwrap();
        let (m, heat) = (plan.steps_per_rev as usize, plan.heating_steps as usize);
        assert_eq!(every.revolutions.len(), plan.complete_revolutions() as usize);
        let h = params.thickness;
        let a = params.expansion_coefficient;
        let n1 = (params.n_elements - 1) as f64;
        let rho_c_dz = params.density * params.specific_heat * plan.dz_m;
        for r in &every.revolutions {
            let k = r.index as usize;
            let entry = &every.samples[k * m];
            let exit = &every.samples[k * m + heat];
            let next = &every.samples[(k + 1) * m];
            assert_eq!(r.t_entry_s, entry.t_s);
            assert_eq!(r.u_in_m, entry.thickness_m);
            assert_eq!(r.u_out_m, exit.thickness_m);
            assert_eq!(r.beta, next.thickness_m / r.u_out_m);
            // (u_out − u_in)/(H a) = ΔT_ave = [Q/(ρcΔz) + ½ΔT_1 + ½ΔT_{n−1}]/(n−1).
            let pass = 2.0 * heat as f64 * heat_flux_in_for_test(&params, 251.0) * plan.dt_s;
            let swing = 0.5
                * ((exit.surface_inner_k - entry.surface_inner_k)
                    + (exit.surface_outer_k - entry.surface_outer_k));
            let predicted = (pass / rho_c_dz + swing) / n1;
            let actual = (r.u_out_m - r.u_in_m) / (h * a);
            assert!((actual - predicted).abs() < 1e-9, "{actual} vs {predicted}");
            assert!(swing > 0.0);
        }
    }

    /// Sampled one step late (after the first heating step), β exceeds 1
    /// when u measures the heat content: the artefact docs/model.md §4 warns of,
    /// and why u_in is taken before that step. (By Eq. 7/8 the face swing
    /// hides it in the first revolutions.)
    #[test]
    fn sampling_one_step_late_breaks_beta() {
        let params = ThermalParams::paper();
        let run = ThermalRun { thickness: ThicknessMeasure::HeatContent, ..ThermalRun::new(251.0, 0.5) };
        let (every, _) = solve(&params, &run, true);
        let m = run.plan(&params).unwrap().steps_per_rev as usize;
        let heat = m / 6;
        // Heat-content thickness from a sample: the trapezoidal excess is the
        // Eq. 7 excess less half of each face's.
        let n = params.n_elements as f64;
        let u = |step: usize| {
            let s = &every.samples[step];
            let excess = (n - 1.0) * (s.mean_k - 293.0)
                - 0.5 * ((s.surface_inner_k - 293.0) + (s.surface_outer_k - 293.0));
            params.thickness * (1.0 + params.expansion_coefficient * excess / (n - 2.0))
        };
        for (k, r) in every.revolutions.iter().enumerate() {
            assert!((u(k * m) / r.u_in_m - 1.0).abs() < 1e-14, "{k}");
            assert!((u(k * m + heat) / r.u_out_m - 1.0).abs() < 1e-14, "{k}");
            assert!(r.alpha > 1.0 && r.beta < 1.0, "{r:?}");
            let late_beta = u((k + 1) * m + 1) / u(k * m + heat + 1);
            assert!(late_beta > 1.0, "revolution {k}: {late_beta}");
        }
    }
}
