//! The α-filtration: the value (a squared radius) at which every simplex enters the
//! α-complex, by the rules of Edelsbrunner's survey §3 (CGAL and GUDHI semantics):
//!
//! - a vertex enters at 0;
//! - a triangle at its squared circumradius;
//! - an edge `ab` at `(|ab|/2)²` when no incident triangle's opposite vertex lies strictly
//!   inside its diametral circle (a *Gabriel* edge), otherwise (an *attached* edge) at the
//!   value of that attaching triangle — never `(|ab|/2)²` regardless, a known trap.
//!
//! A [weighted](Triangulation::weighted) triangulation's simplices take the weighted rules
//! of [`power_radius`](crate::power_radius) instead (the orthogonal circles; values may be
//! negative, and each vertex has a value of its own).
//!
//! Beside each simplex's own value it keeps CGAL's *interval* for the vertices (first and
//! last incident triangle), so that classifying at any α is a handful of comparisons.
//! Computing all of this is the one expensive step after the triangulation; a query at a new
//! α reuses it.

use std::sync::OnceLock;

use crate::geometry::in_diametral_circle;
use crate::triangulation::{Triangulation, NONE};

/// A simplex of the triangulation in the filtration order: a vertex (weighted families
/// only: unweighted vertices all enter first, at 0), an edge or a triangle.
///
/// ```
/// use alphashade_core::{internals::filtration::Filtration, internals::filtration::Simplex, Triangulation};
/// assert!(Simplex::Vertex(9) < Simplex::Edge(0)); // faces first among equal values
/// assert!(Simplex::Edge(9) < Simplex::Triangle(0));
/// let t = Triangulation::new(&[[0.0, 0.0], [1.0, 0.0], [0.25, 0.75]]).unwrap();
/// let kinds: Vec<Simplex> = Filtration::new(&t).order().iter().map(|o| o.1).collect();
/// assert!(matches!(kinds[..], [Simplex::Edge(_), Simplex::Edge(_), Simplex::Edge(_), Simplex::Triangle(0)]));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Simplex {
    /// Vertex id.
    Vertex(u32),
    /// Edge id.
    Edge(u32),
    /// Triangle id.
    Triangle(u32),
}

/// Per-simplex α values (squared radii) of a [`Triangulation`].
///
/// ```
/// use alphashade_core::{internals::filtration::Filtration, Triangulation};
/// // An acute triangle: every edge is Gabriel and enters at (|ab|/2)².
/// let t = Triangulation::new(&[[0.0, 0.0], [1.0, 0.0], [0.25, 0.75]]).unwrap();
/// let f = Filtration::new(&t);
/// assert!((f.triangle_squared()[0] - 0.3125).abs() < 1e-15);
/// let mut edges = f.edge_squared().to_vec();
/// edges.sort_by(f64::total_cmp);
/// assert_eq!(edges, vec![0.15625, 0.25, 0.28125]);
/// ```
#[derive(Debug)]
pub struct Filtration {
    triangle_squared: Vec<f64>,
    edge_squared: Vec<f64>,
    vertex_first_triangle_squared: Vec<f64>,
    vertex_last_triangle_squared: Vec<f64>,
    /// Each vertex's own value: weighted families only (unweighted vertices enter at 0).
    vertex_squared: Option<Vec<f64>>,
    refined_triangles: usize,
    order: OnceLock<Vec<(f64, Simplex)>>,
}

impl Filtration {
    /// Computes every simplex's value (in parallel with the `parallel` feature).
    ///
    /// ```
    /// use alphashade_core::{internals::filtration::Filtration, Triangulation};
    /// let t = Triangulation::new(&alphashade_core::generate::uniform(100, 1)).unwrap();
    /// let f = Filtration::new(&t);
    /// assert_eq!(f.triangle_squared().len(), t.triangles().len());
    /// assert_eq!(f.edge_squared().len(), t.edges().len());
    /// assert_eq!(f.vertex_first_triangle_squared().len(), t.unique_points());
    /// ```
    pub fn new(t: &Triangulation) -> Self {
        if t.weights().is_some() {
            return Self::weighted(t);
        }
        let triangle_values = triangle_values(t);
        let refined_triangles = triangle_values.iter().filter(|v| v.1).count();
        let triangle_squared: Vec<f64> = triangle_values.into_iter().map(|v| v.0).collect();
        // The vertex intervals (one pass, in order) beside the edges' values (split over
        // the threads): both read only the triangles' values.
        let (edge_squared, intervals) = crate::parallel::join(
            || edge_values(t, &triangle_squared),
            || vertex_intervals(t, &triangle_squared),
        );
        let (first, last) = intervals;
        Filtration {
            triangle_squared,
            edge_squared,
            vertex_first_triangle_squared: first,
            vertex_last_triangle_squared: last,
            vertex_squared: None,
            refined_triangles,
            order: OnceLock::new(),
        }
    }

    /// The weighted rules ([`WeightedValues`](crate::power_radius::WeightedValues)): every
    /// value computed exactly.
    fn weighted(t: &Triangulation) -> Self {
        let values = crate::power_radius::WeightedValues::new(t);
        let (first, last) = vertex_intervals(t, &values.triangle_squared);
        Filtration {
            triangle_squared: values.triangle_squared,
            edge_squared: values.edge_squared,
            vertex_first_triangle_squared: first,
            vertex_last_triangle_squared: last,
            vertex_squared: Some(values.vertex_squared),
            refined_triangles: 0,
            order: OnceLock::new(),
        }
    }

    /// Squared circumradius of each triangle, rounded up exactly (`+∞` beyond the doubles).
    ///
    /// ```
    /// use alphashade_core::{internals::filtration::Filtration, Triangulation};
    /// let t = Triangulation::new(&[[0.0, 0.0], [7.0, 0.0], [5.0, 2.0]]).unwrap();
    /// assert_eq!(Filtration::new(&t).triangle_squared(), &[14.5]); // 29/2, not 14.500000000000002
    /// ```
    pub fn triangle_squared(&self) -> &[f64] {
        &self.triangle_squared
    }
    /// The value at which each edge enters the general α-complex.
    ///
    /// ```
    /// use alphashade_core::{internals::filtration::Filtration, Triangulation};
    /// // A right triangle: the legs enter at (2/2)² = 1, the hypotenuse at (√8/2)² = 2.
    /// let t = Triangulation::new(&[[0.0, 0.0], [2.0, 0.0], [0.0, 2.0]]).unwrap();
    /// let mut edges = Filtration::new(&t).edge_squared().to_vec();
    /// edges.sort_by(f64::total_cmp);
    /// assert_eq!(edges, vec![1.0, 1.0, 2.0]);
    /// ```
    pub fn edge_squared(&self) -> &[f64] {
        &self.edge_squared
    }
    /// Per vertex, the smallest value of its triangles (∞ without triangles): from there on
    /// it touches the regularized shape.
    ///
    /// ```
    /// use alphashade_core::{internals::filtration::Filtration, Triangulation};
    /// let t = Triangulation::new(&[[0.0, 0.0], [1.0, 0.0], [0.25, 0.75]]).unwrap();
    /// let f = Filtration::new(&t);
    /// assert!(f.vertex_first_triangle_squared().iter().all(|&v| v == f.triangle_squared()[0]));
    /// let line = Triangulation::new(&[[0.0, 0.0], [1.0, 0.0]]).unwrap(); // no triangles
    /// assert_eq!(Filtration::new(&line).vertex_first_triangle_squared(), &[f64::INFINITY; 2]);
    /// ```
    pub fn vertex_first_triangle_squared(&self) -> &[f64] {
        &self.vertex_first_triangle_squared
    }
    /// Per vertex, the largest value of its triangles, ∞ on the convex hull: from there on
    /// it is an interior vertex.
    ///
    /// ```
    /// use alphashade_core::{internals::filtration::Filtration, Triangulation};
    /// // A unit square and its centre: only the centre is off the hull.
    /// let points = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.5, 0.5]];
    /// let t = Triangulation::new(&points).unwrap();
    /// let f = Filtration::new(&t);
    /// let finite: Vec<f64> = f.vertex_last_triangle_squared().iter().copied().filter(|v| v.is_finite()).collect();
    /// assert_eq!(finite.len(), 1);
    /// assert!((finite[0] - 0.25).abs() < 1e-15);
    /// ```
    pub fn vertex_last_triangle_squared(&self) -> &[f64] {
        &self.vertex_last_triangle_squared
    }
    /// Each vertex's own value for a weighted family (`−w` for a point in its own power
    /// cell, else its smallest edge value); `None` when every vertex enters at 0.
    ///
    /// ```
    /// use alphashade_core::{internals::filtration::Filtration, Triangulation};
    /// let points = [[0.0, 0.0], [1.0, 0.0], [0.25, 0.75]];
    /// assert_eq!(Filtration::new(&Triangulation::new(&points).unwrap()).vertex_squared(), None);
    /// let t = Triangulation::weighted(&points, &[0.5, 0.25, 0.0]).unwrap();
    /// let mut values = Filtration::new(&t).vertex_squared().unwrap().to_vec();
    /// values.sort_by(f64::total_cmp);
    /// assert_eq!(values, [-0.5, -0.25, 0.0]);
    /// ```
    pub fn vertex_squared(&self) -> Option<&[f64]> {
        self.vertex_squared.as_deref()
    }
    /// The value of vertex `v` (0 for an unweighted family).
    #[inline]
    pub fn vertex_value(&self, v: usize) -> f64 {
        self.vertex_squared.as_ref().map_or(0.0, |values| values[v])
    }
    /// How many triangles had an ill-conditioned determinant recomputed exactly.
    ///
    /// ```
    /// use alphashade_core::{internals::filtration::Filtration, Triangulation};
    /// let fat = Triangulation::new(&[[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]).unwrap();
    /// assert_eq!(Filtration::new(&fat).refined_triangles(), 0);
    /// // Nearly collinear: the two products of the determinant cancel.
    /// let sliver = Triangulation::new(&[[0.0, 0.0], [1.0, 1.0], [0.5, 0.5 + 1e-9]]).unwrap();
    /// assert_eq!(Filtration::new(&sliver).refined_triangles(), 1);
    /// ```
    pub fn refined_triangles(&self) -> usize {
        self.refined_triangles
    }

    /// Every edge and triangle — and, for a weighted family, every vertex — sorted by
    /// (value, vertices before edges before triangles, id): the filtration order (a face
    /// always precedes its cofaces). Sorted once, on first use.
    ///
    /// ```
    /// use alphashade_core::{internals::filtration::Filtration, internals::filtration::Simplex, Triangulation};
    /// let t = Triangulation::new(&alphashade_core::generate::uniform(200, 2)).unwrap();
    /// let f = Filtration::new(&t);
    /// let order = f.order();
    /// assert_eq!(order.len(), t.edges().len() + t.triangles().len());
    /// assert!(order.windows(2).all(|w| w[0].0 <= w[1].0));
    /// assert!(order.iter().any(|o| o.1 == Simplex::Triangle(0)));
    /// ```
    pub fn order(&self) -> &[(f64, Simplex)] {
        crate::parallel::once::<Vec<_>>(&self.order, || {
            let vertices = self.vertex_squared.as_deref().unwrap_or_default();
            let (v, e) = (vertices.len(), self.edge_squared.len());
            let mut order =
                crate::parallel::map_indices(v + e + self.triangle_squared.len(), |i| {
                    if i < v {
                        (vertices[i], Simplex::Vertex(i as u32))
                    } else if i < v + e {
                        (self.edge_squared[i - v], Simplex::Edge((i - v) as u32))
                    } else {
                        let t = i - v - e;
                        (self.triangle_squared[t], Simplex::Triangle(t as u32))
                    }
                });
            // Sorted by value alone (one integer compare), then the rare runs of equal
            // values (found side by side) by simplex.
            crate::parallel::sort_by_key(&mut order, |&(v, _)| sort_key(v));
            for run in equal_runs(&order) {
                order[run].sort_unstable_by_key(|&(_, s)| s);
            }
            order
        })
    }

    /// The ascending distinct positive critical **radii** at which the shape in `mode`
    /// changes: GENERAL, the triangle and edge values (and a weighted family's positive
    /// vertex values); REGULARIZED, the triangle values.
    /// Each is the smallest radius whose α includes its value ([`covering_radius`]), so a
    /// radius read off the spectrum and given back as α selects exactly that step; values
    /// equal exactly (the two triangles of a cocircular square) are equal doubles, one step.
    ///
    /// [`covering_radius`]: crate::internals::alpha::covering_radius
    ///
    /// ```
    /// use alphashade_core::{internals::filtration::Filtration, Mode, Triangulation};
    /// let t = Triangulation::new(&[[0.0, 0.0], [1.0, 0.0], [0.25, 0.75]]).unwrap();
    /// let f = Filtration::new(&t);
    /// assert_eq!(f.spectrum(Mode::Regularized).len(), 1); // the triangle
    /// let general = f.spectrum(Mode::General); // three edges, then the triangle
    /// assert_eq!(general.len(), 4);
    /// assert_eq!(general[1], 0.5); // the edge of length 1
    /// ```
    pub fn spectrum(&self, mode: crate::Mode) -> Vec<f64> {
        let mut radii: Vec<f64> = self
            .order()
            .iter()
            .filter(|(v, s)| {
                *v > 0.0 && (mode == crate::Mode::General || matches!(s, Simplex::Triangle(_)))
            })
            .map(|&(v, _)| crate::alpha::covering_radius(v))
            .collect();
        radii.dedup();
        radii
    }

    /// The ascending distinct values (squared, signed) at which the shape in `mode`
    /// changes: GENERAL, every simplex's value — vertices included, all at 0 in an
    /// unweighted family — REGULARIZED, the triangle values. The weighted spectrum in
    /// CGAL's and GUDHI's unit (CGAL's own spectrum drops the values ≤ 0).
    ///
    /// ```
    /// use alphashade_core::{internals::filtration::Filtration, Mode, Triangulation};
    /// let points = [[0.0, 0.0], [1.0, 0.0], [0.25, 0.75]];
    /// let f = Filtration::new(&Triangulation::new(&points).unwrap());
    /// assert_eq!(f.spectrum_squared(Mode::General)[..3], [0.0, 0.15625, 0.25]);
    /// let t = Triangulation::weighted(&points, &[0.1, 0.05, 0.0]).unwrap();
    /// let general = Filtration::new(&t).spectrum_squared(Mode::General);
    /// assert_eq!(general[..3], [-0.1, -0.05, 0.0]);
    /// ```
    pub fn spectrum_squared(&self, mode: crate::Mode) -> Vec<f64> {
        let vertices_at_zero = mode == crate::Mode::General
            && self.vertex_squared.is_none()
            && !self.vertex_first_triangle_squared.is_empty();
        let mut values: Vec<f64> = vertices_at_zero.then_some(0.0).into_iter().collect();
        values.extend(
            self.order()
                .iter()
                .filter(|(_, s)| mode == crate::Mode::General || matches!(s, Simplex::Triangle(_)))
                .map(|&(v, _)| v),
        );
        values.dedup();
        values
    }

    /// True once the order was computed (or installed).
    ///
    /// ```
    /// use alphashade_core::{internals::filtration::Filtration, Triangulation};
    /// let t = Triangulation::new(&[[0.0, 0.0], [1.0, 0.0], [0.25, 0.75]]).unwrap();
    /// let f = Filtration::new(&t);
    /// assert!(!f.is_sorted());
    /// f.order();
    /// assert!(f.is_sorted());
    /// ```
    pub fn is_sorted(&self) -> bool {
        self.order.get().is_some()
    }

    /// Installs an order computed elsewhere (the GPU radix sort), which must equal what
    /// [`Self::order`] would compute; ignored if the order is already known.
    ///
    /// ```
    /// use alphashade_core::{internals::filtration::Filtration, Triangulation};
    /// let t = Triangulation::new(&alphashade_core::generate::uniform(100, 4)).unwrap();
    /// let (sorted, fresh) = (Filtration::new(&t), Filtration::new(&t));
    /// fresh.install_order(sorted.order().to_vec());
    /// assert!(fresh.is_sorted());
    /// assert_eq!(fresh.order(), sorted.order());
    /// ```
    pub fn install_order(&self, order: Vec<(f64, Simplex)>) {
        debug_assert!(order
            .windows(2)
            .all(|w| (sort_key(w[0].0), w[0].1) <= (sort_key(w[1].0), w[1].1)));
        let _ = self.order.set(order);
    }

    /// Heap memory held, in bytes (the order only once it was asked for).
    ///
    /// ```
    /// use alphashade_core::{internals::filtration::Filtration, Triangulation};
    /// let t = Triangulation::new(&alphashade_core::generate::uniform(100, 5)).unwrap();
    /// let f = Filtration::new(&t);
    /// let before = f.heap_bytes();
    /// assert!(before >= 8 * (t.triangles().len() + t.edges().len() + 2 * t.unique_points()));
    /// let entries = f.order().len(); // the order is held once asked for
    /// assert!(f.heap_bytes() >= before + 16 * entries);
    /// ```
    pub fn heap_bytes(&self) -> usize {
        (self.triangle_squared.capacity()
            + self.edge_squared.capacity()
            + self.vertex_first_triangle_squared.capacity()
            + self.vertex_last_triangle_squared.capacity()
            + self.vertex_squared.as_ref().map_or(0, Vec::capacity))
            * 8
            + self.order.get().map_or(0, |o| o.capacity() * 16)
    }
}

/// An integer that sorts like the value (`-0` as `0`; values are never NaN): the bits of a
/// non-negative double with the sign bit set, the complement of a negative one's.
///
/// ```
/// use alphashade_core::internals::filtration::sort_key;
/// let values = [f64::NEG_INFINITY, -2.0, -1e-300, 0.0, 5e-324, 0.25, f64::MAX, f64::INFINITY];
/// assert!(values.windows(2).all(|w| sort_key(w[0]) < sort_key(w[1])));
/// assert_eq!(sort_key(-0.0), sort_key(0.0));
/// ```
#[inline]
pub fn sort_key(value: f64) -> u64 {
    let bits = (value + 0.0).to_bits();
    if bits >> 63 == 0 {
        bits | 1 << 63
    } else {
        !bits
    }
}

/// The runs of two or more equal values in the sorted `order`, as index ranges: looked for
/// in pieces side by side, each run by the piece that holds its second element (and
/// followed past the piece's end).
fn equal_runs(order: &[(f64, Simplex)]) -> Vec<std::ops::Range<usize>> {
    const PIECE: usize = 1 << 16;
    let same = |i: usize| order[i].0 == order[i - 1].0;
    crate::parallel::map_indices(order.len().div_ceil(PIECE), |p| {
        let mut runs = Vec::new();
        let mut i = (p * PIECE).max(1);
        let end = order.len().min((p + 1) * PIECE);
        while i < end {
            if same(i) && (i == 1 || !same(i - 1)) {
                let begin = i - 1;
                while i < order.len() && same(i) {
                    i += 1;
                }
                runs.push(begin..i);
            } else {
                i += 1;
            }
        }
        runs
    })
    .concat()
}

/// The squared circumradius of triangle `tri`, and whether it needed the exact determinant.
///
/// ```
/// use alphashade_core::{internals::filtration::triangle_value, Triangulation};
/// // A right triangle: the circumradius is half the hypotenuse, √2.
/// let t = Triangulation::new(&[[0.0, 0.0], [2.0, 0.0], [0.0, 2.0]]).unwrap();
/// let (value, refined) = triangle_value(&t, 0);
/// assert!((value - 2.0).abs() < 1e-15);
/// assert!(!refined); // well conditioned
/// ```
#[inline]
pub fn triangle_value(t: &Triangulation, tri: u32) -> (f64, bool) {
    let [a, b, c] = t.triangle_points(tri);
    crate::squared_radius::triangle(a, b, c)
}

/// The squared circumradius of every triangle, and whether it needed the exact determinant.
///
/// ```
/// use alphashade_core::{internals::filtration::triangle_values, internals::filtration::Filtration, Triangulation};
/// let t = Triangulation::new(&alphashade_core::generate::uniform(100, 6)).unwrap();
/// let values: Vec<f64> = triangle_values(&t).into_iter().map(|v| v.0).collect();
/// assert_eq!(values, Filtration::new(&t).triangle_squared());
/// ```
pub fn triangle_values(t: &Triangulation) -> Vec<(f64, bool)> {
    let one = |tri: u32| triangle_value(t, tri);
    let n = t.triangles().len() as u32;
    crate::parallel::map_indices(n as usize, |tri| one(tri as u32))
}

/// The value of edge `e`: `(|ab|/2)²` for a Gabriel edge, else the (smaller) value of the
/// attaching triangle.
///
/// ```
/// use alphashade_core::internals::filtration::{edge_value, triangle_value};
/// use alphashade_core::Triangulation;
/// // Obtuse at (1, 0.2): the long edge is attached and enters with the triangle (6.76),
/// // not at (2/2)² = 1; the short edges are Gabriel, at 1.04 / 4.
/// let t = Triangulation::new(&[[0.0, 0.0], [2.0, 0.0], [1.0, 0.2]]).unwrap();
/// let triangles = [triangle_value(&t, 0).0];
/// let mut edges: Vec<f64> = (0..3).map(|e| edge_value(&t, &triangles, e)).collect();
/// edges.sort_by(f64::total_cmp);
/// assert_eq!(edges[2], triangles[0]);
/// assert!((edges[0] - 0.26).abs() < 1e-15 && (triangles[0] - 6.76).abs() < 1e-12);
/// ```
#[inline]
pub fn edge_value(t: &Triangulation, triangle_squared: &[f64], e: usize) -> f64 {
    let ab = t.edges()[e];
    let (a, b) = (t.vertex(ab[0]), t.vertex(ab[1]));
    let mut attached: Option<f64> = None;
    for tri in t.edge_triangles()[e] {
        if tri == NONE {
            continue;
        }
        if in_diametral_circle(a, b, t.vertex(t.opposite_corner(e, tri))) {
            let v = triangle_squared[tri as usize];
            attached = Some(attached.map_or(v, |w| w.min(v)));
        }
    }
    if let Some(value) = attached {
        value
    } else {
        crate::squared_radius::half_edge(a, b)
    }
}

/// The value of every edge: `(|ab|/2)²` for a Gabriel edge, else the (smaller) value of the
/// attaching triangle.
///
/// ```
/// use alphashade_core::{internals::filtration::edge_values, internals::filtration::Filtration, Triangulation};
/// let t = Triangulation::new(&alphashade_core::generate::uniform(100, 7)).unwrap();
/// let f = Filtration::new(&t);
/// assert_eq!(edge_values(&t, f.triangle_squared()), f.edge_squared());
/// ```
pub fn edge_values(t: &Triangulation, triangle_squared: &[f64]) -> Vec<f64> {
    let one = |e: usize| edge_value(t, triangle_squared, e);
    crate::parallel::map_indices(t.edges().len(), one)
}

/// Per vertex: the smallest and largest value of its triangles (∞ when it has none), the
/// largest made ∞ on the convex hull (the outer face never enters).
///
/// ```
/// use alphashade_core::{internals::filtration::vertex_intervals, internals::filtration::Filtration, Triangulation};
/// let t = Triangulation::new(&[[0.0, 0.0], [1.0, 0.0], [0.25, 0.75]]).unwrap();
/// let f = Filtration::new(&t);
/// let (first, last) = vertex_intervals(&t, f.triangle_squared());
/// assert_eq!(first, vec![f.triangle_squared()[0]; 3]);
/// assert_eq!(last, vec![f64::INFINITY; 3]); // all on the hull
/// ```
pub fn vertex_intervals(t: &Triangulation, triangle_squared: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let n = t.unique_points();
    let mut first = vec![f64::INFINITY; n];
    let mut last = vec![f64::NEG_INFINITY; n];
    for (tri, &value) in t.triangles().iter().zip(triangle_squared) {
        for &v in tri {
            let v = v as usize;
            first[v] = first[v].min(value);
            last[v] = last[v].max(value);
        }
    }
    for (ab, sides) in t.edges().iter().zip(t.edge_triangles()) {
        if sides.contains(&NONE) {
            last[ab[0] as usize] = f64::INFINITY;
            last[ab[1] as usize] = f64::INFINITY;
        }
    }
    for l in &mut last {
        if *l == f64::NEG_INFINITY {
            *l = f64::INFINITY;
        }
    }
    (first, last)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn three_points_values() {
        // The golden `three_points`: (0,0), (1,0), (0.25,0.75); circumradius² = 0.3125.
        let t = Triangulation::new(&[[0.0, 0.0], [1.0, 0.0], [0.25, 0.75]]).unwrap();
        let f = Filtration::new(&t);
        assert!((f.triangle_squared()[0] - 0.3125).abs() < 1e-15);
        let mut edges = f.edge_squared().to_vec();
        edges.sort_by(f64::total_cmp);
        // |ab|/2 = 0.5, |ac|² = 0.625 → 0.15625, |bc|² = 1.125 → 0.28125; all Gabriel
        // (the triangle is acute).
        assert_eq!(edges, vec![0.15625, 0.25, 0.28125]);
        assert_eq!(f.order().len(), 4);
        assert_eq!(f.order()[3].1, Simplex::Triangle(0));
    }

    #[test]
    fn attached_edge_takes_triangle_value() {
        // Obtuse at c: edge ab is attached; its value is the triangle's, not (|ab|/2)².
        let t = Triangulation::new(&[[0.0, 0.0], [2.0, 0.0], [1.0, 0.2]]).unwrap();
        let f = Filtration::new(&t);
        let e = t
            .edges()
            .iter()
            .position(|e| {
                let mut e = *e;
                e.sort();
                let mut ids =
                    [0, 1].map(|i| t.vertex_input().iter().position(|&x| x == i).unwrap() as u32);
                ids.sort();
                e == ids
            })
            .unwrap();
        assert_eq!(f.edge_squared()[e], f.triangle_squared()[0]);
        assert!(f.edge_squared()[e] > 1.0);
    }

    /// The runs of equal values are found whole wherever the pieces cut them: at the start,
    /// across one and several piece borders, at the end; against a plain scan.
    #[test]
    fn equal_runs_across_piece_borders() {
        let piece = 1 << 16;
        let mut values: Vec<f64> = (0..3 * piece + 10).map(|i| i as f64).collect();
        let mut tie = |range: std::ops::Range<usize>| {
            let v = values[range.start];
            values[range].iter_mut().for_each(|x| *x = v);
        };
        tie(0..3);
        tie(piece - 2..2 * piece + 5); // over one border, a whole piece and another border
        tie(2 * piece + 9..2 * piece + 11);
        tie(3 * piece - 1..3 * piece + 1);
        tie(3 * piece + 7..3 * piece + 10);
        let order: Vec<(f64, Simplex)> = values
            .iter()
            .enumerate()
            .map(|(i, &v)| (v, Simplex::Edge(i as u32)))
            .collect();
        let mut expected = Vec::new();
        let mut begin = 0;
        while begin < order.len() {
            let mut end = begin + 1;
            while end < order.len() && order[end].0 == order[begin].0 {
                end += 1;
            }
            if end - begin > 1 {
                expected.push(begin..end);
            }
            begin = end;
        }
        assert_eq!(expected.len(), 5);
        assert_eq!(equal_runs(&order), expected);
    }
}
