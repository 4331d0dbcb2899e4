//! A thermal run's result files: thermal.csv and revolutions.csv.

use std::path::Path;

use judder_results::{REVOLUTIONS_CSV, RevolutionRow, THERMAL_CSV, THERMAL_RUN, ThermalRow};

use super::read_sorted;
use crate::ChartError;

/// Everything `judder thermal --out` wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct ThermalData {
    /// thermal.csv, by time.
    pub samples: Vec<ThermalRow>,
    /// revolutions.csv (complete revolutions only), when present.
    pub revolutions: Option<Vec<RevolutionRow>>,
}

impl ThermalData {
    /// Reads thermal.csv (at least two rows, increasing time) and
    /// revolutions.csv when present.
    pub fn load(dir: &Path) -> Result<Self, ChartError> {
        let mut files = vec![THERMAL_CSV];
        if dir.join(REVOLUTIONS_CSV).exists() {
            files.push(REVOLUTIONS_CSV);
        }
        super::verify(dir, THERMAL_RUN, &files)?;
        let samples = read_sorted(dir, THERMAL_CSV, "t_s", |r: &ThermalRow| r.t_s, 2)?;
        let revolutions = dir.join(REVOLUTIONS_CSV).exists();
        let revolutions = revolutions
            .then(|| read_sorted(dir, REVOLUTIONS_CSV, "t_entry_s", |r: &RevolutionRow| r.t_entry_s, 0))
            .transpose()?;
        Ok(Self { samples, revolutions })
    }
}
