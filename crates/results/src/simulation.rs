//! The files of a time simulation (`judder simulate --out`):
//! simulation.json and the waveform, spectrum, profile and hot-spot tables.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::ResultsError;
use crate::format::shortest;
use crate::json::{check_schema, read_json};
use crate::table::Row;

/// File name of the simulation document.
pub const SIMULATION_JSON: &str = "simulation.json";
/// File name of the waveform table.
pub const WAVEFORM_CSV: &str = "waveform.csv";
/// File name of the spectrum table.
pub const SPECTRUM_CSV: &str = "spectrum.csv";
/// File name of the last revolution's expansions.
pub const PROFILE_CSV: &str = "profile.csv";
/// File name of the hot-spot temperatures.
pub const HOTSPOTS_CSV: &str = "hotspots.csv";

/// Version of the simulation.json layout.
pub const SIMULATION_SCHEMA_VERSION: u32 = 1;

/// simulation.json: what a run was, what it gave, and the linear analysis
/// it is compared with.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimulationDoc {
    /// [`SIMULATION_SCHEMA_VERSION`].
    pub schema_version: u32,
    /// The parameters of the run (every key).
    pub params: judder_io::ParamsDocument,
    /// Rotation speed f, Hz.
    pub speed_hz: f64,
    /// Simulated time, s.
    pub duration_s: f64,
    /// Steps per revolution M.
    pub steps_per_rev: usize,
    /// Time step h = T/M, s.
    pub step_s: f64,
    /// Steps taken.
    pub steps: usize,
    /// Steps per period of the highest undamped natural mode.
    pub steps_per_mode_period: f64,
    /// Expansion rate α, dimensionless.
    pub alpha: f64,
    /// Shrinkage rate β, dimensionless.
    pub beta: f64,
    /// Initial displacement x1(0), m.
    pub initial_x1_m: f64,
    /// Growth rate of x1 fitted to the run, 1/s.
    pub growth_per_s: f64,
    /// How the growth was fitted.
    pub growth_fit: GrowthFitDoc,
    /// Spectral peak of x1, Hz.
    pub peak_frequency_hz: f64,
    /// How the spectrum was taken.
    pub spectrum: SpectrumDoc,
    /// Hot spots counted on the inner face over the last revolution.
    pub hot_spots: usize,
    /// Hot spots counted on the outer face.
    pub hot_spots_outer: usize,
    /// Phase of u_o against u_i over the last revolution, degrees.
    pub u_phase_deg: Option<f64>,
    /// Amplitude ratio |u_o|/|u_i| over the last revolution.
    pub u_amplitude_ratio: Option<f64>,
    /// The rightmost characteristic root at this speed.
    pub linear: LinearDoc,
    /// Simulation against the root.
    pub agreement: AgreementDoc,
    /// Highest face temperature of the hot-spot map, K.
    pub max_surface_temp_k: f64,
    /// The hot-spot map (Fig. 10).
    pub hot_spot_map: HotSpotMapDoc,
}

impl SimulationDoc {
    /// Reads `dir/simulation.json`, checking its schema version.
    pub fn read(dir: &Path) -> Result<Self, ResultsError> {
        let path = dir.join(SIMULATION_JSON);
        let doc: SimulationDoc = read_json(&path)?;
        check_schema(&path, doc.schema_version, SIMULATION_SCHEMA_VERSION)?;
        Ok(doc)
    }
}

/// The growth fit of simulation.json.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GrowthFitDoc {
    /// The method, in words.
    pub method: String,
    /// Start of the fit window, s.
    pub start_s: f64,
    /// End of the fit window, s.
    pub end_s: f64,
    /// Extrema of x1 in the fit.
    pub extrema: usize,
    /// RMS residual of ln|x1| about the fitted line, dimensionless.
    pub rms_residual: f64,
    /// ln|x1| of the fitted line at t = 0, ln(m): the line is
    /// ln|x1| = intercept_ln_m + growth_per_s · t.
    pub intercept_ln_m: f64,
}

/// The spectrum of simulation.json.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpectrumDoc {
    /// The window and peak interpolation, in words.
    pub window: String,
    /// Start of the spectrum window, s.
    pub start_s: f64,
    /// End of the spectrum window, s.
    pub end_s: f64,
    /// Frequency resolution of the padded transform, Hz.
    pub frequency_step_hz: f64,
    /// Amplitude of x1 at the peak, m.
    pub peak_amplitude_m: f64,
}

/// The linear analysis of simulation.json: the rightmost root.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LinearDoc {
    /// Growth rate σω of the rightmost root, 1/s.
    pub growth_per_s: f64,
    /// Its judder frequency, Hz.
    pub frequency_hz: f64,
    /// Its hot-spot number.
    pub hot_spots: u32,
    /// σ of the root, dimensionless.
    pub sigma: f64,
    /// Im s of the root, dimensionless.
    pub im: f64,
    /// Its branch name.
    pub branch: String,
    /// Phase of u_o against u_i in its complex mode, degrees.
    pub u_phase_deg: f64,
    /// Whether every strip searched was certified.
    pub certified: bool,
    /// First and last hot-spot number searched.
    pub hot_spot_range: [u32; 2],
}

/// Simulation against the linear analysis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AgreementDoc {
    /// Simulated growth over the root's, minus 1.
    pub growth_relative_difference: f64,
    /// Spectral peak minus the root's frequency, Hz.
    pub frequency_difference_hz: f64,
}

/// The hot-spot map of simulation.json (Fig. 10).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HotSpotMapDoc {
    /// What the map's amplitude means.
    pub note: String,
    /// Disc thickness variation the pattern is scaled to, µm peak-to-peak.
    pub dtv_um: f64,
    /// Factor applied to the simulated u_i, u_o.
    pub scale: f64,
    /// Time of the last pad exit, s.
    pub pad_exit_s: f64,
    /// Section 2 inner face temperature at that exit, K.
    pub face_temperature_inner_k: f64,
    /// Section 2 outer face temperature at that exit, K.
    pub face_temperature_outer_k: f64,
    /// Peak-to-peak expansion of the inner face, µm.
    pub face_expansion_pp_inner_um: f64,
    /// Peak-to-peak expansion of the outer face, µm.
    pub face_expansion_pp_outer_um: f64,
    /// Highest inner face temperature, K.
    pub max_inner_k: f64,
    /// Highest outer face temperature, K.
    pub max_outer_k: f64,
}

/// One row of waveform.csv.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WaveformRow {
    /// Time, s.
    #[serde(with = "shortest")]
    pub t_s: f64,
    /// Inner caliper block x1, m.
    #[serde(with = "shortest")]
    pub x1_m: f64,
    /// Outer caliper block x2, m.
    #[serde(with = "shortest")]
    pub x2_m: f64,
    /// Disc x3, m.
    #[serde(with = "shortest")]
    pub x3_m: f64,
    /// Inner face expansion u_i, m.
    #[serde(with = "shortest")]
    pub u_i_m: f64,
    /// Outer face expansion u_o, m.
    #[serde(with = "shortest")]
    pub u_o_m: f64,
}

impl Row for WaveformRow {
    const HEADER: &'static [&'static str] = &["t_s", "x1_m", "x2_m", "x3_m", "u_i_m", "u_o_m"];
}

/// One row of spectrum.csv: the amplitude spectrum of x1.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SpectrumRow {
    /// Frequency, Hz.
    #[serde(with = "shortest")]
    pub frequency_hz: f64,
    /// Amplitude of x1, m.
    #[serde(with = "shortest")]
    pub amplitude: f64,
}

impl Row for SpectrumRow {
    const HEADER: &'static [&'static str] = &["frequency_hz", "amplitude"];
}

/// One row of profile.csv: the expansions over the last revolution.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ProfileRow {
    /// Disc angle, degrees.
    #[serde(with = "shortest")]
    pub angle_deg: f64,
    /// Inner face expansion u_i, m.
    #[serde(with = "shortest")]
    pub u_i_m: f64,
    /// Outer face expansion u_o, m.
    #[serde(with = "shortest")]
    pub u_o_m: f64,
}

impl Row for ProfileRow {
    const HEADER: &'static [&'static str] = &["angle_deg", "u_i_m", "u_o_m"];
}

/// One row of hotspots.csv: face temperatures around the disc (Fig. 10).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct HotSpotRow {
    /// Disc angle, degrees.
    #[serde(with = "shortest")]
    pub angle_deg: f64,
    /// Inner face temperature, K.
    #[serde(with = "shortest")]
    pub temperature_inner_k: f64,
    /// Outer face temperature, K.
    #[serde(with = "shortest")]
    pub temperature_outer_k: f64,
}

impl Row for HotSpotRow {
    const HEADER: &'static [&'static str] = &["angle_deg", "temperature_inner_k", "temperature_outer_k"];
}
