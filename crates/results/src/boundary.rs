//! boundary.csv and boundary.json: a stability boundary σ = 0 in a (speed,
//! parameter) plane (`judder boundary`).

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::format::{shortest, shortest_option};
use crate::{ResultsError, Row, check_schema, read_json};

/// boundary.csv: every point of every curve, in order along each curve.
pub const BOUNDARY_CSV: &str = "boundary.csv";
/// boundary.json: what was traced, the curves' ends, folds and the
/// critical speeds at the seed slices.
pub const BOUNDARY_JSON: &str = "boundary.json";
/// The manifest's name for a boundary's files.
pub const BOUNDARY_RUN: &str = "boundary";
/// Parameter values boundary.json gives the unstable speeds at.
pub const SHADING_VALUES: usize = 121;
/// Version of the boundary.json layout.
pub const BOUNDARY_SCHEMA_VERSION: u32 = 1;

/// One row of boundary.csv.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BoundaryRow {
    /// The parameter's value, SI.
    #[serde(with = "shortest")]
    pub param_value: f64,
    /// The critical speed, Hz.
    #[serde(with = "shortest")]
    pub speed_hz: f64,
    /// The thermal branch: `anti-phase` or `in-phase`.
    pub branch: String,
    /// The unstable side along the speed: `above` (σ > 0 just above this
    /// speed: a band's onset) or `below` (its end).
    pub side: String,
    /// Index of the curve the point belongs to (rows of one curve are
    /// consecutive and in order along it).
    pub curve: usize,
}

impl Row for BoundaryRow {
    const HEADER: &'static [&'static str] = &["param_value", "speed_hz", "branch", "side", "curve"];
}

/// A curve of boundary.json.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CurveDoc {
    /// Points in boundary.csv.
    pub points: usize,
    /// How its first and last points end it: `box` (it leaves the speed or
    /// parameter range), `closed`, `label_lost` (the root stops carrying
    /// the branch label), `stalled`, `too_long`.
    pub ends: [String; 2],
}

/// A point where the boundary turns back in the parameter.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FoldDoc {
    /// The parameter's value, SI.
    pub param_value: f64,
    /// The speed, Hz.
    pub speed_hz: f64,
}

/// A critical speed with its unstable side.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CriticalSpeedDoc {
    /// The speed, Hz.
    pub speed_hz: f64,
    /// `above` or `below`.
    pub side: String,
}

/// The critical speeds at one parameter value.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SliceDoc {
    /// The parameter's value, SI.
    pub param_value: f64,
    /// Its critical speeds, increasing.
    pub critical_speeds: Vec<CriticalSpeedDoc>,
}

/// The unstable speeds at one parameter value, for the chart's shading.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShadingDoc {
    /// The parameter's value, SI.
    pub param_value: f64,
    /// The unstable speed intervals `[from, to]`, Hz, increasing; None when
    /// the verdict there is unknown (no root of the branch at the lowest
    /// speed and no critical speed).
    pub unstable_hz: Option<Vec<[f64; 2]>>,
}

/// boundary.json.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BoundaryDoc {
    /// [`BOUNDARY_SCHEMA_VERSION`].
    pub schema_version: u32,
    /// The program and version that wrote it.
    pub program: String,
    /// Hot-spot number N.
    pub hot_spots: u32,
    /// The thermal branch traced.
    pub branch: String,
    /// The parameter on the vertical axis (registry key).
    pub param: String,
    /// Its SI unit.
    pub unit: String,
    /// The parameter range, SI.
    pub range: [f64; 2],
    /// The parameter's value in the parameter set used (None: outside the
    /// range is fine, it is marked on the chart when inside).
    #[serde(with = "shortest_option", default)]
    pub base_value: Option<f64>,
    /// The speed range, Hz.
    pub speed_range_hz: [f64; 2],
    /// The full parameter set (the traced parameter as given there).
    pub params: judder_io::ParamsDocument,
    /// α, β.
    pub rates: [f64; 2],
    /// The curves, in boundary.csv order.
    pub curves: Vec<CurveDoc>,
    /// Every fold.
    pub folds: Vec<FoldDoc>,
    /// The critical speeds at the seed slices.
    pub slices: Vec<SliceDoc>,
    /// The unstable speeds at [`SHADING_VALUES`] evenly spaced parameter
    /// values, both ends included (what the chart shades).
    pub shading: Vec<ShadingDoc>,
    /// Wall time, s.
    pub wall_time_s: f64,
}

impl BoundaryDoc {
    /// Reads `dir/boundary.json`, checking its schema version.
    pub fn read(dir: &Path) -> Result<Self, ResultsError> {
        let path = dir.join(BOUNDARY_JSON);
        let doc: BoundaryDoc = read_json(&path)?;
        check_schema(&path, doc.schema_version, BOUNDARY_SCHEMA_VERSION)?;
        Ok(doc)
    }
}
