//! A thermal run's result files: thermal.csv, revolutions.csv and
//! thermal.json.

use std::path::Path;

use judder_results::{
    REVOLUTIONS_CSV, RevolutionRow, THERMAL_CSV, THERMAL_JSON, THERMAL_RUN, ThermalDoc, ThermalRow,
};

use super::read_sorted;
use crate::ChartError;

/// Everything `judder thermal --out` wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct ThermalData {
    /// thermal.csv, by time.
    pub samples: Vec<ThermalRow>,
    /// revolutions.csv (complete revolutions only), when present.
    pub revolutions: Option<Vec<RevolutionRow>>,
    /// thermal.json (parameters, speed, q_in, h, loss, α, β, final state),
    /// when present (runs before it existed lack it).
    pub doc: Option<ThermalDoc>,
}

impl ThermalData {
    /// Reads thermal.csv (at least two rows, increasing time),
    /// revolutions.csv and thermal.json when present.
    pub fn load(dir: &Path) -> Result<Self, ChartError> {
        let mut files = vec![THERMAL_CSV];
        for name in [REVOLUTIONS_CSV, THERMAL_JSON] {
            if dir.join(name).exists() {
                files.push(name);
            }
        }
        super::verify(dir, THERMAL_RUN, &files)?;
        let samples = read_sorted(dir, THERMAL_CSV, "t_s", |r: &ThermalRow| r.t_s, 2)?;
        let revolutions = dir.join(REVOLUTIONS_CSV).exists();
        let revolutions = revolutions
            .then(|| read_sorted(dir, REVOLUTIONS_CSV, "t_entry_s", |r: &RevolutionRow| r.t_entry_s, 0))
            .transpose()?;
        let doc = dir.join(THERMAL_JSON).exists().then(|| ThermalDoc::read(dir)).transpose()?;
        Ok(Self { samples, revolutions, doc })
    }

    /// The rotation speed of the run, Hz: thermal.json's, else from the
    /// period of revolutions.csv.
    pub fn speed_hz(&self) -> Option<f64> {
        if let Some(doc) = &self.doc {
            return Some(doc.speed_hz);
        }
        let revs = self.revolutions.as_deref()?;
        let (first, last) = (revs.first()?, revs.last()?);
        let period = (last.t_entry_s - first.t_entry_s) / (revs.len().max(2) - 1) as f64;
        (revs.len() >= 2 && period > 0.0).then(|| 1.0 / period)
    }
}
