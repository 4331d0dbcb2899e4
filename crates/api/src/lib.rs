//! The computations behind judder's commands, as library functions.
//!
//! Each function takes the command's inputs as plain values (a
//! [`ParamsInput`] for `--params`/`--set`, a request struct for the flags)
//! and returns what the command's `--json` prints, so that the CLI and the
//! Python module (`crates/python`) go through one code path and give the same
//! numbers bit for bit. Errors are an [`ApiError`]: bad input or a failure
//! while running, each with the one-line message the CLI prints
//! ([`one_line`]).
//!
//! This crate reads parameter files (through `judder-io`) and writes
//! nothing.

mod error;
mod modes;
mod params;
mod roots;
mod simulate;
mod sweep;
mod thermal;

pub use error::{ApiError, BoxError, one_line};
pub use modes::modes_json;
pub use params::{ParamsInput, ParamsSource, check_hot_spots, units};
pub use roots::{RootSensitivity, RootsOutcome, RootsRequest, roots};
pub use simulate::{SimOutcome, SimPrepared, SimRequest, prepare_simulation};
pub use sweep::sweep_error;
pub use thermal::{ThermalRequest, thermal};
