//! The sweep driver: stability maps over rotation speed × hot-spot number.
//!
//! A run is three steps, each usable alone:
//! 1. **plan** — [`Plan`]: validated maps (one [`SweepDefinition`] per
//!    parameter set), each cut into units of [`plan::SPEEDS_PER_UNIT`]
//!    consecutive speeds × every hot-spot number, each unit with a stable
//!    global index, each map with a fingerprint of everything that changes
//!    the bytes of its results;
//! 2. **execute** — [`execute::execute`]: computes a selection of units on a
//!    rayon pool into a checkpoint [`Store`], keeping nothing in memory;
//!    a selection can be all units, the missing ones (`--resume`), or one
//!    shard's;
//! 3. **merge** — [`merge::merge_map`]: checks that every unit of a map is
//!    in the store, assembles them by index, analyses the bands and writes
//!    the files. [`run_sweep`] runs it beside the execution
//!    ([`execute::execute_with`], [`merge::MergeBeside`]): the units it
//!    computes are merged as they come in order, the rest from the store.
//!
//! [`run_sweep`] is the three in a row. Units are independent and ordered,
//! so every output file is byte-identical for any thread count and after an
//! interrupted run is resumed. Every cell is a certified argument-principle
//! solve of its strip, seeded by continuation along speed.
//!
//! This crate, `judder-results` and the CLI are the only ones that touch the
//! file system.

pub mod bands;
pub mod compute;
mod error;
pub mod execute;
pub mod merge;
mod onedim;
pub mod plan;
pub mod shard;
mod spec;
pub mod store;
pub mod study;

use std::path::PathBuf;
use std::time::Instant;

pub use error::SweepError;
pub use execute::Cancel;
pub use judder_results::RootsFormat;
pub use onedim::SearchFailure;
pub use plan::{MAX_SHARDS, MapPlan, Plan, Shard, UnitId};
pub use shard::{MergeReport, merge_shards, run_shard};
pub use spec::{
    HotSpotAxis, MAX_SWEEP_FILE_BYTES, Overrides, PAPER_SWEEP, RatesSpec, Run, RunSource, SigmaRange,
    SpeedAxis, SpeedGrid, SweepDefinition, SweepFile, load_run, load_sweep, paper_sweep, parse_run,
    parse_sweep,
};
pub use store::Store;
pub use study::{Axis, Study, StudySet};

use crate::merge::{MapReport, RunContext};

/// Default refusal threshold for the number of cells (`--max-cells`).
pub const DEFAULT_MAX_CELLS: u64 = 100_000_000;

/// How to run a sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct RunOptions {
    /// Output directory (created if missing).
    pub out_dir: PathBuf,
    /// Continue from the checkpoints of an interrupted run.
    pub resume: bool,
    /// Discard the checkpoints of an interrupted run and start over. Without
    /// `resume` or `restart`, a directory holding checkpoints is refused, so
    /// that finished work is never thrown away by accident.
    pub restart: bool,
    /// Worker threads; 0 = one per core.
    pub threads: usize,
    /// Refuse grids with more cells than this unless `force`.
    pub max_cells: u64,
    /// Run grids above `max_cells` anyway.
    pub force: bool,
    /// Stops the run between units when set (see [`Cancel`]).
    pub cancel: Cancel,
    /// Which roots files to write (roots.csv by default).
    pub roots: RootsFormat,
}

impl RunOptions {
    /// A fresh run into `out_dir`: no resume or restart, one thread per
    /// core, the default cell limit.
    pub fn in_dir(out_dir: impl Into<PathBuf>) -> Self {
        Self {
            out_dir: out_dir.into(),
            resume: false,
            restart: false,
            threads: 0,
            max_cells: DEFAULT_MAX_CELLS,
            force: false,
            cancel: Cancel::new(),
            roots: RootsFormat::Csv,
        }
    }
}

/// What a finished sweep wrote.
pub type RunReport = MapReport;

/// Checks the grid against the cell limit (`max_cells`, unless `force`).
/// Memory is no limit: a run holds one unit at a time, whatever the grid.
pub fn check_size(def: &SweepDefinition, options: &RunOptions) -> Result<(), SweepError> {
    let cells = def.cells();
    if cells > options.max_cells && !options.force {
        return Err(SweepError::TooManyCells { cells, limit: options.max_cells });
    }
    Ok(())
}

/// Removes what killed runs left half-written in `dir` (temporary files).
fn remove_temporary_files(dir: &std::path::Path) -> Result<(), SweepError> {
    judder_io::remove_temporary_files(dir)
        .map(|_| ())
        .map_err(|source| SweepError::Io(judder_io::IoError::Write { path: dir.to_owned(), source }))
}

/// Runs a sweep (plan, execute every unit, merge) and writes roots.csv,
/// bands.json and summary.json (plus rates.csv in the thermal-rates mode)
/// into `options.out_dir`.
///
/// The output directory is locked for the run (a second writer is refused,
/// naming this one), temporary files of killed runs are removed, and the
/// files are recorded in the directory's manifest once all are written.
/// `progress` is called with the number of cells finished so far (from any
/// thread); checkpoints of finished units are kept in `out_dir/.partial`
/// until the final files are written.
pub fn run_sweep(
    def: &SweepDefinition,
    options: &RunOptions,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<RunReport, SweepError> {
    let started = Instant::now();
    check_size(def, options)?;
    let out = &options.out_dir;
    std::fs::create_dir_all(out)
        .map_err(|source| SweepError::Io(judder_io::IoError::Write { path: out.clone(), source }))?;
    let _lock = judder_io::DirLock::acquire(out, &format!("judder sweep {}", def.name()))?;
    let store = Store::in_dir(out);
    remove_temporary_files(out)?;
    remove_temporary_files(store.dir())?;
    store.prepare(options.resume, options.restart)?;
    let pool = thread_pool(options.threads)?;
    let threads = pool.current_num_threads();
    let plan = Plan::single(def.clone());
    pool.install(|| {
        let units: Vec<UnitId> = plan.all_units().collect();
        // The units computed are merged as they come in order, beside the
        // grid; resumed units and any the merge fell behind on are loaded
        // from their checkpoints after it.
        let merge = merge::MergeBeside::new(&plan, 0, out, options.roots);
        let on_computed = |unit, result, rows, row_count| {
            merge.offer(merge::LoadedUnit::computed(
                &plan,
                unit,
                result,
                rows,
                row_count,
                options.roots.parquet(),
            ))
        };
        let executed = execute::execute_with(
            &plan,
            &units,
            &store,
            options.resume,
            &options.cancel,
            progress,
            &on_computed,
        )?;
        let run = RunContext {
            started,
            grid_s: started.elapsed().as_secs_f64(),
            threads,
            resumed_units: executed.resumed_units,
            shards: None,
            roots: options.roots,
        };
        let report = merge.finish(&store.clone().with_verified(executed.verified), run, &[])?;
        store.remove()?;
        Ok(report)
    })
}

/// The bands of a sweep computed in memory, without files or checkpoints:
/// the units on the current rayon pool, in batches, streamed into the band
/// analysis in order. Gives the bands a run of the same definition writes.
/// For quick re-analyses (`judder advise`); a batch holds
/// [`IN_MEMORY_BATCH`] units.
pub fn analyse(def: &SweepDefinition) -> Result<bands::BandsOutput, SweepError> {
    use rayon::prelude::*;
    let plan = Plan::single(def.clone());
    let map = &plan.maps()[0];
    let strips = def.hot_spots().len();
    let mut analysis = bands::BandAnalysis::new(def);
    let units: Vec<UnitId> = plan.all_units().collect();
    for batch in units.chunks(IN_MEMORY_BATCH) {
        let results: Vec<judder_results::UnitResult> = batch
            .par_iter()
            .with_max_len(1)
            .map(|&unit| compute::compute_unit(map, unit))
            .collect::<Result<_, _>>()?;
        for (unit, result) in batch.iter().zip(&results) {
            let per_strip = result.cells.len() / strips;
            for (j, k) in map.unit_speeds(unit.index).enumerate() {
                let cells: Vec<&judder_results::Cell> =
                    (0..strips).map(|strip| &result.cells[strip * per_strip + j]).collect();
                let rates = match def.rates() {
                    RatesSpec::Fixed { alpha, beta } => judder_model::ThermalRates { alpha, beta },
                    RatesSpec::Thermal { .. } => {
                        let [alpha, beta] = result.rates[j];
                        judder_model::ThermalRates { alpha, beta }
                    }
                };
                analysis.push(k, &cells, rates);
            }
        }
    }
    Ok(analysis.finish())
}

/// Units computed at once by [`analyse`].
pub const IN_MEMORY_BATCH: usize = 64;

/// What a finished study wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyReport {
    /// study.json.
    pub study: judder_results::StudyDoc,
    /// Each set's summary and bands, by index.
    pub sets: Vec<RunReport>,
}

/// Checks a study against the cell limit (`max_cells`, unless `force`).
pub fn check_study_size(study: &Study, options: &RunOptions) -> Result<(), SweepError> {
    let cells = study.cells();
    if cells > options.max_cells && !options.force {
        return Err(SweepError::TooManyCells { cells, limit: options.max_cells });
    }
    Ok(())
}

/// Runs a parameter study: every set's units on one rayon pool (checkpoints
/// in `out_dir/.partial`, resumable per unit), then each set's files into
/// `out_dir/sets/NNNN/` (exactly the files a plain sweep of that set writes,
/// plus its standalone `sweep.json` and `params.json`), then study.json,
/// study.csv (one row per set, hot-spot number and series) and worst.csv
/// (each set's most dangerous band). The directory is locked for the run;
/// `progress` gets the cells done over the whole study.
pub fn run_study(
    study: &Study,
    options: &RunOptions,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<StudyReport, SweepError> {
    let started = Instant::now();
    check_study_size(study, options)?;
    let out = &options.out_dir;
    std::fs::create_dir_all(out)
        .map_err(|source| SweepError::Io(judder_io::IoError::Write { path: out.clone(), source }))?;
    let _lock = judder_io::DirLock::acquire(out, &format!("judder sweep (study {})", study.name()))?;
    let store = Store::in_dir(out);
    remove_temporary_files(out)?;
    remove_temporary_files(store.dir())?;
    store.prepare(options.resume, options.restart)?;
    let pool = thread_pool(options.threads)?;
    let threads = pool.current_num_threads();
    let plan = study_plan(study);
    pool.install(|| {
        judder_results::begin_run(out, judder_results::STUDY_RUN)?;
        let units: Vec<UnitId> = plan.all_units().collect();
        let executed = execute::execute(&plan, &units, &store, options.resume, &options.cancel, progress)?;
        let run = RunContext {
            started,
            grid_s: started.elapsed().as_secs_f64(),
            threads,
            resumed_units: executed.resumed_units,
            shards: None,
            roots: options.roots,
        };
        let report = write_study(study, &plan, &store.clone().with_verified(executed.verified), out, &run)?;
        store.remove()?;
        Ok(report)
    })
}

/// The plan of a study: one map per set, in set order.
pub fn study_plan(study: &Study) -> Plan {
    Plan::of_maps(study.sets().iter().map(|s| s.def.clone()).collect())
}

/// A rayon pool of `threads` workers (0: one per core).
fn thread_pool(threads: usize) -> Result<rayon::ThreadPool, SweepError> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| SweepError::Threads(e.to_string()))
}

/// The files of a study whose every unit is in `store`: each set's files
/// into `out/sets/NNNN/`, then study.json, study.csv and worst.csv (see
/// [`run_study`]). On the current rayon pool.
pub(crate) fn write_study(
    study: &Study,
    plan: &Plan,
    store: &Store,
    out: &std::path::Path,
    run: &RunContext,
) -> Result<StudyReport, SweepError> {
    use judder_results::{
        AxisDoc, RunWriter, STUDY_CSV, STUDY_JSON, STUDY_RUN, STUDY_SCHEMA_VERSION, SetDoc, StudyDoc,
        StudyRow, WORST_CSV, study_table, worst_band,
    };

    let io = |path: &std::path::Path| {
        let path = path.to_owned();
        move |source| SweepError::Io(judder_io::IoError::Write { path, source })
    };
    judder_results::begin_run(out, STUDY_RUN)?;
    let mut reports = Vec::with_capacity(study.sets().len());
    for (map, set) in study.sets().iter().enumerate() {
        let dir = out.join(Study::set_dir(set.index));
        std::fs::create_dir_all(&dir).map_err(io(&dir))?;
        let params = judder_results::to_json_text(&judder_io::ParamsDocument::full(set.def.params()));
        let extra =
            [("sweep.json", set.sweep_file_text.clone().into_bytes()), ("params.json", params.into_bytes())];
        reports.push(merge::merge_map_with(plan, map, store, &dir, run.clone(), &extra)?);
    }
    let doc = StudyDoc {
        schema_version: STUDY_SCHEMA_VERSION,
        program: format!("judder {}", env!("CARGO_PKG_VERSION")),
        name: study.name().to_owned(),
        file_sha256: study.file_sha256().to_owned(),
        definition: serde_json::to_value(study.file()).expect("sweep files serialise"),
        axes: study
            .axes()
            .iter()
            .map(|a| AxisDoc {
                params: a.params.iter().map(|p| (*p).to_owned()).collect(),
                values: a.values.clone(),
            })
            .collect(),
        sets: study
            .sets()
            .iter()
            .zip(plan.maps())
            .map(|(s, m)| SetDoc {
                index: s.index,
                dir: Study::set_dir(s.index),
                values: s.values.clone(),
                fingerprint: m.fingerprint().to_owned(),
            })
            .collect(),
        cells: study.cells(),
        fingerprint: plan.study_fingerprint(),
    };
    let columns = doc.columns();
    let mut rows = Vec::new();
    let mut worst = Vec::new();
    for (set, report) in doc.sets.iter().zip(&reports) {
        let values = doc.column_values(set);
        rows.extend(report.bands.bands.iter().map(|b| StudyRow::of_band(set.index, values.clone(), b)));
        worst
            .extend(worst_band(&report.bands.bands).map(|b| StudyRow::of_band(set.index, values.clone(), b)));
    }
    let mut writer = RunWriter::begin(out, STUDY_RUN)?;
    writer.bytes(STUDY_CSV, &study_table(&columns, &rows, true))?;
    writer.bytes(WORST_CSV, &study_table(&columns, &worst, false))?;
    writer.json(STUDY_JSON, &doc)?;
    writer.finish(&doc.fingerprint)?;
    Ok(StudyReport { study: doc, sets: reports })
}
