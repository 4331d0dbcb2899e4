//! Errors of the command functions: bad input or a failure while running.

use std::error::Error;

/// Any error, boxed, with its chain of causes.
pub type BoxError = Box<dyn Error + Send + Sync + 'static>;

/// A command that failed: the CLI exits with 2 for [`ApiError::Input`] and 1
/// for [`ApiError::Runtime`]; the Python module raises `judder.JudderError`
/// (a `ValueError`) or `RuntimeError`.
#[derive(Debug, thiserror::Error)]
pub enum ApiError {
    /// The input is wrong: values, files, settings.
    #[error(transparent)]
    Input(BoxError),
    /// Something went wrong while running (e.g. an overflow of a simulation).
    #[error(transparent)]
    Runtime(BoxError),
}

impl ApiError {
    /// Bad input.
    pub fn input(error: impl Into<BoxError>) -> Self {
        Self::Input(error.into())
    }

    /// A failure while running.
    pub fn runtime(error: impl Into<BoxError>) -> Self {
        Self::Runtime(error.into())
    }

    /// The one-line message (see [`one_line`]).
    pub fn message(&self) -> String {
        one_line(self)
    }
}

/// The message of an error and its causes on one line, skipping a cause the
/// message already quotes: what `judder: error: …` prints.
pub fn one_line(error: &(dyn Error + 'static)) -> String {
    let mut message = error.to_string();
    let mut cause = error.source();
    while let Some(e) = cause {
        let text = e.to_string();
        if !message.contains(&text) {
            message = format!("{message}: {text}");
        }
        cause = e.source();
    }
    message.replace('\n', " ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_line_joins_causes_it_does_not_already_quote() {
        let io = std::io::Error::other("disk full");
        let error = judder_io::IoError::Write { path: "x".into(), source: io };
        let line = one_line(&error);
        assert!(line.contains("disk full"), "{line}");
        assert_eq!(line.matches("disk full").count(), 1, "{line}");
        assert_eq!(ApiError::input("two\nlines").message(), "two lines");
    }
}
