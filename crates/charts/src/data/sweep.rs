//! A sweep's result files: roots.csv, bands.json, summary.json, rates.csv.

use std::collections::BTreeMap;
use std::path::Path;

use judder_model::{Branch, Params};
use judder_results::{
    BANDS_JSON, Band, BandsFile, RATES_CSV, ROOTS_CSV, RateRow, ResultsError, RootRow, SUMMARY_JSON,
    SWEEP_RUN, Summary,
};

use super::{read_sorted, require};
use crate::ChartError;

/// The roots of one (hot-spot number, branch) along the speed grid.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Hot-spot number n.
    pub hot_spots: u32,
    /// Anti-phase or in-phase thermal root.
    pub branch: Branch,
    /// The rows of roots.csv of this series, by increasing speed.
    pub points: Vec<RootRow>,
}

/// Everything a sweep wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepData {
    /// Every (hot-spot number, branch) of roots.csv, by n, anti-phase first.
    pub series: Vec<Series>,
    /// bands.json.
    pub bands: BandsFile,
    /// summary.json.
    pub summary: Summary,
    /// The parameters of summary.json, resolved.
    pub params: Params,
    /// rates.csv, in the thermal-rates mode.
    pub rates: Option<Vec<RateRow>>,
}

impl SweepData {
    /// Reads the sweep results in `dir`; roots.csv, bands.json and
    /// summary.json must all be there, rates.csv is read when present.
    pub fn load(dir: &Path) -> Result<Self, ChartError> {
        require(dir, ROOTS_CSV, &[BANDS_JSON, SUMMARY_JSON])?;
        let mut files = vec![ROOTS_CSV, BANDS_JSON, SUMMARY_JSON];
        if dir.join(RATES_CSV).exists() {
            files.push(RATES_CSV);
        }
        super::verify(dir, SWEEP_RUN, &files)?;
        let series = read_roots(&dir.join(ROOTS_CSV))?;
        let bands = BandsFile::read(dir)?;
        let summary = Summary::read(dir)?;
        let params = summary.params.resolve().map_err(|e| ResultsError::Malformed {
            path: dir.join(SUMMARY_JSON),
            message: format!("params: {e}"),
        })?;
        let rates = dir.join(RATES_CSV).exists();
        let rates = rates
            .then(|| read_sorted(dir, RATES_CSV, "speed_hz", |r: &RateRow| r.speed_hz, 1))
            .transpose()?;
        Ok(Self { series, bands, summary, params, rates })
    }

    /// Smallest and largest hot-spot number of roots.csv.
    pub fn hot_spot_range(&self) -> (u32, u32) {
        let lo = self.series.iter().map(|s| s.hot_spots).min().unwrap_or(1);
        let hi = self.series.iter().map(|s| s.hot_spots).max().unwrap_or(1);
        (lo, hi)
    }

    /// Lowest and highest speed of roots.csv, Hz.
    pub fn speed_range(&self) -> (f64, f64) {
        let ends = self.series.iter().flat_map(|s| [s.points.first(), s.points.last()]).flatten();
        ends.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| (lo.min(p.speed_hz), hi.max(p.speed_hz)))
    }

    /// The bands.json entry of a series.
    pub fn band_of(&self, series: &Series) -> Option<&Band> {
        self.bands.bands.iter().find(|b| b.hot_spots == series.hot_spots && b.branch == series.branch.name())
    }
}

fn read_roots(path: &Path) -> Result<Vec<Series>, ChartError> {
    let mut series: BTreeMap<(u32, usize), Series> = BTreeMap::new();
    let rows = judder_results::read_csv(path, |row: RootRow| {
        if row.hot_spots == 0 {
            return Err("hot_spots 0 is not a hot-spot number".into());
        }
        if !row.branch.is_thermal() {
            // Mechanical and unlabelled roots are not part of a thermal series.
            return Ok(());
        }
        let rank = Branch::ALL.iter().position(|&b| b == row.branch).unwrap_or(Branch::ALL.len());
        let entry = series.entry((row.hot_spots, rank)).or_insert_with(|| Series {
            hot_spots: row.hot_spots,
            branch: row.branch,
            points: Vec::new(),
        });
        // A cell may hold several roots of one label (strong coupling): the
        // series is the rightmost, the first of them in file order.
        if entry.points.last().is_some_and(|last| last.speed_hz == row.speed_hz) {
            return Ok(());
        }
        if entry.points.last().is_some_and(|last| last.speed_hz > row.speed_hz) {
            return Err(format!(
                "speed {} Hz does not increase for n = {} ({})",
                row.speed_hz,
                row.hot_spots,
                row.branch.name()
            ));
        }
        entry.points.push(row);
        Ok(())
    })?;
    if rows == 0 {
        return Err(ResultsError::Malformed {
            path: path.to_owned(),
            message: "no roots (only a header)".into(),
        }
        .into());
    }
    Ok(series.into_values().collect())
}
