use std::path::PathBuf;

use thiserror::Error;

/// Why charts or a report cannot be made. Every variant names the file.
#[derive(Debug, Error)]
pub enum ChartError {
    /// A result file is missing, unreadable or malformed.
    #[error(transparent)]
    Results(#[from] judder_results::ResultsError),
    /// The directory holds no results at all.
    #[error(
        "{dir}: no results to plot (expected roots.csv of judder sweep, thermal.csv of judder thermal, waveform.csv of judder simulate, study.json of a study or boundary.json of judder boundary)"
    )]
    NoResults {
        /// The directory.
        dir: PathBuf,
    },
    /// The options do not fit the results (km/h without a vehicle, a set
    /// of a directory that is no study, a set the study lacks).
    #[error("{dir}: {message}")]
    Options {
        /// The results directory.
        dir: PathBuf,
        /// What does not fit, and what would.
        message: String,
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
        match self {
            ChartError::Results(e) => e.is_input(),
            ChartError::NoResults { .. } | ChartError::Options { .. } => true,
            ChartError::Draw { .. } | ChartError::Write(_) => false,
        }
    }
}
