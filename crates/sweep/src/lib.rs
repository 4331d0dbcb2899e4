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
//!    the files.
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
mod spec;
pub mod store;

use std::path::PathBuf;
use std::time::Instant;

pub use error::SweepError;
pub use onedim::SearchFailure;
pub use plan::{MapPlan, Plan, UnitId};
pub use spec::{
    HotSpotAxis, MAX_SWEEP_FILE_BYTES, PAPER_SWEEP, RatesSpec, SigmaRange, SpeedAxis, SpeedGrid,
    SweepDefinition, SweepFile, load_sweep, paper_sweep, parse_sweep,
};
pub use store::Store;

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
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(options.threads)
        .build()
        .map_err(|e| SweepError::Threads(e.to_string()))?;
    let threads = pool.current_num_threads();
    let plan = Plan::single(def.clone());
    pool.install(|| {
        let units: Vec<UnitId> = plan.all_units().collect();
        let executed = execute::execute(&plan, &units, &store, options.resume, progress)?;
        let run = RunContext {
            started,
            grid_s: started.elapsed().as_secs_f64(),
            threads,
            resumed_units: executed.resumed_units,
        };
        let report = merge::merge_map(&plan, 0, &store, out, run)?;
        store.remove()?;
        Ok(report)
    })
}
