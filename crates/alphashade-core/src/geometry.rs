//! Per-simplex geometry: the orientation determinant, the squared circumradius and the
//! Gabriel (diametral-circle) test, accurate even for slivers.
//!
//! The squared circumradius of `abc` is `|ab|²·|bc|²·|ca|² / (4·D²)` with `D` the orientation
//! determinant. The lengths are well conditioned, `D` is not: for a near-collinear triangle
//! the two products in `D` cancel and plain f64 can lose every digit (CGAL's inexact kernel
//! is 40 % off on such hull slivers). So `D` is computed in f64 first, and when it is small
//! next to its terms ([`is_ill_conditioned`]) it is recomputed *exactly* with error-free
//! transformations (Shewchuk-style expansions) from the input doubles, then rounded once.
//! All differences are taken from one vertex of the simplex, so nothing depends on where
//! the point set sits: translating it by 1e6 or scaling it by 1e-6 changes no decision.
//!
//! The filtration's values themselves are rounded up exactly in `squared_radius`.

/// A determinant is *ill-conditioned* when `|D| < ILL_CONDITIONED_RATIO · (|ux·vy| + |uy·vx|)`.
///
/// Plain f64 gets `D` to about `4·ε·(|ux·vy| + |uy·vx|)`; above this ratio that is a relative
/// error below `4·2⁻⁵³·2¹⁰ ≈ 4.5e-13` (and `squared_radius`'s double-double determinant
/// within about 2⁻⁹³ of the exact one).
///
/// ```
/// use alphashade_core::internals::geometry::{is_ill_conditioned, ILL_CONDITIONED_RATIO};
/// assert_eq!(ILL_CONDITIONED_RATIO, 2f64.powi(-10));
/// assert!(is_ill_conditioned(0.5 * ILL_CONDITIONED_RATIO, 1.0, 0.0));
/// ```
pub const ILL_CONDITIONED_RATIO: f64 = 1.0 / 1024.0;

/// True when `det` (computed in plain arithmetic from the products `l = ux·vy`, `r = uy·vx`)
/// must be refined.
///
/// ```
/// use alphashade_core::internals::geometry::is_ill_conditioned;
/// assert!(is_ill_conditioned(1e-6, 1.0, 1.0 - 1e-6)); // the products cancel
/// assert!(!is_ill_conditioned(0.5, 1.0, 0.5));
/// ```
#[inline]
pub fn is_ill_conditioned(det: f64, l: f64, r: f64) -> bool {
    det.abs() < ILL_CONDITIONED_RATIO * (l.abs() + r.abs())
}

/// Twice the signed area of `abc` (positive when counter-clockwise), faithful to the exact
/// value (one rounding) when ill-conditioned, within ~4.5e-13 relative otherwise.
///
/// ```
/// use alphashade_core::internals::geometry::orientation;
/// assert_eq!(orientation([0.0, 0.0], [1.0, 0.0], [0.0, 1.0]), 1.0);
/// // A sliver far from the origin keeps its exact value.
/// let (a, b) = ([1e6, 1e6], [1e6 + 1.0, 1e6 + 1.0]);
/// let c = [1e6 + 0.5, 1e6 + 0.5 + 2f64.powi(-33)];
/// assert_eq!(orientation(a, b, c), 2f64.powi(-33));
/// ```
#[inline]
pub fn orientation(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    let (ux, uy) = (b[0] - a[0], b[1] - a[1]);
    let (vx, vy) = (c[0] - a[0], c[1] - a[1]);
    let l = ux * vy;
    let r = uy * vx;
    let det = l - r;
    if is_ill_conditioned(det, l, r) {
        exact_orientation(a, b, c)
    } else {
        det
    }
}

/// The exact orientation determinant, rounded once to f64.
///
/// ```
/// use alphashade_core::internals::geometry::exact_orientation;
/// assert_eq!(exact_orientation([0.0, 0.0], [1.0, 0.0], [0.0, 1.0]), 1.0);
/// let (a, b) = ([1e6, 1e6], [1e6 + 1.0, 1e6 + 1.0]);
/// assert_eq!(exact_orientation(a, b, [1e6 + 0.5, 1e6 + 0.5]), 0.0); // collinear
/// assert_eq!(exact_orientation(a, b, [1e6 + 0.5, 1e6 + 0.5 + 2f64.powi(-33)]), 2f64.powi(-33));
/// ```
#[cold]
pub fn exact_orientation(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    // u = b - a and v = c - a exactly, as two-term expansions.
    let ux = expansion::two_diff(b[0], a[0]);
    let uy = expansion::two_diff(b[1], a[1]);
    let vx = expansion::two_diff(c[0], a[0]);
    let vy = expansion::two_diff(c[1], a[1]);
    let mut terms = [0.0f64; 16];
    let mut n = 0;
    for (p, q, sign) in [(ux, vy, 1.0), (uy, vx, -1.0)] {
        for &pi in &[p.0, p.1] {
            for &qj in &[q.0, q.1] {
                let (hi, lo) = expansion::two_product(pi, qj);
                terms[n] = sign * hi;
                terms[n + 1] = sign * lo;
                n += 2;
            }
        }
    }
    expansion::exact_sum(&terms)
}

/// The squared circumradius of the (non-degenerate) triangle `abc`.
///
/// ```
/// use alphashade_core::internals::geometry::squared_circumradius;
/// // Right triangle: the circumradius is half the hypotenuse.
/// let r2 = squared_circumradius([0.0, 0.0], [2.0, 0.0], [0.0, 2.0]);
/// assert!((r2 - 2.0).abs() < 1e-15);
/// ```
#[inline]
pub fn squared_circumradius(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    let d = orientation(a, b, c);
    squared_circumradius_with(a, b, c, d)
}

/// The squared circumradius given the orientation determinant `d` (from [`orientation`]).
///
/// ```
/// use alphashade_core::internals::geometry::{orientation, squared_circumradius, squared_circumradius_with};
/// let (a, b, c) = ([0.0, 0.0], [2.0, 0.0], [0.0, 2.0]);
/// let d = orientation(a, b, c);
/// assert_eq!(squared_circumradius_with(a, b, c, d), 2.0);
/// assert_eq!(squared_circumradius_with(a, b, c, d), squared_circumradius(a, b, c));
/// ```
#[inline]
pub fn squared_circumradius_with(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: f64) -> f64 {
    let ab = squared_distance(a, b);
    let bc = squared_distance(b, c);
    let ca = squared_distance(c, a);
    // Ordered to stay inside f64's range for any coordinates the triangulation accepts.
    let two_d = 2.0 * d;
    (ab * bc / two_d) * (ca / two_d)
}

/// The smallest axis-aligned box holding `points`: `(lower-left, upper-right)` corners,
/// `None` for no points.
///
/// ```
/// use alphashade_core::internals::geometry::bounding_box;
/// assert_eq!(bounding_box(&[[1.0, 5.0], [-2.0, 3.0]]), Some(([-2.0, 3.0], [1.0, 5.0])));
/// assert_eq!(bounding_box(&[]), None);
/// ```
pub fn bounding_box(points: &[[f64; 2]]) -> Option<([f64; 2], [f64; 2])> {
    let first = *points.first()?;
    Some(points.iter().fold((first, first), |(lo, hi), p| {
        (
            [lo[0].min(p[0]), lo[1].min(p[1])],
            [hi[0].max(p[0]), hi[1].max(p[1])],
        )
    }))
}

/// `|pq|²`.
///
/// ```
/// assert_eq!(alphashade_core::internals::geometry::squared_distance([1.0, 2.0], [4.0, 6.0]), 25.0);
/// ```
#[inline]
pub fn squared_distance(p: [f64; 2], q: [f64; 2]) -> f64 {
    let dx = q[0] - p[0];
    let dy = q[1] - p[1];
    dx * dx + dy * dy
}

/// True when `c` lies strictly inside the diametral circle of `ab`, i.e. the angle at `c`
/// is obtuse: `(a − c)·(b − c) < 0`. Exact (the sign is re-derived exactly when the f64
/// dot product is too small next to its terms).
///
/// An edge with such an opposite vertex is *attached*: it enters the α-complex with that
/// triangle, not at `(|ab|/2)²`.
///
/// ```
/// use alphashade_core::internals::geometry::in_diametral_circle;
/// let (a, b) = ([0.0, 0.0], [2.0, 0.0]);
/// assert!(in_diametral_circle(a, b, [1.0, 0.5])); // obtuse at c
/// assert!(!in_diametral_circle(a, b, [1.0, 1.0])); // on the circle: not strictly inside
/// assert!(!in_diametral_circle(a, b, [1.0, 1.5]));
/// ```
#[inline]
pub fn in_diametral_circle(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> bool {
    let (px, py) = (a[0] - c[0], a[1] - c[1]);
    let (qx, qy) = (b[0] - c[0], b[1] - c[1]);
    let s = px * qx;
    let t = py * qy;
    let dot = s + t;
    if dot.abs() >= ILL_CONDITIONED_RATIO * (s.abs() + t.abs()) {
        return dot < 0.0;
    }
    exact_dot_sign(a, b, c) < 0.0
}

#[cold]
fn exact_dot_sign(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    let px = expansion::two_diff(a[0], c[0]);
    let py = expansion::two_diff(a[1], c[1]);
    let qx = expansion::two_diff(b[0], c[0]);
    let qy = expansion::two_diff(b[1], c[1]);
    let mut terms = [0.0f64; 16];
    let mut n = 0;
    for (p, q) in [(px, qx), (py, qy)] {
        for &pi in &[p.0, p.1] {
            for &qj in &[q.0, q.1] {
                let (hi, lo) = expansion::two_product(pi, qj);
                terms[n] = hi;
                terms[n + 1] = lo;
                n += 2;
            }
        }
    }
    expansion::exact_sum(&terms)
}

/// Error-free transformations (Dekker, Knuth, Shewchuk) for the rare exact refinements.
pub(crate) mod expansion {
    /// `a - b = hi + lo` exactly.
    ///
    /// ```
    /// // Private; seen through `exact_orientation`, which takes `b − a` and `c − a` with it:
    /// // 1 − 1e-20 and 2 − 1e-20 round to 1 and 2, but the exact differences keep the sign.
    /// use alphashade_core::internals::geometry::exact_orientation;
    /// assert_eq!(exact_orientation([1e-20, 0.0], [1.0, 1.0], [2.0, 2.0]), -1e-20);
    /// ```
    #[inline]
    pub fn two_diff(a: f64, b: f64) -> (f64, f64) {
        let hi = a - b;
        let bv = a - hi;
        let av = hi + bv;
        let lo = (a - av) + (bv - b);
        (hi, lo)
    }

    /// `a + b = hi + lo` exactly.
    #[inline]
    pub fn two_sum(a: f64, b: f64) -> (f64, f64) {
        let hi = a + b;
        let bv = hi - a;
        let av = hi - bv;
        let lo = (a - av) + (b - bv);
        (hi, lo)
    }

    /// `a · b = hi + lo` exactly (barring underflow).
    ///
    /// ```
    /// // Private; seen through `exact_orientation`: (1 + e)(1 − e) − 1 is −e², which a rounded
    /// // product (1 − e² → 1) loses.
    /// use alphashade_core::internals::geometry::exact_orientation;
    /// let e = 2f64.powi(-30);
    /// assert_eq!(exact_orientation([0.0, 0.0], [1.0 + e, 1.0], [1.0, 1.0 - e]), -e * e);
    /// ```
    #[inline]
    pub fn two_product(a: f64, b: f64) -> (f64, f64) {
        let hi = a * b;
        let lo = a.mul_add(b, -hi);
        (hi, lo)
    }

    /// The exact sum of `terms`, rounded faithfully: terms are accumulated into a
    /// non-overlapping expansion (Shewchuk's Grow-Expansion), then its components are
    /// added from the smallest up.
    ///
    /// ```
    /// // Private; seen through `exact_orientation`, which adds its product terms with it:
    /// // (1 + e)(1 − e) − (1 + e)·1 has the terms 1, −e² and −(1 + e), whose sum −e − e²
    /// // plain left-to-right addition rounds to −e.
    /// use alphashade_core::internals::geometry::exact_orientation;
    /// let e = 2f64.powi(-30);
    /// assert_eq!(exact_orientation([0.0, 0.0], [1.0 + e, 1.0 + e], [1.0, 1.0 - e]), -e - e * e);
    /// ```
    pub fn exact_sum(terms: &[f64]) -> f64 {
        let mut e = [0.0f64; 32];
        let mut len = 0usize;
        for &t in terms {
            if t == 0.0 {
                continue;
            }
            let mut q = t;
            let mut out = 0usize;
            for i in 0..len {
                let (hi, lo) = two_sum(q, e[i]);
                if lo != 0.0 {
                    e[out] = lo;
                    out += 1;
                }
                q = hi;
            }
            if q != 0.0 {
                e[out] = q;
                out += 1;
            }
            len = out;
        }
        e[..len].iter().sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn orientation_is_exact_on_slivers_far_from_origin() {
        // Points on the line y = x shifted by 1e6; c off the line by one ulp-ish amount.
        let a = [1e6, 1e6];
        let b = [1e6 + 3.0, 1e6 + 3.0];
        let eps = 2f64.powi(-30);
        let c = [1e6 + 1.0, 1e6 + 1.0 + eps];
        // Exact: D = ux*vy - uy*vx = 3*(1+eps) - 3*1 = 3 eps.
        assert_eq!(orientation(a, b, c), 3.0 * eps);
        assert_eq!(orientation(a, c, b), -3.0 * eps);
        // Collinear exactly.
        assert_eq!(orientation(a, b, [1e6 + 1.0, 1e6 + 1.0]), 0.0);
    }

    #[test]
    fn circumradius_invariant_under_translation_and_scale() {
        let a = [0.1, 0.2];
        let b = [0.7, 0.25];
        let c = [0.4, 0.9];
        let r2 = squared_circumradius(a, b, c);
        let s = |p: [f64; 2], k: f64| [p[0] * k, p[1] * k];
        let r2s = squared_circumradius(s(a, 1e-6), s(b, 1e-6), s(c, 1e-6));
        assert!((r2s / 1e-12 - r2).abs() <= 1e-14 * r2);
        // Translation by 1e6 rounds the coordinates (to ~1.2e-10); the value follows the
        // rounded points, which stay within ~1e-9 relative of the originals here.
        let t = |p: [f64; 2]| [p[0] + 1e6, p[1] + 1e6];
        let r2t = squared_circumradius(t(a), t(b), t(c));
        assert!((r2t - r2).abs() <= 1e-8 * r2);
    }

    #[test]
    fn sliver_circumradius_is_accurate() {
        // a, b far apart, c barely off the segment: circumradius ~ |ab|^2 / (8 h).
        let a = [-1.0, 0.0];
        let b = [1.0, 0.0];
        let h = 1e-9;
        let c = [0.25, h];
        // Exact: circumcentre (0, k) with 1 + k^2 = 0.0625 + (h-k)^2 → k = (h^2 - 0.9375)/(2h).
        let k = (h * h - 0.9375) / (2.0 * h);
        let expected = 1.0 + k * k;
        let got = squared_circumradius(a, b, c);
        assert!(
            ((got - expected) / expected).abs() < 1e-12,
            "{got} vs {expected}"
        );
    }

    #[test]
    fn diametral_circle() {
        let a = [0.0, 0.0];
        let b = [2.0, 0.0];
        assert!(in_diametral_circle(a, b, [1.0, 0.5]));
        assert!(!in_diametral_circle(a, b, [1.0, 1.0])); // on the circle: not strictly inside
        assert!(!in_diametral_circle(a, b, [1.0, 1.5]));
        // On the circle, far from the origin: exact.
        let t = 1e8;
        assert!(!in_diametral_circle(
            [t, t],
            [t + 2.0, t],
            [t + 1.0, t + 1.0]
        ));
    }
}
