use std::fs;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use crate::IoError;

/// Writes `bytes` to `path` atomically: into a temporary file in the same
/// directory, flushed and synced, then renamed over `path`. A reader sees
/// either the old file or the whole new one, never a part.
pub fn atomic_write(path: &Path, bytes: &[u8]) -> Result<(), IoError> {
    atomic_write_with(path, |w| w.write_all(bytes))
}

/// As [`atomic_write`], with the content produced by `fill` on a buffered
/// writer.
pub fn atomic_write_with(
    path: &Path,
    fill: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<(), IoError> {
    write_renamed(path, fill, true)
}

/// As [`atomic_write`] but without the fsync: the rename still makes the
/// file appear whole or not at all to a process that reads it after this
/// one is killed, but a power cut may lose it. For checkpoints, which are
/// validated when read and recomputed when missing.
pub fn atomic_write_unsynced(path: &Path, bytes: &[u8]) -> Result<(), IoError> {
    write_renamed(path, |w| w.write_all(bytes), false)
}

/// A file being written atomically: into a temporary file beside its path
/// (`.NAME.tmp-PID`), renamed over the path by [`AtomicFile::commit`] after
/// an fsync. Dropped without a commit, the temporary file is removed and
/// the path is left as it was.
pub struct AtomicFile {
    path: PathBuf,
    tmp: PathBuf,
    writer: Option<BufWriter<fs::File>>,
}

/// The temporary name of `path` for this process.
fn temporary_path(path: &Path) -> Result<PathBuf, IoError> {
    let dir = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let name = path.file_name().ok_or_else(|| IoError::Write {
        path: path.to_owned(),
        source: std::io::Error::new(std::io::ErrorKind::InvalidInput, "not a file name"),
    })?;
    Ok(dir.join(format!(".{}{TEMPORARY_MARK}{}", name.to_string_lossy(), std::process::id())))
}

/// What the temporary files of [`AtomicFile`] carry in their names
/// (`.NAME.tmp-PID`), so that a later run can remove a killed run's.
pub const TEMPORARY_MARK: &str = ".tmp-";

impl AtomicFile {
    /// Starts writing `path`.
    pub fn create(path: &Path) -> Result<Self, IoError> {
        let tmp = temporary_path(path)?;
        let file =
            fs::File::create(&tmp).map_err(|source| IoError::Write { path: path.to_owned(), source })?;
        Ok(Self { path: path.to_owned(), tmp, writer: Some(BufWriter::new(file)) })
    }

    /// The writer of the content.
    pub fn writer(&mut self) -> &mut dyn Write {
        self.writer.as_mut().expect("an uncommitted AtomicFile has its writer")
    }

    /// Flushes and syncs what was written so far, so that a later
    /// [`Self::commit`] has little left to sync: a caller can let the disk
    /// catch up on another thread while it computes.
    pub fn sync(&mut self) -> Result<(), IoError> {
        let error = |source| IoError::Write { path: self.path.clone(), source };
        let writer = self.writer.as_mut().expect("an uncommitted AtomicFile has its writer");
        writer.flush().map_err(error)?;
        writer.get_ref().sync_all().map_err(error)
    }

    /// A handle that syncs, from another thread, what this file's writer
    /// has handed to the operating system so far, while this thread writes
    /// on: the data goes to the disk during the writing, and [`Self::sync`]
    /// or [`Self::commit`] has only the rest to wait for.
    pub fn sync_handle(&self) -> Result<SyncHandle, IoError> {
        let writer = self.writer.as_ref().expect("an uncommitted AtomicFile has its writer");
        let file = writer
            .get_ref()
            .try_clone()
            .map_err(|source| IoError::Write { path: self.path.clone(), source })?;
        Ok(SyncHandle { path: self.path.clone(), file })
    }

    /// Flushes, syncs and renames the file into place.
    pub fn commit(mut self) -> Result<(), IoError> {
        let error = |source| IoError::Write { path: self.path.clone(), source };
        let writer = self.writer.take().expect("an uncommitted AtomicFile has its writer");
        let file = writer.into_inner().map_err(|e| error(e.into_error()))?;
        file.sync_all().map_err(error)?;
        fs::rename(&self.tmp, &self.path).map_err(error)
    }
}

/// Syncs an [`AtomicFile`]'s data from another thread
/// ([`AtomicFile::sync_handle`]).
pub struct SyncHandle {
    path: PathBuf,
    file: fs::File,
}

impl SyncHandle {
    /// Syncs the data written so far (not what the writer still buffers).
    pub fn sync_data(&self) -> Result<(), IoError> {
        self.file.sync_data().map_err(|source| IoError::Write { path: self.path.clone(), source })
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if self.writer.take().is_some() {
            let _ = fs::remove_file(&self.tmp);
        }
    }
}

/// Removes the temporary files of [`AtomicFile`]s (and of the other atomic
/// writes) that killed runs left in `dir`; returns how many. Call it only
/// while holding the directory's lock.
pub fn remove_temporary_files(dir: &Path) -> std::io::Result<usize> {
    let mut removed = 0;
    let entries = match fs::read_dir(dir) {
        Ok(entries) => entries,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(0),
        Err(e) => return Err(e),
    };
    for entry in entries {
        let entry = entry?;
        let name = entry.file_name();
        let name = name.to_string_lossy();
        if name.starts_with('.') && name.contains(TEMPORARY_MARK) && entry.file_type()?.is_file() {
            fs::remove_file(entry.path())?;
            removed += 1;
        }
    }
    Ok(removed)
}

fn write_renamed(
    path: &Path,
    fill: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
    sync: bool,
) -> Result<(), IoError> {
    let error = |source| IoError::Write { path: path.to_owned(), source };
    let tmp = temporary_path(path)?;
    let result = (|| {
        let file = fs::File::create(&tmp)?;
        let mut writer = std::io::BufWriter::new(file);
        fill(&mut writer)?;
        let file = writer.into_inner().map_err(|e| e.into_error())?;
        if sync {
            file.sync_all()?;
        }
        fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    result.map_err(error)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A file synced while being written keeps what follows, and still
    /// appears only at the commit.
    #[test]
    fn syncs_before_the_commit() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.csv");
        let mut file = AtomicFile::create(&path).unwrap();
        file.writer().write_all(b"head,").unwrap();
        file.sync().unwrap();
        file.writer().write_all(b"tail").unwrap();
        assert!(!path.exists());
        file.commit().unwrap();
        assert_eq!(fs::read(&path).unwrap(), b"head,tail");
    }

    /// Syncs from another thread while the file is written change nothing
    /// of what it holds.
    #[test]
    fn syncs_from_another_thread_while_written() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.csv");
        let mut file = AtomicFile::create(&path).unwrap();
        let handle = file.sync_handle().unwrap();
        std::thread::scope(|scope| {
            let syncing = scope.spawn(|| (0..20).try_for_each(|_| handle.sync_data()));
            for k in 0..2000 {
                writeln!(file.writer(), "{k}").unwrap();
            }
            syncing.join().unwrap().unwrap();
        });
        assert!(!path.exists());
        file.commit().unwrap();
        let expected: String = (0..2000).map(|k| format!("{k}\n")).collect();
        assert_eq!(fs::read_to_string(&path).unwrap(), expected);
    }

    #[test]
    fn writes_and_replaces() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.csv");
        atomic_write(&path, b"one").unwrap();
        atomic_write(&path, b"two").unwrap();
        assert_eq!(fs::read_to_string(&path).unwrap(), "two");
        let leftovers: Vec<_> = fs::read_dir(dir.path()).unwrap().collect();
        assert_eq!(leftovers.len(), 1);
    }

    #[test]
    fn a_failing_writer_leaves_the_old_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.csv");
        atomic_write(&path, b"old").unwrap();
        let err = atomic_write_with(&path, |w| {
            w.write_all(b"partial")?;
            Err(std::io::Error::other("interrupted"))
        });
        assert!(err.is_err());
        assert_eq!(fs::read_to_string(&path).unwrap(), "old");
        assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[test]
    fn unsynced_write_replaces_too() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("unit.json");
        atomic_write_unsynced(&path, b"first").unwrap();
        atomic_write_unsynced(&path, b"second").unwrap();
        assert_eq!(fs::read_to_string(&path).unwrap(), "second");
        assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[test]
    fn an_atomic_file_appears_only_when_committed() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("roots.csv");
        let mut file = AtomicFile::create(&path).unwrap();
        file.writer().write_all(b"rows").unwrap();
        assert!(!path.exists());
        file.commit().unwrap();
        assert_eq!(fs::read_to_string(&path).unwrap(), "rows");
        let mut dropped = AtomicFile::create(&path).unwrap();
        dropped.writer().write_all(b"half").unwrap();
        drop(dropped);
        assert_eq!(fs::read_to_string(&path).unwrap(), "rows");
        assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[test]
    fn temporary_files_of_killed_runs_are_removed() {
        let dir = tempfile::tempdir().unwrap();
        fs::write(dir.path().join(".roots.csv.tmp-12345"), "partial").unwrap();
        fs::write(dir.path().join("roots.csv"), "kept").unwrap();
        assert_eq!(remove_temporary_files(dir.path()).unwrap(), 1);
        assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 1);
        assert_eq!(remove_temporary_files(&dir.path().join("missing")).unwrap(), 0);
    }

    #[test]
    fn missing_directory_is_an_error() {
        let dir = tempfile::tempdir().unwrap();
        let err = atomic_write(&dir.path().join("no/such/dir/x"), b"x").unwrap_err();
        assert!(err.to_string().contains("cannot write"));
    }
}
