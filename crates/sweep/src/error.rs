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
    #[error("the grid has {cells} cells, more than the limit of {limit}")]
    TooManyCells {
        /// Cells in the grid.
        cells: u64,
        /// The limit.
        limit: u64,
    },
    /// A result file cannot be read or written.
    #[error(transparent)]
    Results(#[from] judder_results::ResultsError),
    /// The output directory holds checkpoints of an interrupted run.
    #[error(
        "{} holds {checkpoints} checkpoint file(s) of an interrupted sweep: continue it or discard them",
        dir.display()
    )]
    Interrupted {
        /// The checkpoint directory.
        dir: PathBuf,
        /// Files in it.
        checkpoints: usize,
    },
    /// The run was cancelled ([`crate::Cancel`]) before every unit was done;
    /// the finished units are kept as checkpoints.
    #[error(
        "cancelled: {done} of {units} units done, kept as checkpoints in {}; run again with resume to continue",
        dir.display()
    )]
    Cancelled {
        /// The checkpoint directory.
        dir: PathBuf,
        /// Units finished (computed or resumed) before the cancellation.
        done: usize,
        /// Units of the selection.
        units: usize,
    },
    /// The thermal model failed for a speed of the grid.
    #[error("thermal rates: {0}")]
    Thermal(String),
    /// A unit that a merge needs has no valid checkpoint.
    #[error("{}: unit {unit} has no valid checkpoint", dir.display())]
    MissingUnit {
        /// The checkpoint directory searched.
        dir: PathBuf,
        /// Global index of the unit.
        unit: usize,
    },
    /// A shard of a sharded run is missing, incomplete, damaged or of
    /// another run: the merge writes nothing.
    #[error("{}: shard {index} {problem}", dir.display())]
    Shard {
        /// The shard's directory (`DIR/shards/I`).
        dir: PathBuf,
        /// Its index.
        index: usize,
        /// What is wrong with it.
        problem: String,
    },
    /// The directory holds no shards to merge.
    #[error("{}: no shards to merge (run `judder sweep FILE --out DIR --shard I/N` for I = 0..N-1 first)", dir.display())]
    NoShards {
        /// The directory `DIR/shards` looked in.
        dir: PathBuf,
    },
    /// The worker pool cannot be built.
    #[error("cannot start the worker threads: {0}")]
    Threads(String),
}
