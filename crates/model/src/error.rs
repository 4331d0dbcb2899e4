use thiserror::Error;

/// A parameter that breaks a physical or numerical rule.
///
/// The message names the parameter by its symbol in MODEL.md §2 and the rule
/// it breaks, so it can be shown to a user as it is.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ParamError {
    /// The value is NaN or infinite.
    #[error("parameter `{name}` must be a finite number, got {value}")]
    NotFinite {
        /// Symbol of the parameter.
        name: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A mass, stiffness or material constant that must be strictly positive.
    #[error("parameter `{name}` ({what}) must be positive, got {value}")]
    NotPositive {
        /// Symbol of the parameter.
        name: &'static str,
        /// What the parameter is, in words.
        what: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A damping coefficient or similar quantity that must not be negative.
    #[error("parameter `{name}` ({what}) must not be negative, got {value}")]
    Negative {
        /// Symbol of the parameter.
        name: &'static str,
        /// What the parameter is, in words.
        what: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A value outside a stated range.
    #[error("parameter `{name}` must be {rule}, got {value}")]
    OutOfRange {
        /// Symbol of the parameter.
        name: &'static str,
        /// The rule, e.g. "at least 4".
        rule: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A given diffusivity that disagrees with λ/(ρc).
    #[error(
        "parameter `kappa` = {given} m²/s disagrees with lambda/(rho*c) = {derived} m²/s by more than 1 %; \
         the model uses lambda/(rho*c): change lambda, rho or c, or drop kappa"
    )]
    InconsistentDiffusivity {
        /// The value given.
        given: f64,
        /// λ/(ρc) from the other parameters.
        derived: f64,
    },
}
