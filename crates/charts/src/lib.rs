//! Charts and reports of judder results: the paper's figures and the charts a
//! brake NVH engineer expects, drawn from the files the other commands write.
//!
//! [`Results::load`] reads a results directory: a sweep (roots.csv,
//! bands.json, summary.json, rates.csv), a thermal run (thermal.csv,
//! revolutions.csv, thermal.json) and a simulation (waveform.csv,
//! spectrum.csv, profile.csv, hotspots.csv, simulation.json), whichever are
//! there, or a parameter study (study.json, study.csv, worst.csv and each
//! set's bands), or a stability boundary (boundary.csv, boundary.json).
//! [`figures`] lists every [`Figure`] those results allow; a figure renders
//! itself as SVG or PNG ([`Figure::render`]). [`plot_directory`] writes them
//! all into `DIR/charts/`, [`write_report`] assembles `DIR/report.html`.
//!
//! Invariants: rendering is deterministic (the same results give the same
//! bytes) and needs no system library: text is laid out and rasterised with
//! the DejaVu Sans font embedded in this crate (`fonts/`), registered with
//! plotters' ab_glyph support. This is a presentation crate: it reads result
//! files and writes charts and reports (atomically, through
//! [`judder_io::atomic_write`]); it computes nothing but what it draws.
//!
//! Units are those of the result files (Hz, 1/s, K, m, s) but for speeds,
//! which [`PlotOptions::speed_unit`] shows in Hz, rpm or km/h; axis labels
//! state them. SVG charts carry `<title>` tooltips on their meaningful
//! marks (peaks, map runs, root-locus points).

mod data;
mod diff;
mod error;
mod figure;
mod figures;
mod font;
mod layout;
mod plot;
mod raster;
mod report;
mod style;
mod tips;

pub use data::{
    BoundaryData, Results, Series, SetData, SimData, StudyAxis, StudyData, SweepData, ThermalData, Verdict,
};
pub use diff::{MAX_DIFF_CHARTS, render_diff_page, write_diff_page};
pub use error::ChartError;
pub use figure::{Figure, Format, Size};
pub use figures::{Branches, PlotOptions, figures};
pub use font::FONT_FAMILY;
pub use plot::{PlotOutcome, plot_directory};
pub use report::{ImageFormat, ReportOptions, render_report, write_report};
