//! The sweep driver: stability maps over rotation speed × hot-spot number.
//!
//! A [`SweepDefinition`] (from a sweep file) is cut into units of
//! [`compute::SPEEDS_PER_UNIT`] consecutive speeds × every hot-spot number.
//! Units are independent and ordered: they run in parallel on a rayon pool,
//! each writes a checkpoint when done, and the results are assembled by unit
//! index, so every output file is byte-identical for any thread count and
//! after an interrupted run is resumed. Every cell is a certified
//! argument-principle solve of its strip, seeded by continuation along speed.
//!
//! This crate and the CLI are the only ones that touch the file system.

pub mod bands;
pub mod compute;
mod error;
mod onedim;
pub mod output;
mod spec;

use std::path::PathBuf;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

use judder_model::ThermalRates;
use rayon::prelude::*;

pub use error::SweepError;
pub use spec::{
    HotSpotAxis, PAPER_SWEEP, RatesSpec, SigmaRange, SpeedAxis, SpeedGrid, SweepDefinition, SweepFile,
    load_sweep, paper_sweep, parse_sweep,
};

use crate::bands::Grid;
use crate::compute::{UnitResult, WorkStats, compute_unit, unit_count};
use crate::output::{BandsFile, Counts, RunInfo, SCHEMA_VERSION, Summary, SweepInfo};

/// Default refusal threshold for the number of cells (`--max-cells`).
pub const DEFAULT_MAX_CELLS: u64 = 100_000_000;

/// Bytes of memory one grid cell needs while its sweep runs (the cell in the
/// assembled grid, its checkpoint copy and the CSV buffer), for the memory check.
const BYTES_PER_CELL: f64 = 160.0;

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
    /// Run grids above `max_cells` anyway (the memory check still applies).
    pub force: bool,
}

/// What a finished sweep wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct RunReport {
    /// The summary written to summary.json.
    pub summary: Summary,
    /// The bands written to bands.json.
    pub bands: BandsFile,
}

/// Checks the grid against the cell limit and the machine's memory.
pub fn check_size(def: &SweepDefinition, options: &RunOptions) -> Result<(), SweepError> {
    let cells = def.cells();
    if cells > options.max_cells && !options.force {
        return Err(SweepError::TooManyCells { cells, limit: options.max_cells });
    }
    let needed = cells as f64 * BYTES_PER_CELL;
    if let Some(available) = available_memory_bytes()
        && needed > available
    {
        let gib = |b: f64| b / f64::from(1u32 << 30);
        return Err(SweepError::TooLarge { needed_gib: gib(needed), available_gib: gib(available) });
    }
    Ok(())
}

/// MemAvailable of /proc/meminfo, bytes (None where not readable).
fn available_memory_bytes() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024.0)
}

/// α, β at every grid speed: the fixed pair, or those of the Section 2
/// thermal model (the last complete revolution before the braking time),
/// each distinct speed computed once, in parallel, in input order.
pub fn resolve_rates(def: &SweepDefinition) -> Result<Vec<ThermalRates>, SweepError> {
    match def.rates {
        RatesSpec::Fixed { alpha, beta } => Ok(vec![ThermalRates { alpha, beta }; def.speeds.len()]),
        RatesSpec::Thermal { braking_time_s, refine } => {
            let speeds: Vec<f64> = def.speeds.iter().collect();
            judder_thermal::rates_for_speeds(&def.params.thermal, &speeds, braking_time_s, refine)
                .map_err(|e| SweepError::Thermal(e.to_string()))
        }
    }
}

/// Runs a sweep and writes roots.csv, bands.json and summary.json (plus
/// rates.csv in the thermal-rates mode) into `options.out_dir`.
///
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
    let io_error = |source| SweepError::Io(judder_io::IoError::Write { path: out.clone(), source });
    let partial = output::checkpoint_dir(out);
    if !options.resume && partial.exists() {
        let checkpoints = std::fs::read_dir(&partial).map_err(io_error)?.count();
        if checkpoints > 0 && !options.restart {
            return Err(SweepError::Interrupted { dir: partial, checkpoints });
        }
        std::fs::remove_dir_all(&partial).map_err(io_error)?;
    }
    std::fs::create_dir_all(&partial).map_err(io_error)?;

    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(options.threads)
        .build()
        .map_err(|e| SweepError::Invalid { origin: "--threads".into(), message: e.to_string() })?;
    let threads = pool.current_num_threads();
    let fingerprint = def.fingerprint();

    pool.install(|| {
        let rates = resolve_rates(def)?;
        let units = unit_count(def);
        let done = AtomicU64::new(0);
        let resumed = AtomicU64::new(0);
        let results: Vec<(UnitResult, u64)> = (0..units)
            .into_par_iter()
            .map(|index| {
                let loaded =
                    options.resume.then(|| output::load_checkpoint(out, index, &fingerprint)).flatten();
                let (unit, rows) = match loaded {
                    Some(unit) => {
                        resumed.fetch_add(1, Ordering::Relaxed);
                        // Rows are rewritten from the checkpoint, never trusted from disk.
                        let (text, rows) = output::unit_rows(def, &unit);
                        judder_io::atomic_write_unsynced(&output::rows_path(out, index), text.as_bytes())?;
                        (unit, rows)
                    }
                    None => {
                        let unit = compute_unit(def, &rates, index);
                        let rows = output::save_unit(def, out, &fingerprint, &unit)?;
                        (unit, rows)
                    }
                };
                let cells =
                    done.fetch_add(unit.cells.len() as u64, Ordering::Relaxed) + unit.cells.len() as u64;
                progress(cells);
                Ok((unit, rows))
            })
            .collect::<Result<_, SweepError>>()?;

        // Assemble cells[strip][speed] by unit index.
        let strips = def.hot_spots.len();
        let mut cells = vec![Vec::with_capacity(def.speeds.len()); strips];
        let mut work = WorkStats::default();
        let mut roots = 0;
        for (unit, rows) in &results {
            roots += rows;
            work.add(&unit.stats);
            let per_strip = unit.cells.len() / strips;
            for (strip, chunk) in unit.cells.chunks(per_strip).enumerate() {
                cells[strip].extend_from_slice(chunk);
            }
        }
        drop(results);
        let grid_s = started.elapsed().as_secs_f64();
        let grid = Grid { def, rates: &rates, cells };
        // The band analysis (compute) overlaps writing roots.csv (I/O: the
        // units' row blocks, formatted by the workers, copied in order).
        let ((bands, band_stats, bands_s), written) = rayon::join(
            || {
                let (bands, stats) = bands::analyse(&grid);
                (bands, stats, started.elapsed().as_secs_f64() - grid_s)
            },
            || output::write_roots(&out.join("roots.csv"), out, units),
        );
        written?;
        let bands_file = BandsFile { schema_version: SCHEMA_VERSION, bands };
        output::write_json(&out.join("bands.json"), &bands_file)?;
        if matches!(def.rates, RatesSpec::Thermal { .. }) {
            output::write_rates(&out.join("rates.csv"), def, &rates)?;
        }
        let summary = Summary {
            schema_version: SCHEMA_VERSION,
            program: format!("judder {}", env!("CARGO_PKG_VERSION")),
            sweep: SweepInfo::of(def),
            params: judder_io::ParamsDocument::full(&def.params),
            counts: Counts { roots, work, bands: band_stats },
            run: RunInfo {
                wall_time_s: started.elapsed().as_secs_f64(),
                grid_s,
                bands_s,
                write_s: started.elapsed().as_secs_f64() - grid_s,
                threads,
                resumed_units: resumed.load(Ordering::Relaxed) as usize,
            },
        };
        output::write_json(&out.join("summary.json"), &summary)?;
        std::fs::remove_dir_all(&partial).map_err(io_error)?;
        Ok(RunReport { summary, bands: bands_file })
    })
}
