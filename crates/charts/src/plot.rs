//! `judder plot`: every chart of a results directory into DIR/charts/.

use std::path::{Path, PathBuf};

use rayon::prelude::*;

use crate::{ChartError, Figure, Format, PlotOptions, Results, figures};

/// What [`plot_directory`] wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct PlotOutcome {
    /// The charts directory, `DIR/charts`.
    pub charts_dir: PathBuf,
    /// Every file written, in report order, each format in the order asked.
    pub written: Vec<PathBuf>,
}

/// Reads the results in `dir` and writes every chart they allow into
/// `dir/charts/` (created if missing) in each of `options.formats`, each file
/// atomically. Charts are rendered in parallel (rayon); the files do not
/// depend on the thread count.
pub fn plot_directory(dir: &Path, options: &PlotOptions) -> Result<PlotOutcome, ChartError> {
    let results = Results::load(dir)?;
    let charts_dir = dir.join("charts");
    std::fs::create_dir_all(&charts_dir)
        .map_err(|source| judder_io::IoError::Write { path: charts_dir.clone(), source })?;
    let figures = figures(&results, options);
    let jobs: Vec<(&Figure, Format)> =
        figures.iter().flat_map(|f| options.formats.iter().map(move |&format| (f, format))).collect();
    let written = run_parallel(&jobs, |&(figure, format)| figure.write(&charts_dir, format))?;
    Ok(PlotOutcome { charts_dir, written })
}

/// Runs `job` on every item on rayon's pool; the results in the order of
/// `items`, or the first error in that order (every job runs, so which
/// error is reported never depends on the thread count or timing).
pub(crate) fn run_parallel<T: Sync, R: Send>(
    items: &[T],
    job: impl Fn(&T) -> Result<R, ChartError> + Sync + Send,
) -> Result<Vec<R>, ChartError> {
    let results: Vec<Result<R, ChartError>> = items.par_iter().map(job).collect();
    results.into_iter().collect()
}
