//! JSON result documents: pretty-printed with a trailing newline, written
//! atomically, read with a size cap.

use std::path::Path;

use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::ResultsError;

/// Largest JSON result document read, bytes (summary.json and bands.json of
/// the largest grids are a few MB; a checkpoint of 64 speeds × 10 000
/// hot-spot numbers stays below 100 MB).
pub const MAX_JSON_BYTES: u64 = 256 << 20;

/// `value` as pretty JSON with a trailing newline.
pub fn to_json_text<T: Serialize>(value: &T) -> String {
    let mut text = serde_json::to_string_pretty(value).expect("result documents serialise");
    text.push('\n');
    text
}

/// Writes `value` as pretty JSON with a trailing newline, atomically.
pub fn write_json<T: Serialize>(path: &Path, value: &T) -> Result<(), ResultsError> {
    judder_io::atomic_write(path, to_json_text(value).as_bytes())?;
    Ok(())
}

/// Reads a JSON result document (at most [`MAX_JSON_BYTES`]), naming the
/// file in errors.
pub fn read_json<T: DeserializeOwned>(path: &Path) -> Result<T, ResultsError> {
    let bytes = judder_io::read_capped(path, MAX_JSON_BYTES).map_err(|e| match e {
        judder_io::IoError::Read { path, source } => ResultsError::Read { path, source },
        other => ResultsError::malformed(path, other.to_string()),
    })?;
    serde_json::from_slice(&bytes).map_err(|e| ResultsError::malformed(path, e.to_string()))
}

/// Checks a document's `schema_version` against the version this program
/// writes.
pub fn check_schema(path: &Path, found: u32, expected: u32) -> Result<(), ResultsError> {
    if found == expected {
        Ok(())
    } else {
        Err(ResultsError::malformed(
            path,
            format!(
                "schema_version {found} is not {expected}, the version this judder reads; rerun the command"
            ),
        ))
    }
}
