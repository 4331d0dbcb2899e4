use std::path::PathBuf;

use thiserror::Error;

/// Why charts or a report cannot be made. Every variant names the file.
#[derive(Debug, Error)]
pub enum ChartError {
    /// A result file cannot be read.
    #[error("cannot read {path}: {source}")]
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A result file is malformed (wrong header, a bad number, bad JSON…).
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
        /// Which file needs it.
        reason: String,
    },
    /// The directory holds no results at all.
    #[error(
        "{dir}: no results to plot (expected roots.csv of judder sweep, thermal.csv of judder thermal or waveform.csv of judder simulate)"
    )]
    NoResults {
        /// The directory.
        dir: PathBuf,
    },
    /// Drawing a chart failed.
    #[error("drawing {chart}: {message}")]
    Draw {
        /// File name of the chart, without extension.
        chart: String,
        /// The plotting library's message.
        message: String,
    },
    /// An output file or directory cannot be written.
    #[error(transparent)]
    Write(#[from] judder_io::IoError),
}

impl ChartError {
    /// Whether the error lies in the input (missing or malformed result
    /// files) rather than in drawing or writing.
    pub fn is_input(&self) -> bool {
        matches!(
            self,
            ChartError::Read { .. }
                | ChartError::Malformed { .. }
                | ChartError::Missing { .. }
                | ChartError::NoResults { .. }
        )
    }

    pub(crate) fn malformed(path: impl Into<PathBuf>, message: impl Into<String>) -> Self {
        ChartError::Malformed { path: path.into(), message: message.into() }
    }
}
