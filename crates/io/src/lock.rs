//! An exclusive lock on a results directory: one writer at a time.
//!
//! The lock is an advisory `flock` on `DIR/.lock` (std's `File::try_lock`),
//! held for as long as the [`DirLock`] lives and released by the operating
//! system when the process ends, however it ends: a killed run never leaves
//! a stale lock. The file itself stays; it names the last holder, so that a
//! second writer is told who has the directory.

use std::fs::{File, OpenOptions, TryLockError};
use std::io::{Read, Seek, Write};
use std::path::{Path, PathBuf};

use crate::IoError;

/// Name of the lock file in a locked directory.
pub const LOCK_FILE: &str = ".lock";

/// An exclusive lock on a directory (see the module documentation).
#[derive(Debug)]
pub struct DirLock {
    _file: File,
    path: PathBuf,
}

impl DirLock {
    /// Takes the lock of the existing directory `dir`, recording `holder`
    /// (e.g. the command line) with the process id and the time; fails at
    /// once, naming the current holder, when another process has it.
    pub fn acquire(dir: &Path, holder: &str) -> Result<Self, IoError> {
        let path = dir.join(LOCK_FILE);
        let write_error = |source| IoError::Write { path: path.clone(), source };
        let mut file = OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(&path)
            .map_err(write_error)?;
        match file.try_lock() {
            Ok(()) => {}
            Err(TryLockError::WouldBlock) => {
                return Err(IoError::Locked { dir: dir.to_owned(), holder: read_holder(&mut file) });
            }
            Err(TryLockError::Error(source)) => return Err(write_error(source)),
        }
        let since = std::time::SystemTime::now()
            .duration_since(std::time::SystemTime::UNIX_EPOCH)
            .map_or(0, |d| d.as_secs());
        let record = format!("{holder} (pid {}, since unix time {since})\n", std::process::id());
        file.set_len(0).map_err(write_error)?;
        file.rewind().map_err(write_error)?;
        file.write_all(record.as_bytes()).map_err(write_error)?;
        Ok(Self { _file: file, path })
    }

    /// The lock file.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

/// The holder recorded in a lock file held by another process. The holder
/// writes its record right after taking the lock; a contender that comes in
/// between waits for it (up to half a second) rather than report nobody.
fn read_holder(file: &mut File) -> String {
    for _ in 0..50 {
        let mut text = String::new();
        if file.rewind().is_ok()
            && file.read_to_string(&mut text).is_ok()
            && text.ends_with('\n')
            && let Some(line) = text.lines().next()
        {
            return line.trim().to_owned();
        }
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    "another process".to_owned()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_second_writer_is_refused_naming_the_holder() {
        let dir = tempfile::tempdir().unwrap();
        let first = DirLock::acquire(dir.path(), "judder sweep a.json").unwrap();
        let err = DirLock::acquire(dir.path(), "judder sweep b.json").unwrap_err();
        let message = err.to_string();
        assert!(matches!(err, IoError::Locked { .. }), "{message}");
        assert!(message.contains("judder sweep a.json") && message.contains("pid"), "{message}");
        drop(first);
        let again = DirLock::acquire(dir.path(), "judder sweep b.json").unwrap();
        assert!(again.path().ends_with(LOCK_FILE));
    }
}
