//! What to change: design advice for a finished sweep, verified by
//! re-solving, and stability boundaries in a (speed, parameter) plane
//! traced by continuation.
//!
//! Everything here stands on the analytic sensitivities of judder-det
//! (ds/dθ of a root, d(critical speed)/dθ, d(peak)/dθ) and checks them
//! against re-solved bands of judder-sweep: a prediction is always printed
//! next to the figure found by solving again.

pub mod advise;
pub mod boundary;
mod error;
pub mod probe;

pub use advise::{
    Advice, AdviseOptions, BandAdvice, Effect, Goal, Proposal, StepCheck, Verification, advise,
};
pub use boundary::{Boundary, BoundaryCurve, BoundaryPoint, BoundaryRequest, CurveEnd, Fold, Side, trace};
pub use error::DesignError;
pub use probe::{BandProbe, Change};
