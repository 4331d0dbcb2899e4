//! The files of a thermal run (`judder thermal --out`): thermal.csv and
//! revolutions.csv.

use serde::{Deserialize, Serialize};

use crate::format::shortest;
use crate::table::Row;

/// File name of the temperature series.
pub const THERMAL_CSV: &str = "thermal.csv";
/// File name of the per-revolution rates.
pub const REVOLUTIONS_CSV: &str = "revolutions.csv";
/// File name of the thermal run's document.
pub const THERMAL_JSON: &str = "thermal.json";
/// Version of the thermal.json layout (and of `judder thermal --json`).
pub const THERMAL_SCHEMA_VERSION: u32 = 1;

/// thermal.json (and `judder thermal --json`): what a run was and gave.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ThermalDoc {
    /// [`THERMAL_SCHEMA_VERSION`].
    pub schema_version: u32,
    /// The parameters of the run (every key).
    pub params: judder_io::ParamsDocument,
    /// Angular speed ω, rad/s.
    pub omega_rad_s: f64,
    /// Rotation speed f = ω/2π, Hz.
    pub speed_hz: f64,
    /// Simulated braking time, s (the end of the last step).
    pub duration_s: f64,
    /// Pad heat flux q_in = μFrω/A, W/m² (Eq. 2).
    pub q_in_w_m2: f64,
    /// Rotating-disc convection coefficient h, W/(m² K).
    pub h_w_m2k: f64,
    /// Cooling loss at T_w as a fraction of q_in.
    pub loss_ratio: f64,
    /// Time step Δt = T/M, s.
    pub dt_s: f64,
    /// Largest stable step Δz²/(2κ), s (Eq. 6).
    pub dt_max_s: f64,
    /// Steps per revolution M.
    pub steps_per_rev: u64,
    /// Expansion rate α of the last complete revolution (Eq. 9); null
    /// when the run is shorter than a revolution.
    pub alpha: Option<f64>,
    /// Shrinkage rate β of the last complete revolution (Eq. 9).
    pub beta: Option<f64>,
    /// The disc at the end.
    #[serde(rename = "final")]
    pub last: ThermalFinalDoc,
    /// Relative residual of the energy balance.
    pub energy_error: f64,
}

/// The disc at the end of a thermal run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ThermalFinalDoc {
    /// Inner face temperature, K.
    pub surface_inner_k: f64,
    /// Outer face temperature, K.
    pub surface_outer_k: f64,
    /// Mean temperature (Eq. 7), K.
    pub mean_k: f64,
    /// Thickness (Eq. 8), m.
    pub thickness_m: f64,
}

impl ThermalDoc {
    /// Reads `dir/thermal.json`, checking its schema version.
    pub fn read(dir: &std::path::Path) -> Result<Self, crate::ResultsError> {
        let path = dir.join(THERMAL_JSON);
        let doc: ThermalDoc = crate::read_json(&path)?;
        crate::check_schema(&path, doc.schema_version, THERMAL_SCHEMA_VERSION)?;
        Ok(doc)
    }
}

/// One row of thermal.csv: the disc at one time step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ThermalRow {
    /// Time, s.
    #[serde(with = "shortest")]
    pub t_s: f64,
    /// Inner face temperature T_1, K (Fig. 2).
    #[serde(with = "shortest")]
    pub surface_inner_k: f64,
    /// Outer face temperature T_{n−1}, K.
    #[serde(with = "shortest")]
    pub surface_outer_k: f64,
    /// Mean temperature through the thickness (Eq. 7), K (Fig. 3).
    #[serde(with = "shortest")]
    pub mean_k: f64,
    /// Disc thickness (Eq. 8), m (Fig. 4).
    #[serde(with = "shortest")]
    pub thickness_m: f64,
}

impl Row for ThermalRow {
    const HEADER: &'static [&'static str] =
        &["t_s", "surface_inner_k", "surface_outer_k", "mean_k", "thickness_m"];
}

/// One row of revolutions.csv: the thickness around one pad contact.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RevolutionRow {
    /// Revolution number, from 0.
    pub index: u64,
    /// Time the revolution enters the pads, s.
    #[serde(with = "shortest")]
    pub t_entry_s: f64,
    /// Thickness just before the pads, m.
    #[serde(with = "shortest")]
    pub u_in_m: f64,
    /// Thickness just after the pads, m.
    #[serde(with = "shortest")]
    pub u_out_m: f64,
    /// Expansion rate α = u_out/u_in (Eq. 9), dimensionless.
    #[serde(with = "shortest")]
    pub alpha: f64,
    /// Shrinkage rate β = u'_in/u_out (Eq. 9), dimensionless.
    #[serde(with = "shortest")]
    pub beta: f64,
}

impl Row for RevolutionRow {
    const HEADER: &'static [&'static str] = &["index", "t_entry_s", "u_in_m", "u_out_m", "alpha", "beta"];
}
