//! Reading the result files of a directory.

mod csv;
mod sim;
mod sweep;
mod thermal;

use std::path::{Path, PathBuf};

pub use sim::{HotSpotRow, ProfileRow, SimData, SimLinear, SimSummary, SimWindow, SpectrumRow, WaveformRow};
pub use sweep::{RatesRow, RootPoint, Series, SweepData};
pub use thermal::{RevolutionRow, ThermalData, ThermalRow};

use crate::ChartError;

/// The results found in one directory: any of a sweep, a thermal run and a
/// simulation (each command writes its own files, so one directory may hold
/// several).
#[derive(Debug, Clone, PartialEq)]
pub struct Results {
    /// The directory.
    pub dir: PathBuf,
    /// A sweep's results (roots.csv and its companions).
    pub sweep: Option<SweepData>,
    /// A thermal run's results (thermal.csv, revolutions.csv).
    pub thermal: Option<ThermalData>,
    /// A simulation's results (waveform.csv and its companions).
    pub sim: Option<SimData>,
}

impl Results {
    /// Reads every kind of result in `dir`. A directory without any is an
    /// error ([`ChartError::NoResults`]), as is a malformed or incomplete
    /// set of files (the error names the file).
    pub fn load(dir: &Path) -> Result<Self, ChartError> {
        if let Err(source) = std::fs::read_dir(dir) {
            return Err(ChartError::Read { path: dir.to_owned(), source });
        }
        let present = |name: &str| dir.join(name).exists();
        // A companion file without the file that marks its run.
        for (marker, companions) in
            [(sweep::ROOTS, &["bands.json", "summary.json"][..]), (sim::WAVEFORM, &["simulation.json"][..])]
        {
            if let Some(companion) = companions.iter().find(|c| present(c))
                && !present(marker)
            {
                return Err(ChartError::Missing {
                    path: dir.join(marker),
                    reason: format!("{} needs it", dir.join(companion).display()),
                });
            }
        }
        let sweep = if present(sweep::ROOTS) { Some(SweepData::load(dir)?) } else { None };
        let thermal = if present(thermal::THERMAL) { Some(ThermalData::load(dir)?) } else { None };
        let sim = if present(sim::WAVEFORM) { Some(SimData::load(dir)?) } else { None };
        if sweep.is_none() && thermal.is_none() && sim.is_none() {
            return Err(ChartError::NoResults { dir: dir.to_owned() });
        }
        Ok(Self { dir: dir.to_owned(), sweep, thermal, sim })
    }
}
