//! The files of a sweep: roots.csv, rates.csv, bands.json, summary.json and
//! the per-unit checkpoints of a running sweep.

use std::path::Path;

use judder_model::Branch;
use serde::{Deserialize, Serialize};

use crate::format::{branch_name, shortest};
use crate::json::{check_schema, read_json};
use crate::table::Row;
use crate::{ResultsError, SCHEMA_VERSION};

/// File name of the roots table.
pub const ROOTS_CSV: &str = "roots.csv";
/// File name of the thermal rates table (thermal-rates mode).
pub const RATES_CSV: &str = "rates.csv";
/// File name of the bands document.
pub const BANDS_JSON: &str = "bands.json";
/// File name of the summary document.
pub const SUMMARY_JSON: &str = "summary.json";

/// One row of roots.csv: one root of one strip at one grid speed. Rows are
/// sorted by speed, hot-spot number, then branch (anti-phase first).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RootRow {
    /// Rotation speed f, Hz.
    #[serde(with = "shortest")]
    pub speed_hz: f64,
    /// Hot-spot number N of the strip.
    pub hot_spots: u32,
    /// Branch of the root.
    #[serde(with = "branch_name")]
    pub branch: Branch,
    /// Real part σ of the root s, dimensionless (time scaled by ω).
    #[serde(with = "shortest")]
    pub sigma: f64,
    /// Imaginary part of s, dimensionless (oscillations per revolution).
    #[serde(with = "shortest")]
    pub im: f64,
    /// Growth rate σω = σ·2πf, 1/s.
    #[serde(with = "shortest")]
    pub growth_per_s: f64,
    /// Judder frequency Im(s)·f, Hz.
    #[serde(with = "shortest")]
    pub frequency_hz: f64,
    /// Whether the strip's root count is certified and all its roots found.
    pub certified: bool,
}

impl Row for RootRow {
    const HEADER: &'static [&'static str] =
        &["speed_hz", "hot_spots", "branch", "sigma", "im", "growth_per_s", "frequency_hz", "certified"];
}

/// A block of roots.csv rows (no header), written row by row byte for byte
/// as the csv crate writes them through serde ([`crate::rows_block`]; no
/// field of a root row needs quoting), about three times faster: the text
/// of a speed is formatted once for its rows, and that of a hot-spot
/// number once for the rows of its cell.
pub struct RootRowsWriter {
    out: Vec<u8>,
    rows: u64,
    number: crate::format::Shortest,
    /// The text `speed,hot_spots,` of the cell of the last row.
    prefix: Vec<u8>,
    /// The speed's bits and the hot-spot number of `prefix`.
    prefix_of: Option<(u64, u32)>,
    /// The length of the speed's text in `prefix`.
    speed_length: usize,
}

impl RootRowsWriter {
    /// An empty block with room for `rows` rows of a typical length.
    pub fn with_rows(rows: usize) -> Self {
        // A row is 60 to 110 bytes.
        Self {
            out: Vec::with_capacity(rows * 112),
            rows: 0,
            number: crate::format::Shortest::new(),
            prefix: Vec::with_capacity(48),
            prefix_of: None,
            speed_length: 0,
        }
    }

    /// Appends `row` as one CSV record with its newline.
    pub fn push(&mut self, row: &RootRow) {
        let cell = (row.speed_hz.to_bits(), row.hot_spots);
        if self.prefix_of != Some(cell) {
            if self.prefix_of.map(|(speed, _)| speed) == Some(cell.0) {
                // The speed's text stays: a sweep has many cells per speed.
                self.prefix.truncate(self.speed_length);
            } else {
                self.prefix.clear();
                self.prefix.extend_from_slice(self.number.format(row.speed_hz).as_bytes());
                self.prefix.push(b',');
                self.speed_length = self.prefix.len();
            }
            self.prefix.extend_from_slice(itoa_u32(row.hot_spots, &mut [0; 10]));
            self.prefix.push(b',');
            self.prefix_of = Some(cell);
        }
        let out = &mut self.out;
        out.extend_from_slice(&self.prefix);
        out.extend_from_slice(row.branch.name().as_bytes());
        out.push(b',');
        for x in [row.sigma, row.im, row.growth_per_s, row.frequency_hz] {
            out.extend_from_slice(self.number.format(x).as_bytes());
            out.push(b',');
        }
        out.extend_from_slice(if row.certified { b"true\n" } else { b"false\n" });
        self.rows += 1;
    }

    /// The block and its number of rows.
    pub fn finish(self) -> (Vec<u8>, u64) {
        (self.out, self.rows)
    }
}

/// The decimal digits of `n`, written into the end of `buffer`.
fn itoa_u32(mut n: u32, buffer: &mut [u8; 10]) -> &[u8] {
    let mut start = buffer.len();
    loop {
        start -= 1;
        buffer[start] = b'0' + (n % 10) as u8;
        n /= 10;
        if n == 0 {
            return &buffer[start..];
        }
    }
}

/// One row of rates.csv: α and β of the Section 2 thermal model at one
/// grid speed (thermal-rates mode).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RateRow {
    /// Rotation speed, Hz.
    #[serde(with = "shortest")]
    pub speed_hz: f64,
    /// Expansion rate α, dimensionless (> 1).
    #[serde(with = "shortest")]
    pub alpha: f64,
    /// Shrinkage rate β, dimensionless (< 1).
    #[serde(with = "shortest")]
    pub beta: f64,
}

impl Row for RateRow {
    const HEADER: &'static [&'static str] = &["speed_hz", "alpha", "beta"];
}

/// Where the thermal rates α, β of a sweep come from, as written in sweep
/// files (`"rates"`) and recorded in summary.json.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "mode", rename_all = "lowercase", deny_unknown_fields)]
pub enum RatesSpec {
    /// The same α, β at every speed (the paper's Fig. 6 uses 1, 1).
    Fixed {
        /// Expansion rate α, dimensionless.
        #[serde(default = "one")]
        alpha: f64,
        /// Shrinkage rate β, dimensionless.
        #[serde(default = "one")]
        beta: f64,
    },
    /// α, β of the Section 2 thermal model at each speed: those of the last
    /// complete revolution before the braking time.
    Thermal {
        /// Braking time, s.
        #[serde(default = "ten")]
        braking_time_s: f64,
        /// Time-step refinement factor K of the thermal model.
        #[serde(default = "four")]
        refine: u32,
    },
}

fn one() -> f64 {
    1.0
}
fn ten() -> f64 {
    10.0
}
fn four() -> u32 {
    4
}

impl Default for RatesSpec {
    fn default() -> Self {
        Self::Fixed { alpha: 1.0, beta: 1.0 }
    }
}

impl RatesSpec {
    /// The rates of a summary's sweep definition (`definition.rates`),
    /// fixed α = β = 1 when the definition gives none.
    pub fn of_definition(definition: &serde_json::Value) -> Result<Self, String> {
        match definition.get("rates") {
            None => Ok(Self::default()),
            Some(value) => Self::deserialize(value).map_err(|e| format!("sweep.definition.rates: {e}")),
        }
    }
}

/// The series name of a strip's rightmost root in bands.json.
pub const RIGHTMOST: &str = "rightmost";

/// File name of the critical-speed export.
pub const CRITICAL_SPEEDS_CSV: &str = "critical_speeds.csv";
/// File name of the peak export.
pub const PEAKS_CSV: &str = "peaks.csv";
/// File name of the growth map (speed × hot-spot number).
pub const GROWTH_MAP_CSV: &str = "growth_map.csv";

/// One row of critical_speeds.csv: one unstable interval of one band.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CriticalSpeedRow {
    /// Hot-spot number.
    pub hot_spots: u32,
    /// Series: anti-phase, in-phase or rightmost.
    pub branch: String,
    /// Critical speed where σ turns positive, Hz; empty at the grid's first speed.
    #[serde(with = "crate::format::shortest_option")]
    pub from_hz: Option<f64>,
    /// Critical speed where σ turns negative again, Hz; empty at the grid's last speed.
    #[serde(with = "crate::format::shortest_option")]
    pub to_hz: Option<f64>,
}

impl Row for CriticalSpeedRow {
    const HEADER: &'static [&'static str] = &["hot_spots", "branch", "from_hz", "to_hz"];
}

/// One row of peaks.csv: a growth maximum of one band.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PeakRow {
    /// Hot-spot number.
    pub hot_spots: u32,
    /// Series: anti-phase, in-phase or rightmost.
    pub branch: String,
    /// Rotation speed of the peak, Hz.
    #[serde(with = "shortest")]
    pub speed_hz: f64,
    /// Growth rate σω there, 1/s.
    #[serde(with = "shortest")]
    pub growth_per_s: f64,
    /// Judder frequency there, Hz.
    #[serde(with = "shortest")]
    pub frequency_hz: f64,
    /// Whether it is the band's largest growth over the grid.
    pub is_global: bool,
    /// Whether it sits at the first or last grid speed (the growth may rise
    /// further outside the grid).
    pub at_grid_edge: bool,
}

impl Row for PeakRow {
    const HEADER: &'static [&'static str] =
        &["hot_spots", "branch", "speed_hz", "growth_per_s", "frequency_hz", "is_global", "at_grid_edge"];
}

impl BandsFile {
    /// The rows of critical_speeds.csv, in band order.
    pub fn critical_speed_rows(&self) -> Vec<CriticalSpeedRow> {
        self.bands
            .iter()
            .flat_map(|b| {
                b.unstable.iter().map(|i| CriticalSpeedRow {
                    hot_spots: b.hot_spots,
                    branch: b.branch.clone(),
                    from_hz: i.from_hz,
                    to_hz: i.to_hz,
                })
            })
            .collect()
    }

    /// The rows of peaks.csv, in band order: every interior peak and the
    /// global peak (once), `grid` the first and last grid speeds, Hz.
    pub fn peak_rows(&self, grid: [f64; 2]) -> Vec<PeakRow> {
        let mut rows = Vec::new();
        for b in &self.bands {
            let row = |p: &Peak| PeakRow {
                hot_spots: b.hot_spots,
                branch: b.branch.clone(),
                speed_hz: p.speed_hz,
                growth_per_s: p.growth_per_s,
                frequency_hz: p.frequency_hz,
                is_global: b.peak == Some(*p),
                at_grid_edge: p.speed_hz == grid[0] || p.speed_hz == grid[1],
            };
            let mut peaks: Vec<Peak> = b.peaks.clone();
            if let Some(global) = b.peak
                && !peaks.contains(&global)
            {
                peaks.push(global);
                peaks.sort_by(|x, y| x.speed_hz.total_cmp(&y.speed_hz));
            }
            rows.extend(peaks.iter().map(row));
        }
        rows
    }
}

/// A speed interval where a branch is unstable (σ > 0).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Interval {
    /// Lower critical speed, Hz; None where the interval starts at the grid's
    /// first speed.
    pub from_hz: Option<f64>,
    /// Upper critical speed, Hz; None where it runs to the grid's last speed.
    pub to_hz: Option<f64>,
}

/// A maximum of the growth rate σω along a branch.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Peak {
    /// Rotation speed, Hz.
    pub speed_hz: f64,
    /// Growth rate σω, 1/s.
    pub growth_per_s: f64,
    /// Judder frequency Im(s)·f, Hz.
    pub frequency_hz: f64,
}

/// Bands and peaks of one (hot-spot number, branch).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Band {
    /// Hot-spot number N.
    pub hot_spots: u32,
    /// Series: "anti-phase" or "in-phase" (the rightmost root carrying that
    /// label), or "rightmost" (the strip's rightmost root, whatever its
    /// label: the stability verdict).
    pub branch: String,
    /// Unstable speed intervals (σ > 0), increasing.
    pub unstable: Vec<Interval>,
    /// Speed intervals where the growth σω exceeds the sweep's threshold
    /// (`BandsFile::threshold_growth_per_s`); the same as `unstable` for a
    /// threshold of 0.
    pub above_threshold: Vec<Interval>,
    /// Global maximum of the growth over the grid (refined when interior).
    pub peak: Option<Peak>,
    /// Every interior local maximum, refined, increasing in speed.
    pub peaks: Vec<Peak>,
    /// Share of the grid's speeds at which the series' root has σ > 0
    /// (certified cells), in [0, 1].
    pub unstable_fraction: f64,
}

/// bands.json.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BandsFile {
    /// [`SCHEMA_VERSION`].
    pub schema_version: u32,
    /// Growth rate above which a band counts as dangerous, 1/s (the sweep
    /// file's `threshold_growth_per_s`, 0 by default).
    pub threshold_growth_per_s: f64,
    /// One entry per (hot-spot number, series), ordered by N then series
    /// (anti-phase, in-phase, rightmost).
    pub bands: Vec<Band>,
}

impl BandsFile {
    /// The bands of a finished analysis with `threshold` (1/s), with the
    /// current schema version.
    pub fn new(bands: Vec<Band>, threshold_growth_per_s: f64) -> Self {
        Self { schema_version: SCHEMA_VERSION, threshold_growth_per_s, bands }
    }

    /// Reads `dir/bands.json`, checking its schema version and branches.
    pub fn read(dir: &Path) -> Result<Self, ResultsError> {
        let path = dir.join(BANDS_JSON);
        let file: BandsFile = read_json(&path)?;
        check_schema(&path, file.schema_version, SCHEMA_VERSION)?;
        for band in &file.bands {
            let known =
                band.branch == RIGHTMOST || Branch::from_name(&band.branch).is_some_and(Branch::is_thermal);
            if !known {
                return Err(ResultsError::malformed(path, format!("unknown branch {:?}", band.branch)));
            }
        }
        Ok(file)
    }
}

/// Counts of the work a set of grid cells took, and what they found.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct WorkStats {
    /// Grid cells solved.
    pub cells: u64,
    /// Cells whose count could not be certified (the sum of the three
    /// reasons below).
    pub uncertified_cells: u64,
    /// Uncertified: no contour around the strip could be integrated.
    pub contour_refused_cells: u64,
    /// Uncertified: the roots found did not match the argument-principle count.
    pub count_mismatch_cells: u64,
    /// Uncertified: subdivision reached its depth limit.
    pub depth_exceeded_cells: u64,
    /// Thermal roots expected (one in-phase and one anti-phase per cell)
    /// but not found in the σ region.
    pub missing_thermal_roots: u64,
    /// Roots whose family could not be established (branch `unlabelled`).
    pub unlabelled_roots: u64,
    /// Cells with a mechanical root of σ > 0.
    pub unstable_mechanical_cells: u64,
    /// Newton steps.
    pub newton_iterations: u64,
    /// Evaluations of (det A)'/det A in Newton.
    pub newton_evaluations: u64,
    /// Evaluations of (det A)'/det A on argument-principle contours.
    pub argument_principle_evaluations: u64,
    /// Contours moved off a root.
    pub contour_moves: u64,
    /// Rectangles subdivided.
    pub subdivisions: u64,
}

impl WorkStats {
    /// Adds another set of counts.
    pub fn add(&mut self, o: &WorkStats) {
        self.cells += o.cells;
        self.uncertified_cells += o.uncertified_cells;
        self.contour_refused_cells += o.contour_refused_cells;
        self.count_mismatch_cells += o.count_mismatch_cells;
        self.depth_exceeded_cells += o.depth_exceeded_cells;
        self.missing_thermal_roots += o.missing_thermal_roots;
        self.unlabelled_roots += o.unlabelled_roots;
        self.unstable_mechanical_cells += o.unstable_mechanical_cells;
        self.newton_iterations += o.newton_iterations;
        self.newton_evaluations += o.newton_evaluations;
        self.argument_principle_evaluations += o.argument_principle_evaluations;
        self.contour_moves += o.contour_moves;
        self.subdivisions += o.subdivisions;
    }
}

/// Counts from the band analysis, for the summary.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct BandStats {
    /// Band edges refined to their tolerance.
    pub edges: u64,
    /// Edges or peaks whose refinement failed (a probe could not be
    /// certified); these are omitted from bands.json.
    pub unrefined: u64,
    /// Grid steps where a branch's root is not the continuation of the
    /// previous ones even on an 8× finer speed grid (a jump between roots, or
    /// a swap of the in-/anti-phase character).
    pub branch_discontinuities: u64,
}

impl BandStats {
    /// Adds another set of counts.
    pub fn add(&mut self, o: &BandStats) {
        self.edges += o.edges;
        self.unrefined += o.unrefined;
        self.branch_discontinuities += o.branch_discontinuities;
    }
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
    /// The shards of a sharded run (`judder merge`), by index: then
    /// `wall_time_s`, `bands_s`, `write_s` and `threads` are the merge's,
    /// `grid_s` the longest shard's and `resumed_units` the shards' sum.
    /// Absent for an unsharded run.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shards: Option<Vec<crate::ShardRunInfo>>,
}

/// The sweep section of summary.json.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepInfo {
    /// Sweep name.
    pub name: String,
    /// SHA-256 of the sweep file.
    pub file_sha256: String,
    /// The sweep file as given (its keys in file-format order).
    pub definition: serde_json::Value,
    /// Number of speeds.
    pub speeds: usize,
    /// First and last speed, Hz.
    pub speed_range_hz: [f64; 2],
    /// Number of hot-spot numbers.
    pub hot_spot_numbers: usize,
    /// Fingerprint of everything that determines the results.
    pub fingerprint: String,
}

/// One undamped natural mode of the parameter set (Table 3), for charts.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct NaturalModeDoc {
    /// Natural frequency, Hz.
    pub frequency_hz: f64,
    /// Shape (x1, x2, x3), normalised to x1 = 1.
    pub shape: [f64; 3],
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
    /// Undamped natural modes of those parameters (Table 3).
    pub natural_modes: Vec<NaturalModeDoc>,
    /// The vehicle, when the sweep gives one (for road speeds).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vehicle: Option<judder_io::VehicleSection>,
    /// Deterministic counts.
    pub counts: Counts,
    /// Wall time and threads of this run.
    pub run: RunInfo,
}

impl Summary {
    /// Reads `dir/summary.json`, checking its schema version.
    pub fn read(dir: &Path) -> Result<Self, ResultsError> {
        let path = dir.join(SUMMARY_JSON);
        let summary: Summary = read_json(&path)?;
        check_schema(&path, summary.schema_version, SCHEMA_VERSION)?;
        Ok(summary)
    }
}

/// One root of a grid cell.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CellRoot {
    /// Real part σ of the root, dimensionless.
    pub sigma: f64,
    /// Imaginary part of the root, dimensionless.
    pub im: f64,
    /// Its branch.
    #[serde(with = "branch_name")]
    pub branch: Branch,
}

/// One grid cell of a checkpoint: every root of strip N in the sweep's σ
/// region at one speed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Cell {
    /// Index into the sweep's speeds.
    pub speed_index: u32,
    /// Hot-spot number N.
    pub hot_spots: u32,
    /// Whether the strip's root count is certified and all its roots found.
    pub certified: bool,
    /// The roots found, sorted by σ, largest first (all of them when
    /// certified).
    pub roots: Vec<CellRoot>,
}

impl Cell {
    /// The rightmost root carrying `branch`, if any.
    pub fn root(&self, branch: Branch) -> Option<&CellRoot> {
        self.roots.iter().find(|r| r.branch == branch)
    }
}

/// The results of one unit of a sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct UnitResult {
    /// Global unit index in the run's plan.
    pub index: usize,
    /// Cells ordered by hot-spot number, then speed.
    pub cells: Vec<Cell>,
    /// α, β at each of the unit's speeds in the thermal-rates mode (empty
    /// with fixed rates).
    pub rates: Vec<[f64; 2]>,
    /// Work done.
    pub stats: WorkStats,
}

/// The first bytes of every checkpoint file: the format's name and version.
/// A file without them (e.g. a JSON checkpoint of an older judder) is not a
/// checkpoint, and its unit is recomputed.
pub const CHECKPOINT_MAGIC: &[u8; 16] = b"judder-ckpt-v2\n\0";

/// Largest checkpoint file read: a unit of 64 speeds × a few hundred strips
/// is well below a megabyte.
pub const MAX_CHECKPOINT_BYTES: u64 = 256 << 20;

/// A unit's checkpoint file, written as soon as the unit is done, with
/// checksums that are verified before it is used: a checkpoint whose
/// content was changed is recomputed, never trusted.
///
/// The file is [`CHECKPOINT_MAGIC`] followed by the struct in the postcard
/// format (its fields in order; strings and sequences length-prefixed,
/// integers as varints, floats as their 8 little-endian bytes, so every
/// number reads back bit for bit). A checkpoint is written and read by the
/// same program only, and binary because a text format cost a quarter of
/// a paper sweep's run time in formatting and parsing numbers.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Checkpoint {
    /// The map's fingerprint: a checkpoint of another sweep is ignored.
    pub fingerprint: String,
    /// XXH3-128 of `unit` in the postcard format ([`Self::checksum_of`]).
    pub checksum: u128,
    /// XXH3-128 of the unit's block of roots.csv rows
    /// ([`Self::rows_checksum_of`]).
    pub rows_checksum: u128,
    /// Number of rows in that block.
    pub rows: u64,
    /// The unit's results.
    pub unit: UnitResult,
}

/// The XXH3-128 digest of `bytes`: a checksum against damage (a changed
/// bit, a file cut short, another unit's file), at ~10× the speed of
/// SHA-256. Checkpoints are the program's own scratch files, not shared
/// results, so they need no cryptographic hash; the manifest's SHA-256
/// guards the files people keep.
pub fn xxh3_128(bytes: &[u8]) -> u128 {
    twox_hash::XxHash3_128::oneshot(bytes)
}

/// `value` in the postcard format, appended to `bytes`.
fn append_postcard<T: Serialize + ?Sized>(value: &T, bytes: Vec<u8>) -> Vec<u8> {
    postcard::to_extend(value, bytes).expect("checkpoint fields serialise")
}

impl Checkpoint {
    /// The checkpoint of `unit` of the map with `fingerprint`, whose rows
    /// block is `rows` (`count` rows).
    pub fn new(fingerprint: &str, unit: UnitResult, rows: &[u8], count: u64) -> Self {
        Self {
            fingerprint: fingerprint.to_owned(),
            checksum: Self::checksum_of(&unit),
            rows_checksum: Self::rows_checksum_of(rows),
            rows: count,
            unit,
        }
    }

    /// The bytes of the checkpoint file [`Self::new`] would make of `unit`
    /// and a rows block whose [`Self::rows_checksum_of`] is `rows_checksum`,
    /// equal to [`Self::to_bytes`] of it, with the unit serialised once (for
    /// its checksum and as the file's last field) and not copied.
    pub fn file_bytes(fingerprint: &str, unit: &UnitResult, rows_checksum: u128, count: u64) -> Vec<u8> {
        let unit_bytes = append_postcard(unit, Vec::new());
        let mut bytes = Vec::with_capacity(CHECKPOINT_MAGIC.len() + 256 + unit_bytes.len());
        bytes.extend_from_slice(CHECKPOINT_MAGIC);
        bytes = append_postcard(fingerprint, bytes);
        bytes = append_postcard(&xxh3_128(&unit_bytes), bytes);
        bytes = append_postcard(&rows_checksum, bytes);
        bytes = append_postcard(&count, bytes);
        bytes.extend_from_slice(&unit_bytes);
        bytes
    }

    /// The checkpoint file of `self` as it stands (its checksums are not
    /// recomputed).
    pub fn to_bytes(&self) -> Vec<u8> {
        append_postcard(self, CHECKPOINT_MAGIC.to_vec())
    }

    /// The checkpoint in the file `bytes`: None unless they start with
    /// [`CHECKPOINT_MAGIC`] and the rest is exactly one checkpoint. Its
    /// checksums are not verified ([`Self::intact`]).
    pub fn from_bytes(bytes: &[u8]) -> Option<Self> {
        let body = bytes.strip_prefix(CHECKPOINT_MAGIC.as_slice())?;
        match postcard::take_from_bytes::<Self>(body) {
            Ok((checkpoint, [])) => Some(checkpoint),
            _ => None,
        }
    }

    /// The checksum a checkpoint of `unit` carries: the XXH3-128 of its
    /// postcard bytes.
    pub fn checksum_of(unit: &UnitResult) -> u128 {
        xxh3_128(&append_postcard(unit, Vec::new()))
    }

    /// The checksum a checkpoint carries of its unit's rows block `rows`:
    /// their XXH3-128.
    pub fn rows_checksum_of(rows: &[u8]) -> u128 {
        xxh3_128(rows)
    }

    /// Whether `unit` still has the checksum it was saved with.
    pub fn intact(&self) -> bool {
        Self::checksum_of(&self.unit) == self.checksum
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The checkpoint file built around the unit's bytes is the serialised
    /// checkpoint, so it reads back bit for bit and its checksums hold;
    /// anything but exactly one checkpoint after the magic is refused.
    #[test]
    fn checkpoint_file_bytes_are_the_serialised_checkpoint() {
        let root = |sigma: f64, branch| CellRoot { sigma, im: 10.000_123_4, branch };
        let unit = UnitResult {
            index: 7,
            cells: vec![
                Cell {
                    speed_index: 3,
                    hot_spots: 10,
                    certified: true,
                    roots: vec![root(0.0065, Branch::AntiPhase), root(-1e-7, Branch::InPhase)],
                },
                Cell { speed_index: 4, hot_spots: 10, certified: false, roots: vec![] },
                Cell {
                    speed_index: 5,
                    hot_spots: u32::MAX,
                    certified: true,
                    roots: vec![root(f64::MIN_POSITIVE, Branch::Unlabelled), root(-0.0, Branch::Mechanical)],
                },
            ],
            rates: vec![[1.000_02, 0.999_97]],
            stats: WorkStats {
                cells: 3,
                newton_iterations: 9,
                subdivisions: u64::MAX,
                ..WorkStats::default()
            },
        };
        let rows = b"41.39,10,anti-phase,0.0065,10.0001234,1.69,413.9,true\n";
        for fingerprint in ["abc", "with \"quotes\" and \\ and \u{e9}"] {
            let bytes = Checkpoint::file_bytes(fingerprint, &unit, Checkpoint::rows_checksum_of(rows), 1);
            let checkpoint = Checkpoint::new(fingerprint, unit.clone(), rows, 1);
            assert_eq!(bytes, checkpoint.to_bytes());
            assert!(bytes.starts_with(CHECKPOINT_MAGIC));
            let back = Checkpoint::from_bytes(&bytes).unwrap();
            assert!(back.intact());
            assert_eq!(back, checkpoint);
            assert_eq!(back.unit.cells[2].roots[1].sigma.to_bits(), (-0.0f64).to_bits());

            let mut longer = bytes.clone();
            longer.push(0);
            assert_eq!(Checkpoint::from_bytes(&longer), None, "a trailing byte");
            assert_eq!(Checkpoint::from_bytes(&bytes[..bytes.len() - 1]), None, "cut short");
            assert_eq!(Checkpoint::from_bytes(&bytes[1..]), None, "no magic");
            let mut edited = back.clone();
            edited.unit.cells[0].certified = false;
            assert!(!edited.intact(), "an edited unit keeps its old checksum");
        }
    }

    /// Hand-formatted root rows are byte for byte the csv crate's, over
    /// every branch, both certificates, and numbers from 1e-300 to 1e300
    /// of both signs, whole and not, down to zero and the largest u32.
    #[test]
    fn root_records_equal_the_csv_crates() {
        let numbers = [
            0.0,
            -0.0,
            1.0,
            -1.0,
            10.0,
            100.0,
            0.01,
            41.39,
            -3.2e-5,
            1.5e-5,
            2.5e-4,
            1e-300,
            -7.7e300,
            1e16,
            1.2345678901234567e15,
            123456.789,
            -0.18874553345,
            f64::MIN_POSITIVE,
            f64::MAX,
        ];
        let mut rows = Vec::new();
        for (k, &x) in numbers.iter().enumerate() {
            for (b, &branch) in Branch::ALL.iter().enumerate() {
                let y = numbers[(k + b + 1) % numbers.len()];
                rows.push(RootRow {
                    speed_hz: y.abs(),
                    hot_spots: [0, 1, 9, 10, 30, 99_999, u32::MAX][(k + b) % 7],
                    branch,
                    sigma: x,
                    im: y,
                    growth_per_s: -x * 3.0,
                    frequency_hz: y / 7.0,
                    certified: (k + b) % 2 == 0,
                });
            }
        }
        let root_rows_block = |rows: &[RootRow]| {
            let mut writer = RootRowsWriter::with_rows(rows.len());
            for row in rows {
                writer.push(row);
            }
            writer.finish().0
        };
        assert_eq!(String::from_utf8(root_rows_block(&rows)), String::from_utf8(crate::rows_block(&rows)));
        // Runs of rows at one speed, as a sweep writes them (the speed's
        // text is written once per run), and -0.0 after 0.0.
        let mut runs: Vec<RootRow> =
            rows.iter().flat_map(|row| [*row, *row, RootRow { im: 2.0, ..*row }]).collect();
        // Rows of one speed and several hot-spot numbers, and back.
        runs.extend([1, 2, 2, 1].map(|hot_spots| RootRow { hot_spots, ..rows[3] }));
        runs.push(RootRow { speed_hz: 0.0, ..rows[0] });
        runs.push(RootRow { speed_hz: -0.0, ..rows[0] });
        assert_eq!(String::from_utf8(root_rows_block(&runs)), String::from_utf8(crate::rows_block(&runs)));
    }
}
