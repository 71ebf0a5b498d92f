//! The values of a **weighted** α-filtration (the survey's weighted α-complex, GUDHI's
//! values; CGAL's α, in squared units): at `A` the disk of point `i` has squared radius
//! `wᵢ + A`, and a simplex enters at the squared radius of its smallest *orthogonal* circle
//! (the circle whose power distance to each of its weighted points is zero) — negative
//! values included. Each value is rounded up exactly: the smallest double at least the
//! exact rational, so `value ≤ A` holds exactly when the exact value is at most the double
//! `A`, and values equal exactly are equal doubles.
//!
//! - a triangle at the squared radius of its orthogonal circle;
//! - an edge at the squared radius of its smallest orthogonal circle, unless the third
//!   vertex of a triangle beside it has a power distance to that circle below its squared
//!   radius (the weighted Gabriel test fails: the edge is *attached*), then at the smaller
//!   value of such triangles;
//! - a vertex at `−wᵢ`, unless a neighbour `j` has `|pᵢ − pⱼ|² − wⱼ < −wᵢ` (the point lies
//!   outside its own power cell: the vertex is attached), then at its smallest edge value.
//!
//! The predicates are evaluated in f64 under a static error bound, the values in
//! double-double arithmetic under a bound proportional to their *permanent* (the same
//! formula over the terms' magnitudes); only where a bound cannot certify the sign or the
//! rounding (ties, values that are doubles exactly, extreme magnitudes) does exact dyadic
//! arithmetic decide.

use crate::double_double::{in_range, Dd};
use crate::exact::{round_up, Dyadic};
use crate::geometry::expansion::two_diff;
use crate::triangulation::{Triangulation, NONE};

/// A weighted point: its position and its weight.
type Site = ([f64; 2], f64);

/// `2^k` as a double (`-1022 ≤ k ≤ 1023`).
const fn two_to(k: i32) -> f64 {
    f64::from_bits(((1023 + k) as u64) << 52)
}

/// The predicates' absolute slack: a product that underflows is off by up to `2⁻¹⁰⁷⁴`, and
/// the factors after it stay below `2⁴⁰²`, so underflow moves a sign test by under `2⁻⁶⁶⁰`.
const UNDERFLOW_SLACK: f64 = two_to(-600);

/// Past these magnitudes the predicates' factors (`|q − p|²`, weight differences) or the
/// values' differences and weights leave the range where the bounds are derived.
const PREDICATE_LIMIT: f64 = two_to(400);
const DIFFERENCE_LIMIT: f64 = two_to(60);
const WEIGHT_LIMIT: f64 = two_to(120);

/// The double-double values' relative error, as a fraction of the permanent (times the
/// determinant's condition number for a triangle): the derivations below give under `2⁻⁹⁹`;
/// `2⁻⁹⁰` leaves a wide margin.
const VALUE_ERROR: f64 = two_to(-90);

fn d(x: f64) -> Dyadic {
    Dyadic::from_f64(x).expect("finite input")
}

/// The smallest double at least `num / den` (`den > 0`, any sign), `±∞` beyond the doubles.
fn round_up_signed(num: &Dyadic, den: &Dyadic) -> f64 {
    if num.signum() >= 0 {
        return round_up(num, den);
    }
    let magnitude = Dyadic::zero().sub(num);
    let above = round_up(&magnitude, den); // the smallest double ≥ |num / den|
    if !above.is_finite() {
        return -f64::MAX;
    }
    // −(the largest double ≤ |num / den|)
    let exact = d(above).mul(den).cmp(&magnitude) == std::cmp::Ordering::Equal;
    if exact {
        -above
    } else {
        -above.next_down()
    }
}

/// `|q − p|²` and the components of `q − p`, exactly.
fn difference(p: [f64; 2], q: [f64; 2]) -> (Dyadic, Dyadic, Dyadic) {
    let (x, y) = (d(q[0]).sub(&d(p[0])), d(q[1]).sub(&d(p[1])));
    let squared = x.mul(&x).add(&y.mul(&y));
    (x, y, squared)
}

/// The smallest double at least every number within `bound` of `v`; `None` where that is
/// not one double (the interval holds a double or straddles one), or out of range.
fn round_up_within(v: Dd, bound: f64) -> Option<f64> {
    // Normal with normal neighbours; a NaN or infinite part or bound fails every test.
    if !in_range(v.hi) {
        return None;
    }
    if v.lo > bound {
        // Above hi: next_up(hi) if the whole interval lies below it. The half gap covers
        // the rounding of `lo + bound`.
        let up = v.hi.next_up();
        (v.lo + bound <= 0.5 * (up - v.hi)).then_some(up)
    } else if v.lo < -bound {
        // Below hi: hi if the whole interval lies above next_down(hi).
        (bound - v.lo <= 0.5 * (v.hi - v.hi.next_down())).then_some(v.hi)
    } else {
        None
    }
}

/// A difference of doubles exactly, as a double-double.
fn exact_difference(a: f64, b: f64) -> Dd {
    let (hi, lo) = two_diff(a, b);
    Dd { hi, lo }
}

/// A double as a double-double.
fn single(x: f64) -> Dd {
    Dd { hi: x, lo: 0.0 }
}

/// The squared radius of the circle orthogonal to the weighted points `a b c` (not
/// collinear), rounded up.
///
/// ```
/// use alphashade_core::internals::power_radius::triangle;
/// // Zero weights: the circumcircle (29/2, as for the unweighted value).
/// assert_eq!(triangle(([0.0, 0.0], 0.0), ([7.0, 0.0], 0.0), ([5.0, 2.0], 0.0)), 14.5);
/// // Equal weights w: the circumcircle's squared radius minus w.
/// assert_eq!(triangle(([0.0, 0.0], 0.5), ([7.0, 0.0], 0.5), ([5.0, 2.0], 0.5)), 14.0);
/// ```
#[inline]
pub fn triangle(a: Site, b: Site, c: Site) -> f64 {
    triangle_double_double(a, b, c).unwrap_or_else(|| exact_triangle(a, b, c))
}

/// [`triangle`] in double-double arithmetic, `None` where its bound cannot certify the
/// rounding.
fn triangle_double_double(a: Site, b: Site, c: Site) -> Option<f64> {
    let (bx, by) = (
        exact_difference(b.0[0], a.0[0]),
        exact_difference(b.0[1], a.0[1]),
    );
    let (cx, cy) = (
        exact_difference(c.0[0], a.0[0]),
        exact_difference(c.0[1], a.0[1]),
    );
    let (wab, wac) = (exact_difference(a.1, b.1), exact_difference(a.1, c.1));
    let small = |x: Dd, limit: f64| x.hi.abs() <= limit; // false for NaN
    if !([bx, by, cx, cy]
        .into_iter()
        .all(|x| small(x, DIFFERENCE_LIMIT))
        && [wab, wac, single(a.1)]
            .into_iter()
            .all(|x| small(x, WEIGHT_LIMIT)))
    {
        return None;
    }
    // In units of u² = 2⁻¹⁰⁶ of each quantity's permanent (differences exact; a product
    // adds its factors' errors and 8, a sum takes the larger and adds 4): |b − a|² 12,
    // bb 16, nx and ny 28, nx² + ny² 68; det 12 and, squared, 32 κ of det² (κ = its
    // permanent over |det|); the quotient adds both and 16, the last sum 4: under 2⁷ κ u².
    let b2 = bx.mul(bx).add_positive(by.mul(by));
    let c2 = cx.mul(cx).add_positive(cy.mul(cy));
    let (bb, bc) = (b2.add(wab), c2.add(wac));
    let det = bx.mul(cy).add(by.mul(cx).neg());
    let nx = bb.mul(cy).add(bc.mul(by).neg());
    let ny = bx.mul(bc).add(cx.mul(bb).neg());
    let numerator = nx.mul(nx).add_positive(ny.mul(ny));
    let (pbb, pbc) = (b2.hi + wab.hi.abs(), c2.hi + wac.hi.abs());
    let pnx = pbb * cy.hi.abs() + pbc * by.hi.abs();
    let pny = bx.hi.abs() * pbc + cx.hi.abs() * pbb;
    let pnumerator = pnx * pnx + pny * pny;
    let pdet = (bx.hi * cy.hi).abs() + (by.hi * cx.hi).abs();
    let kappa = pdet / det.hi.abs();
    // Below these, underflowing products (each off by up to 2⁻¹⁰⁷⁴, the factors after them
    // under 2²⁴⁵) would not be small next to the bound; past κ = 2⁴⁰ the second-order
    // terms of the derivation would.
    if !(det.hi.abs() >= two_to(-300) && pnumerator >= two_to(-600) && kappa <= two_to(40)) {
        return None;
    }
    let den = det.mul(det).mul(single(4.0));
    let value = numerator.div(den).add(single(-a.1));
    let permanent = pnumerator / (4.0 * det.hi * det.hi) + a.1.abs();
    round_up_within(value, VALUE_ERROR * kappa * permanent)
}

/// [`triangle`] with exact dyadic arithmetic.
#[cold]
fn exact_triangle(a: Site, b: Site, c: Site) -> f64 {
    let (bx, by, b2) = difference(a.0, b.0);
    let (cx, cy, c2) = difference(a.0, c.0);
    let wa = d(a.1);
    // Centre z (from a) with 2 z·(b − a) = |b − a|² − w_b + w_a, and likewise for c.
    let bb = b2.sub(&d(b.1)).add(&wa);
    let bc = c2.sub(&d(c.1)).add(&wa);
    let det = bx.mul(&cy).sub(&by.mul(&cx));
    let nx = bb.mul(&cy).sub(&bc.mul(&by));
    let ny = bx.mul(&bc).sub(&cx.mul(&bb));
    // ρ = |z|² − w_a = (nx² + ny²) / (4 det²) − w_a
    let den = det.mul(&det).times_power_of_two(2);
    let num = nx.mul(&nx).add(&ny.mul(&ny)).sub(&den.mul(&wa));
    round_up_signed(&num, &den)
}

/// The squared radius of the smallest circle orthogonal to the weighted points `a b`
/// (distinct), rounded up, with the circle's centre as `a + t (b − a)` (`t` exactly, as a
/// ratio `(num, den)`, for [`attaches`]).
fn edge_circle(a: Site, b: Site) -> (Dyadic, Dyadic, Dyadic) {
    let (_, _, l) = difference(a.0, b.0);
    // t = (L + w_a − w_b) / (2L); ρ = t² L − w_a = ((L + w_a − w_b)² − 4 L w_a) / (4L)
    let shifted = l.add(&d(a.1)).sub(&d(b.1));
    let den = l.times_power_of_two(2);
    let num = shifted.mul(&shifted).sub(&den.mul(&d(a.1)));
    (num, den, shifted)
}

/// The squared radius of the smallest circle orthogonal to the weighted points `a b`,
/// rounded up (the value of an edge that is not attached).
///
/// ```
/// use alphashade_core::internals::power_radius::edge;
/// assert_eq!(edge(([0.0, 0.0], 0.0), ([3.0, 4.0], 0.0)), 6.25); // (5/2)²
/// // Disks that overlap already: a negative value.
/// assert_eq!(edge(([0.0, 0.0], 4.0), ([2.0, 0.0], 4.0)), -3.0);
/// ```
#[inline]
pub fn edge(a: Site, b: Site) -> f64 {
    edge_double_double(a, b).unwrap_or_else(|| exact_edge(a, b))
}

/// [`edge`] in double-double arithmetic, `None` where its bound cannot certify the rounding.
fn edge_double_double(a: Site, b: Site) -> Option<f64> {
    let (dx, dy) = (
        exact_difference(b.0[0], a.0[0]),
        exact_difference(b.0[1], a.0[1]),
    );
    let wab = exact_difference(a.1, b.1);
    if !(dx.hi.abs() <= DIFFERENCE_LIMIT
        && dy.hi.abs() <= DIFFERENCE_LIMIT
        && wab.hi.abs() <= WEIGHT_LIMIT
        && a.1.abs() <= WEIGHT_LIMIT)
    {
        return None;
    }
    // ρ = S² / (4L) − w_a, S = L + w_a − w_b. In units of u² of the permanents (as in
    // `triangle_double_double`): L 12, S 16, S² 40, the quotient 68, ρ 72: under 2⁷ u².
    let l = dx.mul(dx).add_positive(dy.mul(dy));
    // Below it, underflowing products would not be small next to the bound.
    if l.hi < two_to(-300) {
        return None;
    }
    let s = l.add(wab);
    let value = s.mul(s).div(l.mul(single(4.0))).add(single(-a.1));
    let ps = l.hi + wab.hi.abs();
    let permanent = ps * ps / (4.0 * l.hi) + a.1.abs();
    round_up_within(value, VALUE_ERROR * permanent)
}

/// [`edge`] with exact dyadic arithmetic.
#[cold]
fn exact_edge(a: Site, b: Site) -> f64 {
    let (num, den, _) = edge_circle(a, b);
    round_up_signed(&num, &den)
}

/// Whether `c` lies strictly inside the smallest circle orthogonal to `a b` in the power
/// sense (its power distance to the centre below the circle's squared radius): then the
/// edge `ab` is attached by the triangle `abc`.
///
/// ```
/// use alphashade_core::internals::power_radius::attaches;
/// let (a, b) = (([0.0, 0.0], 0.0), ([2.0, 0.0], 0.0));
/// assert!(attaches(a, b, ([1.0, 0.5], 0.0))); // inside the diametral circle
/// assert!(!attaches(a, b, ([1.0, 1.5], 0.0)));
/// assert!(attaches(a, b, ([1.0, 1.5], 1.5))); // a heavy point reaches in
/// ```
#[inline]
pub fn attaches(a: Site, b: Site, c: Site) -> bool {
    attaches_f64(a, b, c).unwrap_or_else(|| exact_attaches(a, b, c))
}

/// [`attaches`] in f64, `None` where its error bound cannot certify the sign.
#[inline]
fn attaches_f64(a: Site, b: Site, c: Site) -> Option<bool> {
    let (dx, dy) = (b.0[0] - a.0[0], b.0[1] - a.0[1]);
    let (cx, cy) = (c.0[0] - a.0[0], c.0[1] - a.0[1]);
    let (l, c2) = (dx * dx + dy * dy, cx * cx + cy * cy);
    let (wac, wab) = (a.1 - c.1, a.1 - b.1);
    let (px, py) = (dx * cx, dy * cy);
    let f = l * (c2 + wac) - (l + wab) * (px + py);
    let permanent = l * (c2 + wac.abs()) + (l + wab.abs()) * (px.abs() + py.abs());
    // Each term of f carries at most 11 roundings (differences 1, |q − p|² 4, the weight
    // sums 5, the products 10, the difference 11), so |error| ≤ γ₁₁·P ≤ 11.01 ε P̃ for the
    // computed permanent P̃; 16 ε = 2⁻⁴⁹ is safe. The limits keep every factor below 2⁴⁰².
    if l <= PREDICATE_LIMIT
        && c2 <= PREDICATE_LIMIT
        && wac.abs() <= PREDICATE_LIMIT
        && wab.abs() <= PREDICATE_LIMIT
        && f.abs() > two_to(-49) * permanent + UNDERFLOW_SLACK
    {
        return Some(f < 0.0);
    }
    None
}

/// [`attaches`] with exact dyadic arithmetic.
#[cold]
fn exact_attaches(a: Site, b: Site, c: Site) -> bool {
    let (dx, dy, l) = difference(a.0, b.0);
    let (cx, cy, c2) = difference(a.0, c.0);
    let shifted = l.add(&d(a.1)).sub(&d(b.1));
    // π_c(z) − ρ = |c − a|² − w_c + w_a − 2 t (b − a)·(c − a) < 0, times L > 0:
    let dot = dx.mul(&cx).add(&dy.mul(&cy));
    let lhs = l.mul(&c2.sub(&d(c.1)).add(&d(a.1)));
    lhs.sub(&shifted.mul(&dot)).signum() < 0
}

/// `|p_v − p_o|² − w_o < −w_v`: the point of `v` lies in `o`'s power cell, not its own.
#[inline]
fn in_other_cell(v: Site, o: Site) -> bool {
    in_other_cell_f64(v, o).unwrap_or_else(|| exact_in_other_cell(v, o))
}

/// [`in_other_cell`] in f64, `None` where its error bound cannot certify the sign.
#[inline]
fn in_other_cell_f64(v: Site, o: Site) -> Option<bool> {
    let (dx, dy) = (v.0[0] - o.0[0], v.0[1] - o.0[1]);
    let (l, w) = (dx * dx + dy * dy, v.1 - o.1);
    let s = l + w;
    // Each term carries at most 5 roundings: |error| ≤ γ₅·P ≤ 5.01 ε P̃ for the computed
    // permanent P̃ = l + |w|; 8 ε = 2⁻⁵⁰ is safe (an overflow fails the test).
    (s.abs() > two_to(-50) * (l + w.abs()) + UNDERFLOW_SLACK).then_some(s < 0.0)
}

/// [`in_other_cell`] with exact dyadic arithmetic.
#[cold]
fn exact_in_other_cell(v: Site, o: Site) -> bool {
    let (_, _, l) = difference(v.0, o.0);
    l.add(&d(v.1)).sub(&d(o.1)).signum() < 0
}

/// The values of a weighted triangulation's simplices (see the module's rules).
#[derive(Debug, Clone, PartialEq)]
pub struct WeightedValues {
    /// Per triangle.
    pub triangle_squared: Vec<f64>,
    /// Per edge.
    pub edge_squared: Vec<f64>,
    /// Per vertex.
    pub vertex_squared: Vec<f64>,
}

impl WeightedValues {
    /// The values of every simplex of `t` (weights from [`Triangulation::weights`]; zero
    /// for an unweighted triangulation).
    ///
    /// ```
    /// use alphashade_core::{internals::power_radius::WeightedValues, Triangulation};
    /// let points = [[0.0, 0.0], [2.0, 0.0], [1.0, 3.0]];
    /// let t = Triangulation::weighted(&points, &[0.5, 0.5, 0.0]).unwrap();
    /// let v = WeightedValues::new(&t);
    /// let mut vertices = v.vertex_squared.clone();
    /// vertices.sort_by(f64::total_cmp);
    /// assert_eq!(vertices, [-0.5, -0.5, 0.0]);
    /// assert!(v.edge_squared.iter().all(|&e| e <= v.triangle_squared[0]));
    /// ```
    pub fn new(t: &Triangulation) -> WeightedValues {
        let weight = |v: u32| t.weights().map_or(0.0, |w| w[v as usize]);
        let site = |v: u32| (t.vertex(v), weight(v));
        let triangle_squared: Vec<f64> = crate::parallel::map_indices(t.triangles().len(), |k| {
            let [a, b, c] = t.triangles()[k];
            triangle(site(a), site(b), site(c))
        });
        let edge_squared: Vec<f64> = crate::parallel::map_indices(t.edges().len(), |e| {
            let [a, b] = t.edges()[e];
            let mut attached: Option<f64> = None;
            for tri in t.edge_triangles()[e] {
                if tri != NONE && attaches(site(a), site(b), site(t.opposite_corner(e, tri))) {
                    let v = triangle_squared[tri as usize];
                    attached = Some(attached.map_or(v, |w: f64| w.min(v)));
                }
            }
            attached.unwrap_or_else(|| edge(site(a), site(b)))
        });
        let n = t.unique_points();
        let mut vertex_squared: Vec<f64> = (0..n as u32).map(|v| 0.0 - weight(v)).collect();
        let mut lowest_edge = vec![f64::INFINITY; n];
        let mut attached = vec![false; n];
        for (e, &[a, b]) in t.edges().iter().enumerate() {
            for (v, other) in [(a, b), (b, a)] {
                lowest_edge[v as usize] = lowest_edge[v as usize].min(edge_squared[e]);
                if in_other_cell(site(v), site(other)) {
                    attached[v as usize] = true;
                }
            }
        }
        for v in 0..n {
            if attached[v] {
                vertex_squared[v] = lowest_edge[v];
            }
        }
        WeightedValues {
            triangle_squared,
            edge_squared,
            vertex_squared,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn negative_values_round_up() {
        let (one, three) = (d(1.0), d(3.0));
        let minus_third = round_up_signed(&Dyadic::zero().sub(&one), &three);
        assert!(minus_third >= -1.0 / 3.0 && minus_third.next_down() < -1.0 / 3.0);
        assert_eq!(round_up_signed(&d(-2.0), &d(1.0)), -2.0);
        assert_eq!(round_up_signed(&d(-1.0), &d(2.0)), -0.5);
    }

    /// Two disks: the edge's circle is the radical axis' crossing of the segment.
    #[test]
    fn two_disks_closed_form() {
        // Centres 0 and 4, weights 1 and 9: t = (16 + 1 − 9) / 32 = 1/4, ρ = 1 − 1 = 0.
        assert_eq!(edge(([0.0, 0.0], 1.0), ([4.0, 0.0], 9.0)), 0.0);
        // A third point on the circle's centre with a weight beyond ρ attaches it.
        assert!(attaches(
            ([0.0, 0.0], 1.0),
            ([4.0, 0.0], 9.0),
            ([1.0, 0.5], 0.5)
        ));
        assert!(!attaches(
            ([0.0, 0.0], 1.0),
            ([4.0, 0.0], 9.0),
            ([1.0, 0.5], 0.2)
        ));
    }

    /// How often each fast path decided alone: triangles, edges, attachments, vertices.
    #[derive(Default, Debug)]
    struct Decided {
        checked: [usize; 4],
        fast: [usize; 4],
    }

    /// Every function against its exact twin on `a b c`, bit for bit.
    fn check(a: Site, b: Site, c: Site, decided: &mut Decided) {
        let context = format!("{a:?} {b:?} {c:?}");
        if crate::geometry::exact_orientation(a.0, b.0, c.0) != 0.0 {
            let fast = triangle(a, b, c);
            assert_eq!(
                fast.to_bits(),
                exact_triangle(a, b, c).to_bits(),
                "{context}"
            );
            decided.checked[0] += 1;
            decided.fast[0] += usize::from(triangle_double_double(a, b, c).is_some());
        }
        if a.0 != b.0 {
            let fast = edge(a, b);
            assert_eq!(fast.to_bits(), exact_edge(a, b).to_bits(), "{context}");
            decided.checked[1] += 1;
            decided.fast[1] += usize::from(edge_double_double(a, b).is_some());
            assert_eq!(attaches(a, b, c), exact_attaches(a, b, c), "{context}");
            decided.checked[2] += 1;
            decided.fast[2] += usize::from(attaches_f64(a, b, c).is_some());
        }
        assert_eq!(in_other_cell(a, c), exact_in_other_cell(a, c), "{context}");
        decided.checked[3] += 1;
        decided.fast[3] += usize::from(in_other_cell_f64(a, c).is_some());
    }

    /// A xorshift generator of doubles in [0, 1).
    fn uniform(mut state: u64) -> impl FnMut() -> f64 {
        move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    /// A weight for points `spacing` apart: positive, negative, about the squared
    /// spacing (the disks just touch), or zero.
    fn weight(kind: usize, spacing: f64, next: &mut impl FnMut() -> f64) -> f64 {
        let squared = spacing * spacing;
        match kind % 4 {
            0 => squared * next(),
            1 => -squared * next(),
            2 => squared * (0.25 + 0.01 * (next() - 0.5)),
            _ => 0.0,
        }
    }

    #[test]
    fn fast_paths_agree_with_exact_arithmetic_on_random_doubles() {
        let mut next = uniform(0x9e37_79b9_7f4a_7c15);
        let mut decided = Decided::default();
        for k in 0..24_000 {
            let scale = [1.0, 1e-3, 1e6, 7.0][k % 4];
            let offset = [0.0, 1e3, -5e5, 1e6][(k / 4) % 4];
            let mut point = || [offset + scale * next(), offset + scale * next()];
            let (pa, pb, pc) = (point(), point(), point());
            // Mixed kinds, or one kind for all three (equal weights when the kind is
            // about the squared spacing with no jitter, or zero).
            let sites = if k % 3 == 0 {
                let w = weight(k / 16, scale, &mut next);
                [(pa, w), (pb, w), (pc, w)]
            } else {
                let mut w = |j: usize| weight(k / 16 + j, scale, &mut next);
                [(pa, w(0)), (pb, w(1)), (pc, w(2))]
            };
            let [a, b, c] = sites;
            check(a, b, c, &mut decided);
            check(b, c, a, &mut decided);
        }
        // The fast paths decide nearly everything here (but edges whose value is a double
        // exactly: equal weights and few-bit differences far from the origin).
        for (kind, percent) in [(0, 99), (1, 90), (2, 99), (3, 99)] {
            assert!(
                decided.fast[kind] * 100 >= decided.checked[kind] * percent,
                "{decided:?}"
            );
        }
    }

    /// Small integers and dyadics, with integer or dyadic weights: values are often doubles
    /// exactly and predicates often zero, so the exact fallbacks decide; and the same
    /// nudged by one ulp, values within a hair of a double.
    #[test]
    fn fast_paths_agree_with_exact_arithmetic_on_dyadics_and_ties() {
        let mut next = uniform(0x2545_f491_4f6c_dd1d);
        let mut decided = Decided::default();
        for k in 0..24_000 {
            let (unit, offset) = [(1.0, 0.0), (0.5, 0.0), (1.0, 1e6), (0.125, -3.0)][k % 4];
            let coordinate =
                |next: &mut dyn FnMut() -> f64| offset + unit * (next() * 16.0).floor();
            let point = |next: &mut dyn FnMut() -> f64| [coordinate(next), coordinate(next)];
            let (mut pa, pb, pc) = (point(&mut next), point(&mut next), point(&mut next));
            let squared = unit * unit;
            let w = |next: &mut dyn FnMut() -> f64| match (k / 4) % 4 {
                0 => squared * (next() * 32.0 - 16.0).floor(),
                1 => squared * (next() * 8.0).floor() * 0.25,
                2 => 0.5 * squared,
                _ => 0.0,
            };
            let (mut wa, wb, wc) = (w(&mut next), w(&mut next), w(&mut next));
            if k % 5 == 4 {
                pa[0] = pa[0].next_up();
            } else if k % 5 == 3 {
                wa = wa.next_down();
            }
            let (a, b, c) = ((pa, wa), (pb, wb), (pc, wc));
            check(a, b, c, &mut decided);
            check(c, a, b, &mut decided);
        }
        assert!(decided.checked.iter().all(|&n| n >= 20_000), "{decided:?}");
    }

    /// The rounding from a double-double and its bound, by the gaps on either side.
    #[test]
    fn rounds_up_within_the_bound() {
        let tiny = two_to(-200);
        let dd = |hi, lo| Dd { hi, lo };
        // Below 1 by half the gap beneath it: 1 still. By the whole gap (the interval holds
        // next_down(1)): undecided.
        assert_eq!(round_up_within(dd(1.0, -two_to(-54)), tiny), Some(1.0));
        assert_eq!(round_up_within(dd(1.0, -two_to(-53)), tiny), None);
        // Above −1: the next double towards zero.
        let up = (-1.0f64).next_up();
        assert_eq!(round_up_within(dd(-1.0, two_to(-55)), tiny), Some(up));
        assert_eq!(
            round_up_within(dd(3.0, two_to(-60)), tiny),
            Some(3.0f64.next_up())
        );
        // Within the bound of a double, or near zero: undecided.
        assert_eq!(round_up_within(dd(3.0, two_to(-60)), two_to(-59)), None);
        assert_eq!(round_up_within(dd(0.0, 0.0), 0.0), None);
        assert_eq!(round_up_within(dd(2.0, -two_to(-60)), f64::NAN), None);
    }

    /// Magnitudes beyond the fast paths' range, and non-finite weights' neighbours: the
    /// exact code decides, the results agree.
    #[test]
    fn extreme_magnitudes_fall_back() {
        let mut decided = Decided::default();
        for (a, b, c) in [
            (
                ([0.0, 0.0], 0.0),
                ([1e-200, 0.0], 0.0),
                ([0.0, 3e-200], 1e-401),
            ),
            (
                ([0.0, 0.0], 1e300),
                ([1e100, 0.0], -1e300),
                ([0.0, 3e100], 0.0),
            ),
            (
                ([1e-300, 0.0], 0.0),
                ([1.0, 1e-300], 0.5),
                ([0.5, 2.0], 0.25),
            ),
            (
                ([0.0, 0.0], 0.0),
                ([2f64.powi(61), 0.0], 0.0),
                ([0.0, 1.0], 0.0),
            ),
            (
                ([0.0, 0.0], 1e-320),
                ([1.0, 0.0], -1e-320),
                ([0.0, 1.0], 5e-324),
            ),
        ] {
            check(a, b, c, &mut decided);
            check(b, c, a, &mut decided);
        }
    }
}
