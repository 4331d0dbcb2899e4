//! Result files: roots.csv, bands.json, summary.json, rates.csv, and the
//! per-unit checkpoints of a running sweep.

use std::path::{Path, PathBuf};

use judder_det::Branch;
use judder_io::{atomic_write, atomic_write_with, fmt_f64};
use judder_model::ThermalRates;
use serde::{Deserialize, Serialize};

use crate::bands::{Band, BandStats, THERMAL_BRANCHES};
use crate::compute::{Cell, UnitResult, WorkStats};
use crate::{SweepDefinition, SweepError};

/// Version of the bands.json and summary.json layouts.
pub const SCHEMA_VERSION: u32 = 1;
/// Header of roots.csv.
pub const ROOTS_HEADER: &str = "speed_hz,hot_spots,branch,sigma,im,growth_per_s,frequency_hz,certified";

/// bands.json.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BandsFile {
    /// [`SCHEMA_VERSION`].
    pub schema_version: u32,
    /// One entry per (hot-spot number, branch), ordered by N then branch.
    pub bands: Vec<Band>,
}

/// Counts in summary.json: everything here is the same for any thread count,
/// shard layout or resumption.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Counts {
    /// Rows of roots.csv.
    pub roots: u64,
    /// Work of the grid solves (including the number of cells).
    #[serde(flatten)]
    pub work: WorkStats,
    /// Work of the band analysis.
    #[serde(flatten)]
    pub bands: BandStats,
}

/// The volatile part of summary.json (differs between runs of the same sweep).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunInfo {
    /// Wall-clock time of this run, s.
    pub wall_time_s: f64,
    /// Of which: solving the grid cells (including thermal rates), s.
    pub grid_s: f64,
    /// Band edges, peaks and continuity checks, s (overlapping the
    /// writing of roots.csv).
    pub bands_s: f64,
    /// Writing the result files, s, counted from the end of the grid.
    pub write_s: f64,
    /// Worker threads.
    pub threads: usize,
    /// Units taken from checkpoints of an interrupted run.
    pub resumed_units: usize,
}

/// summary.json.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// [`SCHEMA_VERSION`].
    pub schema_version: u32,
    /// `judder <version>`.
    pub program: String,
    /// The sweep as given, with its file hash and grid size.
    pub sweep: SweepInfo,
    /// The resolved parameters (every key, parameter-file format).
    pub params: judder_io::ParamsDocument,
    /// Deterministic counts.
    pub counts: Counts,
    /// Wall time and threads of this run.
    pub run: RunInfo,
}

/// The sweep section of summary.json.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepInfo {
    /// Sweep name.
    pub name: String,
    /// SHA-256 of the sweep file.
    pub file_sha256: String,
    /// The sweep file as given.
    pub definition: crate::SweepFile,
    /// Number of speeds.
    pub speeds: usize,
    /// First and last speed, Hz.
    pub speed_range_hz: [f64; 2],
    /// Number of hot-spot numbers.
    pub hot_spot_numbers: usize,
    /// Fingerprint of everything that determines the results.
    pub fingerprint: String,
}

impl SweepInfo {
    /// The sweep section of a definition.
    pub fn of(def: &SweepDefinition) -> Self {
        Self {
            name: def.name.clone(),
            file_sha256: def.file_sha256.clone(),
            definition: def.file.clone(),
            speeds: def.speeds.len(),
            speed_range_hz: [def.speeds.at(0), def.speeds.at(def.speeds.len() - 1)],
            hot_spot_numbers: def.hot_spots.len(),
            fingerprint: def.fingerprint(),
        }
    }
}

/// Speeds formatted per parallel task when writing roots.csv.
const CSV_SPEEDS_PER_TASK: usize = 256;
/// Tasks formatted before their text is written (bounds the memory held).
const CSV_TASKS_PER_BATCH: usize = 32;

/// Writes roots.csv: one row per thermal root per grid point, sorted by
/// speed, then hot spots, then branch; numbers in shortest round-trip form.
/// `cells[strip][speed]`. Rows are formatted in parallel in blocks of speeds
/// and written in order. Returns the number of rows.
pub fn write_roots(path: &Path, def: &SweepDefinition, cells: &[Vec<Cell>]) -> Result<u64, SweepError> {
    use rayon::prelude::*;
    use std::fmt::Write as _;

    let format_block = |block: usize| -> (String, u64) {
        let mut text = String::with_capacity(CSV_SPEEDS_PER_TASK * cells.len() * 2 * 110);
        let mut rows = 0;
        let end = ((block + 1) * CSV_SPEEDS_PER_TASK).min(def.speeds.len());
        for k in block * CSV_SPEEDS_PER_TASK..end {
            let speed = def.speeds.at(k);
            for strip in cells {
                let cell = &strip[k];
                for branch in THERMAL_BRANCHES {
                    if let Some(s) = cell.root(branch) {
                        // `{:?}` is Rust's shortest round-trip form (= fmt_f64).
                        let _ = writeln!(
                            text,
                            "{speed:?},{},{},{:?},{:?},{:?},{:?},{}",
                            cell.hot_spots,
                            branch.name(),
                            s.re,
                            s.im,
                            s.re * std::f64::consts::TAU * speed,
                            s.im * speed,
                            cell.certified
                        );
                        rows += 1;
                    }
                }
            }
        }
        (text, rows)
    };
    let blocks = def.speeds.len().div_ceil(CSV_SPEEDS_PER_TASK);
    let mut rows = 0;
    atomic_write_with(path, |w| {
        writeln!(w, "{ROOTS_HEADER}")?;
        for batch in (0..blocks).collect::<Vec<_>>().chunks(CSV_TASKS_PER_BATCH) {
            let texts: Vec<(String, u64)> = batch.par_iter().map(|&b| format_block(b)).collect();
            for (text, n) in texts {
                w.write_all(text.as_bytes())?;
                rows += n;
            }
        }
        Ok(())
    })?;
    Ok(rows)
}

/// Writes rates.csv (speed_hz,alpha,beta) for the thermal-rates mode.
pub fn write_rates(path: &Path, def: &SweepDefinition, rates: &[ThermalRates]) -> Result<(), SweepError> {
    atomic_write_with(path, |w| {
        writeln!(w, "speed_hz,alpha,beta")?;
        for (f, r) in def.speeds.iter().zip(rates) {
            writeln!(w, "{},{},{}", fmt_f64(f), fmt_f64(r.alpha), fmt_f64(r.beta))?;
        }
        Ok(())
    })?;
    Ok(())
}

/// Writes a value as pretty JSON with a trailing newline, atomically.
pub fn write_json<T: Serialize>(path: &Path, value: &T) -> Result<(), SweepError> {
    let mut text = serde_json::to_string_pretty(value).expect("result structs serialise");
    text.push('\n');
    atomic_write(path, text.as_bytes())?;
    Ok(())
}

/// Reads a JSON result file, naming it in errors.
pub fn read_json<T: for<'de> Deserialize<'de>>(path: &Path) -> Result<T, SweepError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| SweepError::Results { path: path.to_owned(), message: e.to_string() })?;
    serde_json::from_str(&text)
        .map_err(|e| SweepError::Results { path: path.to_owned(), message: e.to_string() })
}

/// Reads bands.json of a results directory.
pub fn read_bands(dir: &Path) -> Result<BandsFile, SweepError> {
    let path = dir.join("bands.json");
    let file: BandsFile = read_json(&path)?;
    if file.schema_version != SCHEMA_VERSION {
        return Err(SweepError::Results {
            path,
            message: format!("schema_version {} is not {SCHEMA_VERSION}", file.schema_version),
        });
    }
    for band in &file.bands {
        if Branch::from_name(&band.branch).is_none_or(|b| !b.is_thermal()) {
            return Err(SweepError::Results { path, message: format!("unknown branch {:?}", band.branch) });
        }
    }
    Ok(file)
}

/// A unit's checkpoint file, written as soon as the unit is done.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Checkpoint {
    /// The sweep's fingerprint: a checkpoint of another sweep is ignored.
    pub fingerprint: String,
    /// The unit's results.
    pub unit: UnitResult,
}

/// Directory of the checkpoints of a sweep writing to `out`.
pub fn checkpoint_dir(out: &Path) -> PathBuf {
    out.join(".partial")
}

/// Path of unit `index`'s checkpoint.
pub fn checkpoint_path(out: &Path, index: usize) -> PathBuf {
    checkpoint_dir(out).join(format!("unit-{index:06}.json"))
}

/// Loads unit `index`'s checkpoint if it exists and belongs to this sweep.
pub fn load_checkpoint(out: &Path, index: usize, fingerprint: &str) -> Option<UnitResult> {
    let text = std::fs::read_to_string(checkpoint_path(out, index)).ok()?;
    let checkpoint: Checkpoint = serde_json::from_str(&text).ok()?;
    (checkpoint.fingerprint == fingerprint && checkpoint.unit.index == index).then_some(checkpoint.unit)
}

/// Saves a unit's checkpoint atomically.
pub fn save_checkpoint(out: &Path, fingerprint: &str, unit: &UnitResult) -> Result<(), SweepError> {
    let checkpoint = Checkpoint { fingerprint: fingerprint.to_owned(), unit: unit.clone() };
    let text = serde_json::to_string(&checkpoint).expect("checkpoints serialise");
    let dir = checkpoint_dir(out);
    std::fs::create_dir_all(&dir)
        .map_err(|source| SweepError::Io(judder_io::IoError::Write { path: dir.clone(), source }))?;
    atomic_write(&checkpoint_path(out, unit.index), text.as_bytes())?;
    Ok(())
}
