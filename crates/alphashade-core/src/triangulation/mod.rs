//! The Delaunay triangulation, built once with spade's exact predicates and flattened into
//! index arrays (the exchange format of every later stage, CPU and GPU alike).
//!
//! Duplicate coordinates are merged: a group's *representative* is its smallest input
//! index, and every simplex is reported with representatives.

use crate::error::Result;

mod build;
mod flips;
mod input;
mod regular;
mod spatial_order;
mod strips;

use build::InputVertex;
pub use input::{check_coordinate, CoordinateError};

/// "No such element": a hull edge's missing triangle.
///
/// ```
/// use alphashade_core::{internals::triangulation::NONE, Triangulation};
/// let t = Triangulation::new(&[[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]).unwrap();
/// // One triangle: every edge is on the hull, with the outer face on one side.
/// assert!(t.edge_triangles().iter().all(|&[a, b]| (a == NONE) != (b == NONE)));
/// assert_eq!(NONE, u32::MAX);
/// ```
pub const NONE: u32 = u32::MAX;

/// The flattened Delaunay triangulation of the unique input points.
///
/// Vertex, edge and triangle ids are dense `u32`s (`0..len`). Triangles are counter-clockwise;
/// `triangle_edges[t][k]` is the edge from corner `k` to corner `k + 1`;
/// `edge_triangles[e]` holds the (up to two) triangles beside edge `e`, [`NONE`] for the
/// outer face of a hull edge.
///
/// ```
/// use alphashade_core::Triangulation;
/// let t = Triangulation::new(&[[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 0.0]]).unwrap();
/// assert_eq!(t.triangles().len(), 1);
/// assert_eq!(t.edges().len(), 3);
/// assert_eq!(t.duplicate_groups(), &[vec![1, 3]]); // point 3 repeats point 1
/// ```
#[derive(Debug, Clone)]
pub struct Triangulation {
    vertices: Vec<[f64; 2]>,
    vertex_input: Vec<u32>,
    triangles: Vec<[u32; 3]>,
    triangle_edges: Vec<[u32; 3]>,
    edges: Vec<[u32; 2]>,
    edge_triangles: Vec<[u32; 2]>,
    input_points: usize,
    duplicate_groups: Vec<Vec<u32>>,
    /// See [`Triangulation::half_edge_twins`].
    twins: Vec<u32>,
    /// See [`Triangulation::input_triangles`].
    input_triangles: Vec<[u32; 3]>,
    /// See [`Triangulation::triangle_areas`].
    triangle_areas: Vec<f64>,
    /// See [`Triangulation::weights`] (empty: unweighted).
    weights: Vec<f64>,
    /// See [`Triangulation::hidden_vertices`].
    hidden: Vec<u32>,
}

impl Triangulation {
    /// Triangulates `points` (input order). Errors on an empty set, a non-finite coordinate
    /// or a coordinate outside the range exact predicates support (see [`check_coordinate`]).
    ///
    /// ```
    /// use alphashade_core::{Error, Triangulation};
    /// let t = Triangulation::new(&[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]).unwrap();
    /// assert_eq!((t.triangles().len(), t.edges().len()), (2, 5));
    /// assert!(matches!(Triangulation::new(&[]), Err(Error::NoPoints { .. })));
    /// assert!(matches!(Triangulation::new(&[[0.0, f64::NAN]]), Err(Error::NonFinite { line: 1, .. })));
    /// ```
    pub fn new(points: &[[f64; 2]]) -> Result<Self> {
        Self::build(points, None)
    }

    /// [`Triangulation::new`] built in `strips` vertical strips, triangulated side by side
    /// and stitched along the seams (see the `strips` module); `1` is one bulk load of
    /// everything. The result is the same for every strip count — `new` picks one from the
    /// number of points and threads — so this is for measuring and testing that.
    ///
    /// ```
    /// use alphashade_core::{generate, Triangulation};
    /// let points = generate::uniform(3000, 7);
    /// let one = Triangulation::with_strips(&points, 1).unwrap();
    /// let five = Triangulation::with_strips(&points, 5).unwrap();
    /// assert_eq!(one.triangles(), five.triangles());
    /// assert_eq!(one.edges(), five.edges());
    /// ```
    pub fn with_strips(points: &[[f64; 2]], strips: usize) -> Result<Self> {
        Self::build(points, Some(strips.max(1)))
    }

    /// Unique point coordinates by vertex id.
    ///
    /// ```
    /// # use alphashade_core::Triangulation;
    /// # let points = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 0.0]]; // point 3 repeats point 1
    /// # let t = Triangulation::new(&points).unwrap();
    /// assert_eq!(t.vertices().len(), 3); // duplicates merged
    /// assert!(t.vertices().contains(&[1.0, 0.0]));
    /// ```
    pub fn vertices(&self) -> &[[f64; 2]] {
        &self.vertices
    }

    /// The representative input index of each vertex.
    ///
    /// ```
    /// # use alphashade_core::Triangulation;
    /// # let points = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 0.0]]; // point 3 repeats point 1
    /// # let t = Triangulation::new(&points).unwrap();
    /// let mut reps = t.vertex_input().to_vec();
    /// reps.sort();
    /// assert_eq!(reps, vec![0, 1, 2]); // point 3 is represented by point 1
    /// ```
    pub fn vertex_input(&self) -> &[u32] {
        &self.vertex_input
    }

    /// Counter-clockwise vertex ids of each triangle.
    ///
    /// ```
    /// use alphashade_core::{internals::geometry::orientation, Triangulation};
    /// let t = Triangulation::new(&alphashade_core::generate::uniform(100, 1)).unwrap();
    /// assert!(t.triangles().iter().all(|tri| {
    ///     let [a, b, c] = tri.map(|v| t.vertex(v));
    ///     orientation(a, b, c) > 0.0 // counter-clockwise
    /// }));
    /// ```
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }

    /// Edge ids of each triangle: `[k]` runs from corner `k` to corner `k + 1`.
    ///
    /// ```
    /// use alphashade_core::Triangulation;
    /// let t = Triangulation::new(&alphashade_core::generate::uniform(50, 2)).unwrap();
    /// for (corners, edges) in t.triangles().iter().zip(t.triangle_edges()) {
    ///     let [a, b] = t.edges()[edges[0] as usize]; // from corner 0 to corner 1
    ///     assert!([a, b] == [corners[0], corners[1]] || [b, a] == [corners[0], corners[1]]);
    /// }
    /// ```
    pub fn triangle_edges(&self) -> &[[u32; 3]] {
        &self.triangle_edges
    }

    /// Endpoint vertex ids of each edge.
    ///
    /// ```
    /// # use alphashade_core::Triangulation;
    /// # let t = Triangulation::new(&[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]).unwrap();
    /// assert_eq!(t.edges().len(), 5); // four sides and one diagonal
    /// assert!(t.edges().iter().all(|&[a, b]| a != b));
    /// ```
    pub fn edges(&self) -> &[[u32; 2]] {
        &self.edges
    }

    /// The triangles beside each edge ([`NONE`] for the outer face).
    ///
    /// ```
    /// use alphashade_core::{internals::triangulation::NONE, Triangulation};
    /// let t = Triangulation::new(&[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]).unwrap();
    /// let inner = t.edge_triangles().iter().filter(|s| !s.contains(&NONE)).count();
    /// assert_eq!(inner, 1); // the diagonal, between both triangles
    /// ```
    pub fn edge_triangles(&self) -> &[[u32; 2]] {
        &self.edge_triangles
    }

    /// The corner of triangle `tri` (one beside edge `e`) that is not an endpoint of `e`.
    ///
    /// ```
    /// use alphashade_core::Triangulation;
    /// let t = Triangulation::new(&[[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]).unwrap();
    /// for e in 0..3 {
    ///     let c = t.opposite_corner(e, 0);
    ///     assert!(t.triangles()[0].contains(&c) && !t.edges()[e].contains(&c));
    /// }
    /// ```
    pub fn opposite_corner(&self, e: usize, tri: u32) -> u32 {
        let [a, b] = self.edges[e];
        let [p, q, r] = self.triangles[tri as usize];
        (p as u64 + q as u64 + r as u64 - a as u64 - b as u64) as u32
    }

    /// Number of input points, duplicates included.
    ///
    /// ```
    /// # use alphashade_core::Triangulation;
    /// # let points = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 0.0]]; // point 3 repeats point 1
    /// # let t = Triangulation::new(&points).unwrap();
    /// assert_eq!(t.input_points(), 4);
    /// ```
    pub fn input_points(&self) -> usize {
        self.input_points
    }

    /// Number of unique points (vertices).
    ///
    /// ```
    /// # use alphashade_core::Triangulation;
    /// # let points = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 0.0]]; // point 3 repeats point 1
    /// # let t = Triangulation::new(&points).unwrap();
    /// assert_eq!(t.unique_points(), 3);
    /// ```
    pub fn unique_points(&self) -> usize {
        self.vertices.len()
    }

    /// Groups of input indices with identical coordinates, each ascending (its first element
    /// is the representative), groups ordered by representative.
    ///
    /// ```
    /// # use alphashade_core::Triangulation;
    /// # let points = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 0.0]]; // point 3 repeats point 1
    /// # let t = Triangulation::new(&points).unwrap();
    /// assert_eq!(t.duplicate_groups(), &[vec![1, 3]]);
    /// ```
    pub fn duplicate_groups(&self) -> &[Vec<u32>] {
        &self.duplicate_groups
    }

    /// Each vertex's weight for a [weighted](Triangulation::weighted) triangulation, else
    /// `None`.
    ///
    /// ```
    /// use alphashade_core::Triangulation;
    /// let points = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]];
    /// assert!(Triangulation::new(&points).unwrap().weights().is_none());
    /// let t = Triangulation::weighted(&points, &[0.5, 0.5, 0.5]).unwrap();
    /// assert_eq!(t.weights(), Some(&[0.5, 0.5, 0.5][..]));
    /// ```
    pub fn weights(&self) -> Option<&[f64]> {
        (!self.weights.is_empty()).then_some(&self.weights[..])
    }

    /// The input indices (representatives, ascending) of the points that are not vertices:
    /// in a weighted triangulation, those whose power cell is empty. Empty when unweighted.
    pub fn hidden_vertices(&self) -> &[u32] {
        &self.hidden
    }

    /// The Delaunay dimension: 0 (one point), 1 (all points collinear) or 2.
    ///
    /// ```
    /// use alphashade_core::Triangulation;
    /// assert_eq!(Triangulation::new(&[[1.0, 2.0]; 3]).unwrap().dimension(), 0);
    /// assert_eq!(Triangulation::new(&[[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]]).unwrap().dimension(), 1);
    /// assert_eq!(Triangulation::new(&[[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]).unwrap().dimension(), 2);
    /// ```
    pub fn dimension(&self) -> usize {
        if !self.triangles.is_empty() {
            2
        } else if !self.edges.is_empty() {
            1
        } else {
            0
        }
    }

    /// Coordinates of a vertex.
    ///
    /// ```
    /// # use alphashade_core::Triangulation;
    /// # let points = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 0.0]]; // point 3 repeats point 1
    /// # let t = Triangulation::new(&points).unwrap();
    /// for v in 0..t.unique_points() as u32 {
    ///     assert_eq!(t.vertex(v), points[t.vertex_input()[v as usize] as usize]);
    /// }
    /// ```
    #[inline]
    pub fn vertex(&self, v: u32) -> [f64; 2] {
        self.vertices[v as usize]
    }

    /// Coordinates of a triangle's corners.
    ///
    /// ```
    /// # use alphashade_core::Triangulation;
    /// # let t = Triangulation::new(&[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]).unwrap();
    /// assert_eq!(t.triangle_points(1), t.triangles()[1].map(|v| t.vertex(v)));
    /// ```
    #[inline]
    pub fn triangle_points(&self, t: u32) -> [[f64; 2]; 3] {
        self.triangles[t as usize].map(|v| self.vertices[v as usize])
    }

    /// The opposite of every half-edge: half-edge `3·t + k` runs from corner `k` of triangle
    /// `t` to corner `k + 1`, and its twin is the same edge in the neighbouring triangle
    /// ([`NONE`] on the hull). Found with the edges (region flood fills and ring walks
    /// step across edges with it in one load).
    ///
    /// ```
    /// use alphashade_core::{internals::triangulation::NONE, Triangulation};
    /// let t = Triangulation::new(&[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]).unwrap();
    /// let twins = t.half_edge_twins();
    /// assert_eq!(twins.len(), 6);
    /// assert_eq!(twins.iter().filter(|&&h| h != NONE).count(), 2); // the diagonal, both ways
    /// for (h, &o) in twins.iter().enumerate() {
    ///     if o != NONE {
    ///         assert_eq!(twins[o as usize], h as u32);
    ///     }
    /// }
    /// ```
    pub fn half_edge_twins(&self) -> &[u32] {
        &self.twins
    }

    /// Each triangle's corners as representative input indices, counter-clockwise,
    /// starting at the smallest: the form shapes report (made with the edges, so a shape
    /// copies it instead of looking up three vertices per triangle).
    ///
    /// ```
    /// use alphashade_core::Triangulation;
    /// let t = Triangulation::new(&[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]).unwrap();
    /// for (corners, inputs) in t.triangles().iter().zip(t.input_triangles()) {
    ///     let mut a = corners.map(|v| t.vertex_input()[v as usize]);
    ///     let k = (0..3).min_by_key(|&k| a[k]).unwrap();
    ///     a.rotate_left(k);
    ///     assert_eq!(&a, inputs);
    /// }
    /// ```
    pub fn input_triangles(&self) -> &[[u32; 3]] {
        &self.input_triangles
    }

    /// Each triangle's area (positive: triangles are counter-clockwise), as
    /// [`crate::geometry::orientation`] gives it. Made with the edges.
    ///
    /// ```
    /// use alphashade_core::Triangulation;
    /// let t = Triangulation::new(&[[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [0.0, 1.0]]).unwrap();
    /// assert_eq!(t.triangle_areas(), &[1.0, 1.0]);
    /// ```
    pub fn triangle_areas(&self) -> &[f64] {
        &self.triangle_areas
    }

    /// Heap memory held, in bytes.
    ///
    /// ```
    /// use alphashade_core::Triangulation;
    /// let t = Triangulation::new(&alphashade_core::generate::uniform(1000, 1)).unwrap();
    /// assert!(t.heap_bytes() >= 16 * t.vertices().len() + 24 * t.triangles().len() + 16 * t.edges().len());
    /// ```
    pub fn heap_bytes(&self) -> usize {
        self.vertices.capacity() * 16
            + self.vertex_input.capacity() * 4
            + self.triangles.capacity() * 12
            + self.triangle_edges.capacity() * 12
            + self.edges.capacity() * 8
            + self.edge_triangles.capacity() * 8
            + self.twins.capacity() * 4
            + self.input_triangles.capacity() * 12
            + self.triangle_areas.capacity() * 8
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A stitch that came out wrong (one triangle clockwise, so two half-edges run the same
    /// way along one edge) is not taken for a triangulation: `build` then falls back to one
    /// bulk load.
    #[test]
    fn a_wrong_stitch_is_not_whole() {
        let points = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        let raw = |second: [u32; 3]| strips::Raw {
            vertices: points.to_vec(),
            vertex_input: vec![0, 1, 2, 3],
            triangles: vec![[0, 1, 2], second],
        };
        let good = Triangulation::from_raw(raw([0, 2, 3]), &points);
        assert!(Triangulation::is_whole(&good));
        assert_eq!(good.edges().len(), 5);
        let flipped = Triangulation::from_raw(raw([0, 3, 2]), &points);
        assert!(!Triangulation::is_whole(&flipped));
    }

    /// The triangles' input form and areas are those of the final triangles — also where
    /// flips changed them (a grid, every square cocircular, in one bulk load and in strips).
    #[test]
    fn input_form_and_areas_are_the_final_triangles() {
        let grid: Vec<[f64; 2]> = (0..60_000)
            .map(|i| [(i % 250) as f64, (i / 250) as f64])
            .collect();
        let uniform = crate::generate::uniform(60_000, 9);
        for points in [&grid, &uniform] {
            for t in [
                Triangulation::new(points).unwrap(),
                Triangulation::with_strips(points, 1).unwrap(),
            ] {
                let inputs = build::input_triangles_of(&t.triangles, &t.vertex_input);
                assert_eq!(t.input_triangles(), &inputs[..]);
                assert_eq!(
                    t.triangle_areas(),
                    &build::areas_of(&t.triangles, &t.vertices)[..]
                );
                assert!(t.triangle_areas().iter().all(|&a| a > 0.0));
            }
        }
    }

    #[test]
    fn square_has_two_triangles_five_edges() {
        let t = Triangulation::new(&[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]).unwrap();
        assert_eq!(t.triangles().len(), 2);
        assert_eq!(t.edges().len(), 5);
        for tri in 0..2u32 {
            let [a, b, c] = t.triangle_points(tri);
            assert!(
                crate::geometry::orientation(a, b, c) > 0.0,
                "counter-clockwise"
            );
        }
        // Every triangle edge knows the triangle.
        for (ti, es) in t.triangle_edges().iter().enumerate() {
            for (k, &e) in es.iter().enumerate() {
                let [a, b] = t.edges()[e as usize];
                let tv = t.triangles()[ti];
                let (p, q) = (tv[k], tv[(k + 1) % 3]);
                assert!((a, b) == (p, q) || (a, b) == (q, p));
                assert!(t.edge_triangles()[e as usize].contains(&(ti as u32)));
            }
        }
    }

    #[test]
    fn duplicates_merge_to_smallest_index() {
        let pts = [
            [1.0, 1.0],
            [0.0, 0.0],
            [1.0, 1.0],
            [2.0, 0.0],
            [0.0, 0.0],
            [-0.0, 0.0],
        ];
        let t = Triangulation::new(&pts).unwrap();
        assert_eq!(t.unique_points(), 3);
        assert_eq!(t.duplicate_groups(), &[vec![0, 2], vec![1, 4, 5]]);
        let mut reps = t.vertex_input().to_vec();
        reps.sort();
        assert_eq!(reps, vec![0, 1, 3]);
    }

    #[test]
    fn cocircular_squares_take_cgal_diagonals() {
        // A 3×3 grid (row-major): CGAL's perturbation picks, in every unit square, the
        // diagonal from (x+1, y) to (x, y+1) — whatever order the points arrive in.
        let grid: Vec<[f64; 2]> = (0..3)
            .flat_map(|y| (0..3).map(move |x| [x as f64, y as f64]))
            .collect();
        for order in [grid.clone(), grid.iter().rev().copied().collect()] {
            let t = Triangulation::new(&order).unwrap();
            assert_eq!(t.triangles().len(), 8);
            for &[a, b] in t.edges() {
                let (p, q) = (t.vertex(a), t.vertex(b));
                if p[0] != q[0] && p[1] != q[1] {
                    // A diagonal: x and y move in opposite directions.
                    assert!((q[0] - p[0]) * (q[1] - p[1]) < 0.0, "diagonal {p:?}–{q:?}");
                }
            }
        }
    }

    #[test]
    fn collinear_input_is_a_path_along_the_line() {
        // Shuffled, with a duplicate, on a line that is neither horizontal nor vertical.
        let ks = [5.0, 1.0, 4.0, 0.0, 3.0, 2.0, 4.0];
        let pts: Vec<[f64; 2]> = ks.iter().map(|&k| [k, -2.0 * k + 1.0]).collect();
        let t = Triangulation::new(&pts).unwrap();
        assert_eq!(t.dimension(), 1);
        assert_eq!(t.unique_points(), 6);
        assert_eq!(t.duplicate_groups(), &[vec![2, 6]]);
        // Consecutive along the line: every edge spans one unit step of k.
        for &[a, b] in t.edges() {
            assert_eq!((t.vertex(a)[0] - t.vertex(b)[0]).abs(), 1.0);
        }
        // Vertical line too, and all points identical.
        let v = Triangulation::new(&[[1.0, 3.0], [1.0, -1.0], [1.0, 0.0]]).unwrap();
        assert_eq!(v.edges().len(), 2);
        assert_eq!(Triangulation::new(&[[2.0, 2.0]; 4]).unwrap().dimension(), 0);
        // 200 000 collinear points: linear time, not spade's quadratic degenerate case.
        let many: Vec<[f64; 2]> = (0..200_000)
            .map(|k| [((k * 7919) % 200_000) as f64, 0.5])
            .collect();
        assert_eq!(Triangulation::new(&many).unwrap().edges().len(), 199_999);
    }

    #[test]
    fn degenerate_dimensions() {
        assert_eq!(Triangulation::new(&[[1.0, 2.0]]).unwrap().dimension(), 0);
        let line = Triangulation::new(&[[0.0, 0.0], [2.0, 2.0], [1.0, 1.0]]).unwrap();
        assert_eq!(line.dimension(), 1);
        assert_eq!(line.edges().len(), 2);
        assert!(Triangulation::new(&[]).is_err());
        assert!(Triangulation::new(&[[f64::NAN, 0.0]]).is_err());
        assert!(Triangulation::new(&[[1e300, 0.0], [0.0, 1.0], [1.0, 0.0]]).is_err());
    }
}
