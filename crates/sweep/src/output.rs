//! Result files: roots.csv, bands.json, summary.json, rates.csv, and the
//! per-unit checkpoints of a running sweep.

use std::path::{Path, PathBuf};

use judder_det::Branch;
use judder_io::{atomic_write, atomic_write_unsynced, atomic_write_with, fmt_f64};
use judder_model::ThermalRates;
use serde::{Deserialize, Serialize};

use crate::bands::{Band, BandStats, THERMAL_BRANCHES};
use crate::compute::{UnitResult, WorkStats};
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

/// The rows of roots.csv for one unit, in file order (speed, then hot
/// spots, then branch; `anti-phase` before `in-phase`), numbers in shortest
/// round-trip form, and their number. A unit covers consecutive speeds, so
/// its rows are one contiguous block of the file.
pub fn unit_rows(def: &SweepDefinition, unit: &UnitResult) -> (String, u64) {
    use std::fmt::Write as _;
    let strips = def.hot_spots.len();
    let per_strip = unit.cells.len() / strips.max(1);
    let mut text = String::with_capacity(unit.cells.len() * 2 * 110);
    let mut rows = 0;
    for j in 0..per_strip {
        for strip in 0..strips {
            let cell = &unit.cells[strip * per_strip + j];
            let speed = def.speeds.at(cell.speed_index as usize);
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
}

/// Writes roots.csv (atomically, durably): the header, then the rows of
/// every unit in unit order, copied from their checkpoint parts.
pub fn write_roots(path: &Path, out: &Path, units: usize) -> Result<(), SweepError> {
    atomic_write_with(path, |w| {
        writeln!(w, "{ROOTS_HEADER}")?;
        for index in 0..units {
            let mut part = std::fs::File::open(rows_path(out, index))?;
            std::io::copy(&mut part, w)?;
        }
        Ok(())
    })?;
    Ok(())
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

/// Path of unit `index`'s block of roots.csv rows.
pub fn rows_path(out: &Path, index: usize) -> PathBuf {
    checkpoint_dir(out).join(format!("unit-{index:06}.csv"))
}

/// Loads unit `index`'s checkpoint if it exists and belongs to this sweep.
pub fn load_checkpoint(out: &Path, index: usize, fingerprint: &str) -> Option<UnitResult> {
    let text = std::fs::read_to_string(checkpoint_path(out, index)).ok()?;
    let checkpoint: Checkpoint = serde_json::from_str(&text).ok()?;
    (checkpoint.fingerprint == fingerprint && checkpoint.unit.index == index).then_some(checkpoint.unit)
}

/// Saves a unit: its block of roots.csv rows, then its checkpoint (whose
/// presence marks the unit done). Both are renamed into place but not
/// fsynced: a checkpoint lost to a power cut is recomputed, a damaged one
/// fails to parse and is recomputed, and the rows are always rewritten from
/// the checkpoint's cells when a unit is resumed. Returns the number of rows.
pub fn save_unit(
    def: &SweepDefinition,
    out: &Path,
    fingerprint: &str,
    unit: &UnitResult,
) -> Result<u64, SweepError> {
    let dir = checkpoint_dir(out);
    std::fs::create_dir_all(&dir)
        .map_err(|source| SweepError::Io(judder_io::IoError::Write { path: dir.clone(), source }))?;
    let (rows_text, rows) = unit_rows(def, unit);
    atomic_write_unsynced(&rows_path(out, unit.index), rows_text.as_bytes())?;
    save_checkpoint(out, fingerprint, unit)?;
    Ok(rows)
}

/// Saves a unit's checkpoint alone (see [`save_unit`]).
pub fn save_checkpoint(out: &Path, fingerprint: &str, unit: &UnitResult) -> Result<(), SweepError> {
    let checkpoint = Checkpoint { fingerprint: fingerprint.to_owned(), unit: unit.clone() };
    let text = serde_json::to_string(&checkpoint).expect("checkpoints serialise");
    let dir = checkpoint_dir(out);
    std::fs::create_dir_all(&dir)
        .map_err(|source| SweepError::Io(judder_io::IoError::Write { path: dir.clone(), source }))?;
    atomic_write_unsynced(&checkpoint_path(out, unit.index), text.as_bytes())?;
    Ok(())
}
