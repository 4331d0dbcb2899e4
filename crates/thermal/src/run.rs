//! The run configuration, its step plan (Δt, M, Eq. 6) and the surface fluxes
//! (Eqs. 1–2 and the cooling law of docs/model.md §4).

use std::f64::consts::PI;

use judder_model::ThermalParams;

use crate::{ThermalError, ThicknessMeasure};

/// Most time steps one run may take (2³⁰ ≈ 1.07e9, about a minute of CPU
/// for the paper's grid). A 10 s braking at the default step takes ~4e4.
pub const MAX_TOTAL_STEPS: u64 = 1 << 30;

/// One thermal run: the operating point and the numerical choices.
///
/// The physical problem (Table 1) is [`ThermalParams`]; this struct only
/// says how fast the disc turns, for how long, with which time step, and how
/// the pad heat is shared between the faces.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThermalRun {
    /// Angular speed of the disc ω, rad/s, > 0 (the paper's Section 2
    /// example: 251). Constant over the run.
    pub omega_rad_s: f64,
    /// Duration of the braking t_end, s, > 0 (Figs. 2–4: 10). The run takes
    /// every whole time step with t ≤ t_end (to 1e-9 of a step).
    pub duration_s: f64,
    /// Refinement factor K ≥ 1: the default M is K times the smallest
    /// multiple of 6 that meets Eq. 6 (default [`ThermalRun::DEFAULT_REFINE`]).
    /// Ignored when `steps_per_rev` is given.
    pub refine: u32,
    /// Explicit steps per revolution M (a positive multiple of 6); `None`
    /// for the default K·M_min. A value violating Eq. 6 is an error.
    pub steps_per_rev: Option<u64>,
    /// Scale factor on the pad heat flux q_in into the inner face (node 1),
    /// dimensionless, finite and ≥ 0; 1 is the paper's symmetric pad pair.
    pub heating_inner: f64,
    /// Scale factor on the pad heat flux q_in into the outer face (node
    /// n−1), dimensionless, finite and ≥ 0; 1 is the paper's symmetric pair.
    pub heating_outer: f64,
    /// Most samples kept of the per-step series by [`crate::simulate`],
    /// ≥ 2: the series is decimated to a fixed stride and always holds the
    /// first (t = 0) and the last step. Default
    /// [`ThermalRun::DEFAULT_MAX_SAMPLES`].
    pub max_samples: usize,
    /// How the thickness u of Eq. 9 is measured (default
    /// [`ThicknessMeasure::Eq8`], the paper's).
    pub thickness: ThicknessMeasure,
}

impl ThermalRun {
    /// Default refinement factor K (issue 4): four times the smallest stable M.
    pub const DEFAULT_REFINE: u32 = 4;
    /// Default sample budget of the per-step series (the CLI's `thermal.csv`).
    pub const DEFAULT_MAX_SAMPLES: usize = 20_000;

    /// A run at angular speed `omega_rad_s` (rad/s) for `duration_s` (s),
    /// with the default step (K = 4), symmetric heating and the default
    /// sample budget. Not validated: see [`ThermalRun::validate`].
    pub fn new(omega_rad_s: f64, duration_s: f64) -> Self {
        Self {
            omega_rad_s,
            duration_s,
            refine: Self::DEFAULT_REFINE,
            steps_per_rev: None,
            heating_inner: 1.0,
            heating_outer: 1.0,
            max_samples: Self::DEFAULT_MAX_SAMPLES,
            thickness: ThicknessMeasure::Eq8,
        }
    }

    /// As [`ThermalRun::new`], the speed given as a rotation frequency f in
    /// Hz (ω = 2πf); a non-positive or non-finite f is an error.
    pub fn at_speed_hz(speed_hz: f64, duration_s: f64) -> Result<Self, ThermalError> {
        if !(speed_hz.is_finite() && speed_hz > 0.0) {
            return Err(ThermalError::Speed(speed_hz));
        }
        Ok(Self::new(2.0 * PI * speed_hz, duration_s))
    }

    /// The same run with refinement factor `refine`.
    pub fn with_refine(self, refine: u32) -> Self {
        Self { refine, ..self }
    }

    /// Rotation frequency f = ω/(2π), Hz.
    pub fn speed_hz(&self) -> f64 {
        self.omega_rad_s / (2.0 * PI)
    }

    /// Revolution period T = 2π/ω, s.
    pub fn period_s(&self) -> f64 {
        2.0 * PI / self.omega_rad_s
    }

    /// Checks the fields that do not depend on the parameters: ω and the
    /// duration positive and finite, K ≥ 1, M (if given) a positive multiple
    /// of 6, heating factors finite and ≥ 0, at least 2 samples.
    pub fn validate(&self) -> Result<(), ThermalError> {
        if !(self.omega_rad_s.is_finite() && self.omega_rad_s > 0.0) {
            return Err(ThermalError::Omega(self.omega_rad_s));
        }
        if !(self.duration_s.is_finite() && self.duration_s > 0.0) {
            return Err(ThermalError::Duration(self.duration_s));
        }
        if self.refine == 0 {
            return Err(ThermalError::Refine(self.refine));
        }
        if let Some(m) = self.steps_per_rev
            && (m == 0 || m % 6 != 0)
        {
            return Err(ThermalError::StepsPerRev(m));
        }
        for (face, value) in [("inner", self.heating_inner), ("outer", self.heating_outer)] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(ThermalError::HeatingFactor { face, value });
            }
        }
        if self.max_samples < 2 {
            return Err(ThermalError::MaxSamples(self.max_samples));
        }
        Ok(())
    }

    /// Validates the parameters and the run and resolves the time step.
    pub fn plan(&self, params: &ThermalParams) -> Result<StepPlan, ThermalError> {
        params.validate()?;
        self.validate()?;
        StepPlan::new(params, self)
    }
}

/// The resolved grid and time step of one run (docs/model.md §4, Eq. 6).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepPlan {
    /// Node spacing Δz = H/(n−2), m (faces at nodes 1 and n−1).
    pub dz_m: f64,
    /// Revolution period T = 2π/ω, s.
    pub period_s: f64,
    /// Stability bound of Eq. 6, Δz²/(2κ), s.
    pub dt_max_s: f64,
    /// The smallest multiple of 6 with T/M ≤ Δz²/(2κ).
    pub min_steps_per_rev: u64,
    /// Steps per revolution M in use (a multiple of 6).
    pub steps_per_rev: u64,
    /// Heating steps per revolution, M/6 (the pad covers 1/6 of the
    /// circumference, assumption (4) of Section 2).
    pub heating_steps: u64,
    /// Time step Δt = T/M, s.
    pub dt_s: f64,
    /// Mesh ratio κΔt/Δz², dimensionless, ≤ ½ by Eq. 6.
    pub mesh_ratio: f64,
    /// Time steps of the run: every whole step with t ≤ duration.
    pub total_steps: u64,
}

impl StepPlan {
    fn new(params: &ThermalParams, run: &ThermalRun) -> Result<Self, ThermalError> {
        let kappa = params.diffusivity();
        let dz_m = params.thickness / (params.n_elements - 2) as f64;
        let dt_max_s = dz_m * dz_m / (2.0 * kappa);
        let period_s = run.period_s();
        let limit = MAX_TOTAL_STEPS as f64;
        let too_many = |steps: f64, m: f64| ThermalError::TooManySteps { steps, steps_per_rev: m, limit };
        let sixths = (period_s / (6.0 * dt_max_s)).ceil();
        if sixths.is_nan() || sixths * 6.0 > limit {
            return Err(too_many(run.duration_s / dt_max_s, sixths * 6.0));
        }
        // The smallest multiple of 6 meeting Eq. 6, robust to the rounding of
        // the ceil above.
        let mut min_steps_per_rev = 6 * (sixths as u64).max(1);
        while min_steps_per_rev > 6 && period_s / (min_steps_per_rev - 6) as f64 <= dt_max_s {
            min_steps_per_rev -= 6;
        }
        while period_s / min_steps_per_rev as f64 > dt_max_s {
            min_steps_per_rev += 6;
        }
        let steps_per_rev = match run.steps_per_rev {
            Some(m) => m,
            None => min_steps_per_rev
                .checked_mul(u64::from(run.refine))
                .filter(|&m| m as f64 <= limit)
                .ok_or_else(|| too_many(f64::INFINITY, min_steps_per_rev as f64 * f64::from(run.refine)))?,
        };
        let dt_s = period_s / steps_per_rev as f64;
        if dt_s > dt_max_s {
            return Err(ThermalError::Unstable { steps_per_rev, dt_s, dt_max_s, min_steps_per_rev });
        }
        let steps = (run.duration_s / dt_s + 1e-9).floor();
        if steps > limit {
            return Err(too_many(steps, steps_per_rev as f64));
        }
        let total_steps = steps as u64;
        if total_steps == 0 {
            return Err(ThermalError::TooShort { duration_s: run.duration_s, dt_s });
        }
        Ok(Self {
            dz_m,
            period_s,
            dt_max_s,
            min_steps_per_rev,
            steps_per_rev,
            heating_steps: steps_per_rev / 6,
            dt_s,
            mesh_ratio: kappa * dt_s / (dz_m * dz_m),
            total_steps,
        })
    }

    /// Complete revolutions in the run (entry and the next entry both within it).
    pub fn complete_revolutions(&self) -> u64 {
        self.total_steps / self.steps_per_rev
    }
}

/// Pad heat flux q_in = μFrω/A (Eq. 2), W/m², for the unscaled pad.
pub fn heat_flux_in(params: &ThermalParams, omega_rad_s: f64) -> f64 {
    params.mu * params.pad_force * params.friction_radius * omega_rad_s / params.pad_area
}

/// Rotating-disc convection coefficient h = f(Pr)·λ0·√(ω/ν0), W/(m²·K)
/// (docs/model.md §4; 32.6 at ω = 251 rad/s).
pub fn convection_coefficient(params: &ThermalParams, omega_rad_s: f64) -> f64 {
    params.convection_coefficient * params.air_conductivity * (omega_rad_s / params.air_viscosity).sqrt()
}

/// The surface fluxes of one run, precomputed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Fluxes {
    /// Heat flux into the inner face while under the pad, W/m².
    pub q_in_inner: f64,
    /// Heat flux into the outer face while under the pad, W/m².
    pub q_in_outer: f64,
    /// Convection coefficient h, W/(m²·K).
    pub h: f64,
    /// ε·σ_SB, W/(m²·K⁴).
    pub eps_sigma: f64,
    /// T∞, K.
    pub t_inf: f64,
    /// T∞⁴, K⁴.
    pub t_inf4: f64,
}

impl Fluxes {
    pub fn new(params: &ThermalParams, run: &ThermalRun) -> Self {
        let q_in = heat_flux_in(params, run.omega_rad_s);
        let t_inf = params.ambient_temperature;
        Self {
            q_in_inner: run.heating_inner * q_in,
            q_in_outer: run.heating_outer * q_in,
            h: convection_coefficient(params, run.omega_rad_s),
            eps_sigma: params.emissivity * params.stefan_boltzmann,
            t_inf,
            t_inf4: (t_inf * t_inf) * (t_inf * t_inf),
        }
    }

    /// Cooling loss q_out = h(T_s − T∞) + εσ_SB(T_s⁴ − T∞⁴), W/m², leaving
    /// a face at temperature `t_s` (K).
    #[inline(always)]
    pub fn cooling(&self, t_s: f64) -> f64 {
        let t2 = t_s * t_s;
        self.h * (t_s - self.t_inf) + self.eps_sigma * (t2 * t2 - self.t_inf4)
    }
}

/// Cooling-loss ratio q_out(T_w)/q_in at angular speed ω (docs/model.md §4: the
/// paper's check, 0.397 % at ω = 251 rad/s; this formula gives 0.395 %),
/// dimensionless fraction, for the unscaled pad. Infinite when q_in = 0
/// (μ = 0).
pub fn loss_ratio(params: &ThermalParams, omega_rad_s: f64) -> f64 {
    let run = ThermalRun::new(omega_rad_s, 1.0);
    let fluxes = Fluxes::new(params, &run);
    let q_in = heat_flux_in(params, omega_rad_s);
    let q_out = fluxes.cooling(params.wall_temperature);
    if q_in == 0.0 { f64::INFINITY } else { q_out / q_in }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Table 1 and docs/model.md §4: q_in = 1.021e7 W/m², h = 32.6 W/(m²K) and a
    /// cooling loss of 0.395 % (the paper prints 0.397 %) at ω = 251 rad/s.
    #[test]
    fn paper_fluxes_at_251_rad_s() {
        let p = ThermalParams::paper();
        let q_in = heat_flux_in(&p, 251.0);
        assert_eq!((q_in / 1e4).round(), 1021.0, "{q_in}");
        let h = convection_coefficient(&p, 251.0);
        assert_eq!((h * 10.0).round(), 326.0, "{h}");
        let ratio = loss_ratio(&p, 251.0);
        assert!((100.0 * ratio - 0.395).abs() <= 0.005, "{ratio}");
        // By hand: h·(1073 − 293) + 0.2·5.67e-8·(1073⁴ − 293⁴) = 40 388 W/m².
        let q_out = h * 780.0 + 0.2 * 5.67e-8 * (1073f64.powi(4) - 293f64.powi(4));
        assert!((ratio - q_out / q_in).abs() < 1e-15);
        assert!((q_out - 40_388.0).abs() < 1.0, "{q_out}");
    }

    #[test]
    fn default_step_at_251_rad_s() {
        let p = ThermalParams::paper();
        let plan = ThermalRun::new(251.0, 10.0).plan(&p).unwrap();
        let dz = 0.028 / 219.0;
        assert_eq!(plan.dz_m, dz);
        assert!((plan.dt_max_s - dz * dz / (2.0 * p.diffusivity())).abs() < 1e-18);
        // T = 25.03 ms, Δz²/(2κ) = 1.299 ms: 19.3 steps, so M_min = 24, M = 96.
        assert_eq!(plan.min_steps_per_rev, 24);
        assert_eq!(plan.steps_per_rev, 96);
        assert_eq!(plan.heating_steps, 16);
        assert_eq!(plan.total_steps, 38_349);
        assert!(plan.mesh_ratio <= 0.5 / 4.0 + 1e-12, "{}", plan.mesh_ratio);
    }

    /// M_min is the smallest multiple of 6 meeting Eq. 6, at any speed.
    #[test]
    fn min_steps_is_the_smallest_stable_multiple_of_6() {
        let p = ThermalParams::paper();
        for speed_hz in [0.5, 10.0, 21.4, 39.95, 41.39, 63.0, 100.0, 400.0, 5000.0] {
            let run = ThermalRun::at_speed_hz(speed_hz, 1.0).unwrap();
            let plan = run.plan(&p).unwrap();
            let m = plan.min_steps_per_rev;
            assert_eq!(m % 6, 0);
            assert!(plan.period_s / m as f64 <= plan.dt_max_s, "{speed_hz}");
            assert!(m == 6 || plan.period_s / (m - 6) as f64 > plan.dt_max_s, "{speed_hz}: {m}");
            assert_eq!(plan.steps_per_rev, 4 * m);
        }
    }

    #[test]
    fn explicit_steps_per_rev_violating_eq_6_is_refused() {
        let p = ThermalParams::paper();
        let run = ThermalRun { steps_per_rev: Some(18), ..ThermalRun::new(251.0, 10.0) };
        let err = run.plan(&p).unwrap_err();
        let ThermalError::Unstable { steps_per_rev, dt_s, dt_max_s, min_steps_per_rev } = err else {
            panic!("{err:?}")
        };
        assert_eq!((steps_per_rev, min_steps_per_rev), (18, 24));
        assert!(dt_s > dt_max_s);
        let msg = err.to_string();
        for needle in ["Eq. 6", "1.39", "1.29", "smallest valid M is 24"] {
            assert!(msg.contains(needle), "{needle}: {msg}");
        }
        let ok = ThermalRun { steps_per_rev: Some(24), ..run };
        assert_eq!(ok.plan(&p).unwrap().steps_per_rev, 24);
        let odd = ThermalRun { steps_per_rev: Some(100), ..run };
        assert!(matches!(odd.plan(&p), Err(ThermalError::StepsPerRev(100))));
    }

    #[test]
    fn run_fields_are_validated() {
        let p = ThermalParams::paper();
        let base = ThermalRun::new(251.0, 10.0);
        let cases = [
            (ThermalRun { omega_rad_s: 0.0, ..base }, "angular speed"),
            (ThermalRun { omega_rad_s: -251.0, ..base }, "angular speed"),
            (ThermalRun { omega_rad_s: f64::NAN, ..base }, "angular speed"),
            (ThermalRun { duration_s: 0.0, ..base }, "duration"),
            (ThermalRun { duration_s: -1.0, ..base }, "duration"),
            (ThermalRun { duration_s: f64::INFINITY, ..base }, "duration"),
            (ThermalRun { refine: 0, ..base }, "refinement factor"),
            (ThermalRun { heating_outer: -0.5, ..base }, "outer face"),
            (ThermalRun { heating_inner: f64::NAN, ..base }, "inner face"),
            (ThermalRun { max_samples: 1, ..base }, "at least 2 samples"),
            (ThermalRun { duration_s: 1e-5, ..base }, "shorter than one time step"),
            (ThermalRun { refine: u32::MAX, ..base }, "limit"),
            (ThermalRun { duration_s: 1e9, ..base }, "limit"),
        ];
        for (run, needle) in cases {
            let err = run.plan(&p).unwrap_err();
            assert!(err.to_string().contains(needle), "{run:?}: {err}");
        }
        assert!(matches!(ThermalRun::at_speed_hz(0.0, 1.0), Err(ThermalError::Speed(_))));
    }

    #[test]
    fn parameters_are_validated_first() {
        let base = ThermalRun::new(251.0, 10.0);
        let p = ThermalParams::paper();
        for (params, name) in [
            (ThermalParams { conductivity: 0.0, ..p }, "lambda"),
            (ThermalParams { conductivity: -31.4, ..p }, "lambda"),
            (ThermalParams { density: 0.0, ..p }, "rho"),
            (ThermalParams { density: -7180.0, ..p }, "rho"),
            (ThermalParams { thickness: 0.0, ..p }, "H"),
            (ThermalParams { thickness: -0.028, ..p }, "H"),
            (ThermalParams { n_elements: 3, ..p }, "n_elements"),
            (ThermalParams { specific_heat: f64::NAN, ..p }, "`thermal.c`"),
        ] {
            let err = base.plan(&params).unwrap_err();
            assert!(matches!(err, ThermalError::Param(_)), "{err:?}");
            assert!(err.to_string().contains(name), "{name}: {err}");
        }
    }
}
