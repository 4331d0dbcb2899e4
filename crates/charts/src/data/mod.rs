//! Reading the result files of a directory, through `judder-results`.

mod boundary;
mod sim;
mod study;
mod sweep;
mod thermal;

use std::path::{Path, PathBuf};

pub use boundary::BoundaryData;
use judder_model::Vehicle;
use judder_results::{
    BOUNDARY_JSON, ROOTS_CSV, ResultsError, SIMULATION_JSON, STUDY_JSON, SpeedScale, SpeedUnit, THERMAL_CSV,
    WAVEFORM_CSV,
};
pub use sim::SimData;
pub(crate) use study::set_dir;
pub use study::{SetData, StudyAxis, StudyData};
pub use sweep::{Series, SweepData, Verdict};
pub use thermal::ThermalData;

use crate::ChartError;

/// The results found in one directory: any of a sweep, a thermal run and a
/// simulation (each command writes its own files, so one directory may hold
/// several), or a parameter study.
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
    /// A parameter study's results (study.json and its companions).
    pub study: Option<StudyData>,
    /// A stability boundary (boundary.json, boundary.csv).
    pub boundary: Option<BoundaryData>,
}

impl Results {
    /// Reads every kind of result in `dir`. A directory without any is an
    /// error ([`ChartError::NoResults`]), as is a malformed or incomplete
    /// set of files (the error names the file).
    pub fn load(dir: &Path) -> Result<Self, ChartError> {
        if let Err(source) = std::fs::read_dir(dir) {
            return Err(ResultsError::Read { path: dir.to_owned(), source }.into());
        }
        let present = |name: &str| dir.join(name).exists();
        // A sweep's roots are in roots.csv or roots.parquet.
        let roots = judder_results::roots_file(dir).unwrap_or(ROOTS_CSV);
        // A companion file without the file that marks its run.
        for (marker, companions) in
            [(roots, &["bands.json", "summary.json"][..]), (WAVEFORM_CSV, &[SIMULATION_JSON][..])]
        {
            if let Some(companion) = companions.iter().find(|c| present(c))
                && !present(marker)
            {
                return Err(missing(dir, marker, companion));
            }
        }
        let sweep = if present(roots) { Some(SweepData::load(dir)?) } else { None };
        let thermal = if present(THERMAL_CSV) { Some(ThermalData::load(dir)?) } else { None };
        let sim = if present(WAVEFORM_CSV) { Some(SimData::load(dir)?) } else { None };
        let study = if present(STUDY_JSON) { Some(StudyData::load(dir)?) } else { None };
        let boundary = if present(BOUNDARY_JSON) { Some(BoundaryData::load(dir)?) } else { None };
        if sweep.is_none() && thermal.is_none() && sim.is_none() && study.is_none() && boundary.is_none() {
            return Err(ChartError::NoResults { dir: dir.to_owned() });
        }
        Ok(Self { dir: dir.to_owned(), sweep, thermal, sim, study, boundary })
    }

    /// The vehicle of the results (rolling radius, for road speeds): the
    /// sweep's, else the thermal run's or the simulation's parameters', else
    /// a study's first set's, else a boundary's parameters'.
    pub fn vehicle(&self) -> Option<Vehicle> {
        let sweep = self.sweep.as_ref().and_then(|s| s.vehicle);
        let thermal = || self.thermal.as_ref().and_then(|t| t.doc.as_ref()).and_then(|d| d.params.vehicle());
        let sim = || self.sim.as_ref().and_then(|s| s.summary.params.vehicle());
        let study = || {
            let first = self.study.as_ref().and_then(|s| s.sets.first());
            first.and_then(|set| set.summary.vehicle.as_ref().map(|v| v.0))
        };
        let boundary = || self.boundary.as_ref().and_then(|b| b.doc.params.vehicle());
        sweep.or_else(thermal).or_else(sim).or_else(study).or_else(boundary)
    }

    /// The scale that shows this directory's speeds in `unit`; km/h needs
    /// a vehicle ([`Self::vehicle`]), else an input error naming the
    /// directory.
    pub fn speed_scale(&self, unit: SpeedUnit) -> Result<SpeedScale, ChartError> {
        SpeedScale::new(unit, self.vehicle())
            .map_err(|reason| ChartError::Options { dir: self.dir.clone(), message: reason })
    }
}

/// `dir/name` is missing, and `dir/needed_by` needs it.
fn missing(dir: &Path, name: &str, needed_by: &str) -> ChartError {
    ResultsError::Missing {
        path: dir.join(name),
        reason: format!("{} needs it", dir.join(needed_by).display()),
    }
    .into()
}

/// Checks the files `names` of run `kind` in `dir` against the directory's
/// manifest: they must be those the run wrote, whole and unchanged, and all
/// of one generation.
fn verify(dir: &Path, kind: &str, names: &[&str]) -> Result<(), ChartError> {
    judder_results::verify_run(dir, kind, names)?;
    Ok(())
}

/// Requires each of `names` to be in `dir`, as companions of `marker`.
fn require(dir: &Path, marker: &str, names: &[&str]) -> Result<(), ChartError> {
    match names.iter().find(|name| !dir.join(name).exists()) {
        Some(name) => Err(missing(dir, name, marker)),
        None => Ok(()),
    }
}

/// Requires `values` (column `name` of `path`, one per data line) to
/// increase strictly, and at least `min_rows` of them.
fn check_increasing(
    path: &Path,
    name: &str,
    values: impl IntoIterator<Item = f64>,
    min_rows: usize,
) -> Result<(), ChartError> {
    let mut previous: Option<f64> = None;
    let mut rows = 0;
    for (k, v) in values.into_iter().enumerate() {
        if let Some(p) = previous
            && v <= p
        {
            let message = format!("line {}: {name} {v} does not increase from {p}", k + 2);
            return Err(ResultsError::Malformed { path: path.to_owned(), message }.into());
        }
        previous = Some(v);
        rows += 1;
    }
    if rows < min_rows {
        let message = format!("{rows} data rows, at least {min_rows} needed");
        return Err(ResultsError::Malformed { path: path.to_owned(), message }.into());
    }
    Ok(())
}

/// Every row of `dir/name`, after checking that `key` (its column `column`)
/// increases strictly over at least `min_rows` rows.
fn read_sorted<R: judder_results::Row>(
    dir: &Path,
    name: &str,
    column: &str,
    key: fn(&R) -> f64,
    min_rows: usize,
) -> Result<Vec<R>, ChartError> {
    let path = dir.join(name);
    let mut rows = Vec::new();
    judder_results::read_csv(&path, |row| {
        rows.push(row);
        Ok(())
    })?;
    check_increasing(&path, column, rows.iter().map(key), min_rows)?;
    Ok(rows)
}
