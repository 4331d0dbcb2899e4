use std::path::PathBuf;

use judder_model::ParamError;
use thiserror::Error;

/// An input or output file that cannot be used.
#[derive(Debug, Error)]
pub enum IoError {
    /// The file cannot be read.
    #[error("cannot read {path}: {source}")]
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The file cannot be written.
    #[error("cannot write {path}: {source}")]
    Write {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// Another process is writing into the directory.
    #[error("{dir} is being written by {holder}; wait for it to finish, or write elsewhere")]
    Locked {
        /// The directory.
        dir: PathBuf,
        /// Who holds its lock, as recorded in its lock file.
        holder: String,
    },
    /// A `--set KEY=VALUE` that cannot be used.
    #[error("--set {text}: {message}")]
    Setting {
        /// The argument as given (at most 80 characters).
        text: String,
        /// What is wrong.
        message: String,
    },
    /// The file is larger than the reader accepts.
    #[error("{path} is larger than {limit} bytes; is it the right file?")]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// The cap, bytes.
        limit: u64,
    },
    /// The file is not valid JSON of the expected shape.
    #[error("{origin}: {message}")]
    Parse {
        /// The file (or "built-in default").
        origin: String,
        /// serde_json's message, with line and column.
        message: String,
    },
    /// A parameter in the file breaks a rule.
    #[error("{origin}: {source}")]
    Param {
        /// The file.
        origin: String,
        /// The broken rule.
        source: ParamError,
    },
}
