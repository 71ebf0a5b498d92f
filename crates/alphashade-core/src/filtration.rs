//! The α-filtration: the value (a squared radius) at which every simplex enters the
//! α-complex, by the rules of Edelsbrunner's survey §3 (CGAL and GUDHI semantics):
//!
//! - a vertex enters at 0;
//! - a triangle at its squared circumradius;
//! - an edge `ab` at `(|ab|/2)²` when no incident triangle's opposite vertex lies strictly
//!   inside its diametral circle (a *Gabriel* edge), otherwise (an *attached* edge) at the
//!   value of that attaching triangle — never `(|ab|/2)²` regardless, a known trap.
//!
//! Beside each simplex's own value it keeps CGAL's *interval* for the vertices (first and
//! last incident triangle), so that classifying at any α is a handful of comparisons.
//! Computing all of this is the one expensive step after the triangulation; a query at a new
//! α reuses it.

use std::sync::OnceLock;

use crate::geometry::{
    in_diametral_circle, is_ill_conditioned, squared_circumradius_with, squared_distance,
};
use crate::triangulation::{Triangulation, NONE};

/// A simplex of the triangulation in the filtration order: an edge or a triangle
/// (vertices all enter first, at 0).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Simplex {
    /// Edge id.
    Edge(u32),
    /// Triangle id.
    Triangle(u32),
}

/// Per-simplex α values (squared radii) of a [`Triangulation`].
#[derive(Debug)]
pub struct Filtration {
    triangle_squared: Vec<f64>,
    edge_squared: Vec<f64>,
    vertex_first_triangle_squared: Vec<f64>,
    vertex_last_triangle_squared: Vec<f64>,
    refined_triangles: usize,
    order: OnceLock<Vec<(f64, Simplex)>>,
}

impl Filtration {
    /// Computes every simplex's value (in parallel with the `parallel` feature).
    pub fn new(t: &Triangulation) -> Self {
        let triangle_values = triangle_values(t);
        let refined_triangles = triangle_values.iter().filter(|v| v.1).count();
        let triangle_squared: Vec<f64> = triangle_values.into_iter().map(|v| v.0).collect();
        let edge_squared = edge_values(t, &triangle_squared);
        Self::from_values(t, triangle_squared, edge_squared, refined_triangles)
    }

    /// A filtration from values computed elsewhere (the GPU `thresholds` kernel): the vertex
    /// intervals are derived here. `refined_triangles` is how many were refined exactly.
    pub fn from_values(
        t: &Triangulation,
        triangle_squared: Vec<f64>,
        edge_squared: Vec<f64>,
        refined_triangles: usize,
    ) -> Self {
        let (first, last) = vertex_intervals(t, &triangle_squared);
        Filtration {
            triangle_squared,
            edge_squared,
            vertex_first_triangle_squared: first,
            vertex_last_triangle_squared: last,
            refined_triangles,
            order: OnceLock::new(),
        }
    }

    /// Squared circumradius of each triangle.
    pub fn triangle_squared(&self) -> &[f64] {
        &self.triangle_squared
    }
    /// The value at which each edge enters the general α-complex.
    pub fn edge_squared(&self) -> &[f64] {
        &self.edge_squared
    }
    /// Per vertex, the smallest value of its triangles (∞ without triangles): from there on
    /// it touches the regularized shape.
    pub fn vertex_first_triangle_squared(&self) -> &[f64] {
        &self.vertex_first_triangle_squared
    }
    /// Per vertex, the largest value of its triangles, ∞ on the convex hull: from there on
    /// it is an interior vertex.
    pub fn vertex_last_triangle_squared(&self) -> &[f64] {
        &self.vertex_last_triangle_squared
    }
    /// How many triangles had an ill-conditioned determinant recomputed exactly.
    pub fn refined_triangles(&self) -> usize {
        self.refined_triangles
    }

    /// Every edge and triangle sorted by (value, edges before triangles, id): the filtration
    /// order (a face always precedes its cofaces). Sorted once, on first use.
    pub fn order(&self) -> &[(f64, Simplex)] {
        self.order.get_or_init(|| {
            let mut order: Vec<(f64, Simplex)> =
                Vec::with_capacity(self.edge_squared.len() + self.triangle_squared.len());
            order.extend(
                self.edge_squared
                    .iter()
                    .enumerate()
                    .map(|(e, &v)| (v, Simplex::Edge(e as u32))),
            );
            order.extend(
                self.triangle_squared
                    .iter()
                    .enumerate()
                    .map(|(t, &v)| (v, Simplex::Triangle(t as u32))),
            );
            // Values are non-negative: their bit patterns sort like the numbers.
            let key = |&(v, s): &(f64, Simplex)| (v.to_bits(), s);
            #[cfg(feature = "parallel")]
            {
                use rayon::slice::ParallelSliceMut;
                order.par_sort_unstable_by_key(key);
            }
            #[cfg(not(feature = "parallel"))]
            order.sort_unstable_by_key(key);
            order
        })
    }

    /// The ascending distinct positive critical **radii** at which the shape in `mode`
    /// changes: GENERAL, the triangle and edge values; REGULARIZED, the triangle values.
    /// Values that differ by no more than 4 ulps are one value (exactly equal values, such
    /// as the two triangles of a cocircular square, come out of the circumradius formula as
    /// neighbouring doubles).
    pub fn spectrum(&self, mode: crate::Mode) -> Vec<f64> {
        let mut squared: Vec<f64> = self
            .order()
            .iter()
            .filter(|(v, s)| {
                *v > 0.0 && (mode == crate::Mode::General || matches!(s, Simplex::Triangle(_)))
            })
            .map(|&(v, _)| v)
            .collect();
        squared.dedup_by(|b, a| *b <= *a * (1.0 + 4.0 * f64::EPSILON));
        let mut radii: Vec<f64> = squared
            .into_iter()
            .map(crate::alpha::covering_radius)
            .collect();
        radii.dedup();
        radii
    }

    /// True once the order was computed (or installed).
    pub fn is_sorted(&self) -> bool {
        self.order.get().is_some()
    }

    /// Installs an order computed elsewhere (the GPU radix sort), which must equal what
    /// [`Self::order`] would compute; ignored if the order is already known.
    pub fn install_order(&self, order: Vec<(f64, Simplex)>) {
        debug_assert!(order
            .windows(2)
            .all(|w| (w[0].0.to_bits(), w[0].1) <= (w[1].0.to_bits(), w[1].1)));
        let _ = self.order.set(order);
    }

    /// Heap memory held, in bytes (the order only once it was asked for).
    pub fn heap_bytes(&self) -> usize {
        (self.triangle_squared.capacity()
            + self.edge_squared.capacity()
            + self.vertex_first_triangle_squared.capacity()
            + self.vertex_last_triangle_squared.capacity())
            * 8
            + self.order.get().map_or(0, |o| o.capacity() * 16)
    }
}

/// The squared circumradius of triangle `tri`, and whether it needed the exact determinant.
#[inline]
pub fn triangle_value(t: &Triangulation, tri: u32) -> (f64, bool) {
    let [a, b, c] = t.triangle_points(tri);
    let (ux, uy) = (b[0] - a[0], b[1] - a[1]);
    let (vx, vy) = (c[0] - a[0], c[1] - a[1]);
    let (l, r) = (ux * vy, uy * vx);
    let det = l - r;
    let refine = is_ill_conditioned(det, l, r);
    let d = if refine {
        crate::geometry::exact_orientation(a, b, c)
    } else {
        det
    };
    (squared_circumradius_with(a, b, c, d), refine)
}

/// The squared circumradius of every triangle, and whether it needed the exact determinant.
/// This is the CPU mirror of the GPU `thresholds` kernel's triangle half.
pub fn triangle_values(t: &Triangulation) -> Vec<(f64, bool)> {
    let one = |tri: u32| triangle_value(t, tri);
    let n = t.triangles().len() as u32;
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        (0..n).into_par_iter().with_min_len(4096).map(one).collect()
    }
    #[cfg(not(feature = "parallel"))]
    (0..n).map(one).collect()
}

/// The value of edge `e`: `(|ab|/2)²` for a Gabriel edge, else the (smaller) value of the
/// attaching triangle.
#[inline]
pub fn edge_value(t: &Triangulation, triangle_squared: &[f64], e: usize) -> f64 {
    let ab = t.edges()[e];
    let (a, b) = (t.vertex(ab[0]), t.vertex(ab[1]));
    let mut attached = f64::INFINITY;
    for tri in t.edge_triangles()[e] {
        if tri == NONE {
            continue;
        }
        let [p, q, r] = t.triangles()[tri as usize];
        // The corner that is neither endpoint.
        let opposite = (p as u64 + q as u64 + r as u64 - ab[0] as u64 - ab[1] as u64) as u32;
        if in_diametral_circle(a, b, t.vertex(opposite)) {
            attached = attached.min(triangle_squared[tri as usize]);
        }
    }
    if attached.is_finite() {
        attached
    } else {
        squared_distance(a, b) / 4.0
    }
}

/// The value of every edge: `(|ab|/2)²` for a Gabriel edge, else the (smaller) value of the
/// attaching triangle. The CPU mirror of the GPU `thresholds` kernel's edge half.
pub fn edge_values(t: &Triangulation, triangle_squared: &[f64]) -> Vec<f64> {
    let one = |e: usize| edge_value(t, triangle_squared, e);
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        (0..t.edges().len())
            .into_par_iter()
            .with_min_len(4096)
            .map(one)
            .collect()
    }
    #[cfg(not(feature = "parallel"))]
    (0..t.edges().len()).map(one).collect()
}

/// Per vertex: the smallest and largest value of its triangles (∞ when it has none), the
/// largest made ∞ on the convex hull (the outer face never enters).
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
}
