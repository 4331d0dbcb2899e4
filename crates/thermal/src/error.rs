use judder_model::ParamError;
use thiserror::Error;

/// Why a thermal run cannot be done, or did not give a usable result.
///
/// Every message names the quantity, its unit and the rule it breaks, so it
/// can be shown to a user as it is.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ThermalError {
    /// A thermal parameter (Table 1) breaks a rule.
    #[error(transparent)]
    Param(#[from] ParamError),
    /// The angular speed is not a positive finite number.
    #[error("angular speed must be a positive finite number of rad/s, got {0}")]
    Omega(f64),
    /// The rotation speed is not a positive finite number.
    #[error("rotation speed must be a positive finite number of Hz, got {0}")]
    Speed(f64),
    /// The duration (braking time) is not a positive finite number.
    #[error("duration must be a positive finite number of seconds, got {0}")]
    Duration(f64),
    /// The refinement factor K is zero.
    #[error("refinement factor K must be at least 1, got {0}")]
    Refine(u32),
    /// A per-face heat-flux scale factor is negative or not finite.
    #[error("heating factor of the {face} face must be a finite number ≥ 0, got {value}")]
    HeatingFactor {
        /// "inner" or "outer".
        face: &'static str,
        /// The offending factor.
        value: f64,
    },
    /// The requested number of steps per revolution M is not a positive
    /// multiple of 6 (the contact phase, 1/6 of a revolution, must be a whole
    /// number of steps).
    #[error("steps per revolution M must be a positive multiple of 6, got {0}")]
    StepsPerRev(u64),
    /// The time step violates the stability bound of Eq. 6.
    #[error(
        "time step dt = T/M = {dt_s:.4e} s (M = {steps_per_rev}) violates Eq. 6: dt <= dz^2/(2 kappa) = \
         {dt_max_s:.4e} s; the smallest valid M is {min_steps_per_rev}"
    )]
    Unstable {
        /// The requested M.
        steps_per_rev: u64,
        /// Δt = T/M, s.
        dt_s: f64,
        /// Δz²/(2κ), s.
        dt_max_s: f64,
        /// The smallest multiple of 6 that meets Eq. 6.
        min_steps_per_rev: u64,
    },
    /// The run would need more time steps than can be counted, or than is
    /// sensible (see [`crate::MAX_TOTAL_STEPS`]).
    #[error(
        "the run needs {steps:.3e} time steps (M = {steps_per_rev:.3e} per revolution), more than the limit \
         of {limit:.3e}: shorten the duration or lower the refinement"
    )]
    TooManySteps {
        /// Time steps the run would take.
        steps: f64,
        /// Steps per revolution.
        steps_per_rev: f64,
        /// The limit.
        limit: f64,
    },
    /// The duration is shorter than one time step.
    #[error("duration {duration_s} s is shorter than one time step dt = {dt_s:.4e} s")]
    TooShort {
        /// The duration, s.
        duration_s: f64,
        /// The time step, s.
        dt_s: f64,
    },
    /// α and β were asked for, but the duration holds no complete revolution.
    #[error(
        "duration {duration_s} s holds no complete revolution (T = {period_s:.4e} s): α and β of Eq. 9 \
         need the thickness one revolution after entry"
    )]
    NoCompleteRevolution {
        /// The duration, s.
        duration_s: f64,
        /// The revolution period T = 2π/ω, s.
        period_s: f64,
    },
    /// The sample budget of the per-step series is below 2 (the first and
    /// the last step are always kept).
    #[error("the per-step series needs room for at least 2 samples, got {0}")]
    MaxSamples(usize),
    /// A temperature became NaN or infinite (e.g. explicit radiation cooling
    /// with an absurd emissivity × σ_SB).
    #[error("temperature is no longer finite at t = {t_s} s: the explicit scheme diverged")]
    Diverged {
        /// Time of the first non-finite value found, s.
        t_s: f64,
    },
}
