//! A sweep's result files: roots.csv, bands.json, summary.json, rates.csv,
//! and the names of its spreadsheet exports (critical_speeds.csv, peaks.csv,
//! growth_map.csv).

use std::collections::BTreeMap;
use std::path::Path;

use judder_model::{Branch, Params, Vehicle};
use judder_results::{
    BANDS_JSON, Band, BandsFile, CRITICAL_SPEEDS_CSV, GROWTH_MAP_CSV, PEAKS_CSV, RATES_CSV, ROOTS_CSV,
    RateRow, ResultsError, RootRow, SUMMARY_JSON, SWEEP_RUN, Summary,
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

/// The verdict of one hot-spot number along the speed grid: at each grid
/// speed the strip's rightmost root (largest σ), whatever its label.
#[derive(Debug, Clone, PartialEq)]
pub struct Verdict {
    /// Hot-spot number n.
    pub hot_spots: u32,
    /// One row of roots.csv per grid speed, by increasing speed: the cell's
    /// root with the largest σ (its `branch` says which family it is).
    pub points: Vec<RootRow>,
}

/// Everything a sweep wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepData {
    /// Every labelled thermal (hot-spot number, branch) of roots.csv, by n,
    /// anti-phase first: per cell the rightmost root carrying the label.
    pub series: Vec<Series>,
    /// The strips' rightmost roots, one [`Verdict`] per hot-spot number, by n.
    pub rightmost: Vec<Verdict>,
    /// Every row of roots.csv that is in no labelled series: mechanical and
    /// unlabelled roots, and further roots of a label in one cell, in file
    /// order.
    pub others: Vec<RootRow>,
    /// bands.json.
    pub bands: BandsFile,
    /// summary.json.
    pub summary: Summary,
    /// The parameters of summary.json, resolved.
    pub params: Params,
    /// The vehicle of summary.json (rolling radius, for road speeds).
    pub vehicle: Option<Vehicle>,
    /// rates.csv, in the thermal-rates mode.
    pub rates: Option<Vec<RateRow>>,
    /// The spreadsheet exports present in the directory (verified against
    /// the manifest): [`CRITICAL_SPEEDS_CSV`], [`PEAKS_CSV`], [`GROWTH_MAP_CSV`].
    pub exports: Vec<&'static str>,
}

impl SweepData {
    /// Reads the sweep results in `dir`; roots.csv, bands.json and
    /// summary.json must all be there, rates.csv and the exports are read
    /// (verified) when present.
    pub fn load(dir: &Path) -> Result<Self, ChartError> {
        let roots_file = judder_results::roots_file(dir).unwrap_or(ROOTS_CSV);
        require(dir, roots_file, &[BANDS_JSON, SUMMARY_JSON])?;
        let mut files = vec![roots_file, BANDS_JSON, SUMMARY_JSON];
        let exports: Vec<&'static str> = [CRITICAL_SPEEDS_CSV, PEAKS_CSV, GROWTH_MAP_CSV]
            .into_iter()
            .filter(|name| dir.join(name).exists())
            .collect();
        files.extend(&exports);
        if dir.join(RATES_CSV).exists() {
            files.push(RATES_CSV);
        }
        super::verify(dir, SWEEP_RUN, &files)?;
        let (series, rightmost, others) = read_roots(dir)?;
        let bands = BandsFile::read(dir)?;
        let summary = Summary::read(dir)?;
        let params = summary.params.resolve().map_err(|e| ResultsError::Malformed {
            path: dir.join(SUMMARY_JSON),
            message: format!("params: {e}"),
        })?;
        let vehicle = summary.vehicle.as_ref().map(|v| v.0);
        let rates = dir.join(RATES_CSV).exists();
        let rates = rates
            .then(|| read_sorted(dir, RATES_CSV, "speed_hz", |r: &RateRow| r.speed_hz, 1))
            .transpose()?;
        Ok(Self { series, rightmost, others, bands, summary, params, vehicle, rates, exports })
    }

    /// Smallest and largest hot-spot number of roots.csv.
    pub fn hot_spot_range(&self) -> (u32, u32) {
        let lo = self.rightmost.iter().map(|s| s.hot_spots).min().unwrap_or(1);
        let hi = self.rightmost.iter().map(|s| s.hot_spots).max().unwrap_or(1);
        (lo, hi)
    }

    /// Lowest and highest speed of roots.csv, Hz.
    pub fn speed_range(&self) -> (f64, f64) {
        let ends = self.rightmost.iter().flat_map(|s| [s.points.first(), s.points.last()]).flatten();
        ends.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| (lo.min(p.speed_hz), hi.max(p.speed_hz)))
    }

    /// The bands.json entry of a series.
    pub fn band_of(&self, series: &Series) -> Option<&Band> {
        self.band(series.hot_spots, series.branch.name())
    }

    /// The bands.json entry of hot-spot number `n` and series `name`
    /// (`anti-phase`, `in-phase` or `rightmost`).
    pub fn band(&self, n: u32, name: &str) -> Option<&Band> {
        self.bands.bands.iter().find(|b| b.hot_spots == n && b.branch == name)
    }

    /// Every root of roots.csv: the labelled series' and the others.
    pub fn every_root(&self) -> impl Iterator<Item = &RootRow> {
        self.series.iter().flat_map(|s| &s.points).chain(&self.others)
    }
}

type Roots = (Vec<Series>, Vec<Verdict>, Vec<RootRow>);

/// The roots of roots.csv, or of roots.parquet when there is no CSV.
fn read_roots(dir: &Path) -> Result<Roots, ChartError> {
    let mut series: BTreeMap<(u32, usize), Series> = BTreeMap::new();
    let mut verdicts: BTreeMap<u32, Verdict> = BTreeMap::new();
    let mut others = Vec::new();
    let rows = judder_results::read_roots(dir, |row: RootRow| {
        if row.hot_spots == 0 {
            return Err("hot_spots 0 is not a hot-spot number".into());
        }
        // The strip's rightmost root: the rows of one cell are consecutive.
        let verdict = verdicts
            .entry(row.hot_spots)
            .or_insert_with(|| Verdict { hot_spots: row.hot_spots, points: Vec::new() });
        match verdict.points.last_mut() {
            Some(last) if last.speed_hz == row.speed_hz => {
                if row.sigma > last.sigma {
                    *last = row;
                }
            }
            Some(last) if last.speed_hz > row.speed_hz => {
                return Err(format!("speed {} Hz does not increase for n = {}", row.speed_hz, row.hot_spots));
            }
            _ => verdict.points.push(row),
        }
        if !row.branch.is_thermal() {
            others.push(row);
            return Ok(());
        }
        let rank = Branch::ALL.iter().position(|&b| b == row.branch).unwrap_or(Branch::ALL.len());
        let entry = series.entry((row.hot_spots, rank)).or_insert_with(|| Series {
            hot_spots: row.hot_spots,
            branch: row.branch,
            points: Vec::new(),
        });
        // A cell may hold several roots of one label (strong coupling): the
        // series takes the rightmost of them, the others are kept apart.
        match entry.points.last_mut() {
            Some(last) if last.speed_hz == row.speed_hz => {
                if row.sigma > last.sigma {
                    others.push(*last);
                    *last = row;
                } else {
                    others.push(row);
                }
            }
            _ => entry.points.push(row),
        }
        Ok(())
    })?;
    if rows == 0 {
        return Err(ResultsError::Malformed {
            path: dir.join(judder_results::roots_file(dir).unwrap_or(ROOTS_CSV)),
            message: "no roots (only a header)".into(),
        }
        .into());
    }
    Ok((series.into_values().collect(), verdicts.into_values().collect(), others))
}
