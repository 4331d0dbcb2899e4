//! The file system at the edge of judder (the numerical crates take plain
//! structs): parameter files, atomic file writes, reads with a size cap, and
//! the number format of tables.

mod atomic;
mod error;
mod lock;
mod params_file;
mod read;
mod setting;
pub mod strict;

pub use atomic::{
    AtomicFile, SyncHandle, TEMPORARY_MARK, atomic_write, atomic_write_unsynced, atomic_write_with,
    remove_temporary_files,
};
pub use error::IoError;
pub use lock::{DirLock, LOCK_FILE};
pub use params_file::{
    MAX_PARAMS_BYTES, ParamsDocument, VehicleSection, document_from_json, load_document, load_params,
    params_from_json,
};
pub use read::{LineCapped, MAX_LINE_BYTES, read_capped, read_text_capped};
pub use setting::{Setting, parse_setting};

/// Shortest text that reads back as exactly `x` (Rust's `{:?}` for f64:
/// round-trip, with an exponent for very small or large magnitudes).
pub fn fmt_f64(x: f64) -> String {
    format!("{x:?}")
}
