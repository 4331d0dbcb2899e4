//! A simulation's result files: waveform.csv, spectrum.csv, profile.csv,
//! hotspots.csv and simulation.json.

use std::path::Path;

use judder_results::{
    HOTSPOTS_CSV, HotSpotRow, PROFILE_CSV, ProfileRow, SIMULATION_JSON, SIMULATION_RUN, SPECTRUM_CSV,
    SimulationDoc, SpectrumRow, WAVEFORM_CSV, WaveformRow,
};

use super::{read_sorted, require};
use crate::ChartError;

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
    pub summary: SimulationDoc,
}

impl SimData {
    /// Reads the five files of a simulation; all must be there.
    pub fn load(dir: &Path) -> Result<Self, ChartError> {
        require(dir, WAVEFORM_CSV, &[SPECTRUM_CSV, PROFILE_CSV, HOTSPOTS_CSV, SIMULATION_JSON])?;
        super::verify(
            dir,
            SIMULATION_RUN,
            &[WAVEFORM_CSV, SPECTRUM_CSV, PROFILE_CSV, HOTSPOTS_CSV, SIMULATION_JSON],
        )?;
        let waveform = read_sorted(dir, WAVEFORM_CSV, "t_s", |r: &WaveformRow| r.t_s, 2)?;
        let spectrum = read_sorted(dir, SPECTRUM_CSV, "frequency_hz", |r: &SpectrumRow| r.frequency_hz, 2)?;
        let profile = read_sorted(dir, PROFILE_CSV, "angle_deg", |r: &ProfileRow| r.angle_deg, 2)?;
        let hot_spots = read_sorted(dir, HOTSPOTS_CSV, "angle_deg", |r: &HotSpotRow| r.angle_deg, 2)?;
        let summary = SimulationDoc::read(dir)?;
        Ok(Self { waveform, spectrum, profile, hot_spots, summary })
    }
}
