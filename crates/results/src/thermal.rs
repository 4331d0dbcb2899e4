//! The files of a thermal run (`judder thermal --out`): thermal.csv and
//! revolutions.csv.

use serde::{Deserialize, Serialize};

use crate::format::shortest;
use crate::table::Row;

/// File name of the temperature series.
pub const THERMAL_CSV: &str = "thermal.csv";
/// File name of the per-revolution rates.
pub const REVOLUTIONS_CSV: &str = "revolutions.csv";

/// One row of thermal.csv: the disc at one time step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ThermalRow {
    /// Time, s.
    #[serde(with = "shortest")]
    pub t_s: f64,
    /// Inner face temperature T_1, K (Fig. 2).
    #[serde(with = "shortest")]
    pub surface_inner_k: f64,
    /// Outer face temperature T_{n−1}, K.
    #[serde(with = "shortest")]
    pub surface_outer_k: f64,
    /// Mean temperature through the thickness (Eq. 7), K (Fig. 3).
    #[serde(with = "shortest")]
    pub mean_k: f64,
    /// Disc thickness (Eq. 8), m (Fig. 4).
    #[serde(with = "shortest")]
    pub thickness_m: f64,
}

impl Row for ThermalRow {
    const HEADER: &'static [&'static str] =
        &["t_s", "surface_inner_k", "surface_outer_k", "mean_k", "thickness_m"];
}

/// One row of revolutions.csv: the thickness around one pad contact.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RevolutionRow {
    /// Revolution number, from 0.
    pub index: u64,
    /// Time the revolution enters the pads, s.
    #[serde(with = "shortest")]
    pub t_entry_s: f64,
    /// Thickness just before the pads, m.
    #[serde(with = "shortest")]
    pub u_in_m: f64,
    /// Thickness just after the pads, m.
    #[serde(with = "shortest")]
    pub u_out_m: f64,
    /// Expansion rate α = u_out/u_in (Eq. 9), dimensionless.
    #[serde(with = "shortest")]
    pub alpha: f64,
    /// Shrinkage rate β = u'_in/u_out (Eq. 9), dimensionless.
    #[serde(with = "shortest")]
    pub beta: f64,
}

impl Row for RevolutionRow {
    const HEADER: &'static [&'static str] = &["index", "t_entry_s", "u_in_m", "u_out_m", "alpha", "beta"];
}
