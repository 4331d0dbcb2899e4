//! A thermal run's result files: thermal.csv and revolutions.csv.

use std::path::Path;

use super::csv::{check_increasing, read_columns};
use crate::ChartError;

/// One row of thermal.csv.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThermalRow {
    /// Time, s.
    pub t_s: f64,
    /// Inner face temperature T_1, K.
    pub surface_inner_k: f64,
    /// Outer face temperature T_{n−1}, K.
    pub surface_outer_k: f64,
    /// Mean temperature through the thickness (Eq. 7), K.
    pub mean_k: f64,
    /// Disc thickness (Eq. 8), m.
    pub thickness_m: f64,
}

/// One row of revolutions.csv: the thickness around one pad contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RevolutionRow {
    /// Revolution number, from 0.
    pub index: u64,
    /// Time the revolution enters the pads, s.
    pub t_entry_s: f64,
    /// Thickness just before the pads, m.
    pub u_in_m: f64,
    /// Thickness just after the pads, m.
    pub u_out_m: f64,
    /// Expansion rate α = u_out/u_in (Eq. 9), dimensionless.
    pub alpha: f64,
    /// Shrinkage rate β = u'_in/u_out (Eq. 9), dimensionless.
    pub beta: f64,
}

/// Everything `judder thermal --out` wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct ThermalData {
    /// thermal.csv, by time.
    pub samples: Vec<ThermalRow>,
    /// revolutions.csv (complete revolutions only), when present.
    pub revolutions: Option<Vec<RevolutionRow>>,
}

/// The file that marks a thermal run.
pub(crate) const THERMAL: &str = "thermal.csv";

impl ThermalData {
    /// Reads thermal.csv (at least two rows, increasing time) and
    /// revolutions.csv when present.
    pub fn load(dir: &Path) -> Result<Self, ChartError> {
        let path = dir.join(THERMAL);
        let names = ["t_s", "surface_inner_k", "surface_outer_k", "mean_k", "thickness_m"];
        let c = read_columns(&path, &names, 2)?;
        check_increasing(&path, "t_s", &c[0], true)?;
        let samples = (0..c[0].len())
            .map(|k| ThermalRow {
                t_s: c[0][k],
                surface_inner_k: c[1][k],
                surface_outer_k: c[2][k],
                mean_k: c[3][k],
                thickness_m: c[4][k],
            })
            .collect();
        let path = dir.join("revolutions.csv");
        let revolutions = if path.exists() {
            let names = ["index", "t_entry_s", "u_in_m", "u_out_m", "alpha", "beta"];
            let c = read_columns(&path, &names, 0)?;
            check_increasing(&path, "t_entry_s", &c[1], true)?;
            let rows = (0..c[0].len())
                .map(|k| RevolutionRow {
                    index: c[0][k] as u64,
                    t_entry_s: c[1][k],
                    u_in_m: c[2][k],
                    u_out_m: c[3][k],
                    alpha: c[4][k],
                    beta: c[5][k],
                })
                .collect();
            Some(rows)
        } else {
            None
        };
        Ok(Self { samples, revolutions })
    }
}
