//! A simulation's result files: waveform.csv, spectrum.csv, profile.csv,
//! hotspots.csv and simulation.json.

use std::path::Path;

use serde::Deserialize;

use super::csv::{check_increasing, read_columns};
use crate::ChartError;

/// One row of waveform.csv.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WaveformRow {
    /// Time, s.
    pub t_s: f64,
    /// Inner caliper block x1, m.
    pub x1_m: f64,
    /// Outer caliper block x2, m.
    pub x2_m: f64,
    /// Disc x3, m.
    pub x3_m: f64,
    /// Inner face expansion u_i, m.
    pub u_i_m: f64,
    /// Outer face expansion u_o, m.
    pub u_o_m: f64,
}

/// One row of spectrum.csv: the amplitude spectrum of x1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpectrumRow {
    /// Frequency, Hz.
    pub frequency_hz: f64,
    /// Amplitude of x1, m.
    pub amplitude: f64,
}

/// One row of profile.csv: the expansions over the last revolution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProfileRow {
    /// Disc angle, degrees.
    pub angle_deg: f64,
    /// Inner face expansion u_i, m.
    pub u_i_m: f64,
    /// Outer face expansion u_o, m.
    pub u_o_m: f64,
}

/// One row of hotspots.csv: face temperatures around the disc (Fig. 10).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HotSpotRow {
    /// Disc angle, degrees.
    pub angle_deg: f64,
    /// Inner face temperature, K.
    pub inner_k: f64,
    /// Outer face temperature, K.
    pub outer_k: f64,
}

/// The fields of simulation.json the charts and the report use.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct SimSummary {
    /// Rotation speed, Hz.
    pub speed_hz: f64,
    /// Simulated time, s.
    pub duration_s: f64,
    /// Growth rate of x1 fitted to the run, 1/s.
    pub growth_per_s: f64,
    /// Spectral peak of x1, Hz.
    pub peak_frequency_hz: f64,
    /// Hot spots counted on the inner face over the last revolution.
    pub hot_spots: u64,
    /// The rightmost characteristic root, for comparison.
    pub linear: SimLinear,
    /// The window of the growth fit.
    pub growth_fit: SimWindow,
    /// The window of the spectrum.
    pub spectrum: SimWindow,
}

/// The linear analysis in simulation.json.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct SimLinear {
    /// Growth rate σω of the rightmost root, 1/s.
    pub growth_per_s: f64,
    /// Its judder frequency, Hz.
    pub frequency_hz: f64,
    /// Its hot-spot number.
    pub hot_spots: u32,
}

/// A time window of simulation.json.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
pub struct SimWindow {
    /// Start, s.
    pub start_s: f64,
    /// End, s.
    pub end_s: f64,
}

/// Everything `judder simulate --out` wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct SimData {
    /// waveform.csv, by time.
    pub waveform: Vec<WaveformRow>,
    /// spectrum.csv, by frequency.
    pub spectrum: Vec<SpectrumRow>,
    /// profile.csv, by angle.
    pub profile: Vec<ProfileRow>,
    /// hotspots.csv, by angle.
    pub hot_spots: Vec<HotSpotRow>,
    /// simulation.json.
    pub summary: SimSummary,
}

/// The file that marks a simulation.
pub(crate) const WAVEFORM: &str = "waveform.csv";

impl SimData {
    /// Reads the five files of a simulation; all must be there.
    pub fn load(dir: &Path) -> Result<Self, ChartError> {
        for name in ["spectrum.csv", "profile.csv", "hotspots.csv", "simulation.json"] {
            let path = dir.join(name);
            if !path.exists() {
                return Err(ChartError::Missing {
                    path,
                    reason: format!("{} needs it", dir.join(WAVEFORM).display()),
                });
            }
        }
        let path = dir.join(WAVEFORM);
        let c = read_columns(&path, &["t_s", "x1_m", "x2_m", "x3_m", "u_i_m", "u_o_m"], 2)?;
        check_increasing(&path, "t_s", &c[0], true)?;
        let waveform = (0..c[0].len())
            .map(|k| WaveformRow {
                t_s: c[0][k],
                x1_m: c[1][k],
                x2_m: c[2][k],
                x3_m: c[3][k],
                u_i_m: c[4][k],
                u_o_m: c[5][k],
            })
            .collect();
        let path = dir.join("spectrum.csv");
        let c = read_columns(&path, &["frequency_hz", "amplitude"], 2)?;
        check_increasing(&path, "frequency_hz", &c[0], true)?;
        let spectrum =
            (0..c[0].len()).map(|k| SpectrumRow { frequency_hz: c[0][k], amplitude: c[1][k] }).collect();
        let path = dir.join("profile.csv");
        let c = read_columns(&path, &["angle_deg", "u_i_m", "u_o_m"], 2)?;
        check_increasing(&path, "angle_deg", &c[0], true)?;
        let profile = (0..c[0].len())
            .map(|k| ProfileRow { angle_deg: c[0][k], u_i_m: c[1][k], u_o_m: c[2][k] })
            .collect();
        let path = dir.join("hotspots.csv");
        let c = read_columns(&path, &["angle_deg", "temperature_inner_k", "temperature_outer_k"], 2)?;
        check_increasing(&path, "angle_deg", &c[0], true)?;
        let hot_spots = (0..c[0].len())
            .map(|k| HotSpotRow { angle_deg: c[0][k], inner_k: c[1][k], outer_k: c[2][k] })
            .collect();
        let path = dir.join("simulation.json");
        let text = std::fs::read_to_string(&path)
            .map_err(|source| ChartError::Read { path: path.clone(), source })?;
        let summary = serde_json::from_str(&text).map_err(|e| ChartError::malformed(&path, e.to_string()))?;
        Ok(Self { waveform, spectrum, profile, hot_spots, summary })
    }
}
