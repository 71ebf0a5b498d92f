//! The one error type of the library: every failure a user can cause is one of these,
//! with a message a person can act on. Nothing a user can type makes the library panic.

use std::path::PathBuf;

/// Everything that can go wrong, with a human message.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The point set is empty (after skipping blank and comment lines).
    #[error("{source_name}: no points")]
    NoPoints {
        /// The file (or `<stdin>`, `<points>`) that had no points.
        source_name: String,
    },
    /// A coordinate is NaN or infinite.
    #[error("{source_name}:{line}: coordinate {value} is not a finite number")]
    NonFinite {
        /// Where the point came from.
        source_name: String,
        /// 1-based line (or item) number.
        line: usize,
        /// The offending value as read.
        value: f64,
    },
    /// A line or record could not be parsed.
    #[error("{source_name}:{line}: {message}")]
    Parse {
        /// Where the record came from.
        source_name: String,
        /// 1-based line (or feature) number.
        line: usize,
        /// What is wrong with it.
        message: String,
    },
    /// A coordinate outside the range the exact triangulation can represent.
    #[error("{source_name}:{line}: coordinate {value:e} is out of range (the points span more than the exact predicates can handle: |x| must stay between about 1e-300 and 1e300 and the set must not mix both ends)")]
    OutOfRange {
        /// Where the point came from.
        source_name: String,
        /// 1-based line number.
        line: usize,
        /// The offending value.
        value: f64,
    },
    /// An α that is not a non-negative number.
    #[error("invalid alpha: {0}")]
    InvalidAlpha(String),
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's reason.
        source: std::io::Error,
    },
    /// A usage error of an output or option (unknown format, overwriting an input, …).
    #[error("{0}")]
    Usage(String),
    /// The triangulation refused the points (should not happen after validation).
    #[error("triangulation failed: {0}")]
    Triangulation(String),
}

/// The library's result type.
pub type Result<T, E = Error> = std::result::Result<T, E>;

impl Error {
    /// Wraps an I/O error with the path it concerns.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Io {
            path: path.into(),
            source,
        }
    }

    /// True when the error is the user's (bad input or usage) rather than a bug.
    pub fn is_user_error(&self) -> bool {
        !matches!(self, Error::Triangulation(_))
    }
}
