//! Point queries against the shape at one α: is a point in it (and in which triangle and
//! region), and how far is it from the boundary — one at a time or in batches.
//!
//! Location walks the triangulation from a hint with exact orientation tests (a visibility
//! walk, which terminates on Delaunay triangulations); batches hand each point the previous
//! one's triangle, so nearby points cost a step or two. Distances use a uniform grid over
//! the regular edges.

use crate::alpha::Alpha;
use crate::alpha_shape::AlphaShape;
use crate::classification::{Class, Mode};
use crate::geometry::orientation;
use crate::polygons;
use crate::triangulation::{Triangulation, NONE};

/// Where a point falls.
///
/// ```
/// use alphashade_core::{Alpha, AlphaShape, Mode};
/// let points = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
/// let family = AlphaShape::new(&points).unwrap();
/// let q = family.query(Alpha::radius(1.0).unwrap(), Mode::Regularized);
/// let hit = q.contains([0.25, 0.25]).unwrap();
/// let mut corners = hit.triangle;
/// corners.sort();
/// assert_eq!((corners, hit.polygon), ([0, 1, 3], 0)); // below the diagonal from 1 to 3
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Hit {
    /// The interior triangle containing the point (input indices, counter-clockwise).
    pub triangle: [u32; 3],
    /// The index of its region's polygon in [`crate::Shape::polygons`].
    pub polygon: usize,
}

/// The shape at one α, prepared for point queries.
///
/// ```
/// use alphashade_core::{Alpha, AlphaShape, Mode};
/// let points = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
/// let family = AlphaShape::new(&points).unwrap();
/// let q = family.query(Alpha::radius(1.0).unwrap(), Mode::Regularized);
/// assert!(q.contains([0.5, 0.25]).is_some());
/// assert!(q.contains([2.0, 0.5]).is_none());
/// assert!((q.distance_to_boundary([0.5, 0.25]) - 0.25).abs() < 1e-15);
/// ```
#[derive(Debug)]
pub struct ShapeQuery<'a> {
    t: &'a Triangulation,
    polygon_of_triangle: Vec<u32>,
    grid: EdgeGrid,
}

impl AlphaShape {
    /// The shape at `alpha` prepared for point queries.
    ///
    /// ```
    /// use alphashade_core::{Alpha, AlphaShape, Mode};
    /// let points = alphashade_core::generate::annulus(2000, 0.5, 1.0, 1);
    /// let family = AlphaShape::new(&points).unwrap();
    /// let q = family.query(Alpha::radius(0.08).unwrap(), Mode::Regularized);
    /// assert!(q.contains([0.75, 0.0]).is_some()); // in the ring
    /// assert!(q.contains([0.0, 0.0]).is_none()); // in its hole
    /// ```
    pub fn query(&self, alpha: Alpha, mode: Mode) -> ShapeQuery<'_> {
        let t = self.triangulation();
        let c = self.classify(alpha, mode);
        let interior: Vec<bool> = c.triangles.iter().map(|&k| k == Class::Interior).collect();
        let (region, regions) = polygons::regions(t, &interior);
        let boundary: Vec<u32> = (0..c.edges.len())
            .filter(|&e| c.edges[e] == Class::Regular)
            .map(|e| {
                let [l, r] = t.edge_triangles()[e];
                let tri = if l != NONE && interior[l as usize] {
                    l
                } else {
                    r
                };
                polygons::half_edge_of(t, tri, e as u32)
            })
            .collect();
        let (_, polygon_of_region) = polygons::polygons_by_region(t, &region, regions, &boundary);
        let polygon_of_triangle = region
            .iter()
            .map(|&r| {
                if r == NONE {
                    NONE
                } else {
                    polygon_of_region[r as usize]
                }
            })
            .collect();
        let segments: Vec<[[f64; 2]; 2]> = (0..c.edges.len())
            .filter(|&e| c.edges[e] == Class::Regular)
            .map(|e| t.edges()[e].map(|v| t.vertex(v)))
            .collect();
        ShapeQuery {
            t,
            polygon_of_triangle,
            grid: EdgeGrid::new(segments),
        }
    }
}

impl ShapeQuery<'_> {
    /// The triangle of the whole triangulation that contains `p` (on its closure), walking
    /// from `hint`; `None` outside the convex hull.
    ///
    /// ```
    /// use alphashade_core::{internals::geometry::orientation, Alpha, AlphaShape, Mode};
    /// let points = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
    /// let family = AlphaShape::new(&points).unwrap();
    /// let q = family.query(Alpha::radius(0.1).unwrap(), Mode::Regularized); // an empty shape
    /// let tri = q.locate([0.25, 0.25], 0).unwrap(); // still in the triangulation
    /// let [a, b, c] = family.triangulation().triangle_points(tri);
    /// assert!([(a, b), (b, c), (c, a)].iter().all(|&(u, v)| orientation(u, v, [0.25, 0.25]) >= 0.0));
    /// assert_eq!(q.locate([2.0, 2.0], tri), None); // outside the convex hull
    /// ```
    pub fn locate(&self, p: [f64; 2], hint: u32) -> Option<u32> {
        let t = self.t;
        let n = t.triangles().len() as u32;
        if n == 0 || !p[0].is_finite() || !p[1].is_finite() {
            return None;
        }
        let mut tri = if hint < n { hint } else { 0 };
        // A Delaunay walk visits each triangle at most once; the bound only guards bugs.
        for _ in 0..=n {
            let corners = t.triangle_points(tri);
            let mut next = None;
            for k in 0..3 {
                if orientation(corners[k], corners[(k + 1) % 3], p) < 0.0 {
                    let e = t.triangle_edges()[tri as usize][k];
                    let [a, b] = t.edge_triangles()[e as usize];
                    let across = if a == tri { b } else { a };
                    if across == NONE {
                        return None; // beyond a hull edge
                    }
                    next = Some(across);
                    break;
                }
            }
            match next {
                Some(x) => tri = x,
                None => return Some(tri),
            }
        }
        None
    }

    /// The interior triangle and polygon containing `p`, if `p` is in the shape.
    ///
    /// ```
    /// # use alphashade_core::{Alpha, AlphaShape, Mode};
    /// # let points = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
    /// # let family = AlphaShape::new(&points).unwrap();
    /// # let q = family.query(Alpha::radius(1.0).unwrap(), Mode::Regularized);
    /// assert!(q.contains([0.5, 0.5]).is_some());
    /// assert!(q.contains([1.0, 0.5]).is_some()); // the boundary belongs to the shape
    /// assert!(q.contains([1.5, 0.5]).is_none());
    /// ```
    pub fn contains(&self, p: [f64; 2]) -> Option<Hit> {
        self.hit(p, 0).1
    }

    fn hit(&self, p: [f64; 2], hint: u32) -> (u32, Option<Hit>) {
        match self.locate(p, hint) {
            Some(tri) => {
                let hit = self.interior_at(tri, p).map(|inside| Hit {
                    triangle: self.t.triangles()[inside as usize]
                        .map(|v| self.t.vertex_input()[v as usize]),
                    polygon: self.polygon_of_triangle[inside as usize] as usize,
                });
                (tri, hit)
            }
            None => (hint, None),
        }
    }

    /// An interior triangle containing `p`, given a triangle `tri` that contains it: `tri`
    /// itself, or — when `p` lies on `tri`'s boundary — one around that edge or vertex (the
    /// shape is closed: its boundary belongs to it).
    fn interior_at(&self, tri: u32, p: [f64; 2]) -> Option<u32> {
        let t = self.t;
        let is_in = |x: u32| self.polygon_of_triangle[x as usize] != NONE;
        if is_in(tri) {
            return Some(tri);
        }
        // Triangles reachable across edges that p lies on (a vertex's whole fan, or the
        // two sides of an edge), each containing p.
        let mut stack = vec![tri];
        let mut seen = vec![tri];
        while let Some(x) = stack.pop() {
            if is_in(x) {
                return Some(x);
            }
            let corners = t.triangle_points(x);
            for k in 0..3 {
                if orientation(corners[k], corners[(k + 1) % 3], p) != 0.0 {
                    continue;
                }
                let e = t.triangle_edges()[x as usize][k];
                let [a, b] = t.edge_triangles()[e as usize];
                let across = if a == x { b } else { a };
                if across != NONE && !seen.contains(&across) && seen.len() < 64 {
                    seen.push(across);
                    stack.push(across);
                }
            }
        }
        None
    }

    /// [`Self::contains`] for many points (each walk starts where the previous ended).
    ///
    /// ```
    /// # use alphashade_core::{Alpha, AlphaShape, Mode};
    /// # let points = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
    /// # let family = AlphaShape::new(&points).unwrap();
    /// # let q = family.query(Alpha::radius(1.0).unwrap(), Mode::Regularized);
    /// let hits = q.contains_many(&[[0.25, 0.25], [2.0, 0.0], [0.75, 0.75]]);
    /// assert_eq!(hits.iter().map(Option::is_some).collect::<Vec<_>>(), [true, false, true]);
    /// assert_eq!(hits[0], q.contains([0.25, 0.25]));
    /// ```
    pub fn contains_many(&self, points: &[[f64; 2]]) -> Vec<Option<Hit>> {
        let mut hint = 0;
        points
            .iter()
            .map(|&p| {
                let (tri, hit) = self.hit(p, hint);
                hint = tri;
                hit
            })
            .collect()
    }

    /// The distance from `p` to the nearest boundary (regular) edge; +∞ when the shape has
    /// no boundary.
    ///
    /// ```
    /// # use alphashade_core::{Alpha, AlphaShape, Mode};
    /// # let points = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
    /// # let family = AlphaShape::new(&points).unwrap();
    /// # let q = family.query(Alpha::radius(1.0).unwrap(), Mode::Regularized);
    /// assert_eq!(q.distance_to_boundary([0.5, 0.5]), 0.5);
    /// assert_eq!(q.distance_to_boundary([2.0, 0.5]), 1.0); // outside too
    /// let empty = family.query(Alpha::radius(0.1).unwrap(), Mode::Regularized);
    /// assert_eq!(empty.distance_to_boundary([0.5, 0.5]), f64::INFINITY);
    /// ```
    pub fn distance_to_boundary(&self, p: [f64; 2]) -> f64 {
        self.grid.nearest(p)
    }

    /// [`Self::distance_to_boundary`] for many points.
    ///
    /// ```
    /// # use alphashade_core::{Alpha, AlphaShape, Mode};
    /// # let points = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
    /// # let family = AlphaShape::new(&points).unwrap();
    /// # let q = family.query(Alpha::radius(1.0).unwrap(), Mode::Regularized);
    /// let d = q.distances_to_boundary(&[[0.5, 0.5], [0.5, 0.1]]);
    /// assert_eq!(d[0], 0.5);
    /// assert!((d[1] - 0.1).abs() < 1e-15);
    /// ```
    pub fn distances_to_boundary(&self, points: &[[f64; 2]]) -> Vec<f64> {
        points.iter().map(|&p| self.grid.nearest(p)).collect()
    }
}

/// A uniform grid of segments: each segment listed in every cell its bounding box meets.
#[derive(Debug)]
struct EdgeGrid {
    segments: Vec<[[f64; 2]; 2]>,
    origin: [f64; 2],
    cell: f64,
    size: usize,
    cells: Vec<Vec<u32>>,
}

impl EdgeGrid {
    fn new(segments: Vec<[[f64; 2]; 2]>) -> Self {
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for s in &segments {
            for p in s {
                for k in 0..2 {
                    lo[k] = lo[k].min(p[k]);
                    hi[k] = hi[k].max(p[k]);
                }
            }
        }
        let size = ((segments.len() as f64).sqrt().ceil() as usize).clamp(1, 2048);
        let span = (hi[0] - lo[0]).max(hi[1] - lo[1]);
        let cell = if span > 0.0 { span / size as f64 } else { 1.0 };
        let mut grid = EdgeGrid {
            origin: lo,
            cell,
            size,
            cells: vec![Vec::new(); size * size],
            segments: Vec::new(),
        };
        for (i, s) in segments.iter().enumerate() {
            let (a, b) = (grid.cell_of(s[0]), grid.cell_of(s[1]));
            for y in a.1.min(b.1)..=a.1.max(b.1) {
                for x in a.0.min(b.0)..=a.0.max(b.0) {
                    grid.cells[y * size + x].push(i as u32);
                }
            }
        }
        grid.segments = segments;
        grid
    }

    fn cell_of(&self, p: [f64; 2]) -> (usize, usize) {
        let c = |k: usize| {
            (((p[k] - self.origin[k]) / self.cell).floor().max(0.0) as usize).min(self.size - 1)
        };
        (c(0), c(1))
    }

    fn nearest(&self, p: [f64; 2]) -> f64 {
        if self.segments.is_empty() {
            return f64::INFINITY;
        }
        let (cx, cy) = self.cell_of(p);
        let mut best = f64::INFINITY;
        for r in 0..=self.size {
            // Cells at Chebyshev distance r from (cx, cy): every cell beyond lies at least
            // (r − 1) · cell away (a point off the grid is only farther).
            if best <= (r as f64 - 1.0) * self.cell {
                break;
            }
            let (x0, x1) = (cx.saturating_sub(r), (cx + r).min(self.size - 1));
            let (y0, y1) = (cy.saturating_sub(r), (cy + r).min(self.size - 1));
            for y in y0..=y1 {
                for x in x0..=x1 {
                    if x.abs_diff(cx) != r && y.abs_diff(cy) != r {
                        continue; // inner cells were searched already
                    }
                    for &i in &self.cells[y * self.size + x] {
                        best = best.min(segment_distance(p, self.segments[i as usize]));
                    }
                }
            }
        }
        best
    }
}

fn segment_distance(p: [f64; 2], [a, b]: [[f64; 2]; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let len2 = dx * dx + dy * dy;
    let s = if len2 > 0.0 {
        (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let (qx, qy) = (a[0] + s * dx - p[0], a[1] + s * dy - p[1]);
    (qx * qx + qy * qy).sqrt()
}
