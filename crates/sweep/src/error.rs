use std::path::PathBuf;

use thiserror::Error;

/// Why a sweep cannot run or its results cannot be read or written.
#[derive(Debug, Error)]
pub enum SweepError {
    /// The sweep file cannot be read.
    #[error("cannot read sweep file {path}: {source}")]
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The sweep definition is malformed or breaks a rule.
    #[error("{origin}: {message}")]
    Invalid {
        /// The file (or "built-in").
        origin: String,
        /// What is wrong.
        message: String,
    },
    /// A parameter file or parameter is wrong, or a file cannot be written.
    #[error(transparent)]
    Io(#[from] judder_io::IoError),
    /// The grid exceeds the cell limit.
    #[error(
        "the grid has {cells} cells, more than the limit of {limit}; narrow it, raise --max-cells, or pass --force"
    )]
    TooManyCells {
        /// Cells in the grid.
        cells: u64,
        /// The limit.
        limit: u64,
    },
    /// The grid's results would not fit in memory.
    #[error(
        "the grid needs about {needed_gib:.1} GiB of memory for its results, more than the {available_gib:.1} GiB available"
    )]
    TooLarge {
        /// Estimated need.
        needed_gib: f64,
        /// What the machine has.
        available_gib: f64,
    },
    /// A results directory is missing a file or holds a malformed one.
    #[error("{path}: {message}")]
    Results {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// The output directory holds checkpoints of an interrupted run.
    #[error(
        "{} holds {checkpoints} checkpoint file(s) of an interrupted sweep: pass --resume to continue it \
         or --restart to discard them",
        dir.display()
    )]
    Interrupted {
        /// The checkpoint directory.
        dir: PathBuf,
        /// Files in it.
        checkpoints: usize,
    },
    /// The thermal model failed for a speed of the grid.
    #[error("thermal rates: {0}")]
    Thermal(String),
}
