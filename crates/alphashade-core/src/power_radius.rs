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
//! Computed with exact dyadic arithmetic.

use crate::exact::{round_up, Dyadic};
use crate::triangulation::{Triangulation, NONE};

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
pub fn triangle(a: ([f64; 2], f64), b: ([f64; 2], f64), c: ([f64; 2], f64)) -> f64 {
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
fn edge_circle(a: ([f64; 2], f64), b: ([f64; 2], f64)) -> (Dyadic, Dyadic, Dyadic) {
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
pub fn edge(a: ([f64; 2], f64), b: ([f64; 2], f64)) -> f64 {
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
pub fn attaches(a: ([f64; 2], f64), b: ([f64; 2], f64), c: ([f64; 2], f64)) -> bool {
    let (dx, dy, l) = difference(a.0, b.0);
    let (cx, cy, c2) = difference(a.0, c.0);
    let shifted = l.add(&d(a.1)).sub(&d(b.1));
    // π_c(z) − ρ = |c − a|² − w_c + w_a − 2 t (b − a)·(c − a) < 0, times L > 0:
    let dot = dx.mul(&cx).add(&dy.mul(&cy));
    let lhs = l.mul(&c2.sub(&d(c.1)).add(&d(a.1)));
    lhs.sub(&shifted.mul(&dot)).signum() < 0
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
                // |p_v − p_o|² − w_o < −w_v: the point lies in o's power cell, not its own.
                let (_, _, l) = difference(t.vertex(v), t.vertex(other));
                if l.add(&d(weight(v))).sub(&d(weight(other))).signum() < 0 {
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
}
