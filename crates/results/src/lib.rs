//! The result files of judder: one home for every file the program writes
//! and reads back.
//!
//! Each CSV file has a row struct ([`Row`]: its header and its fields, in
//! SI units with the unit in the name) and each JSON file a document struct
//! with a `schema_version`; the same types write the files (producers fill
//! them from the numerical crates' results) and read them back (the charts,
//! `judder bands`, resumption). Floats are written in their shortest
//! round-trip text, so a file read back gives the numbers bit for bit.
//!
//! - a sweep: [`ROOTS_CSV`] ([`RootRow`]) and/or [`ROOTS_PARQUET`] (the same
//!   rows, [`RootsParquetWriter`], [`read_roots`]), [`RATES_CSV`] ([`RateRow`]),
//!   [`BANDS_JSON`] ([`BandsFile`]), [`SUMMARY_JSON`] ([`Summary`]),
//!   [`SENSITIVITIES_JSON`] ([`SensitivitiesFile`]), and the per-unit
//!   [`Checkpoint`]s of a running sweep;
//! - a boundary: [`BOUNDARY_CSV`] ([`BoundaryRow`]), [`BOUNDARY_JSON`]
//!   ([`BoundaryDoc`]);
//! - a thermal run: [`THERMAL_CSV`] ([`ThermalRow`]), [`REVOLUTIONS_CSV`]
//!   ([`RevolutionRow`]);
//! - a simulation: [`SIMULATION_JSON`] ([`SimulationDoc`]),
//!   [`WAVEFORM_CSV`], [`SPECTRUM_CSV`], [`PROFILE_CSV`], [`HOTSPOTS_CSV`].
//!
//! This crate depends on the model's plain types only; it does no
//! numerics. Every write is atomic (through `judder-io`).

mod boundary;
mod diff;
mod error;
pub mod format;
mod headline;
mod integrity;
mod json;
mod manifest;
mod roots_parquet;
mod sensitivity;
mod shard;
mod simulation;
mod study;
mod sweep;
mod table;
mod thermal;
mod units;

pub use boundary::{
    BOUNDARY_CSV, BOUNDARY_JSON, BOUNDARY_RUN, BOUNDARY_SCHEMA_VERSION, BoundaryDoc, BoundaryRow,
    CriticalSpeedDoc, CurveDoc, FoldDoc, SHADING_VALUES, ShadingDoc, SliceDoc,
};
pub use diff::{
    Change, DIFF_SCHEMA_VERSION, DiffReport, DiffRow, IntervalChange, KindMismatch, ParamChange, PeakChange,
    Run, SET_MATCH_REL, SeriesChange, SetDiff, SetRef, StudyDiff, StudyRun, SweepDiff, SweepRun, Tolerances,
    ValueChange, diff_runs, diff_studies, diff_sweeps, parameter_values,
};
pub use error::ResultsError;
pub use headline::{HeadlineRow, headline};
pub use integrity::{HashingWriter, sha256_hex};
pub use json::{MAX_JSON_BYTES, check_schema, read_json, to_json_text, write_json};
pub use manifest::{
    FileEntry, MANIFEST_JSON, MANIFEST_SCHEMA_VERSION, Manifest, RunEntry, RunWriter, begin_run, finish_run,
    verify_run,
};
pub use roots_parquet::{
    ROOTS_PARQUET, RootsFormat, RootsParquetWriter, read_roots, read_roots_parquet, roots_file, roots_schema,
};
pub use sensitivity::{
    EdgeDoc, EdgeSensitivity, ParameterDoc, PeakDoc, PeakSensitivity, SENSITIVITIES_JSON,
    SENSITIVITIES_SCHEMA_VERSION, SensitivitiesFile, SensitivityStatus,
};
pub use shard::{SHARD_JSON, SHARD_SCHEMA_VERSION, ShardDoc, ShardRunInfo, ShardSweepDoc};
pub use simulation::{
    AgreementDoc, GrowthFitDoc, HOTSPOTS_CSV, HotSpotMapDoc, HotSpotRow, LinearDoc, PROFILE_CSV, ProfileRow,
    SIMULATION_JSON, SIMULATION_SCHEMA_VERSION, SPECTRUM_CSV, SimulationDoc, SpectrumDoc, SpectrumRow,
    WAVEFORM_CSV, WaveformRow,
};
pub use study::{
    AxisDoc, STUDY_CSV, STUDY_JSON, STUDY_RUN, STUDY_SCHEMA_VERSION, SetDoc, StudyDoc, StudyRow, WORST_CSV,
    read_study_table, study_table, worst_band,
};
pub use sweep::{
    BANDS_JSON, Band, BandStats, BandsFile, CHECKPOINT_MAGIC, CRITICAL_SPEEDS_CSV, Cell, CellRoot,
    Checkpoint, Counts, CriticalSpeedRow, GROWTH_MAP_CSV, Interval, MAX_CHECKPOINT_BYTES, NaturalModeDoc,
    PEAKS_CSV, Peak, PeakRow, RATES_CSV, RIGHTMOST, ROOTS_CSV, RateRow, RatesSpec, RootRow, RootRowsWriter,
    RunInfo, SUMMARY_JSON, Summary, SweepInfo, UnitResult, WorkStats, xxh3_128,
};
pub use table::{Row, read_csv, rows_block, write_csv, write_rows};
pub use thermal::{
    REVOLUTIONS_CSV, RevolutionRow, THERMAL_CSV, THERMAL_JSON, THERMAL_SCHEMA_VERSION, ThermalDoc,
    ThermalFinalDoc, ThermalRow,
};
pub use units::{SpeedScale, SpeedUnit};

/// Version of the bands.json and summary.json layouts.
pub const SCHEMA_VERSION: u32 = 1;

/// The manifest's name for a sweep's files (roots.csv, bands.json,
/// summary.json, rates.csv).
pub const SWEEP_RUN: &str = "sweep";
/// The manifest's name for a thermal run's files.
pub const THERMAL_RUN: &str = "thermal";
/// The manifest's name for a simulation's files.
pub const SIMULATION_RUN: &str = "simulation";
