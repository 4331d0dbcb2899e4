//! Shared pieces of judder's fuzz targets (`fuzz_targets/*.rs`, run by
//! `scripts/fuzz.sh`): a structure-aware JSON generator ([`json`]), the
//! multi-file container of the result-directory targets ([`container`],
//! [`results`]) and per-process scratch directories on a RAM disk
//! ([`scratch_dir`]).
//!
//! Every target takes either raw bytes or, when the input starts with
//! [`STRUCTURED`], a generated document: raw inputs keep the real files of
//! the corpora meaningful, generated ones reach the checks behind the
//! syntax (the right keys, duplicates, arrays for objects, numbers at and
//! beyond every limit, deep nesting).

pub mod container;
pub mod json;
pub mod results;

pub use results::RESULT_FILES;

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// First byte of an input that is to be decoded by the target's generator
/// instead of being parsed as it is (0xFF never starts UTF-8 text, so no
/// real file in a corpus is read that way).
pub const STRUCTURED: u8 = 0xFF;

/// The input split into its mode: `Ok(rest)` for a structured input
/// (first byte [`STRUCTURED`]), `Err(data)` for a raw one.
pub fn split_mode(data: &[u8]) -> Result<&[u8], &[u8]> {
    match data.split_first() {
        Some((&STRUCTURED, rest)) => Ok(rest),
        _ => Err(data),
    }
}

/// A scratch directory of this process for `target`, created on first use
/// under `$JUDDER_FUZZ_SCRATCH`, else `/dev/shm` (a RAM disk: the writers
/// fsync), else the system's temporary directory. `scripts/fuzz.sh`
/// removes those of finished processes.
pub fn scratch_dir(target: &str) -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let base = std::env::var_os("JUDDER_FUZZ_SCRATCH").map(PathBuf::from).unwrap_or_else(|| {
            let shm = Path::new("/dev/shm");
            if shm.is_dir() { shm.to_owned() } else { std::env::temp_dir() }
        });
        let dir = base.join(format!("judder-fuzz-{target}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("the scratch directory can be created");
        dir
    })
}

/// The files of the manifest target's directory (name, content), shared
/// with the seed generator (`examples/seeds.rs`) so that its manifests
/// match them.
pub const MANIFEST_DIR_FILES: &[(&str, &[u8])] = &[
    ("roots.csv", b"speed_hz,hot_spots\n40.0,9\n"),
    ("bands.json", b"{}\n"),
    ("thermal.csv", b""),
    ("waveform.csv", b"t_s\n0.0\n1.0\n"),
];

/// The sweep files of the checkpoint target's two plans: fixed rates, and
/// thermal rates.
pub const CHECKPOINT_PLANS: [&str; 2] = [
    r#"{"name": "fixed", "speed_hz": {"values": [40, 41.39]}, "hot_spots": {"from": 9, "to": 10}}"#,
    r#"{"name": "thermal", "speed_hz": {"from": 30, "to": 31, "step": 0.5}, "hot_spots": {"from": 1, "to": 2},
        "rates": {"mode": "thermal", "braking_time_s": 2, "refine": 1}}"#,
];

/// Empties `dir` (files and subdirectories), keeping the directory.
pub fn clear_dir(dir: &Path) {
    for entry in std::fs::read_dir(dir).expect("the scratch directory is readable").flatten() {
        let path = entry.path();
        if entry.file_type().is_ok_and(|t| t.is_dir()) {
            std::fs::remove_dir_all(&path).expect("scratch subdirectories can be removed");
        } else {
            std::fs::remove_file(&path).expect("scratch files can be removed");
        }
    }
}
