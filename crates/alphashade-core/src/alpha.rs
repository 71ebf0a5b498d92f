//! The α parameter in the four conventions users arrive with.
//!
//! alphashade's public parameter is the **radius** `r` of the empty disk. Internally every
//! value is a **squared radius** `r²` (as in CGAL and GUDHI). A simplex belongs to the
//! complex at α iff its value ≤ `r²` (closed, as CGAL).

use crate::error::{Error, Result};

/// An α value. Stored as the squared radius; built from any of the four conventions.
///
/// ```
/// use alphashade_core::Alpha;
/// let a = Alpha::radius(0.5).unwrap();
/// assert_eq!(a.squared_radius(), 0.25);
/// assert_eq!(Alpha::squared(0.25).unwrap(), a);        // CGAL, GUDHI, PostGIS
/// assert_eq!(Alpha::inverse(2.0).unwrap(), a);         // 1/r: Python `alphashape`
/// assert_eq!(Alpha::inverse_squared(4.0).unwrap(), a); // 1/r²: BurstTriangulator
/// ```
#[derive(Debug, Clone, Copy, PartialEq, PartialOrd)]
pub struct Alpha {
    squared_radius: f64,
}

impl Alpha {
    /// α from the radius `r ≥ 0` of the empty disk (`+∞` allowed: the convex hull).
    ///
    /// ```
    /// use alphashade_core::Alpha;
    /// assert_eq!(Alpha::radius(0.5).unwrap().squared_radius(), 0.25);
    /// assert_eq!(Alpha::radius(f64::INFINITY).unwrap().squared_radius(), f64::INFINITY);
    /// assert!(Alpha::radius(-1.0).is_err());
    /// ```
    pub fn radius(r: f64) -> Result<Self> {
        check("radius", r)?;
        Ok(Alpha {
            squared_radius: r * r,
        })
    }

    /// α from the squared radius `r² ≥ 0` (CGAL, GUDHI and PostGIS convention).
    ///
    /// ```
    /// use alphashade_core::Alpha;
    /// assert_eq!(Alpha::squared(0.25).unwrap().radius_value(), 0.5);
    /// assert!(Alpha::squared(f64::NAN).is_err());
    /// ```
    pub fn squared(r_squared: f64) -> Result<Self> {
        check("squared radius", r_squared)?;
        Ok(Alpha {
            squared_radius: r_squared,
        })
    }

    /// α from the inverse radius `1/r > 0` (Python `alphashape`, the 1983 paper).
    /// `0` means an infinite radius.
    ///
    /// ```
    /// use alphashade_core::Alpha;
    /// assert_eq!(Alpha::inverse(2.0).unwrap().radius_value(), 0.5);
    /// assert_eq!(Alpha::inverse(0.0).unwrap().squared_radius(), f64::INFINITY);
    /// assert!(Alpha::inverse(-0.5).is_err());
    /// ```
    pub fn inverse(inverse_radius: f64) -> Result<Self> {
        check("inverse radius", inverse_radius)?;
        Ok(Alpha {
            squared_radius: 1.0 / (inverse_radius * inverse_radius),
        })
    }

    /// α from the inverse squared radius `1/r² > 0` (BurstTriangulator's `alpha`).
    /// `0` means an infinite radius.
    ///
    /// ```
    /// use alphashade_core::Alpha;
    /// assert_eq!(Alpha::inverse_squared(4.0).unwrap().squared_radius(), 0.25);
    /// assert_eq!(Alpha::inverse_squared(0.0).unwrap().squared_radius(), f64::INFINITY);
    /// ```
    pub fn inverse_squared(inverse_squared_radius: f64) -> Result<Self> {
        check("inverse squared radius", inverse_squared_radius)?;
        Ok(Alpha {
            squared_radius: 1.0 / inverse_squared_radius,
        })
    }

    /// The squared radius `r²`: the value simplices are compared with.
    ///
    /// ```
    /// assert_eq!(alphashade_core::Alpha::radius(3.0).unwrap().squared_radius(), 9.0);
    /// ```
    pub fn squared_radius(self) -> f64 {
        self.squared_radius
    }

    /// The radius `r`: the smallest double whose square is at least the squared radius, so
    /// that `Alpha::radius(a.radius_value())` never drops a simplex of value `r²`.
    ///
    /// ```
    /// use alphashade_core::Alpha;
    /// assert_eq!(Alpha::radius(0.5).unwrap().radius_value(), 0.5);
    /// let a = Alpha::squared(2.0).unwrap();
    /// let r = a.radius_value();
    /// assert!(r * r >= 2.0 && Alpha::radius(r).unwrap() >= a);
    /// ```
    pub fn radius_value(self) -> f64 {
        covering_radius(self.squared_radius)
    }

    /// `1/r`.
    ///
    /// ```
    /// assert_eq!(alphashade_core::Alpha::radius(0.25).unwrap().inverse_radius(), 4.0);
    /// ```
    pub fn inverse_radius(self) -> f64 {
        1.0 / self.radius_value()
    }

    /// `1/r²`.
    ///
    /// ```
    /// assert_eq!(alphashade_core::Alpha::radius(0.5).unwrap().inverse_squared_radius(), 4.0);
    /// ```
    pub fn inverse_squared_radius(self) -> f64 {
        1.0 / self.squared_radius
    }
}

/// The radius that covers a squared radius: `√v` rounded so that `r · r ≥ v`. Every radius
/// the library reports (spectrum, Betti curve, persistence, optimal α) is one of these, so a
/// radius read off the spectrum and passed back as `--alpha` includes the simplex it names.
///
/// ```
/// use alphashade_core::alpha::covering_radius;
/// for v in [0.3125, 2.0, 1e-300, 7.0e20] {
///     let r = covering_radius(v);
///     assert!(r * r >= v && r <= v.sqrt() * (1.0 + 1e-15));
/// }
/// ```
pub fn covering_radius(v: f64) -> f64 {
    let mut r = v.sqrt();
    while r.is_finite() && r * r < v {
        r = r.next_up();
    }
    r
}

fn check(what: &str, v: f64) -> Result<()> {
    if v.is_nan() || v < 0.0 {
        return Err(Error::InvalidAlpha(format!(
            "the {what} must be a non-negative number, got {v}"
        )));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn conventions_agree() {
        let r = 0.3_f64;
        let a = Alpha::radius(r).unwrap();
        assert!(
            (Alpha::squared(r * r).unwrap().squared_radius() - a.squared_radius()).abs() < 1e-16
        );
        assert!(
            (Alpha::inverse(1.0 / r).unwrap().squared_radius() - a.squared_radius()).abs() < 1e-15
        );
        assert!(
            (Alpha::inverse_squared(1.0 / (r * r))
                .unwrap()
                .squared_radius()
                - a.squared_radius())
            .abs()
                < 1e-15
        );
        assert!((a.inverse_radius() - 1.0 / r).abs() < 1e-12);
    }

    #[test]
    fn rejects_negative_and_nan() {
        assert!(Alpha::radius(-1.0).is_err());
        assert!(Alpha::squared(f64::NAN).is_err());
        assert!(Alpha::inverse(-0.5).is_err());
        assert_eq!(Alpha::inverse(0.0).unwrap().squared_radius(), f64::INFINITY);
        assert_eq!(
            Alpha::radius(f64::INFINITY).unwrap().squared_radius(),
            f64::INFINITY
        );
    }
}
