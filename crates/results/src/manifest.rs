//! The manifest of a results directory: which runs it holds, and each of
//! their files with its length and SHA-256.
//!
//! Protocol (always under the directory's lock, `judder_io::DirLock`): a
//! writer first removes its run's entry ([`begin_run`]), then writes its
//! files, then records them ([`finish_run`]), the manifest itself written
//! atomically each time. A reader checks the entry of every file it reads
//! ([`verify_run`]): a directory killed half-way through a write (new
//! roots.csv, old bands.json) has no entry for that run and is refused, as
//! is a file changed or cut short since it was written. A directory can hold
//! several runs (a sweep, a thermal run, a simulation), one entry each.

use std::collections::BTreeMap;
use std::io::Read;
use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::json::{check_schema, read_json, write_json};
use crate::{ResultsError, sha256_hex};

/// File name of the manifest.
pub const MANIFEST_JSON: &str = "manifest.json";
/// Version of the manifest layout.
pub const MANIFEST_SCHEMA_VERSION: u32 = 1;

/// One file of a run.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct FileEntry {
    /// File name, relative to the directory.
    pub name: String,
    /// Length, bytes.
    pub bytes: u64,
    /// SHA-256, lower-case hex.
    pub sha256: String,
    /// Data rows of a CSV file (lines after the header).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rows: Option<u64>,
}

impl FileEntry {
    /// The entry of `bytes` written as `name` (a `.csv` name records its
    /// rows).
    pub fn of_bytes(name: &str, bytes: &[u8]) -> Self {
        let rows = is_csv(name).then(|| csv_rows(bytes));
        Self { name: name.to_owned(), bytes: bytes.len() as u64, sha256: sha256_hex(bytes), rows }
    }

    /// The entry of the file `dir/name` as it is on disk.
    pub fn of_file(dir: &Path, name: &str) -> Result<Self, ResultsError> {
        let path = dir.join(name);
        let (sha256, bytes, lines) = hash_file(&path)?;
        let rows = is_csv(name).then(|| lines.saturating_sub(1));
        Ok(Self { name: name.to_owned(), bytes, sha256, rows })
    }
}

fn is_csv(name: &str) -> bool {
    name.ends_with(".csv")
}

/// Data rows of CSV bytes: lines after the header.
fn csv_rows(bytes: &[u8]) -> u64 {
    (bytes.iter().filter(|&&b| b == b'\n').count() as u64).saturating_sub(1)
}

/// SHA-256, length and newline count of a file.
fn hash_file(path: &Path) -> Result<(String, u64, u64), ResultsError> {
    let read_error = |source| ResultsError::Read { path: path.to_owned(), source };
    let mut file = std::fs::File::open(path).map_err(read_error)?;
    let mut hasher = crate::HashingWriter::new(std::io::sink());
    let mut buffer = vec![0u8; 1 << 16];
    let mut lines = 0;
    loop {
        let n = file.read(&mut buffer).map_err(read_error)?;
        if n == 0 {
            break;
        }
        lines += buffer[..n].iter().filter(|&&b| b == b'\n').count() as u64;
        std::io::Write::write_all(&mut hasher, &buffer[..n]).expect("a sink accepts everything");
    }
    let (sha256, bytes) = hasher.digest();
    Ok((sha256, bytes, lines))
}

/// One run's entry in the manifest.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct RunEntry {
    /// `judder <version>` that wrote it.
    pub program: String,
    /// What identifies this generation of the run (e.g. the sweep's
    /// fingerprint): two entries with the same generation hold the same
    /// results.
    pub generation: String,
    /// Its files.
    pub files: Vec<FileEntry>,
}

/// manifest.json.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Manifest {
    /// [`MANIFEST_SCHEMA_VERSION`].
    pub schema_version: u32,
    /// The runs in the directory, by kind (`sweep`, `thermal`, `simulation`,
    /// `study`).
    pub runs: BTreeMap<String, RunEntry>,
}

impl Manifest {
    /// The manifest of `dir`; an empty one when there is none (a directory
    /// written by nothing yet). A damaged manifest is an error.
    pub fn read(dir: &Path) -> Result<Self, ResultsError> {
        let path = dir.join(MANIFEST_JSON);
        if !path.exists() {
            return Ok(Self { schema_version: MANIFEST_SCHEMA_VERSION, runs: BTreeMap::new() });
        }
        let manifest: Manifest = read_json(&path)?;
        check_schema(&path, manifest.schema_version, MANIFEST_SCHEMA_VERSION)?;
        Ok(manifest)
    }

    fn write(&self, dir: &Path) -> Result<(), ResultsError> {
        write_json(&dir.join(MANIFEST_JSON), self)
    }
}

/// Removes the entry of run `kind` before its files are written (the other
/// runs' entries stay). A manifest that cannot be read is replaced.
pub fn begin_run(dir: &Path, kind: &str) -> Result<(), ResultsError> {
    let mut manifest = Manifest::read(dir).unwrap_or_default();
    manifest.schema_version = MANIFEST_SCHEMA_VERSION;
    manifest.runs.remove(kind);
    manifest.write(dir)
}

/// Records run `kind` with its files, after they are all written.
pub fn finish_run(
    dir: &Path,
    kind: &str,
    generation: &str,
    files: Vec<FileEntry>,
) -> Result<(), ResultsError> {
    let mut manifest = Manifest::read(dir).unwrap_or_default();
    manifest.schema_version = MANIFEST_SCHEMA_VERSION;
    let program = format!("judder {}", env!("CARGO_PKG_VERSION"));
    manifest.runs.insert(kind.to_owned(), RunEntry { program, generation: generation.to_owned(), files });
    manifest.write(dir)
}

/// Checks that run `kind` of `dir` is complete and that each of `files` is
/// exactly as it was written (length and SHA-256); returns the run's entry.
/// A file missing from the entry, or the entry missing, means the run was
/// interrupted or its files come from different runs.
pub fn verify_run(dir: &Path, kind: &str, files: &[&str]) -> Result<RunEntry, ResultsError> {
    let manifest_path = dir.join(MANIFEST_JSON);
    for &name in files {
        if !dir.join(name).exists() {
            return Err(ResultsError::Missing {
                path: dir.join(name),
                reason: format!("the directory holds no finished {kind} run"),
            });
        }
    }
    if !manifest_path.exists() {
        return Err(ResultsError::Missing {
            path: manifest_path,
            reason: "no judder run finished writing into this directory (an interrupted run?)".to_owned(),
        });
    }
    let manifest = Manifest::read(dir)?;
    let Some(entry) = manifest.runs.get(kind) else {
        return Err(ResultsError::Malformed {
            path: manifest_path,
            message: format!(
                "no finished {kind} run is recorded: the directory holds an interrupted or foreign run \
                 (rerun the command that writes it)"
            ),
        });
    };
    for &name in files {
        let Some(recorded) = entry.files.iter().find(|f| f.name == name) else {
            return Err(ResultsError::Malformed {
                path: manifest_path,
                message: format!("{name} is not a file of the recorded {kind} run"),
            });
        };
        let path = dir.join(name);
        let (sha256, length, lines) = hash_file(&path)?;
        if length != recorded.bytes {
            let found = lines.saturating_sub(1);
            let message = match recorded.rows {
                Some(rows) if found < rows => format!(
                    "{found} rows, the run wrote {rows}: {} rows are missing (the file was cut short)",
                    rows - found
                ),
                _ => format!(
                    "{length} bytes, the run wrote {} (the file was cut short or changed since)",
                    recorded.bytes
                ),
            };
            return Err(ResultsError::Malformed { path, message });
        }
        if sha256 != recorded.sha256 {
            return Err(ResultsError::Malformed {
                path,
                message: "its content differs from what the run wrote (SHA-256 mismatch)".to_owned(),
            });
        }
    }
    Ok(entry.clone())
}

/// Writes the files of one run and records them in the manifest: the
/// run's entry is removed by [`RunWriter::begin`] and written again, with
/// every file's length and SHA-256, by [`RunWriter::finish`]. Hold the
/// directory's lock (`judder_io::DirLock`) while it lives.
pub struct RunWriter<'a> {
    dir: &'a Path,
    kind: &'a str,
    files: Vec<FileEntry>,
}

impl<'a> RunWriter<'a> {
    /// Starts writing run `kind` into `dir` (created if missing).
    pub fn begin(dir: &'a Path, kind: &'a str) -> Result<Self, ResultsError> {
        std::fs::create_dir_all(dir)
            .map_err(|source| judder_io::IoError::Write { path: dir.to_owned(), source })?;
        begin_run(dir, kind)?;
        Ok(Self { dir, kind, files: Vec::new() })
    }

    /// Writes a CSV file of the run (header and rows), atomically.
    pub fn csv<'r, R: crate::Row + 'r>(
        &mut self,
        name: &str,
        rows: impl IntoIterator<Item = &'r R>,
    ) -> Result<(), ResultsError> {
        let mut bytes = format!("{}\n", R::header_line()).into_bytes();
        crate::write_rows(&mut bytes, rows).expect("writing to memory cannot fail");
        self.bytes(name, &bytes)
    }

    /// Writes a JSON document of the run, atomically.
    pub fn json<T: Serialize>(&mut self, name: &str, value: &T) -> Result<(), ResultsError> {
        self.bytes(name, crate::to_json_text(value).as_bytes())
    }

    /// Writes a file of the run with these exact bytes, atomically.
    pub fn bytes(&mut self, name: &str, bytes: &[u8]) -> Result<(), ResultsError> {
        judder_io::atomic_write(&self.dir.join(name), bytes)?;
        self.files.push(FileEntry::of_bytes(name, bytes));
        Ok(())
    }

    /// Records the run's files in the manifest.
    pub fn finish(self, generation: &str) -> Result<(), ResultsError> {
        finish_run(self.dir, self.kind, generation, self.files)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_run_is_verified_until_a_file_changes() {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        begin_run(d, "sweep").unwrap();
        std::fs::write(d.join("roots.csv"), "a,b\n1,2\n").unwrap();
        std::fs::write(d.join("bands.json"), "{}\n").unwrap();
        let files =
            vec![FileEntry::of_file(d, "roots.csv").unwrap(), FileEntry::of_bytes("bands.json", b"{}\n")];
        finish_run(d, "sweep", "g1", files).unwrap();
        assert_eq!(verify_run(d, "sweep", &["roots.csv", "bands.json"]).unwrap().generation, "g1");
        // Another run's entry is independent.
        begin_run(d, "thermal").unwrap();
        assert!(verify_run(d, "sweep", &["roots.csv"]).is_ok());
        assert!(verify_run(d, "thermal", &[]).is_err());
        // Cut short, changed, or a new generation begun: refused.
        std::fs::write(d.join("roots.csv"), "a,b\n1,3\n").unwrap();
        let err = verify_run(d, "sweep", &["roots.csv"]).unwrap_err().to_string();
        assert!(err.contains("SHA-256"), "{err}");
        std::fs::write(d.join("roots.csv"), "a,b\n").unwrap();
        let err = verify_run(d, "sweep", &["roots.csv"]).unwrap_err().to_string();
        assert!(err.contains("0 rows, the run wrote 1: 1 rows are missing"), "{err}");
        begin_run(d, "sweep").unwrap();
        let err = verify_run(d, "sweep", &["bands.json"]).unwrap_err().to_string();
        assert!(err.contains("interrupted"), "{err}");
    }
}
