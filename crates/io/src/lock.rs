//! An exclusive lock on a results directory: one writer at a time.
//!
//! The lock is an advisory `flock` on `DIR/.lock` (std's `File::try_lock`),
//! held for as long as the [`DirLock`] lives and released by the operating
//! system when the process ends, however it ends: a killed run never leaves
//! a stale lock. The file itself stays; while the lock is held it names the
//! holder, so that a second writer is told who has the directory. A holder
//! empties it when it lets go; a record left by a killed holder names a
//! process that no longer runs and is never reported.

use std::fs::{File, OpenOptions, TryLockError};
use std::io::{Read, Seek, Write};
use std::path::{Path, PathBuf};

use crate::IoError;

/// Name of the lock file in a locked directory.
pub const LOCK_FILE: &str = ".lock";

/// An exclusive lock on a directory (see the module documentation).
#[derive(Debug)]
pub struct DirLock {
    file: File,
    path: PathBuf,
}

impl DirLock {
    /// Takes the lock of the existing directory `dir`, recording `holder`
    /// (e.g. the command line) with the process id and the time; fails at
    /// once (within half a second), naming the current holder, when another
    /// process has it.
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
        // A contender that comes in between a holder taking the lock and
        // writing its record (or between a holder emptying its record and
        // letting go) reads no live holder: it tries again, for up to half a
        // second, rather than report nobody or a process that has gone.
        let mut attempts = 0;
        loop {
            match file.try_lock() {
                Ok(()) => break,
                Err(TryLockError::WouldBlock) => {
                    if let Some(holder) = live_holder(&mut file) {
                        return Err(IoError::Locked { dir: dir.to_owned(), holder });
                    }
                    attempts += 1;
                    if attempts == 50 {
                        let holder = "another process".to_owned();
                        return Err(IoError::Locked { dir: dir.to_owned(), holder });
                    }
                    std::thread::sleep(std::time::Duration::from_millis(10));
                }
                Err(TryLockError::Error(source)) => return Err(write_error(source)),
            }
        }
        let since = std::time::SystemTime::now()
            .duration_since(std::time::SystemTime::UNIX_EPOCH)
            .map_or(0, |d| d.as_secs());
        let record = format!("{holder} (pid {}, since unix time {since})\n", std::process::id());
        file.set_len(0).map_err(write_error)?;
        file.rewind().map_err(write_error)?;
        file.write_all(record.as_bytes()).map_err(write_error)?;
        Ok(Self { file, path })
    }

    /// The lock file.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

impl Drop for DirLock {
    /// Empties the record before the lock is released (when the file
    /// closes), so no later contender reads this process as the holder.
    fn drop(&mut self) {
        let _ = self.file.set_len(0);
    }
}

/// The holder recorded in a lock file, if it is complete and names a
/// process that still runs.
fn live_holder(file: &mut File) -> Option<String> {
    let mut text = String::new();
    file.rewind().ok()?;
    file.read_to_string(&mut text).ok()?;
    let line = text.lines().next().filter(|_| text.ends_with('\n'))?;
    record_pid(line).is_some_and(process_is_running).then(|| line.trim().to_owned())
}

/// The process id in a record `"… (pid N, since unix time T)"`.
fn record_pid(line: &str) -> Option<u32> {
    let (_, rest) = line.rsplit_once("(pid ")?;
    rest.split(',').next()?.trim().parse().ok()
}

/// Whether a process with this id exists. Where `/proc` is not mounted the
/// record is trusted.
fn process_is_running(pid: u32) -> bool {
    !Path::new("/proc/self").exists() || Path::new(&format!("/proc/{pid}")).exists()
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
        drop(again);
        assert_eq!(std::fs::read_to_string(dir.path().join(LOCK_FILE)).unwrap(), "");
    }

    #[test]
    fn a_record_left_by_a_process_that_has_gone_is_not_reported() {
        assert_eq!(record_pid("judder sweep a.json (pid 4242, since unix time 7)"), Some(4242));
        assert_eq!(record_pid("no pid here"), None);
        assert!(process_is_running(std::process::id()));
        // Linux pids stay below 2^22 (pid_max); this one never runs.
        assert!(!process_is_running(u32::MAX - 1));
    }
}
