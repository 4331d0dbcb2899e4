//! What to simulate, and its validation into a step plan.

use judder_model::{MechanicalParams, ThermalRates, natural_modes};

use crate::SimError;

/// Fewest steps per period of the highest undamped natural mode
/// ([`judder_model::natural_modes`]) a run may use. The fixed-step
/// integration must resolve the stiffest mode: Runge–Kutta–Gill is stable
/// up to θ = ωh = 2√2 (2.2 steps per period); at 20 steps (θ = 2π/20) its
/// numerical damping 1 − |R(iθ)| ≈ θ⁶/144 is 7e-6 per step (an equivalent
/// damping ratio of 2e-5) and its relative frequency error θ⁴/120 is 8e-5.
pub const MIN_STEPS_PER_MODE_PERIOD: f64 = 20.0;

/// Steps per period of the highest undamped natural mode that the default
/// number of steps per revolution gives ([`default_steps_per_rev`]).
pub const DEFAULT_STEPS_PER_MODE_PERIOD: f64 = 40.0;

/// Fewest steps per revolution under any condition: the history stencils
/// reach three samples past the delayed time, which must still lie in the
/// past (M ≥ 3); 6 leaves a margin.
pub const MIN_STEPS_PER_REV: usize = 6;

/// Most steps a run may take (the x1 trace stores one f64 per step: 1.6 GB).
pub const MAX_STEPS: u64 = 200_000_000;

/// Default duration of a run, s (the paper's Figs. 7–10 show 10 s).
pub const DEFAULT_DURATION_S: f64 = 10.0;

/// Default largest number of rows of the decimated waveform.
pub const DEFAULT_WAVEFORM_ROWS: usize = 50_000;

/// Default initial displacement of the inner caliper block x1(0), m.
pub const DEFAULT_INITIAL_X1_M: f64 = 1e-6;

/// The state at t = 0 and the expansion history before it.
///
/// The model is linear, so the size of the disturbance only scales the whole
/// response; its shape decides how strongly each characteristic root is
/// excited.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InitialState {
    /// Displacements (x1, x2, x3) at t = 0, m.
    pub x: [f64; 3],
    /// Velocities (x1', x2', x3') at t = 0, m/s.
    pub v: [f64; 3],
    /// Expansions (u_i, u_o) for −T ≤ t < 0, m, held constant.
    pub history: [f64; 2],
}

impl Default for InitialState {
    /// x1(0) = [`DEFAULT_INITIAL_X1_M`] (1 µm), everything else 0, zero
    /// history: a small knock on the inner caliper, as in the paper's Fig. 7.
    fn default() -> Self {
        Self { x: [DEFAULT_INITIAL_X1_M, 0.0, 0.0], v: [0.0; 3], history: [0.0; 2] }
    }
}

impl InitialState {
    /// Checks that every value is finite.
    pub fn validate(&self) -> Result<(), SimError> {
        let names = ["x1", "x2", "x3", "v1", "v2", "v3", "u_i", "u_o"];
        let values = self.x.iter().chain(&self.v).chain(&self.history);
        for (name, &value) in names.into_iter().zip(values) {
            if !value.is_finite() {
                return Err(SimError::InitialState { name, value });
            }
        }
        Ok(())
    }
}

/// One simulation of Eqs. (10)–(14) at a fixed rotation speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimConfig {
    /// Rotation speed f, Hz, > 0. The delay is one revolution T = 1/f.
    pub speed_hz: f64,
    /// Simulated time, s, > 0; rounded to a whole number of steps.
    pub duration_s: f64,
    /// Steps per revolution M (step h = T/M); `None` for
    /// [`default_steps_per_rev`]. Must give at least
    /// [`MIN_STEPS_PER_MODE_PERIOD`] steps per period of the highest
    /// undamped natural mode.
    pub steps_per_rev: Option<usize>,
    /// Expansion and shrinkage rates α, β of Eqs. (13), (14).
    pub rates: ThermalRates,
    /// State at t = 0 and history before it.
    pub initial: InitialState,
    /// Largest number of rows of the decimated waveform kept in the run
    /// (≥ 2). Default [`DEFAULT_WAVEFORM_ROWS`].
    pub waveform_rows: usize,
}

impl SimConfig {
    /// A run at `speed_hz` (Hz) for `duration_s` (s) with the defaults:
    /// default M, α = β = 1, [`InitialState::default`].
    pub fn new(speed_hz: f64, duration_s: f64) -> Self {
        Self {
            speed_hz,
            duration_s,
            steps_per_rev: None,
            rates: ThermalRates::UNIT,
            initial: InitialState::default(),
            waveform_rows: DEFAULT_WAVEFORM_ROWS,
        }
    }

    /// Validates the configuration against the parameters and fixes the
    /// step plan. The error names the first broken rule.
    pub fn plan(&self, params: &MechanicalParams) -> Result<Plan, SimError> {
        params.validate()?;
        self.rates.validate()?;
        self.initial.validate()?;
        positive_speed(self.speed_hz)?;
        if !(self.duration_s.is_finite() && self.duration_s > 0.0) {
            return Err(SimError::Duration(self.duration_s));
        }
        if self.waveform_rows < 2 {
            return Err(SimError::Analysis {
                name: "waveform_rows",
                rule: "at least 2",
                value: self.waveform_rows as f64,
            });
        }
        let highest_mode_hz = highest_mode_hz(params);
        let steps_per_rev = match self.steps_per_rev {
            Some(m) => m,
            None => default_steps_per_rev(params, self.speed_hz)?,
        };
        let minimum = minimum_steps_per_rev(params, self.speed_hz)?;
        let steps_per_mode_period = steps_per_rev as f64 * self.speed_hz / highest_mode_hz;
        if steps_per_rev < minimum {
            return Err(SimError::TooFewSteps {
                steps_per_rev,
                speed_hz: self.speed_hz,
                mode_hz: highest_mode_hz,
                steps_per_period: steps_per_mode_period,
                required: MIN_STEPS_PER_MODE_PERIOD,
                minimum,
            });
        }
        let revolutions = self.duration_s * self.speed_hz;
        let steps = (revolutions * steps_per_rev as f64).round();
        // Finite or +∞ (speed and duration are finite and positive).
        if steps > MAX_STEPS as f64 {
            return Err(SimError::TooManySteps {
                steps: steps as u64,
                duration_s: self.duration_s,
                steps_per_rev,
                speed_hz: self.speed_hz,
            });
        }
        let steps = (steps as usize).max(1);
        let step_s = 1.0 / (self.speed_hz * steps_per_rev as f64);
        Ok(Plan {
            speed_hz: self.speed_hz,
            steps_per_rev,
            step_s,
            steps,
            duration_s: steps as f64 * step_s,
            highest_mode_hz,
            steps_per_mode_period,
        })
    }
}

/// A validated run: the step and how many steps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plan {
    /// Rotation speed f, Hz.
    pub speed_hz: f64,
    /// Steps per revolution M.
    pub steps_per_rev: usize,
    /// Step h = 1/(f·M), s.
    pub step_s: f64,
    /// Number of steps; the run ends at t = steps·h.
    pub steps: usize,
    /// Simulated time steps·h, s (the duration asked for, rounded to a
    /// whole number of steps).
    pub duration_s: f64,
    /// Frequency of the highest undamped natural mode, Hz.
    pub highest_mode_hz: f64,
    /// Steps per period of that mode.
    pub steps_per_mode_period: f64,
}

/// Frequency of the highest undamped natural mode of the caliper/disc
/// (≈ 2.3 kHz for the paper's Table 2), Hz.
fn highest_mode_hz(params: &MechanicalParams) -> f64 {
    natural_modes(params).last().map_or(0.0, |m| m.frequency_hz)
}

fn positive_speed(speed_hz: f64) -> Result<(), SimError> {
    if speed_hz.is_finite() && speed_hz > 0.0 { Ok(()) } else { Err(SimError::Speed(speed_hz)) }
}

/// Smallest M with at least `per_period` steps per period of the highest
/// mode, and at least [`MIN_STEPS_PER_REV`].
fn steps_for(params: &MechanicalParams, speed_hz: f64, per_period: f64) -> Result<usize, SimError> {
    params.validate()?;
    positive_speed(speed_hz)?;
    let mode_hz = highest_mode_hz(params);
    let mut m = (per_period * mode_hz / speed_hz).ceil().max(1.0) as usize;
    // Guard the rounding of the ceiling: M·f/f_mode ≥ per_period exactly.
    while (m as f64) * speed_hz / mode_hz < per_period {
        m += 1;
    }
    Ok(m.max(MIN_STEPS_PER_REV))
}

/// The smallest admissible steps per revolution at `speed_hz`:
/// ⌈[`MIN_STEPS_PER_MODE_PERIOD`]·f_max/f⌉ with f_max the highest undamped
/// natural frequency (1110 for the paper's parameters at 41.39 Hz).
pub fn minimum_steps_per_rev(params: &MechanicalParams, speed_hz: f64) -> Result<usize, SimError> {
    steps_for(params, speed_hz, MIN_STEPS_PER_MODE_PERIOD)
}

/// The default steps per revolution at `speed_hz`: the smallest M giving
/// [`DEFAULT_STEPS_PER_MODE_PERIOD`] (40) steps per period of the highest
/// undamped natural mode, ⌈40·f_max/f⌉: 2219 for the paper's parameters at
/// 41.39 Hz (f_max = 2295.4 Hz), 1775 at 51.74 Hz, 2884 at 31.84 Hz.
///
/// A fixed M cannot serve every speed: M = 2000 gives fewer than 20 steps
/// per period of the 2.3 kHz mode below 23 Hz. Measured at 41.39 Hz, 10 s,
/// the growth rate of x1 changes by less than 1e-8 relative between M and 2M
/// for any M from the minimum (1110) up, so accuracy does not call for more
/// than the minimum; twice the minimum is margin for parameter sets with
/// lighter damping or closer modes, at ~0.1 µs per step.
pub fn default_steps_per_rev(params: &MechanicalParams, speed_hz: f64) -> Result<usize, SimError> {
    steps_for(params, speed_hz, DEFAULT_STEPS_PER_MODE_PERIOD)
}
