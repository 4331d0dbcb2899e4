//! sensitivities.json: how every band edge and growth peak of bands.json
//! moves when one parameter changes.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::{ResultsError, check_schema, read_json};

/// sensitivities.json, written by a sweep with `"sensitivity": true`.
pub const SENSITIVITIES_JSON: &str = "sensitivities.json";

/// Version of the sensitivities.json layout.
pub const SENSITIVITIES_SCHEMA_VERSION: u32 = 1;

/// One parameter the derivatives are taken with respect to.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ParameterDoc {
    /// The registry key (as in `--set`): `mechanical.ki`, `rates.alpha`.
    pub param: String,
    /// SI unit of the parameter; every `d_*` is per one of these.
    pub unit: String,
    /// Its value in the sweep.
    pub value: f64,
}

/// Whether a derivative could be taken, and why not.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SensitivityStatus {
    /// The derivatives are given.
    Ok,
    /// The root is nearly double (`condition` ≥ 1e10): a derivative would
    /// be a meaningless huge number.
    IllConditioned,
    /// The growth touches the level without crossing it, or has no strict
    /// maximum there: the speed moves like the square root of the change.
    Degenerate,
    /// The band analysis could not refine this edge or peak (it sits at the
    /// end of its grid bracket), or the root was lost nearby.
    NotRefined,
}

/// The derivatives of a critical (or threshold) speed with respect to one
/// parameter.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EdgeSensitivity {
    /// The registry key.
    pub param: String,
    /// d(speed)/d(parameter), Hz per unit of the parameter.
    pub d_speed_hz: f64,
    /// The change of the speed for +1 % of the parameter, Hz.
    pub speed_change_per_percent: f64,
}

/// One band edge of bands.json and how it moves.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EdgeDoc {
    /// Hot-spot number N.
    pub hot_spots: u32,
    /// Series of bands.json: `anti-phase`, `in-phase` or `rightmost`.
    pub branch: String,
    /// `unstable` (an edge of an `unstable` interval, σ = 0) or
    /// `above_threshold` (of an `above_threshold` interval).
    pub interval: String,
    /// `onset` (the band begins as the speed rises) or `end`.
    pub side: String,
    /// The edge, Hz.
    pub speed_hz: f64,
    /// Whether the derivatives are given.
    pub status: SensitivityStatus,
    /// Condition figure of the root (≥ 1; see `judder roots --sensitivity`).
    pub condition: f64,
    /// One entry per parameter, in the order of `parameters`; empty unless
    /// `status` is `ok`.
    pub sensitivity: Vec<EdgeSensitivity>,
}

/// The derivatives of a growth peak with respect to one parameter.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PeakSensitivity {
    /// The registry key.
    pub param: String,
    /// d(peak growth)/d(parameter), 1/s per unit of the parameter.
    pub d_growth_per_s: f64,
    /// d(peak speed)/d(parameter), Hz per unit of the parameter.
    pub d_speed_hz: f64,
    /// The change of the peak growth for +1 % of the parameter, 1/s.
    pub growth_change_per_percent: f64,
    /// The change of the peak speed for +1 % of the parameter, Hz.
    pub speed_change_per_percent: f64,
}

/// One interior growth peak of bands.json and how it moves.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PeakDoc {
    /// Hot-spot number N.
    pub hot_spots: u32,
    /// Series of bands.json.
    pub branch: String,
    /// The peak's speed, Hz.
    pub speed_hz: f64,
    /// The peak growth rate σω, 1/s.
    pub growth_per_s: f64,
    /// Whether this is the band's global peak (`peak` of bands.json).
    pub is_global: bool,
    /// Whether the derivatives are given.
    pub status: SensitivityStatus,
    /// Condition figure of the root.
    pub condition: f64,
    /// One entry per parameter, in the order of `parameters`; empty unless
    /// `status` is `ok`.
    pub sensitivity: Vec<PeakSensitivity>,
}

/// sensitivities.json.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SensitivitiesFile {
    /// [`SENSITIVITIES_SCHEMA_VERSION`].
    pub schema_version: u32,
    /// The parameters, with their units and values.
    pub parameters: Vec<ParameterDoc>,
    /// Every refined edge of every band, in the order of bands.json.
    pub edges: Vec<EdgeDoc>,
    /// Every interior peak of every band, in the order of bands.json.
    pub peaks: Vec<PeakDoc>,
}

impl SensitivitiesFile {
    /// Reads `dir/sensitivities.json`, checking its schema version.
    pub fn read(dir: &Path) -> Result<Self, ResultsError> {
        let path = dir.join(SENSITIVITIES_JSON);
        let file: SensitivitiesFile = read_json(&path)?;
        check_schema(&path, file.schema_version, SENSITIVITIES_SCHEMA_VERSION)?;
        Ok(file)
    }
}
