//! The values of the filtration **rounded up exactly**: for a triangle its squared
//! circumradius `|ab|²·|bc|²·|ca|² / (4·D²)`, for a Gabriel edge `|ab|² / 4`, each the
//! smallest double at least the exact value. So `value ≤ α²` holds exactly when the exact
//! value is at most the double `α²`, and values that are equal exactly are equal doubles
//! (the two triangles of a cocircular square, every square of a grid).
//!
//! A triangle's value is evaluated in double-double arithmetic (about 100 bits, with an
//! error bound far below one ulp) and rounded up from there; only where that result lies
//! within its bound of a double — an exact double value, common for integer and dyadic
//! coordinates — or where the determinant cancels or the range runs out, is it computed
//! with big integers. An edge's value is a sum of exact products: its rounding comes from
//! error-free expansions alone.

use crate::double_double::{in_range, two_product, Dd};
use crate::exact::{round_up, Dyadic};
use crate::geometry::expansion::{two_diff, two_sum};
use crate::geometry::is_ill_conditioned;

/// The squared circumradius of `abc` rounded up, and whether the determinant was
/// ill-conditioned (refined exactly). `+∞` when the value is beyond the largest double.
///
/// ```
/// use alphashade_core::internals::squared_radius::triangle;
/// // Exactly 29/2: its circumcircle through (0, 0), (7, 0), (5, 2) has centre (3.5, -1.5).
/// assert_eq!(triangle([0.0, 0.0], [7.0, 0.0], [5.0, 2.0]), (14.5, false));
/// // 130/36 is no double: the value is the double just above it.
/// let (v, _) = triangle([0.0, 0.0], [1.0, 0.0], [2.0, 3.0]);
/// assert!(v * 36.0 >= 130.0 && v.next_down() < 130.0 / 36.0);
/// ```
#[inline]
pub fn triangle(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> (f64, bool) {
    let (ux, uy) = (b[0] - a[0], b[1] - a[1]);
    let (vx, vy) = (c[0] - a[0], c[1] - a[1]);
    let (l, r) = (ux * vy, uy * vx);
    if is_ill_conditioned(l - r, l, r) {
        return (exact_triangle(a, b, c), true);
    }
    (
        triangle_double_double(a, b, c).unwrap_or_else(|| exact_triangle(a, b, c)),
        false,
    )
}

/// `|ab|² / 4` rounded up (the value of a Gabriel edge).
///
/// ```
/// use alphashade_core::internals::squared_radius::half_edge;
/// assert_eq!(half_edge([0.0, 0.0], [3.0, 4.0]), 6.25);
/// // 0.7² is no double: 0.7 · 0.7 rounds it down, the value is the double above.
/// assert_eq!(half_edge([0.0, 0.0], [0.7, 0.0]), (0.7f64 * 0.7).next_up() / 4.0);
/// ```
#[inline]
pub fn half_edge(a: [f64; 2], b: [f64; 2]) -> f64 {
    let (dx, dy) = (two_diff(b[0], a[0]), two_diff(b[1], a[1]));
    // Dividing by 4 is exact: the value is far above the subnormals for accepted coordinates.
    squared_length_rounded_up(dx, dy) / 4.0
}

/// `|d|²` rounded up, for a difference held exactly as `(hi, lo)` on each axis.
#[inline]
fn squared_length_rounded_up(dx: (f64, f64), dy: (f64, f64)) -> f64 {
    if dx.1 == 0.0 && dy.1 == 0.0 {
        let ((p, e), (q, f)) = (two_product(dx.0, dx.0), two_product(dy.0, dy.0));
        if e == 0.0 && f == 0.0 {
            // Both squares are doubles: their sum is s + t exactly.
            let (s, t) = two_sum(p, q);
            return if t > 0.0 { s.next_up() } else { s };
        }
        let sum = Dd { hi: p, lo: e }.add_positive(Dd { hi: q, lo: f });
        // A sum of two positive double-doubles: within a few 2⁻¹⁰⁶ of the exact one.
        let bound = sum.hi * SUM_ERROR;
        if sum.lo > bound {
            return sum.hi.next_up();
        } else if sum.lo < -bound {
            return sum.hi;
        }
    }
    let mut terms = [0.0; 12];
    for (k, d) in [dx, dy].into_iter().enumerate() {
        // d = hi + lo exactly, so d² = hi² + 2·hi·lo + lo², each product exact in two terms.
        let products = [
            two_product(d.0, d.0),
            two_product(2.0 * d.0, d.1),
            two_product(d.1, d.1),
        ];
        for (j, p) in products.into_iter().enumerate() {
            terms[6 * k + 2 * j] = p.0;
            terms[6 * k + 2 * j + 1] = p.1;
        }
    }
    sum_rounded_up(&terms)
}

/// The relative error bound of a sum of two positive double-doubles (2⁻¹⁰⁰: a wide margin).
const SUM_ERROR: f64 = 1.0 / (1u128 << 100) as f64;

/// The smallest double at least the exact sum of `terms`.
fn sum_rounded_up(terms: &[f64]) -> f64 {
    let mut e = [0.0f64; 16];
    let len = grow(&mut e, 0, terms);
    // Summed from the smallest component up: within an ulp or so of the exact sum; the sign
    // of the exact remainder then moves it onto the rounding upward.
    let exceeds = |q: f64| {
        let mut rest = e;
        let n = grow(&mut rest, len, &[-q]);
        rest[..n].last().is_some_and(|&top| top > 0.0) // the largest component's sign
    };
    let mut q: f64 = e[..len].iter().sum();
    while exceeds(q) {
        q = q.next_up();
    }
    while !exceeds(q.next_down()) && q.next_down() != q {
        q = q.next_down();
    }
    q
}

/// Adds `terms` into the non-overlapping expansion `e[..len]` (Shewchuk's Grow-Expansion,
/// zero components dropped, ascending magnitude); returns the new length.
fn grow(e: &mut [f64; 16], mut len: usize, terms: &[f64]) -> usize {
    for &t in terms {
        if t == 0.0 {
            continue;
        }
        let mut q = t;
        let mut out = 0;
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
    len
}

/// The relative error bound of [`triangle_double_double`] before rounding: the operations
/// contribute a few 2⁻¹⁰⁶ each, the determinant's cancellation (bounded by the
/// ill-conditioning filter's 2¹⁰) about 2⁻⁹³; 2⁻⁸⁰ leaves a wide margin.
const DOUBLE_DOUBLE_ERROR: f64 = 1.0 / (1u128 << 80) as f64;

/// The triangle's value rounded up from double-double arithmetic, `None` where the result
/// is too close to a double to round it (and no cheap exact check applies) or out of the
/// range where the bound holds.
fn triangle_double_double(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> Option<f64> {
    let diff = |p: [f64; 2], q: [f64; 2]| [two_diff(p[0], q[0]), two_diff(p[1], q[1])];
    let (u, v, w) = (diff(b, a), diff(c, a), diff(c, b));
    // Scaled by a power of two (exactly) so that the largest difference is about 1: the
    // products below then stay far inside the range, and the value scales back by 4^k.
    let largest = [u[0].0, u[1].0, v[0].0, v[1].0, w[0].0, w[1].0]
        .into_iter()
        .fold(0.0f64, |m, x| m.max(x.abs()));
    let k = ((largest.to_bits() >> 52) & 0x7ff) as i64 - 1023;
    let scale = power_of_two(-k)?;
    let dd = |d: (f64, f64)| Dd {
        hi: d.0 * scale,
        lo: d.1 * scale,
    };
    let (u, v, w) = (u.map(dd), v.map(dd), w.map(dd));
    let squared = |d: [Dd; 2]| d[0].mul(d[0]).add_positive(d[1].mul(d[1]));
    let d = u[0].mul(v[1]).add(u[1].mul(v[0]).neg());
    let numerator = squared(u).mul(squared(v)).mul(squared(w));
    let denominator = d.mul(d);
    let value = numerator.div(denominator); // the value · 4^-k · 4
    let unscale = power_of_two(2 * k - 2)?;
    // Every part away from the subnormals, where the bound holds (a tiny scaled D² would
    // lose bits there).
    let parts = [numerator.hi, denominator.hi, value.hi, value.hi * unscale];
    if !parts.into_iter().all(in_range) {
        return None;
    }
    let bound = DOUBLE_DOUBLE_ERROR * value.hi;
    let up = if value.lo > bound {
        true
    } else if value.lo < -bound {
        false
    } else {
        // Within the bound of the double value.hi (an exact double value, typically): the
        // exact sign of numerator − value.hi · denominator decides.
        exceeds(u, v, w, d, value.hi)?
    };
    let rounded = if up { value.hi.next_up() } else { value.hi };
    Some(rounded * unscale)
}

/// Whether the exact value exceeds `q` (all scaled), where every quantity is a double
/// exactly — integer and dyadic coordinates — so the check is a short expansion; `None`
/// where one is not (the big integers decide then).
fn exceeds(u: [Dd; 2], v: [Dd; 2], w: [Dd; 2], d: Dd, q: f64) -> Option<bool> {
    let single = |x: Dd| (x.lo == 0.0).then_some(x.hi);
    let exact_product = |x: f64, y: f64| {
        let (p, e) = two_product(x, y);
        (e == 0.0).then_some(p)
    };
    let squared = |d: [Dd; 2]| {
        let (x, y) = (single(d[0])?, single(d[1])?);
        let (s, t) = two_sum(exact_product(x, x)?, exact_product(y, y)?);
        (t == 0.0).then_some(s)
    };
    let (lu, lv, lw) = (squared(u)?, squared(v)?, squared(w)?);
    let d = single(d)?;
    // numerator = lu·lv·lw, denominator = d² (the 4 and 4^k are outside): both as exact
    // expansions, and q · denominator beside them.
    let (n1, n2) = two_product(lu, lv);
    let (m1, m2) = two_product(n1, lw);
    let (m3, m4) = two_product(n2, lw);
    let (d1, d2) = two_product(d, d);
    let (q1, q2) = two_product(q, d1);
    let (q3, q4) = two_product(q, d2);
    let mut e = [0.0f64; 16];
    let len = grow(&mut e, 0, &[m1, m2, m3, m4, -q1, -q2, -q3, -q4]);
    Some(e[..len].last().is_some_and(|&top| top > 0.0))
}

/// `2^k` as a double, `None` outside the normal range.
fn power_of_two(k: i64) -> Option<f64> {
    (-1022..=1023)
        .contains(&k)
        .then(|| f64::from_bits(((1023 + k) as u64) << 52))
}

/// The triangle's value from big integers, rounded up.
#[cold]
fn exact_triangle(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    let point = |p: [f64; 2]| {
        [
            Dyadic::from_f64(p[0]).expect("finite coordinate"),
            Dyadic::from_f64(p[1]).expect("finite coordinate"),
        ]
    };
    let (a, b, c) = (point(a), point(b), point(c));
    let diff = |p: &[Dyadic; 2], q: &[Dyadic; 2]| [p[0].sub(&q[0]), p[1].sub(&q[1])];
    let squared = |d: &[Dyadic; 2]| d[0].mul(&d[0]).add(&d[1].mul(&d[1]));
    let (u, v, w) = (diff(&b, &a), diff(&c, &a), diff(&c, &b));
    let d = u[0].mul(&v[1]).sub(&u[1].mul(&v[0]));
    let numerator = squared(&u).mul(&squared(&v)).mul(&squared(&w));
    let denominator = d.mul(&d).times_power_of_two(2);
    round_up(&numerator, &denominator)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The exact reference: big integers for every triangle.
    fn reference(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
        exact_triangle(a, b, c)
    }

    #[test]
    fn double_double_agrees_with_big_integers() {
        let mut rng = 0x9e3779b97f4a7c15u64;
        let mut next = || {
            rng ^= rng << 13;
            rng ^= rng >> 7;
            rng ^= rng << 17;
            (rng >> 11) as f64 / (1u64 << 53) as f64
        };
        for k in 0..20_000 {
            let scale = [1.0, 1e-3, 1e6, 7.0][k % 4];
            let offset = [0.0, 1e3, -5e5, 0.25][k % 4];
            let p = |x: f64, y: f64| [offset + scale * x, offset + scale * y];
            let (a, b, c) = (p(next(), next()), p(next(), next()), p(next(), next()));
            if crate::geometry::exact_orientation(a, b, c) == 0.0 {
                continue;
            }
            assert_eq!(triangle(a, b, c).0, reference(a, b, c), "{a:?} {b:?} {c:?}");
        }
        // Small integers and halves: values are often exact doubles, decided by the short
        // expansion check; far from the origin, by the big integers.
        for k in 0..20_000 {
            let (unit, offset) = [(1.0, 0.0), (0.5, 0.0), (1.0, 1e15), (0.125, -3.0)][k % 4];
            let mut coordinate = || offset + unit * (next() * 24.0).floor();
            let (a, b, c) = (
                [coordinate(), coordinate()],
                [coordinate(), coordinate()],
                [coordinate(), coordinate()],
            );
            if crate::geometry::exact_orientation(a, b, c) == 0.0 {
                continue;
            }
            assert_eq!(triangle(a, b, c).0, reference(a, b, c), "{a:?} {b:?} {c:?}");
            assert_eq!(half_edge(a, b), {
                let d = |p: f64, q: f64| {
                    Dyadic::from_f64(p)
                        .unwrap()
                        .sub(&Dyadic::from_f64(q).unwrap())
                };
                let (x, y) = (d(b[0], a[0]), d(b[1], a[1]));
                round_up(&x.mul(&x).add(&y.mul(&y)), &Dyadic::from_f64(4.0).unwrap())
            });
        }
    }

    #[test]
    fn integer_and_dyadic_values_are_exact() {
        for (a, b, c, value) in [
            ([0.0, 0.0], [7.0, 0.0], [5.0, 2.0], 14.5),
            ([0.0, 0.0], [1.0, 0.0], [0.0, 1.0], 0.5),
            ([0.0, 0.0], [1.0, 0.0], [1.0, 1.0], 0.5),
            ([0.0, 0.0], [0.25, 0.0], [0.0, 0.25], 0.03125),
            ([1e6, 1e6], [1e6 + 2.0, 1e6], [1e6, 1e6 + 2.0], 2.0),
        ] {
            assert_eq!(triangle(a, b, c).0, value);
        }
    }

    #[test]
    fn rounds_up_not_to_nearest() {
        // 1/3 · 3 = 1 exactly: an equilateral-free check through the reference.
        let (a, b, c) = ([0.0, 0.0], [3.0, 0.0], [1.0, 1.0]);
        let v = triangle(a, b, c).0; // |ab|²|bc|²|ca|²/(4D²) = 9·5·2/36 = 2.5
        assert_eq!(v, 2.5);
        let (a, b, c) = ([0.0, 0.0], [3.0, 0.0], [1.0, 2.0]); // 9·8·5/144 = 2.5
        assert_eq!(triangle(a, b, c).0, 2.5);
        let (a, b, c) = ([0.0, 0.0], [1.0, 0.0], [0.0, 3.0]); // 10/4: exact
        assert_eq!(triangle(a, b, c).0, 2.5);
        let (a, b, c) = ([0.0, 0.0], [1.0, 0.0], [2.0, 3.0]); // 1·10·13/36 = 130/36
        let v = triangle(a, b, c).0;
        let d = |x: f64| Dyadic::from_f64(x).unwrap();
        let times_36 = |x: f64| d(x).mul(&d(36.0)).cmp(&d(130.0));
        assert_eq!(times_36(v), std::cmp::Ordering::Greater); // 130/36 is no double
        assert_eq!(times_36(v.next_down()), std::cmp::Ordering::Less);
    }

    #[test]
    fn edges_round_up_exactly() {
        assert_eq!(half_edge([0.0, 0.0], [1.0, 1.0]), 0.5);
        assert_eq!(half_edge([1e16, 0.0], [1e16 + 2.0, 0.0]), 1.0);
        let exact = |a: [f64; 2], b: [f64; 2]| {
            let d = |p: f64, q: f64| {
                Dyadic::from_f64(p)
                    .unwrap()
                    .sub(&Dyadic::from_f64(q).unwrap())
            };
            let (x, y) = (d(b[0], a[0]), d(b[1], a[1]));
            round_up(&x.mul(&x).add(&y.mul(&y)), &Dyadic::from_f64(4.0).unwrap())
        };
        for (a, b) in [
            ([0.1, 0.2], [0.3, 0.7]),
            ([1e-20, 0.0], [1.0, 1e-30]),
            ([123456.789, -0.001], [-98765.4321, 3.3]),
            ([0.0, 0.0], [1e-40, 3e-41]),
        ] {
            assert_eq!(half_edge(a, b), exact(a, b), "{a:?} {b:?}");
        }
    }

    /// A scaled determinant so small that its square is subnormal: the big integers decide.
    #[test]
    fn tiny_determinants_after_scaling_are_exact() {
        for (a, b, c) in [
            ([0.0, 0.0], [1e-18, 0.0], [2f64.powi(201), 5e-18]),
            ([0.0, 0.0], [1e-30, 0.0], [2f64.powi(150), 3e-30]),
            ([0.0, 0.0], [1e-12, 0.0], [2f64.powi(190), 7e-13]),
        ] {
            assert_eq!(triangle(a, b, c).0, reference(a, b, c), "{a:?} {b:?} {c:?}");
        }
    }

    #[test]
    fn beyond_the_range_is_infinite() {
        // A sliver across 2e60 with a height of 1e-40: r² ≈ (1e60)⁴ / (1e60 · 1e-40)² ≈ 1e200·1e80.
        let v = triangle([-1e60, 0.0], [1e60, 0.0], [0.0, 1e-40]).0;
        assert_eq!(v, f64::INFINITY);
    }
}
