//! The one error type of the library: every failure a user can cause is one of these,
//! with a message a person can act on. Nothing a user can type makes the library panic.

use std::path::PathBuf;

/// Everything that can go wrong, with a human message.
///
/// ```
/// use alphashade_core::{Error, Triangulation};
/// let e = Triangulation::new(&[]).unwrap_err();
/// assert!(matches!(e, Error::NoPoints { .. }));
/// assert_eq!(e.to_string(), "<points>: no points");
/// ```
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
    /// A weight is NaN or infinite.
    #[error("{source_name}:{line}: weight {value} is not a finite number")]
    NonFiniteWeight {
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
    #[error("{source_name}:{line}: coordinate {value:e} is out of range: exact predicates need 0 or a magnitude between 2^-142 (about 1.8e-43) and 2^201 (about 3.2e60); scale the data into that range")]
    OutOfRange {
        /// Where the point came from.
        source_name: String,
        /// 1-based line number.
        line: usize,
        /// The offending value.
        value: f64,
    },
    /// A simplex's value (a squared radius) beyond the largest double.
    #[error("{0}")]
    ValueBeyondRange(String),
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
    /// A tiling that cannot give the exact shape: a tile size that is no size, a halo too
    /// thin for an α, pieces that do not fit together.
    #[error("tiles: {0}")]
    Tiles(String),
    /// The triangulation refused the points (should not happen after validation).
    #[error("triangulation failed: {0}")]
    Triangulation(String),
}

/// The library's result type.
///
/// ```
/// use alphashade_core::Alpha;
/// fn half(r: f64) -> alphashade_core::Result<Alpha> {
///     Alpha::radius(r / 2.0)
/// }
/// assert_eq!(half(1.0).unwrap().as_radius(), 0.5);
/// assert!(half(-1.0).is_err());
/// ```
pub type Result<T, E = Error> = std::result::Result<T, E>;

impl Error {
    /// Wraps an I/O error with the path it concerns.
    ///
    /// ```
    /// use alphashade_core::Error;
    /// let e = Error::io("points.txt", std::io::Error::new(std::io::ErrorKind::NotFound, "missing"));
    /// assert_eq!(e.to_string(), "points.txt: missing");
    /// assert!(e.is_user_error());
    /// ```
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Io {
            path: path.into(),
            source,
        }
    }

    /// True when the error is the user's (bad input or usage) rather than a bug.
    ///
    /// ```
    /// use alphashade_core::{Alpha, Error};
    /// assert!(Alpha::radius(-1.0).unwrap_err().is_user_error());
    /// assert!(!Error::Triangulation("a bug".into()).is_user_error());
    /// ```
    pub fn is_user_error(&self) -> bool {
        !matches!(self, Error::Triangulation(_))
    }
}
