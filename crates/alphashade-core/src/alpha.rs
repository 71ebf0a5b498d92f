//! The α parameter in the four conventions users arrive with.
//!
//! alphashade's public parameter is the **radius** `r` of the empty disk. Internally every
//! value is a **squared radius** `r²` (as in CGAL and GUDHI). A simplex belongs to the
//! complex at α iff its value ≤ `r²` (closed, as CGAL).

use std::cmp::Ordering;

use crate::error::{Error, Result};
use crate::exact::{cmp_ratio, round_up, Dyadic, Ratio};

/// An α value, kept exactly as given in its convention (so `Alpha::radius(1e-200)` stays
/// 1e-200 though its square is below the smallest double), with the squared radius the
/// simplices are compared with derived from it. Equality and order are those of the exact
/// squared radii, whatever the conventions.
///
/// Each convention has a constructor and a getter of the same name: `Alpha::radius(r)` and
/// `a.as_radius()`, `Alpha::squared(s)` and `a.as_squared()`, and so on.
///
/// ```
/// use alphashade_core::Alpha;
/// let a = Alpha::radius(0.5).unwrap();
/// assert_eq!(a.as_squared(), 0.25);
/// assert_eq!(Alpha::squared(0.25).unwrap(), a);        // CGAL, GUDHI, PostGIS
/// assert_eq!(Alpha::inverse(2.0).unwrap(), a);         // 1/r: Python `alphashape`
/// assert_eq!(Alpha::inverse_squared(4.0).unwrap(), a); // 1/r²: BurstTriangulator
/// // 0.1² is not the double 0.01: the exact squares differ.
/// assert!(Alpha::radius(0.1).unwrap() != Alpha::squared(0.01).unwrap());
/// assert_eq!(Alpha::radius(1e-200).unwrap().as_radius(), 1e-200);
/// ```
#[derive(Debug, Clone, Copy)]
// serde: `{"radius": 0.5}` (or `squared`, `inverse`, `inverse_squared`), checked as the
// constructors check.
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(into = "Given", try_from = "Given")
)]
pub struct Alpha {
    given: Given,
}

/// How an α was given: the number, in its convention.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "snake_case")
)]
enum Given {
    Radius(f64),
    Squared(f64),
    Inverse(f64),
    InverseSquared(f64),
}

impl Alpha {
    /// α from the radius `r ≥ 0` of the empty disk (`+∞` allowed: the convex hull).
    ///
    /// ```
    /// use alphashade_core::Alpha;
    /// assert_eq!(Alpha::radius(0.5).unwrap().as_squared(), 0.25);
    /// assert_eq!(Alpha::radius(f64::INFINITY).unwrap().as_squared(), f64::INFINITY);
    /// assert!(Alpha::radius(-1.0).is_err());
    /// ```
    pub fn radius(r: f64) -> Result<Self> {
        check("radius", r)?;
        Ok(Alpha {
            given: Given::Radius(r.abs()),
        })
    }

    /// α from the squared radius `r²` (CGAL, GUDHI and PostGIS convention). Any real number
    /// or `+∞`: a weighted family's values may be negative (at `A` the disk of a point of
    /// weight `w` has squared radius `w + A`), and a negative `A` has no radius — its
    /// [`as_radius`](Self::as_radius) is 0, the smallest radius whose α includes it.
    ///
    /// ```
    /// use alphashade_core::Alpha;
    /// assert_eq!(Alpha::squared(0.25).unwrap().as_radius(), 0.5);
    /// assert!(Alpha::squared(f64::NAN).is_err());
    /// assert!(Alpha::squared(f64::NEG_INFINITY).is_err());
    /// let below = Alpha::squared(-2.0).unwrap();
    /// assert_eq!((below.as_squared(), below.as_radius()), (-2.0, 0.0));
    /// assert!(below < Alpha::squared(-1.0).unwrap() && below < Alpha::radius(0.0).unwrap());
    /// ```
    pub fn squared(r_squared: f64) -> Result<Self> {
        if r_squared.is_nan() || r_squared == f64::NEG_INFINITY {
            return Err(Error::InvalidAlpha(format!(
                "the squared radius must be a number below +∞ or +∞ itself, got {r_squared}"
            )));
        }
        // −0 is 0: one zero, whose square root is not −0.
        Ok(Alpha {
            given: Given::Squared(r_squared + 0.0),
        })
    }

    /// α from the inverse radius `1/r > 0` (Python `alphashape`, the 1983 paper).
    /// `0` means an infinite radius.
    ///
    /// ```
    /// use alphashade_core::Alpha;
    /// assert_eq!(Alpha::inverse(2.0).unwrap().as_radius(), 0.5);
    /// assert_eq!(Alpha::inverse(0.0).unwrap().as_squared(), f64::INFINITY);
    /// assert!(Alpha::inverse(-0.5).is_err());
    /// ```
    pub fn inverse(inverse_radius: f64) -> Result<Self> {
        check("inverse radius", inverse_radius)?;
        Ok(Alpha {
            given: Given::Inverse(inverse_radius.abs()),
        })
    }

    /// α from the inverse squared radius `1/r² > 0` (BurstTriangulator's `alpha`).
    /// `0` means an infinite radius.
    ///
    /// ```
    /// use alphashade_core::Alpha;
    /// assert_eq!(Alpha::inverse_squared(4.0).unwrap().as_squared(), 0.25);
    /// assert_eq!(Alpha::inverse_squared(0.0).unwrap().as_squared(), f64::INFINITY);
    /// ```
    pub fn inverse_squared(inverse_squared_radius: f64) -> Result<Self> {
        check("inverse squared radius", inverse_squared_radius)?;
        Ok(Alpha {
            given: Given::InverseSquared(inverse_squared_radius.abs()),
        })
    }

    /// The squared radius `r²` the simplices' values are compared with: the given one, or
    /// the exact square of what was given rounded up to a double. A simplex is in the
    /// complex exactly when its exact value is at most this double (values are rounded up
    /// too), so a radius and its squared radius select the same shape.
    ///
    /// ```
    /// use alphashade_core::Alpha;
    /// assert_eq!(Alpha::radius(3.0).unwrap().as_squared(), 9.0);
    /// // 0.7² is no double; 0.7 · 0.7 rounds it down, α² is the double above.
    /// assert_eq!(Alpha::radius(0.7).unwrap().as_squared(), (0.7f64 * 0.7).next_up());
    /// assert_eq!(Alpha::inverse_squared(3.0).unwrap().as_squared(), (1.0f64 / 3.0).next_up());
    /// ```
    pub fn as_squared(self) -> f64 {
        match self.given {
            Given::Squared(s) => s,
            Given::Radius(r) if r.is_infinite() => f64::INFINITY,
            // r·r = p + e exactly (away from the subnormals): p rounded up is p, or the next
            // double where e is positive.
            // (Above 1e-145 the residual e is exact: ulp(r)² is above the subnormals.)
            Given::Radius(r) if (1e-145..1e150).contains(&r) => {
                let p = r * r;
                if r.mul_add(r, -p) > 0.0 {
                    p.next_up()
                } else {
                    p
                }
            }
            _ => match self.exact_squared() {
                Some((num, den)) => round_up(&num, &den),
                None => f64::INFINITY,
            },
        }
    }

    /// The radius `r`: the given one, or the smallest double whose square is at least the
    /// squared radius, so that `Alpha::radius(a.as_radius())` never drops a simplex of
    /// value `r²`.
    ///
    /// ```
    /// use alphashade_core::Alpha;
    /// assert_eq!(Alpha::radius(0.5).unwrap().as_radius(), 0.5);
    /// let a = Alpha::squared(2.0).unwrap();
    /// let r = a.as_radius();
    /// assert!(r * r >= 2.0 && Alpha::radius(r).unwrap() >= a);
    /// ```
    pub fn as_radius(self) -> f64 {
        match self.given {
            Given::Radius(r) => r,
            _ => covering_radius(self.as_squared()),
        }
    }

    /// `1/r` (the given one for [`Alpha::inverse`]).
    ///
    /// ```
    /// assert_eq!(alphashade_core::Alpha::radius(0.25).unwrap().as_inverse(), 4.0);
    /// ```
    pub fn as_inverse(self) -> f64 {
        match self.given {
            Given::Inverse(a) => a,
            _ => 1.0 / self.as_radius(),
        }
    }

    /// `1/r²` (the given one for [`Alpha::inverse_squared`]).
    ///
    /// ```
    /// assert_eq!(alphashade_core::Alpha::radius(0.5).unwrap().as_inverse_squared(), 4.0);
    /// ```
    pub fn as_inverse_squared(self) -> f64 {
        match self.given {
            Given::InverseSquared(b) => b,
            _ => 1.0 / self.as_squared(),
        }
    }

    /// True when the radius is infinite (the whole triangulation).
    ///
    /// ```
    /// use alphashade_core::Alpha;
    /// assert!(Alpha::inverse(0.0).unwrap().is_infinite());
    /// assert!(!Alpha::radius(1e200).unwrap().is_infinite()); // its square is beyond f64, not ∞
    /// ```
    pub fn is_infinite(self) -> bool {
        match self.given {
            Given::Radius(x) | Given::Squared(x) => x == f64::INFINITY,
            Given::Inverse(x) | Given::InverseSquared(x) => x == 0.0,
        }
    }

    /// The exact squared radius as `numerator / denominator` (`None` when infinite).
    pub(crate) fn exact_squared(self) -> Option<Ratio> {
        let d = |x: f64| Dyadic::from_f64(x);
        let one = || d(1.0).expect("1 is finite");
        if self.is_infinite() {
            return None;
        }
        Some(match self.given {
            Given::Radius(r) => (d(r)?.mul(&d(r)?), one()),
            Given::Squared(s) => (d(s)?, one()),
            Given::Inverse(a) => (one(), d(a)?.mul(&d(a)?)),
            Given::InverseSquared(b) => (one(), d(b)?),
        })
    }
}

impl PartialEq for Alpha {
    fn eq(&self, other: &Alpha) -> bool {
        self.partial_cmp(other) == Some(Ordering::Equal)
    }
}

impl PartialOrd for Alpha {
    /// The order of the exact squared radii.
    fn partial_cmp(&self, other: &Alpha) -> Option<Ordering> {
        if self.given == other.given {
            return Some(Ordering::Equal);
        }
        // Far apart, the rounded squares decide; near, the exact ones.
        let (a, b) = (self.as_squared(), other.as_squared());
        let apart = 8.0 * f64::EPSILON * a.max(b);
        if a.is_finite() && b.is_finite() && (a - b).abs() > apart && a.min(b) > 1e-290 {
            return a.partial_cmp(&b);
        }
        Some(match (self.exact_squared(), other.exact_squared()) {
            (None, None) => Ordering::Equal,
            (None, Some(_)) => Ordering::Greater,
            (Some(_), None) => Ordering::Less,
            (Some(x), Some(y)) => cmp_ratio(&x, &y),
        })
    }
}

/// The radius that covers a squared radius: the smallest `r` whose α includes the value `v`
/// (`Alpha::radius(r).as_squared() ≥ v`). Every radius the library reports (spectrum,
/// Betti curve, persistence, optimal α) is one of these, so a radius read off the spectrum
/// and passed back as `--alpha` selects exactly the step it names.
///
/// ```
/// use alphashade_core::{internals::alpha::covering_radius, Alpha};
/// assert_eq!(covering_radius(f64::INFINITY), f64::INFINITY);
/// assert_eq!(Alpha::radius(1e-200).unwrap().as_squared(), 5e-324); // rounded up, not to 0
/// assert_eq!(covering_radius(-3.0), 0.0); // a weighted value below 0
/// for v in [0.3125, 2.0, 14.5, 1e-300, 7.0e20, 1e-315] {
///     let r = covering_radius(v);
///     assert!(Alpha::radius(r).unwrap().as_squared() >= v);
///     assert!(Alpha::radius(r.next_down()).unwrap().as_squared() < v);
/// }
/// ```
pub fn covering_radius(v: f64) -> f64 {
    if v <= 0.0 {
        return 0.0; // radius 0 includes every value up to 0: the weighted ones below it too
    }
    if v.is_infinite() {
        return f64::INFINITY; // no double's square rounds up to the value: only ∞ covers it
    }
    let covers = |r: f64| Alpha::radius(r).is_ok_and(|a| a.as_squared() >= v);
    let mut r = v.sqrt();
    while !covers(r) && r.is_finite() {
        r = r.next_up();
    }
    while r > 0.0 && covers(r.next_down()) {
        r = r.next_down();
    }
    r
}

#[cfg(feature = "serde")]
impl From<Alpha> for Given {
    fn from(a: Alpha) -> Given {
        a.given
    }
}

#[cfg(feature = "serde")]
impl TryFrom<Given> for Alpha {
    type Error = Error;
    fn try_from(g: Given) -> Result<Alpha> {
        match g {
            Given::Radius(r) => Alpha::radius(r),
            Given::Squared(s) => Alpha::squared(s),
            Given::Inverse(i) => Alpha::inverse(i),
            Given::InverseSquared(i) => Alpha::inverse_squared(i),
        }
    }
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
        assert!((Alpha::squared(r * r).unwrap().as_squared() - a.as_squared()).abs() < 1e-16);
        assert!((Alpha::inverse(1.0 / r).unwrap().as_squared() - a.as_squared()).abs() < 1e-15);
        assert!(
            (Alpha::inverse_squared(1.0 / (r * r)).unwrap().as_squared() - a.as_squared()).abs()
                < 1e-15
        );
        assert!((a.as_inverse() - 1.0 / r).abs() < 1e-12);
    }

    #[test]
    fn rejects_negative_and_nan() {
        assert!(Alpha::radius(-1.0).is_err());
        assert!(Alpha::squared(f64::NAN).is_err());
        assert!(Alpha::inverse(-0.5).is_err());
        assert_eq!(Alpha::inverse(0.0).unwrap().as_squared(), f64::INFINITY);
        assert_eq!(
            Alpha::radius(f64::INFINITY).unwrap().as_squared(),
            f64::INFINITY
        );
    }
}
