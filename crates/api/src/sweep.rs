//! Sweep errors as the commands report them.

use judder_sweep::SweepError;

use crate::ApiError;

/// A sweep error as the CLI reports it: bad input with the flag that changes
/// the outcome, or a failure while running (writing, threads).
pub fn sweep_error(error: SweepError) -> ApiError {
    let hint = match &error {
        SweepError::TooManyCells { .. } => Some("narrow the grid, raise --max-cells, or pass --force"),
        SweepError::Interrupted { .. } => Some("pass --resume to continue it or --restart to discard them"),
        SweepError::Cancelled { .. } => Some("pass --resume to continue it"),
        _ => None,
    };
    let runtime = matches!(&error, SweepError::Io(judder_io::IoError::Write { .. }) | SweepError::Threads(_))
        || matches!(&error, SweepError::Results(e) if !e.is_input());
    let error: crate::BoxError = match hint {
        Some(hint) => format!("{}; {hint}", crate::one_line(&error)).into(),
        None => Box::new(error),
    };
    if runtime { ApiError::Runtime(error) } else { ApiError::Input(error) }
}
