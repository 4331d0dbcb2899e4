//! `judder plot`: every chart of a results directory into DIR/charts/.

use std::path::{Path, PathBuf};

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
/// atomically. Charts are rendered on all cores; the files do not depend on
/// the thread count.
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

/// Runs `job` on every item on up to one thread per core; results in the
/// order of `items`, the first error (in that order) if any failed.
pub(crate) fn run_parallel<T: Sync, R: Send>(
    items: &[T],
    job: impl Fn(&T) -> Result<R, ChartError> + Sync,
) -> Result<Vec<R>, ChartError> {
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get()).min(items.len()).max(1);
    let mut slots: Vec<Option<Result<R, ChartError>>> = (0..items.len()).map(|_| None).collect();
    std::thread::scope(|scope| {
        let job = &job;
        let mut rest: &mut [Option<Result<R, ChartError>>] = &mut slots;
        let mut handles = Vec::new();
        // Interleaved shares would balance better, but contiguous chunks
        // keep the code simple and the charts are of similar cost.
        let chunk = items.len().div_ceil(threads);
        for part in items.chunks(chunk) {
            let (mine, tail) = rest.split_at_mut(part.len());
            rest = tail;
            handles.push(scope.spawn(move || {
                for (slot, item) in mine.iter_mut().zip(part) {
                    *slot = Some(job(item));
                }
            }));
        }
        for handle in handles {
            if let Err(panic) = handle.join() {
                std::panic::resume_unwind(panic);
            }
        }
    });
    slots.into_iter().map(|slot| slot.expect("every job ran")).collect()
}
