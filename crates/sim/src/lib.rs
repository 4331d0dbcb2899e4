//! Time-domain simulation of the hot-judder delay equations (10)–(14) and the
//! analysis of a run (the paper's Section 3.4, Figs. 7–10).
//!
//! [`simulate`] integrates the caliper/disc vibration x1, x2, x3 with the
//! Runge–Kutta–Gill method at a fixed step h = T/M (T = 1/f one revolution,
//! M steps per revolution), the face expansions u_i, u_o on a ring buffer of
//! one revolution; [`analyse`] reads off the growth rate and spectrum of x1,
//! the number of hot spots and the phase between the faces; [`rightmost_root`]
//! gives the linear analysis (judder-det) to compare them with; [`hot_spot_map`]
//! turns the expansion pattern into face temperatures on top of the Section 2
//! thermal model (judder-thermal, [`pad_exit_temperatures`]; Fig. 10).
//!
//! The model is linear: the response scales with the initial disturbance,
//! and its growth rate and frequency are those of the rightmost
//! characteristic root. Their agreement is the project's strongest check of
//! both halves of the program (docs/model.md §7).
//!
//! Units are SI (m, s, Hz, K). This crate does no I/O.

mod analysis;
mod config;
mod error;
mod linear;
mod map;
pub mod rkg;
mod simulate;

pub use analysis::{
    Analysis, AnalysisOptions, GrowthFit, MIN_PROMINENCE, Profile, Spectrum, analyse, growth_fit, profile,
    spectrum,
};
pub use config::{
    DEFAULT_DURATION_S, DEFAULT_INITIAL_X1_M, DEFAULT_STEPS_PER_MODE_PERIOD, DEFAULT_WAVEFORM_ROWS,
    InitialState, MAX_STEPS, MIN_STEPS_PER_MODE_PERIOD, MIN_STEPS_PER_REV, Plan, SimConfig,
    default_steps_per_rev, minimum_steps_per_rev,
};
pub use error::SimError;
pub use linear::{DEFAULT_HOT_SPOT_RANGE, LinearReference, rightmost_root};
pub use map::{DEFAULT_DTV_M, HotSpotMap, PadExit, hot_spot_map, pad_exit_temperatures};
pub use simulate::{Progress, Revolution, Run, State, WaveformSample, simulate, simulate_with_progress};
