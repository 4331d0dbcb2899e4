//! File formats of judder, kept at the edge (the numerical crates take plain
//! structs): parameter files, atomic file writes, and the number format used
//! in every CSV and table.

mod atomic;
mod error;
mod params_file;

pub use atomic::{atomic_write, atomic_write_unsynced, atomic_write_with};
pub use error::IoError;
pub use params_file::{ParamsDocument, load_params, params_from_json, params_from_value};

/// Shortest text that reads back as exactly `x` (Rust's `{:?}` for f64:
/// round-trip, with an exponent for very small or large magnitudes).
pub fn fmt_f64(x: f64) -> String {
    format!("{x:?}")
}
