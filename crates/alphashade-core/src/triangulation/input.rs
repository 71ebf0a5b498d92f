//! What the triangulation accepts: coordinates exact predicates can hold, and duplicates
//! merged into their smallest input index.

use crate::error::Error;

/// Accepts a coordinate the exact triangulation can handle: finite, `|c| ≤ 2²⁰¹` and either
/// zero or `|c| ≥ 2⁻¹⁴²` (spade's documented range; squared values stay inside f64 too).
///
/// ```
/// use alphashade_core::internals::triangulation::{check_coordinate, CoordinateError};
/// assert!(check_coordinate(0.0).is_ok() && check_coordinate(-1.5e60).is_ok());
/// assert!(matches!(check_coordinate(f64::INFINITY), Err(CoordinateError::NonFinite(_))));
/// assert!(matches!(check_coordinate(1e300), Err(CoordinateError::OutOfRange(_))));
/// assert!(matches!(check_coordinate(1e-300), Err(CoordinateError::OutOfRange(_))));
/// ```
pub fn check_coordinate(c: f64) -> std::result::Result<(), CoordinateError> {
    if !c.is_finite() {
        Err(CoordinateError::NonFinite(c))
    } else if c.abs() > spade::MAX_ALLOWED_VALUE || (c != 0.0 && c.abs() < spade::MIN_ALLOWED_VALUE)
    {
        Err(CoordinateError::OutOfRange(c))
    } else {
        Ok(())
    }
}

/// Why a coordinate was refused (see [`check_coordinate`]).
///
/// ```
/// use alphashade_core::internals::triangulation::{check_coordinate, CoordinateError};
/// match check_coordinate(f64::NAN) {
///     Err(CoordinateError::NonFinite(v)) => assert!(v.is_nan()),
///     other => panic!("{other:?}"),
/// }
/// ```
#[derive(Debug, Clone, Copy)]
pub enum CoordinateError {
    /// NaN or ±∞.
    NonFinite(f64),
    /// Too large or too tiny for exact predicates.
    OutOfRange(f64),
}

impl CoordinateError {
    /// The error, located at `line` of `source_name`.
    ///
    /// ```
    /// use alphashade_core::internals::triangulation::check_coordinate;
    /// let e = check_coordinate(f64::NAN).unwrap_err().at("points.txt", 3);
    /// assert_eq!(e.to_string(), "points.txt:3: coordinate NaN is not a finite number");
    /// ```
    pub fn at(self, source_name: &str, line: usize) -> Error {
        match self {
            CoordinateError::NonFinite(value) => Error::NonFinite {
                source_name: source_name.into(),
                line,
                value,
            },
            CoordinateError::OutOfRange(value) => Error::OutOfRange {
                source_name: source_name.into(),
                line,
                value,
            },
        }
    }
}

/// The groups of two or more identical input points, each ascending, in no particular
/// order (`-0.0` and `0.0` are one position).
pub(super) fn positions_in_groups(points: &[[f64; 2]]) -> Vec<Vec<u32>> {
    let key = |i: u32| {
        let p = points[i as usize];
        ((p[0] + 0.0).to_bits(), (p[1] + 0.0).to_bits())
    };
    let mut order: Vec<u32> = (0..points.len() as u32).collect();
    // Any total order that puts equal positions together will do; bits are cheapest.
    order.sort_unstable_by_key(|&i| (key(i), i));
    order
        .chunk_by(|&i, &j| key(i) == key(j))
        .filter(|group| group.len() > 1)
        .map(<[u32]>::to_vec)
        .collect()
}

/// Groups identical input points (the triangulation kept one of each, with whichever input
/// index it saw last), makes every vertex carry its group's smallest index and returns the
/// groups. Runs only when duplicates exist, so the common case pays no sort.
pub(super) fn merge_duplicates(points: &[[f64; 2]], vertex_input: &mut [u32]) -> Vec<Vec<u32>> {
    let mut groups = positions_in_groups(points);
    let mut representative: Vec<u32> = (0..points.len() as u32).collect();
    for group in &groups {
        for &i in group {
            representative[i as usize] = group[0]; // the smallest index
        }
    }
    for v in vertex_input.iter_mut() {
        *v = representative[*v as usize];
    }
    groups.sort_unstable_by_key(|g| g[0]);
    groups
}
