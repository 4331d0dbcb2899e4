//! Everything written to stdout goes through here, so that a closed pipe
//! (`judder params --json | head -1`) ends the command quietly instead of
//! panicking in `println!`.

use std::io::Write as _;

use crate::failure::Failure;

/// Writes `args` to stdout and flushes: [`Failure::Closed`] when the reader
/// has gone (broken pipe), a failure while running for any other error.
pub fn write_fmt(args: std::fmt::Arguments) -> Result<(), Failure> {
    let mut out = std::io::stdout().lock();
    out.write_fmt(args).and_then(|()| out.flush()).map_err(failure)
}

/// Writes `bytes` to stdout and flushes, as [`write_fmt`].
pub fn write_bytes(bytes: &[u8]) -> Result<(), Failure> {
    let mut out = std::io::stdout().lock();
    out.write_all(bytes).and_then(|()| out.flush()).map_err(failure)
}

fn failure(error: std::io::Error) -> Failure {
    if error.kind() == std::io::ErrorKind::BrokenPipe {
        Failure::Closed
    } else {
        Failure::Runtime(anyhow::anyhow!("cannot write to stdout: {error}"))
    }
}

/// `print!` that returns `Result<(), Failure>` (see [`write_fmt`]).
macro_rules! out {
    ($($arg:tt)*) => {
        $crate::output::write_fmt(format_args!($($arg)*))
    };
}

/// `println!` that returns `Result<(), Failure>` (see [`write_fmt`]).
macro_rules! outln {
    () => {
        $crate::output::write_fmt(format_args!("\n"))
    };
    ($($arg:tt)*) => {
        $crate::output::write_fmt(format_args!("{}\n", format_args!($($arg)*)))
    };
}

pub(crate) use {out, outln};
