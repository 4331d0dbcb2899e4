use judder_det::DetError;
use judder_model::ParamError;
use judder_thermal::ThermalError;
use thiserror::Error;

/// Why a simulation cannot be run or a run cannot be analysed.
///
/// Every message names the quantity, its unit and the rule it breaks, so it
/// can be shown to a user as it is.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SimError {
    /// A model parameter or thermal rate breaks a rule.
    #[error(transparent)]
    Param(#[from] ParamError),
    /// The linear analysis used for the comparison failed.
    #[error(transparent)]
    Det(#[from] DetError),
    /// The Section 2 thermal model used for the hot-spot map failed.
    #[error(transparent)]
    Thermal(#[from] ThermalError),
    /// The rotation speed is not a positive finite number.
    #[error("rotation speed must be a positive finite number of Hz, got {0}")]
    Speed(f64),
    /// The duration is not a positive finite number.
    #[error("duration must be a positive finite number of seconds, got {0}")]
    Duration(f64),
    /// Too few steps per revolution to resolve the structural modes, or to
    /// hold the history stencils.
    #[error(
        "{steps_per_rev} steps per revolution at {speed_hz} Hz give {steps_per_period:.1} steps per period \
         of the highest undamped natural mode ({mode_hz:.1} Hz); at least {required} are needed: \
         use at least {minimum} steps per revolution"
    )]
    TooFewSteps {
        /// Steps per revolution M asked for.
        steps_per_rev: usize,
        /// Rotation speed f, Hz.
        speed_hz: f64,
        /// Frequency of the highest undamped natural mode, Hz.
        mode_hz: f64,
        /// Steps per period of that mode, f_mode⁻¹/h.
        steps_per_period: f64,
        /// Steps per period required ([`crate::MIN_STEPS_PER_MODE_PERIOD`]).
        required: f64,
        /// The smallest admissible M at this speed.
        minimum: usize,
    },
    /// The run would take more steps than [`crate::MAX_STEPS`].
    #[error(
        "{steps} steps ({duration_s} s at {steps_per_rev} steps per revolution and {speed_hz} Hz) exceed \
         the limit of {max} steps: shorten the run or lower the steps per revolution",
        max = crate::MAX_STEPS
    )]
    TooManySteps {
        /// Steps the run would take.
        steps: u64,
        /// Duration asked for, s.
        duration_s: f64,
        /// Steps per revolution M.
        steps_per_rev: usize,
        /// Rotation speed f, Hz.
        speed_hz: f64,
    },
    /// A value of the initial state is NaN or infinite.
    #[error("initial value `{name}` must be a finite number, got {value}")]
    InitialState {
        /// Which value (x1, x2, x3, v1, v2, v3, u_i, u_o).
        name: &'static str,
        /// The offending value.
        value: f64,
    },
    /// The solution overflowed (it grows exponentially when the operating
    /// point is unstable).
    #[error(
        "the solution is no longer finite at t = {time_s} s: the response grew beyond the range of \
         floating point numbers; shorten the run or start from a smaller disturbance"
    )]
    NotFinite {
        /// Time of the first non-finite state found, s.
        time_s: f64,
    },
    /// A setting of the analysis is out of range.
    #[error("analysis setting `{name}` must be {rule}, got {value}")]
    Analysis {
        /// The setting.
        name: &'static str,
        /// The rule, e.g. "a positive number of seconds".
        rule: &'static str,
        /// The offending value.
        value: f64,
    },
    /// x1 stayed exactly 0 (no disturbance): there is nothing to analyse.
    #[error("the response is identically zero: start from a non-zero disturbance")]
    ZeroResponse,
    /// The run is too short for a part of its analysis.
    #[error("the run is too short for the {what}: it needs {needed}, the run has {available}")]
    TooShort {
        /// Which part of the analysis.
        what: &'static str,
        /// What it needs, with unit.
        needed: String,
        /// What the run offers, with unit.
        available: String,
    },
    /// The hot-spot range of the linear comparison is empty or starts at 0.
    #[error("hot-spot range must satisfy 1 ≤ first ≤ last, got {first}..={last}")]
    HotSpotRange {
        /// First hot-spot number.
        first: u32,
        /// Last hot-spot number.
        last: u32,
    },
    /// No characteristic root in any strip of the range.
    #[error("no characteristic root found in the strips {first}..={last} at {speed_hz} Hz")]
    NoRoot {
        /// First hot-spot number.
        first: u32,
        /// Last hot-spot number.
        last: u32,
        /// Rotation speed, Hz.
        speed_hz: f64,
    },
    /// The hot-spot map cannot be scaled.
    #[error("hot-spot map: {0}")]
    Map(String),
}
