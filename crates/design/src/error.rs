use thiserror::Error;

/// Why advice or a boundary cannot be computed.
#[derive(Debug, Error)]
pub enum DesignError {
    /// The sweep (or a changed copy of it) cannot be analysed.
    #[error(transparent)]
    Sweep(#[from] judder_sweep::SweepError),
    /// A changed parameter breaks its rule.
    #[error(transparent)]
    Param(#[from] judder_model::ParamError),
    /// An operating point is not valid.
    #[error(transparent)]
    Det(#[from] judder_det::DetError),
    /// The request itself is wrong (an unknown series, a parameter that does
    /// not enter A(s), an empty range).
    #[error("{0}")]
    Invalid(String),
}
