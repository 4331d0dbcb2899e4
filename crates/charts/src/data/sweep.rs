//! A sweep's result files: roots.csv, bands.json, summary.json, rates.csv.

use std::collections::BTreeMap;
use std::path::Path;

use judder_det::Branch;
use judder_model::Params;
use judder_sweep::output::{BandsFile, Summary};

use super::csv::{for_each_row, number, read_columns};
use crate::ChartError;

/// One row of roots.csv: a thermal root at one speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RootPoint {
    /// Rotation speed f, Hz.
    pub speed_hz: f64,
    /// Real part σ of the root s (time scaled by the rotation), dimensionless.
    pub sigma: f64,
    /// Growth rate σω, 1/s.
    pub growth_per_s: f64,
    /// Judder frequency Im(s)·f, Hz.
    pub frequency_hz: f64,
    /// Whether the cell's root count was certified.
    pub certified: bool,
}

/// The roots of one (hot-spot number, branch) along the speed grid.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Hot-spot number n.
    pub hot_spots: u32,
    /// Anti-phase or in-phase thermal root.
    pub branch: Branch,
    /// Roots by increasing speed.
    pub points: Vec<RootPoint>,
}

/// One row of rates.csv (thermal-rates mode): α, β at one speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RatesRow {
    /// Rotation speed, Hz.
    pub speed_hz: f64,
    /// Expansion rate α, dimensionless (> 1).
    pub alpha: f64,
    /// Shrinkage rate β, dimensionless (< 1).
    pub beta: f64,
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
    pub rates: Option<Vec<RatesRow>>,
}

fn read_summary(path: &Path) -> Result<Summary, ChartError> {
    let summary: Summary = match judder_sweep::output::read_json(path) {
        Ok(summary) => summary,
        Err(judder_sweep::SweepError::Results { message, .. }) => {
            return Err(ChartError::malformed(path, message));
        }
        Err(other) => return Err(ChartError::malformed(path, other.to_string())),
    };
    if summary.schema_version != judder_sweep::output::SCHEMA_VERSION {
        return Err(ChartError::malformed(
            path,
            format!(
                "schema_version {} is not {}",
                summary.schema_version,
                judder_sweep::output::SCHEMA_VERSION
            ),
        ));
    }
    Ok(summary)
}

/// The file that marks a sweep's results.
pub(crate) const ROOTS: &str = "roots.csv";

fn branch_rank(branch: Branch) -> u8 {
    match branch {
        Branch::AntiPhase => 0,
        Branch::InPhase => 1,
        Branch::Mechanical => 2,
    }
}

impl SweepData {
    /// Reads the sweep results in `dir`; roots.csv, bands.json and
    /// summary.json must all be there, rates.csv is read when present.
    pub fn load(dir: &Path) -> Result<Self, ChartError> {
        let roots_path = dir.join(ROOTS);
        for name in ["bands.json", "summary.json"] {
            let path = dir.join(name);
            if !path.exists() {
                return Err(ChartError::Missing {
                    path,
                    reason: format!("{} needs it", roots_path.display()),
                });
            }
        }
        let series = read_roots(&roots_path)?;
        let results = |e: judder_sweep::SweepError| match e {
            judder_sweep::SweepError::Results { path, message } => ChartError::Malformed { path, message },
            other => ChartError::malformed(dir, other.to_string()),
        };
        let bands = judder_sweep::output::read_bands(dir).map_err(results)?;
        let summary_path = dir.join("summary.json");
        let summary = read_summary(&summary_path)?;
        let params = summary
            .params
            .resolve()
            .map_err(|e| ChartError::malformed(&summary_path, format!("params: {e}")))?;
        let rates_path = dir.join("rates.csv");
        let rates = if rates_path.exists() { Some(read_rates(&rates_path)?) } else { None };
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
        let lo = self
            .series
            .iter()
            .filter_map(|s| s.points.first())
            .map(|p| p.speed_hz)
            .fold(f64::INFINITY, f64::min);
        let hi = self
            .series
            .iter()
            .filter_map(|s| s.points.last())
            .map(|p| p.speed_hz)
            .fold(f64::NEG_INFINITY, f64::max);
        (lo, hi)
    }
}

fn read_roots(path: &Path) -> Result<Vec<Series>, ChartError> {
    let names = ["speed_hz", "hot_spots", "branch", "sigma", "growth_per_s", "frequency_hz", "certified"];
    let mut series: BTreeMap<(u32, u8), Series> = BTreeMap::new();
    let rows = for_each_row(path, &names, |f| {
        let hot_spots: u32 = f[1]
            .parse()
            .ok()
            .filter(|&n| n >= 1)
            .ok_or_else(|| format!("hot_spots {:?} is not a positive integer", f[1]))?;
        let branch = Branch::from_name(f[2])
            .filter(|b| b.is_thermal())
            .ok_or_else(|| format!("branch {:?} is neither anti-phase nor in-phase", f[2]))?;
        let certified = match f[6] {
            "true" => true,
            "false" => false,
            other => return Err(format!("certified {other:?} is neither true nor false")),
        };
        let point = RootPoint {
            speed_hz: number(f[0], "speed_hz")?,
            sigma: number(f[3], "sigma")?,
            growth_per_s: number(f[4], "growth_per_s")?,
            frequency_hz: number(f[5], "frequency_hz")?,
            certified,
        };
        let entry = series.entry((hot_spots, branch_rank(branch))).or_insert_with(|| Series {
            hot_spots,
            branch,
            points: Vec::new(),
        });
        if entry.points.last().is_some_and(|last| last.speed_hz >= point.speed_hz) {
            return Err(format!(
                "speed {} Hz does not increase for n = {hot_spots} ({})",
                point.speed_hz,
                branch.name()
            ));
        }
        entry.points.push(point);
        Ok(())
    })?;
    if rows == 0 {
        return Err(ChartError::malformed(path, "no roots (only a header)"));
    }
    Ok(series.into_values().collect())
}

fn read_rates(path: &Path) -> Result<Vec<RatesRow>, ChartError> {
    let c = read_columns(path, &["speed_hz", "alpha", "beta"], 1)?;
    super::csv::check_increasing(path, "speed_hz", &c[0], true)?;
    Ok((0..c[0].len()).map(|k| RatesRow { speed_hz: c[0][k], alpha: c[1][k], beta: c[2][k] }).collect())
}
