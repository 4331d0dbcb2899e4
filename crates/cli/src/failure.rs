//! The ways a command fails, and how each is reported.

use std::process::ExitCode;

/// A failed command: bad input (exit 2) or a failure while running (exit 1).
#[derive(Debug)]
pub enum Failure {
    /// The input is wrong: flags, values, files. Exit code 2.
    Input(anyhow::Error),
    /// Something went wrong while running. Exit code 1.
    Runtime(anyhow::Error),
    /// Whoever read stdout has closed it (`judder … | head -1`): the
    /// command stops writing and ends quietly with exit code 0, as `cat`
    /// or ripgrep do.
    Closed,
    /// The command ran to its end and its answer is "yes, something
    /// differs" (`judder diff`): exit code 1, nothing on stderr (as
    /// diff(1) and `git diff --exit-code`).
    Differs,
}

impl Failure {
    /// Prints `judder: error: …` as one line and returns the exit code.
    pub fn report(self) -> ExitCode {
        let (error, code) = match self {
            Failure::Input(e) => (e, 2),
            Failure::Runtime(e) => (e, 1),
            Failure::Closed => return ExitCode::SUCCESS,
            Failure::Differs => return ExitCode::from(1),
        };
        let message = judder_api::one_line(&*error);
        eprintln!("judder: error: {message}");
        ExitCode::from(code)
    }
}

impl From<judder_api::ApiError> for Failure {
    fn from(error: judder_api::ApiError) -> Self {
        match error {
            judder_api::ApiError::Input(e) => Failure::Input(anyhow::Error::from_boxed(e)),
            judder_api::ApiError::Runtime(e) => Failure::Runtime(anyhow::Error::from_boxed(e)),
        }
    }
}

/// Marks any error as bad input.
pub trait InputContext<T> {
    /// Wraps the error as [`Failure::Input`].
    fn input(self) -> Result<T, Failure>;
}

impl<T, E: Into<anyhow::Error>> InputContext<T> for Result<T, E> {
    fn input(self) -> Result<T, Failure> {
        self.map_err(|e| Failure::Input(e.into()))
    }
}
