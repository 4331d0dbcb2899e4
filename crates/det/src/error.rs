use judder_model::ParamError;
use thiserror::Error;

/// Why an operating point or a search region cannot be analysed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum DetError {
    /// A model parameter or thermal rate breaks a rule.
    #[error(transparent)]
    Param(#[from] ParamError),
    /// The rotation speed is not a positive finite number.
    #[error("rotation speed must be a positive finite number of Hz, got {0}")]
    Speed(f64),
    /// The hot-spot number is below 1.
    #[error("hot-spot number must be at least 1, got {0}")]
    HotSpots(i64),
    /// The hot-spot number is beyond the range the model is meaningful for.
    #[error(
        "hot-spot number {0} is beyond {max}: far out the neutral delay system has a chain of \
         roots whose real part grows like ln|s|/(2π), a limit of the model (docs/model.md §5)",
        max = crate::MAX_HOT_SPOTS
    )]
    HotSpotsTooLarge(i64),
    /// The search rectangle is empty, reversed or not finite.
    #[error("search region {what}: {detail}")]
    Region {
        /// Which bound is wrong.
        what: &'static str,
        /// The offending values, formatted.
        detail: String,
    },
}
