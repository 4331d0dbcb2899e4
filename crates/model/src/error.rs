use thiserror::Error;

/// A parameter that breaks a physical or numerical rule.
///
/// The message names the parameter by its registry key (`mechanical.m2`)
/// and the rule it breaks, so it can be shown to a user as it is.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ParamError {
    /// The value is NaN or infinite.
    #[error("parameter `{name}` must be a finite number, got {value}")]
    NotFinite {
        /// Key of the parameter, `group.name`.
        name: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A value that breaks the parameter's rule (positive, not negative,
    /// in [0, 1], a whole number in range).
    #[error("parameter `{name}` ({what}) must be {rule}, got {value}")]
    Rule {
        /// Key of the parameter, `group.name`.
        name: &'static str,
        /// What the parameter is, in words.
        what: &'static str,
        /// The rule, in words.
        rule: String,
        /// The offending value.
        value: f64,
    },
    /// A value of an absurd magnitude (a typo such as a stiffness of 1e300).
    #[error(
        "parameter `{name}` ({what}) = {value:e} {unit} is outside the plausible range {min:e} to {max:e} {unit} \
         (up to 10^6 times the paper's value either way)"
    )]
    Implausible {
        /// Key of the parameter.
        name: &'static str,
        /// What the parameter is, in words.
        what: &'static str,
        /// Its SI unit.
        unit: &'static str,
        /// The offending value.
        value: f64,
        /// Smallest plausible value.
        min: f64,
        /// Largest plausible value.
        max: f64,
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
