use std::path::PathBuf;

use thiserror::Error;

/// Why a result file cannot be read or written. Every variant names the file.
#[derive(Debug, Error)]
pub enum ResultsError {
    /// The file cannot be read.
    #[error("cannot read {path}: {source}")]
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The file is malformed: wrong header, a bad number, bad JSON, a wrong
    /// schema version, counts that disagree with another file.
    #[error("{path}: {message}")]
    Malformed {
        /// The file.
        path: PathBuf,
        /// What is wrong, with the line where there is one.
        message: String,
    },
    /// A file that belongs with the others of its run is missing.
    #[error("{path} is missing: {reason}")]
    Missing {
        /// The missing file.
        path: PathBuf,
        /// Which file needs it, or what it is for.
        reason: String,
    },
    /// A file cannot be written.
    #[error(transparent)]
    Write(#[from] judder_io::IoError),
}

impl ResultsError {
    /// Whether the error lies in the files read (missing, malformed,
    /// unreadable) rather than in writing.
    pub fn is_input(&self) -> bool {
        !matches!(self, ResultsError::Write(_))
    }

    pub(crate) fn malformed(path: impl Into<PathBuf>, message: impl Into<String>) -> Self {
        ResultsError::Malformed { path: path.into(), message: message.into() }
    }
}
