//! `judder plot`: every chart of a results directory into DIR/charts/.

use std::path::{Path, PathBuf};

use judder_results::{STUDY_JSON, StudyDoc};
use rayon::prelude::*;

use crate::{ChartError, Figure, Format, PlotOptions, Results, figures};

/// What [`plot_directory`] wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct PlotOutcome {
    /// The charts directory, `DIR/charts` (`DIR/sets/NNNN/charts` for a
    /// set of a study).
    pub charts_dir: PathBuf,
    /// Every file written, in report order, each format in the order asked.
    pub written: Vec<PathBuf>,
}

/// Reads the results in `dir` and writes every chart they allow into
/// `dir/charts/` (created if missing) in each of `options.formats`, each file
/// atomically. With `options.set = Some(k)`, `dir` must be a study and the
/// charts are those of its set k (the sweep in `dir/sets/NNNN/`), written
/// into `dir/sets/NNNN/charts/`. Charts are rendered in parallel (rayon);
/// the files do not depend on the thread count.
pub fn plot_directory(dir: &Path, options: &PlotOptions) -> Result<PlotOutcome, ChartError> {
    let dir = results_dir(dir, options.set)?;
    let results = Results::load(&dir)?;
    let charts_dir = dir.join("charts");
    std::fs::create_dir_all(&charts_dir)
        .map_err(|source| judder_io::IoError::Write { path: charts_dir.clone(), source })?;
    let figures = figures(&results, options)?;
    let jobs: Vec<(&Figure, Format)> =
        figures.iter().flat_map(|f| options.formats.iter().map(move |&format| (f, format))).collect();
    let written = run_parallel(&jobs, |&(figure, format)| figure.write(&charts_dir, format))?;
    Ok(PlotOutcome { charts_dir, written })
}

/// The directory whose results to draw: `dir`, or with `set = Some(k)` the
/// directory of set k of the study in `dir` (an input error when `dir` is
/// no study or has no set k).
pub(crate) fn results_dir(dir: &Path, set: Option<usize>) -> Result<PathBuf, ChartError> {
    let Some(k) = set else { return Ok(dir.to_owned()) };
    if !dir.join(STUDY_JSON).exists() {
        let message = format!("--set {k} needs a study directory (with {STUDY_JSON}); this one has none");
        return Err(ChartError::Options { dir: dir.to_owned(), message });
    }
    judder_results::verify_run(dir, judder_results::STUDY_RUN, &[STUDY_JSON])?;
    let doc = StudyDoc::read(dir)?;
    let Some(entry) = doc.sets.iter().find(|s| s.index == k) else {
        let last = doc.sets.len().saturating_sub(1);
        let message = format!("the study {} has no set {k} (its sets are 0..={last})", doc.name);
        return Err(ChartError::Options { dir: dir.to_owned(), message });
    };
    crate::data::set_dir(dir, entry)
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
