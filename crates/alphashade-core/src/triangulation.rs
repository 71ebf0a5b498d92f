//! The Delaunay triangulation, built once with spade's exact predicates and flattened into
//! index arrays (the exchange format of every later stage, CPU and GPU alike).
//!
//! Duplicate coordinates are merged: a group's *representative* is its smallest input
//! index, and every simplex is reported with representatives.

use spade::{HasPosition, Point2};

use crate::error::{Error, Result};
use crate::parallel;

mod strips;

/// "No such element": a hull edge's missing triangle.
///
/// ```
/// use alphashade_core::{triangulation::NONE, Triangulation};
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
    /// Found with the edges (else on first use): see [`Triangulation::half_edge_twins`].
    twins: std::sync::OnceLock<Vec<u32>>,
    /// Made beside the edges by [`Triangulation::new_beside`], else on first use: see
    /// [`Triangulation::input_triangles`].
    input_triangles: std::sync::OnceLock<Vec<[u32; 3]>>,
    /// Made like `input_triangles`: see [`Triangulation::triangle_areas`].
    triangle_areas: std::sync::OnceLock<Vec<f64>>,
}

/// What runs beside the edges' pass (see [`Triangulation::new_beside`]), if anything.
type Beside<'a, R> = Option<&'a (dyn Fn(&[[u32; 3]]) -> R + Sync)>;

/// Nothing beside the edges: the triangles' input form and areas wait for first use.
const NOTHING_BESIDE: Beside<'static, ()> = None;

#[derive(Clone, Copy)]
struct InputVertex {
    position: Point2<f64>,
    input: u32,
}

impl HasPosition for InputVertex {
    type Scalar = f64;
    fn position(&self) -> Point2<f64> {
        self.position
    }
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
        Ok(Self::build(points, None, NOTHING_BESIDE)?.0)
    }

    /// [`Triangulation::new`], running `beside` on the final triangles — as
    /// [`Triangulation::input_triangles`] lists them — while their edges are found (one
    /// pass on one core: the others are free then). For work that needs the triangles
    /// alone, such as formatting them for several outputs. The triangles' input form and
    /// areas, which every shape needs, are made there too (`new` leaves them to first use:
    /// 20 bytes a triangle that a spectrum never reads). `beside` may run more than once —
    /// again where flips change the triangles, as on a grid — and the result on the final
    /// triangles is returned.
    ///
    /// ```
    /// use alphashade_core::{generate, Triangulation};
    /// let points = generate::uniform(5000, 2);
    /// let (t, count) = Triangulation::new_beside(&points, |triangles| triangles.len()).unwrap();
    /// assert_eq!(count, t.triangles().len());
    /// let grid: Vec<[f64; 2]> = (0..100).map(|i| [(i % 10) as f64, (i / 10) as f64]).collect();
    /// let (t, first) = Triangulation::new_beside(&grid, |triangles| triangles[0]).unwrap();
    /// assert_eq!(first, t.input_triangles()[0]);
    /// ```
    pub fn new_beside<R: Send>(
        points: &[[f64; 2]],
        beside: impl Fn(&[[u32; 3]]) -> R + Sync,
    ) -> Result<(Self, R)> {
        let (t, done) = Self::build(points, None, Some(&beside))?;
        // (Always made when asked for; made here otherwise, all the same.)
        let done = done.unwrap_or_else(|| beside(t.input_triangles()));
        Ok((t, done))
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
        Ok(Self::build(points, Some(strips.max(1)), NOTHING_BESIDE)?.0)
    }

    /// The strip count `new` uses: one bulk load for small sets, else at least two strips
    /// per thread and at most ~1.25M points a strip (where spade is still fast per point).
    /// Strips pay from about 10 000 points on two cores (1e5: 4 strips ≈ 20 % faster than
    /// one bulk load); below 50 000 the saving is a few milliseconds at most.
    fn default_strips(points: usize) -> usize {
        if points < 50_000 {
            return 1;
        }
        (2 * parallel::threads())
            .max(points.div_ceil(1_250_000))
            .clamp(4, 64)
    }

    fn build<R: Send>(
        points: &[[f64; 2]],
        strips: Option<usize>,
        beside: Beside<'_, R>,
    ) -> Result<(Self, Option<R>)> {
        if points.is_empty() {
            return Err(Error::NoPoints {
                source_name: "<points>".into(),
            });
        }
        if points.len() >= NONE as usize {
            return Err(Error::Usage(format!(
                "{} points: at most {} are supported",
                points.len(),
                NONE - 1
            )));
        }
        for (i, p) in points.iter().enumerate() {
            for &c in p {
                check_coordinate(c).map_err(|e| e.at("<points>", i + 1))?;
            }
        }
        if let Some(line) = Self::collinear(points) {
            return Ok((line, beside.map(|beside| beside(&[]))));
        }
        // The fast bulk load (not bulk_load_stable, 60 % slower): the vertex carries its
        // input index, so the order it picks costs nothing.
        let input = || {
            points
                .iter()
                .enumerate()
                .map(|(i, p)| InputVertex {
                    // +0.0 turns -0.0 into 0.0: one position for the triangulation and us.
                    position: Point2::new(p[0] + 0.0, p[1] + 0.0),
                    input: i as u32,
                })
                .collect::<Vec<_>>()
        };
        let single = || -> Result<(Self, Option<R>)> {
            let raw = strips::single(input()).map_err(Error::Triangulation)?;
            Ok(Self::from_raw(raw, points, beside))
        };
        let strips_asked = strips;
        let strips = strips.unwrap_or_else(|| Self::default_strips(points.len()));
        let (mut t, mut beside_done) = if strips > 1 {
            let stitched = strips::in_strips(input(), strips)
                .map(|raw| Self::from_raw(raw, points, beside))
                .and_then(|t| {
                    Self::is_whole(&t.0).then_some(t).ok_or_else(|| {
                        strips::StitchFailure("the triangles do not tile the hull once".into())
                    })
                });
            match (stitched, strips_asked) {
                (Ok(t), _) => t,
                // Asked for by the caller: say so rather than hide it.
                (Err(failure), Some(_)) => {
                    return Err(Error::Triangulation(format!("strips: {}", failure.0)))
                }
                // Never expected; one bulk load is always right.
                (Err(_), None) => single()?,
            }
        } else {
            single()?
        };
        if t.resolve_cocircular() {
            beside_done = t.canonical_order(beside);
        }
        Ok((t, beside_done))
    }

    /// Whether the triangles tile the convex hull once, with every vertex used: every edge
    /// appears once (the edges strictly in the canonical order) with its sides running
    /// opposite ways, and Euler's formula for a triangulated disk, `T = 2V − 2 − H` (`H`
    /// hull edges), holds.
    fn is_whole(t: &Self) -> bool {
        let hull = t.edge_triangles.iter().filter(|s| s[1] == NONE).count();
        let key = |[a, b]: [u32; 2]| (a.min(b), a.max(b));
        t.triangles.len() + 2 + hull == 2 * t.vertices.len()
            && t.edges.len() == t.triangles.len() + t.vertices.len() - 1
            && t.edges.windows(2).all(|w| key(w[0]) < key(w[1]))
    }

    /// The 1-D (or 0-D) triangulation of points that all lie on one line (exactly), or
    /// `None`. Built directly by sorting along the line: spade's bulk load is quadratic on
    /// such input (100 000 collinear points took minutes).
    fn collinear(points: &[[f64; 2]]) -> Option<Self> {
        let p0 = points[0];
        let same = |p: &[f64; 2], q: &[f64; 2]| p[0] == q[0] && p[1] == q[1];
        let p1 = points.iter().find(|p| !same(p, &p0)).copied();
        if let Some(p1) = p1 {
            let on_line = |p: &[f64; 2]| robust::orient2d(coord(p0), coord(p1), coord(*p)) == 0.0;
            if !points.iter().all(on_line) {
                return None;
            }
        }
        // Along a line, the lexicographic order (x, then y) is the order along it.
        let mut order: Vec<u32> = (0..points.len() as u32).collect();
        order.sort_unstable_by(|&i, &j| {
            let (p, q) = (points[i as usize], points[j as usize]);
            // +0.0: -0.0 and 0.0 are one position.
            (p[0] + 0.0)
                .total_cmp(&(q[0] + 0.0))
                .then((p[1] + 0.0).total_cmp(&(q[1] + 0.0)))
                .then(i.cmp(&j))
        });
        let mut vertices = Vec::new();
        let mut vertex_input = Vec::new();
        let mut duplicate_groups = Vec::new();
        let mut start = 0;
        while start < order.len() {
            let first = points[order[start] as usize];
            let mut end = start + 1;
            while end < order.len() && same(&points[order[end] as usize], &first) {
                end += 1;
            }
            vertices.push([first[0] + 0.0, first[1] + 0.0]);
            vertex_input.push(order[start]); // ascending index within equal points
            if end - start > 1 {
                duplicate_groups.push(order[start..end].to_vec());
            }
            start = end;
        }
        duplicate_groups.sort_unstable_by_key(|g: &Vec<u32>| g[0]);
        let n = vertices.len() as u32;
        let edges: Vec<[u32; 2]> = (1..n).map(|v| [v - 1, v]).collect();
        Some(Triangulation {
            edge_triangles: vec![[NONE, NONE]; edges.len()],
            edges,
            vertices,
            vertex_input,
            triangles: Vec::new(),
            triangle_edges: Vec::new(),
            input_points: points.len(),
            duplicate_groups,
            twins: Default::default(),
            input_triangles: Default::default(),
            triangle_areas: Default::default(),
        })
    }

    /// The flattened triangulation in its canonical order (see [`Self::canonical_order`]),
    /// edges and adjacency from the triangles alone (each edge found under its smaller end,
    /// see below).
    ///
    /// Vertices are renumbered first, along a Hilbert curve, and the triangles sorted, so
    /// that every pass from here on — this one, the filtration, classification, regions,
    /// rings, Betti numbers, the GPU kernels — walks memory mostly in order instead of
    /// missing the cache on each neighbour (at 10M points that was most of the time).
    fn from_raw<R: Send>(
        raw: strips::Raw,
        points: &[[f64; 2]],
        beside: Beside<'_, R>,
    ) -> (Self, Option<R>) {
        let strips::Raw {
            vertices,
            vertex_input,
            triangles,
        } = raw;
        let (vertices, mut vertex_input, triangles) =
            spatial_order(vertices, &vertex_input, triangles);
        let duplicate_groups = if vertices.len() < points.len() {
            merge_duplicates(points, &mut vertex_input)
        } else {
            Vec::new()
        };
        let mut t = Triangulation {
            vertices,
            vertex_input,
            triangles,
            triangle_edges: Vec::new(),
            edges: Vec::new(),
            edge_triangles: Vec::new(),
            input_points: points.len(),
            duplicate_groups,
            twins: Default::default(),
            input_triangles: Default::default(),
            triangle_areas: Default::default(),
        };
        let beside_done = t.find_edges(beside);
        (t, beside_done)
    }

    /// Makes the edges and adjacency from the triangles (see [`edges_of`]), and with
    /// `beside` — beside that serial pass — the triangles' input form and areas, and
    /// `beside` on the former (without it, those wait for first use). The twins found with
    /// the edges hold as long as no flip renumbers the triangles.
    fn find_edges<R: Send>(&mut self, beside: Beside<'_, R>) -> Option<R> {
        let this = &*self;
        let (edges, made) = parallel::join(
            || edges_of(this.vertices.len(), &this.triangles),
            || {
                beside.map(|beside| {
                    parallel::join(
                        || {
                            let inputs = input_triangles_of(&this.triangles, &this.vertex_input);
                            let done = beside(&inputs);
                            (inputs, done)
                        },
                        || areas_of(&this.triangles, &this.vertices),
                    )
                })
            },
        );
        let (triangle_edges, edges, edge_triangles, twins) = edges;
        self.triangle_edges = triangle_edges;
        self.edges = edges;
        self.edge_triangles = edge_triangles;
        self.twins = twins.into();
        let (made, areas) = made.unzip();
        let (inputs, done) = made.unzip();
        self.input_triangles = inputs.map(Into::into).unwrap_or_default();
        self.triangle_areas = areas.map(Into::into).unwrap_or_default();
        done
    }

    /// Makes the triangulation unique where the Delaunay condition alone leaves a choice
    /// (four or more cocircular points, e.g. every square of a grid): it becomes the Delaunay
    /// triangulation of CGAL's symbolic perturbation (`Delaunay_triangulation_2`'s
    /// `side_of_oriented_circle(…, perturb = true)`), so our triangles are CGAL's — whatever
    /// order spade inserted the points in.
    ///
    /// Lawson flips: an edge whose quad is exactly cocircular is flipped when, under the
    /// perturbation, the far vertex lies inside; the perturbed points are in general
    /// position, so the flips converge to their unique Delaunay triangulation. Only exactly
    /// cocircular quads are examined again, so input in general position pays one exact
    /// (filtered) in-circle test per edge.
    fn resolve_cocircular(&mut self) -> bool {
        let cocircular = |t: &Triangulation, e: u32| -> Option<Quad> {
            let q = t.quad(e)?;
            let [a, b, c, d] = q.vertices.map(|v| t.vertex(v));
            (surely_not_cocircular(a, b, c, d).is_none()
                && robust::incircle(coord(a), coord(b), coord(c), coord(d)) == 0.0)
                .then_some(q)
        };
        let candidates: Vec<u32> = {
            let one = |e: usize| cocircular(self, e as u32).map(|_| e as u32);
            let len = self.edges.len();
            parallel::map_items((0..len.div_ceil(4096)).collect(), |c| {
                (c * 4096..len.min((c + 1) * 4096))
                    .filter_map(one)
                    .collect::<Vec<u32>>()
            })
            .concat()
        };
        let mut stack = candidates;
        let mut flipped = false;
        while let Some(e) = stack.pop() {
            let Some(q) = cocircular(self, e) else {
                continue;
            };
            let [a, b, c, d] = q.vertices.map(|v| self.vertex(v));
            if !perturbed_in_circle(a, b, c, d) {
                continue;
            }
            self.flip(e, &q);
            flipped = true;
            stack.extend_from_slice(&q.outer_edges);
        }
        flipped
    }

    /// Puts triangles and edges in their canonical order (after flips changed them):
    /// triangles by smallest corner then the corner after it (counter-clockwise), edges by
    /// smaller then larger end — an order that depends on the vertex numbering alone, not on
    /// the triangulator's internals. Within each item the same: a triangle starts at its
    /// smallest corner, an inner edge runs from its smaller end (the triangle on its left
    /// first), a hull edge along its triangle. The edges are made again from the sorted
    /// triangles, as [`Self::from_raw`] makes them.
    fn canonical_order<R: Send>(&mut self, beside: Beside<'_, R>) -> Option<R> {
        let n = self.vertices.len();
        let triangles = &self.triangles;
        let (tri_old, _) = order_by(
            n,
            &parallel::map_indices(triangles.len(), |t| {
                let [a, b, _] = start_at_smallest(triangles[t]);
                [a, b]
            }),
        );
        self.triangles = parallel::map_indices(tri_old.len(), |new| {
            start_at_smallest(triangles[tri_old[new] as usize])
        });
        self.find_edges(beside)
    }

    /// The two triangles beside interior edge `e`: `t0 = (a, b, c)` and `t1 = (b, a, d)`,
    /// both counter-clockwise, with the four outer edges `bc, ca, ad, db`.
    fn quad(&self, e: u32) -> Option<Quad> {
        let [t0, t1] = self.edge_triangles[e as usize];
        if t0 == NONE || t1 == NONE {
            return None;
        }
        let k0 = self.triangle_edges[t0 as usize]
            .iter()
            .position(|&x| x == e)?;
        let k1 = self.triangle_edges[t1 as usize]
            .iter()
            .position(|&x| x == e)?;
        let (v0, e0) = (
            self.triangles[t0 as usize],
            self.triangle_edges[t0 as usize],
        );
        let (v1, e1) = (
            self.triangles[t1 as usize],
            self.triangle_edges[t1 as usize],
        );
        Some(Quad {
            triangles: [t0, t1],
            vertices: [v0[k0], v0[(k0 + 1) % 3], v0[(k0 + 2) % 3], v1[(k1 + 2) % 3]],
            outer_edges: [
                e0[(k0 + 1) % 3],
                e0[(k0 + 2) % 3],
                e1[(k1 + 1) % 3],
                e1[(k1 + 2) % 3],
            ],
        })
    }

    /// Replaces diagonal `ab` of the quad by `cd`: `t0 = (c, a, d)`, `t1 = (d, b, c)`.
    fn flip(&mut self, e: u32, q: &Quad) {
        let [t0, t1] = q.triangles;
        let [a, b, c, d] = q.vertices;
        let [bc, ca, ad, db] = q.outer_edges;
        self.triangles[t0 as usize] = [c, a, d];
        self.triangle_edges[t0 as usize] = [ca, ad, e];
        self.triangles[t1 as usize] = [d, b, c];
        self.triangle_edges[t1 as usize] = [db, bc, e];
        // t0 holds d→c: it is left of the edge stored as d→c.
        self.edges[e as usize] = [d, c];
        self.edge_triangles[e as usize] = [t0, t1];
        for (edge, from, to) in [(ad, t1, t0), (bc, t0, t1)] {
            for side in &mut self.edge_triangles[edge as usize] {
                if *side == from {
                    *side = to;
                }
            }
        }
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
    /// use alphashade_core::{geometry::orientation, Triangulation};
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
    /// use alphashade_core::{triangulation::NONE, Triangulation};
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
    /// Every edge's ends, then [`Self::opposite_corner`] on each side ([`NONE`] for the outer
    /// face): what the GPU's edge thresholds read instead of the triangles, so that they walk
    /// the edges in windows without reading triangles at random.
    ///
    /// ```
    /// use alphashade_core::{triangulation::NONE, Triangulation};
    /// let t = Triangulation::new(&[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]).unwrap();
    /// let corners = t.edge_corners();
    /// let diagonal = t.edge_triangles().iter().position(|s| !s.contains(&NONE)).unwrap();
    /// let [a, b, c, d] = corners[diagonal];
    /// assert_eq!([a, b], t.edges()[diagonal]);
    /// let mut all = [a, b, c, d];
    /// all.sort();
    /// assert_eq!(all, [0, 1, 2, 3]); // the diagonal's ends and the square's two other corners
    /// assert!(corners.iter().all(|c| c[2] != NONE || c[3] != NONE)); // every edge has a side
    /// ```
    pub fn edge_corners(&self) -> Vec<[u32; 4]> {
        parallel::map_indices(self.edges.len(), |e| {
            let [a, b] = self.edges[e];
            let [c, d] = self.edge_triangles[e].map(|tri| {
                if tri == NONE {
                    NONE
                } else {
                    self.opposite_corner(e, tri)
                }
            });
            [a, b, c, d]
        })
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
    /// use alphashade_core::{triangulation::NONE, Triangulation};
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
        parallel::once::<Vec<_>>(&self.twins, || {
            let mut twins = vec![NONE; 3 * self.triangles.len()];
            let half_edge = |tri: u32, e: u32| {
                let k = self.triangle_edges[tri as usize]
                    .iter()
                    .position(|&x| x == e)
                    .unwrap_or(0);
                3 * tri + k as u32
            };
            for (e, &[a, b]) in self.edge_triangles.iter().enumerate() {
                if a != NONE && b != NONE {
                    let (ha, hb) = (half_edge(a, e as u32), half_edge(b, e as u32));
                    twins[ha as usize] = hb;
                    twins[hb as usize] = ha;
                }
            }
            twins
        })
    }

    /// Each triangle's corners as representative input indices, counter-clockwise,
    /// starting at the smallest: the form shapes report. Made once — beside the edges by
    /// [`Triangulation::new_beside`], else on first use — so a shape at a new α copies it
    /// instead of looking up three vertices per triangle.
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
        parallel::once::<Vec<_>>(&self.input_triangles, || {
            input_triangles_of(&self.triangles, &self.vertex_input)
        })
    }

    /// Each triangle's area (positive: triangles are counter-clockwise), as
    /// [`crate::geometry::orientation`] gives it. Made once, like
    /// [`Triangulation::input_triangles`].
    ///
    /// ```
    /// use alphashade_core::Triangulation;
    /// let t = Triangulation::new(&[[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [0.0, 1.0]]).unwrap();
    /// assert_eq!(t.triangle_areas(), &[1.0, 1.0]);
    /// ```
    pub fn triangle_areas(&self) -> &[f64] {
        parallel::once::<Vec<_>>(&self.triangle_areas, || {
            areas_of(&self.triangles, &self.vertices)
        })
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
            + self.twins.get().map_or(0, |t| t.capacity() * 4)
            + self.input_triangles.get().map_or(0, |t| t.capacity() * 12)
            + self.triangle_areas.get().map_or(0, |t| t.capacity() * 8)
    }
}

/// The edges of counter-clockwise `triangles` over `vertices` vertices, numbered in the
/// canonical order (by smaller then larger end), as `(triangle_edges, edges,
/// edge_triangles, twins)` of [`Triangulation`]: an inner edge runs from its smaller end
/// with the triangle on its left first, a hull edge along its triangle.
///
/// Every half-edge is grouped under its edge's smaller end (a counting sort), as
/// `(larger end, half-edge)`: each vertex's group, sorted, lists its edges to larger ends in
/// the canonical order, each with its one or two half-edges — so the edges come out
/// numbered canonically, with no search for twins and no later sort.
#[allow(clippy::type_complexity)]
fn edges_of(
    vertices: usize,
    triangles: &[[u32; 3]],
) -> (Vec<[u32; 3]>, Vec<[u32; 2]>, Vec<[u32; 2]>, Vec<u32>) {
    let corner = |h: usize| triangles[h / 3][h % 3];
    let next = |h: usize| triangles[h / 3][(h % 3 + 1) % 3];
    let owner = |h: usize| corner(h).min(next(h));
    let half_edges = 3 * triangles.len();
    let mut start = vec![0u32; vertices + 1];
    for h in 0..half_edges {
        start[owner(h) as usize + 1] += 1;
    }
    for v in 0..vertices {
        start[v + 1] += start[v];
    }
    let mut owned = vec![0u64; half_edges];
    let mut cursor = start.clone();
    for h in 0..half_edges {
        let slot = &mut cursor[owner(h) as usize];
        owned[*slot as usize] = (u64::from(corner(h).max(next(h))) << 32) | h as u64;
        *slot += 1;
    }
    drop(cursor);
    let mut triangle_edges = vec![[NONE; 3]; triangles.len()];
    let mut twins = vec![NONE; half_edges];
    let mut edges = Vec::with_capacity(vertices + triangles.len());
    let mut edge_triangles = Vec::with_capacity(vertices + triangles.len());
    let larger = |g: u64| g >> 32;
    let half_edge = |g: u64| (g & 0xffff_ffff) as usize;
    for a in 0..vertices {
        let group = &mut owned[start[a] as usize..start[a + 1] as usize];
        group.sort_unstable();
        let mut i = 0;
        while i < group.len() {
            let (end, h) = (larger(group[i]), half_edge(group[i]));
            let e = edges.len() as u32;
            triangle_edges[h / 3][h % 3] = e;
            // The other half-edge of this edge, running the opposite way. (Anything else —
            // only a broken stitch of strips — leaves a repeated edge, which `is_whole`
            // rejects.)
            let twin = group
                .get(i + 1)
                .filter(|&&g| larger(g) == end && corner(half_edge(g)) != corner(h))
                .map(|&g| half_edge(g));
            if let Some(o) = twin {
                // An inner edge, from its smaller end: the triangle of `a → b` first.
                triangle_edges[o / 3][o % 3] = e;
                (twins[h], twins[o]) = (o as u32, h as u32);
                let (left, right) = if corner(h) == a as u32 {
                    (h, o)
                } else {
                    (o, h)
                };
                edges.push([corner(left), next(left)]);
                edge_triangles.push([(left / 3) as u32, (right / 3) as u32]);
                i += 2;
            } else {
                // A hull edge, along its triangle.
                edges.push([corner(h), next(h)]);
                edge_triangles.push([(h / 3) as u32, NONE]);
                i += 1;
            }
        }
    }
    (triangle_edges, edges, edge_triangles, twins)
}

/// Each triangle's corners as representative input indices, starting at the smallest
/// (see [`Triangulation::input_triangles`]).
fn input_triangles_of(triangles: &[[u32; 3]], vertex_input: &[u32]) -> Vec<[u32; 3]> {
    parallel::map_indices(triangles.len(), |t| {
        start_at_smallest(triangles[t].map(|v| vertex_input[v as usize]))
    })
}

/// A triangle's three distinct corners, rotated (the orientation kept) to start at the
/// smallest.
#[inline]
fn start_at_smallest([a, b, c]: [u32; 3]) -> [u32; 3] {
    if a < b && a < c {
        [a, b, c]
    } else if b < c {
        [b, c, a]
    } else {
        [c, a, b]
    }
}

/// Each triangle's area (see [`Triangulation::triangle_areas`]).
fn areas_of(triangles: &[[u32; 3]], vertices: &[[f64; 2]]) -> Vec<f64> {
    parallel::map_indices(triangles.len(), |t| {
        let [a, b, c] = triangles[t].map(|v| vertices[v as usize]);
        0.5 * crate::geometry::orientation(a, b, c)
    })
}

/// Renumbers vertices along a Hilbert curve (ties by position, so the order depends on the
/// points alone), renames the triangles' corners, starts each triangle at its smallest
/// corner and sorts the triangles by that corner then the next.
fn spatial_order(
    vertices: Vec<[f64; 2]>,
    vertex_input: &[u32],
    triangles: Vec<[u32; 3]>,
) -> (Vec<[f64; 2]>, Vec<u32>, Vec<[u32; 3]>) {
    let n = vertices.len();
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in &vertices {
        for k in 0..2 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    let span = (hi[0] - lo[0]).max(hi[1] - lo[1]);
    let scale = if span > 0.0 { 65535.0 / span } else { 0.0 };
    let mut keyed: Vec<u64> = parallel::map_indices(n, |v| {
        let p = vertices[v];
        let q = |k: usize| (((p[k] - lo[k]) * scale) as u32).min(65535);
        (hilbert_index(q(0), q(1)) << 32) | v as u64
    });
    parallel::sort_by_key(&mut keyed, |&k| k);
    let mut begin = 0;
    while begin < keyed.len() {
        let cell = keyed[begin] >> 32;
        let mut end = begin + 1;
        while end < keyed.len() && keyed[end] >> 32 == cell {
            end += 1;
        }
        if end - begin > 1 {
            keyed[begin..end].sort_unstable_by(|&a, &b| {
                let (p, q) = (
                    vertices[(a & 0xffff_ffff) as usize],
                    vertices[(b & 0xffff_ffff) as usize],
                );
                p[0].total_cmp(&q[0]).then(p[1].total_cmp(&q[1]))
            });
        }
        begin = end;
    }
    let old_vertex = |new: usize| (keyed[new] & 0xffff_ffff) as usize;
    let mut vertex_new = vec![0u32; n];
    for new in 0..n {
        vertex_new[old_vertex(new)] = new as u32;
    }
    let new_vertices = parallel::map_indices(n, |new| vertices[old_vertex(new)]);
    let new_input = parallel::map_indices(n, |new| vertex_input[old_vertex(new)]);
    drop(keyed);
    let renamed = parallel::map_indices(triangles.len(), |t| {
        start_at_smallest(triangles[t].map(|v| vertex_new[v as usize]))
    });
    drop(triangles);
    let (tri_old, _) = order_by(
        n,
        &parallel::map_indices(renamed.len(), |t| [renamed[t][0], renamed[t][1]]),
    );
    let sorted = parallel::map_indices(tri_old.len(), |new| renamed[tri_old[new] as usize]);
    (new_vertices, new_input, sorted)
}

/// The position of `(x, y)` on the Hilbert curve filling the 2¹⁶ × 2¹⁶ grid.
fn hilbert_index(mut x: u32, mut y: u32) -> u64 {
    let n: u32 = 1 << 16;
    let mut d = 0u64;
    let mut s = n / 2;
    while s > 0 {
        let rx = u32::from(x & s > 0);
        let ry = u32::from(y & s > 0);
        d += (s as u64) * (s as u64) * u64::from((3 * rx) ^ ry);
        if ry == 0 {
            if rx == 1 {
                x = n - 1 - x;
                y = n - 1 - y;
            }
            std::mem::swap(&mut x, &mut y);
        }
        s /= 2;
    }
    d
}

/// The order of items by `keys` (vertex ids `[first, second]`, distinct pairs), as
/// `(old id of each new position, new id of each old item)`. A counting sort on the first
/// key, then the few items of each bucket by the second: linear, where a comparison sort of
/// millions of keys was the most expensive step of the renumbering.
fn order_by(vertices: usize, keys: &[[u32; 2]]) -> (Vec<u32>, Vec<u32>) {
    let mut start = vec![0u32; vertices + 1];
    for k in keys {
        start[k[0] as usize + 1] += 1;
    }
    for i in 0..vertices {
        start[i + 1] += start[i];
    }
    let bucket_ends = start[1..].to_vec();
    let mut old_of = vec![0u32; keys.len()];
    for (old, k) in keys.iter().enumerate() {
        old_of[start[k[0] as usize] as usize] = old as u32;
        start[k[0] as usize] += 1;
    }
    let mut begin = 0;
    for &end in &bucket_ends {
        old_of[begin..end as usize].sort_unstable_by_key(|&old| keys[old as usize][1]);
        begin = end as usize;
    }
    let mut new_of = vec![0u32; keys.len()];
    for (new, &old) in old_of.iter().enumerate() {
        new_of[old as usize] = new as u32;
    }
    (old_of, new_of)
}

struct Quad {
    triangles: [u32; 2],
    vertices: [u32; 4],
    outer_edges: [u32; 4],
}

/// Shewchuk's in-circle filter: `Some(sign)` when the plain f64 determinant is certainly
/// non-zero (almost every edge of real data), `None` when only the exact test can tell.
fn surely_not_cocircular(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> Option<f64> {
    let (adx, ady) = (a[0] - d[0], a[1] - d[1]);
    let (bdx, bdy) = (b[0] - d[0], b[1] - d[1]);
    let (cdx, cdy) = (c[0] - d[0], c[1] - d[1]);
    let (bdxcdy, cdxbdy) = (bdx * cdy, cdx * bdy);
    let (cdxady, adxcdy) = (cdx * ady, adx * cdy);
    let (adxbdy, bdxady) = (adx * bdy, bdx * ady);
    let alift = adx * adx + ady * ady;
    let blift = bdx * bdx + bdy * bdy;
    let clift = cdx * cdx + cdy * cdy;
    let det = alift * (bdxcdy - cdxbdy) + blift * (cdxady - adxcdy) + clift * (adxbdy - bdxady);
    let permanent = (bdxcdy.abs() + cdxbdy.abs()) * alift
        + (cdxady.abs() + adxcdy.abs()) * blift
        + (adxbdy.abs() + bdxady.abs()) * clift;
    // iccerrboundA = (10 + 96ε)ε with ε = 2⁻⁵³, rounded up.
    (det.abs() > 1.2e-15 * permanent).then_some(det.signum())
}

fn coord(p: [f64; 2]) -> robust::Coord<f64> {
    robust::Coord { x: p[0], y: p[1] }
}

/// CGAL's perturbed `side_of_oriented_circle(p0, p1, p2, p) == ON_POSITIVE_SIDE` for
/// counter-clockwise `p0 p1 p2` and `p` exactly on their circle: the points are ranked
/// lexicographically (x, then y) and the leading non-zero minor of the perturbed
/// determinant decides (CGAL `Delaunay_triangulation_2.h`).
fn perturbed_in_circle(p0: [f64; 2], p1: [f64; 2], p2: [f64; 2], p: [f64; 2]) -> bool {
    let orient =
        |a: [f64; 2], b: [f64; 2], c: [f64; 2]| robust::orient2d(coord(a), coord(b), coord(c));
    let lex = |q: &[f64; 2]| (q[0], q[1]);
    let mut ranked = [(p0, 0), (p1, 1), (p2, 2), (p, 3)];
    ranked.sort_by(|x, y| {
        lex(&x.0)
            .partial_cmp(&lex(&y.0))
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    for &(_, who) in ranked[1..].iter().rev() {
        let o = match who {
            3 => return false,
            2 => orient(p0, p1, p),
            1 => orient(p0, p, p2),
            _ => orient(p, p1, p2),
        };
        if o != 0.0 {
            return o > 0.0;
        }
    }
    false
}

/// Accepts a coordinate the exact triangulation can handle: finite, `|c| ≤ 2²⁰¹` and either
/// zero or `|c| ≥ 2⁻¹⁴²` (spade's documented range; squared values stay inside f64 too).
///
/// ```
/// use alphashade_core::triangulation::{check_coordinate, CoordinateError};
/// assert!(check_coordinate(0.0).is_ok() && check_coordinate(-1.5e60).is_ok());
/// assert!(matches!(check_coordinate(f64::INFINITY), Err(CoordinateError::NonFinite(_))));
/// assert!(matches!(check_coordinate(1e300), Err(CoordinateError::OutOfRange(_))));
/// assert!(matches!(check_coordinate(1e-300), Err(CoordinateError::OutOfRange(_))));
/// ```
pub fn check_coordinate(c: f64) -> std::result::Result<(), CoordinateError> {
    if !c.is_finite() {
        Err(CoordinateError::NonFinite(c))
    } else if c.abs() > spade::MAX_ALLOWED_VALUE || (c != 0.0 && c.abs() < spade::MIN_ALLOWED_VALUE)
    {
        Err(CoordinateError::OutOfRange(c))
    } else {
        Ok(())
    }
}

/// Why a coordinate was refused (see [`check_coordinate`]).
///
/// ```
/// use alphashade_core::triangulation::{check_coordinate, CoordinateError};
/// match check_coordinate(f64::NAN) {
///     Err(CoordinateError::NonFinite(v)) => assert!(v.is_nan()),
///     other => panic!("{other:?}"),
/// }
/// ```
#[derive(Debug, Clone, Copy)]
pub enum CoordinateError {
    /// NaN or ±∞.
    NonFinite(f64),
    /// Too large or too tiny for exact predicates.
    OutOfRange(f64),
}

impl CoordinateError {
    /// The error, located at `line` of `source_name`.
    ///
    /// ```
    /// use alphashade_core::triangulation::check_coordinate;
    /// let e = check_coordinate(f64::NAN).unwrap_err().at("points.txt", 3);
    /// assert_eq!(e.to_string(), "points.txt:3: coordinate NaN is not a finite number");
    /// ```
    pub fn at(self, source_name: &str, line: usize) -> Error {
        match self {
            CoordinateError::NonFinite(value) => Error::NonFinite {
                source_name: source_name.into(),
                line,
                value,
            },
            CoordinateError::OutOfRange(value) => Error::OutOfRange {
                source_name: source_name.into(),
                line,
                value,
            },
        }
    }
}

/// Groups identical input points (the triangulation kept one of each, with whichever input
/// index it saw last), makes every vertex carry its group's smallest index and returns the
/// groups. Runs only when duplicates exist, so the common case pays no sort.
fn merge_duplicates(points: &[[f64; 2]], vertex_input: &mut [u32]) -> Vec<Vec<u32>> {
    let key = |i: u32| {
        let p = points[i as usize];
        ((p[0] + 0.0).to_bits() as i64, (p[1] + 0.0).to_bits() as i64)
    };
    let mut order: Vec<u32> = (0..points.len() as u32).collect();
    // Any total order that puts equal positions together will do; bits are cheapest.
    order.sort_unstable_by_key(|&i| (key(i), i));
    let mut representative = vec![0u32; points.len()];
    let mut groups = Vec::new();
    let mut start = 0;
    while start < order.len() {
        let k = key(order[start]);
        let mut end = start + 1;
        while end < order.len() && key(order[end]) == k {
            end += 1;
        }
        let rep = order[start]; // ascending index within equal keys
        for &i in &order[start..end] {
            representative[i as usize] = rep;
        }
        if end - start > 1 {
            groups.push(order[start..end].to_vec());
        }
        start = end;
    }
    for v in vertex_input.iter_mut() {
        *v = representative[*v as usize];
    }
    groups.sort_unstable_by_key(|g| g[0]);
    groups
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
        let (good, _) = Triangulation::from_raw(raw([0, 2, 3]), &points, NOTHING_BESIDE);
        assert!(Triangulation::is_whole(&good));
        assert_eq!(good.edges().len(), 5);
        let (flipped, _) = Triangulation::from_raw(raw([0, 3, 2]), &points, NOTHING_BESIDE);
        assert!(!Triangulation::is_whole(&flipped));
    }

    /// The triangles' input form and areas, made beside the edges, are those of the final
    /// triangles — also where flips changed them (a grid, every square cocircular, in one
    /// bulk load and in strips) — and `beside` saw the same.
    #[test]
    fn caches_made_beside_the_edges_are_the_final_triangles() {
        let grid: Vec<[f64; 2]> = (0..60_000)
            .map(|i| [(i % 250) as f64, (i / 250) as f64])
            .collect();
        let uniform = crate::generate::uniform(60_000, 9);
        for points in [&grid, &uniform] {
            let (t, seen) = Triangulation::new_beside(points, |tris| tris.to_vec()).unwrap();
            let inputs = input_triangles_of(&t.triangles, &t.vertex_input);
            assert_eq!(t.input_triangles(), &inputs[..]);
            assert_eq!(seen, inputs);
            assert_eq!(t.triangle_areas(), &areas_of(&t.triangles, &t.vertices)[..]);
            assert!(t.triangle_areas().iter().all(|&a| a > 0.0));
            // `new` leaves them to first use, and they come out the same.
            let one = Triangulation::with_strips(points, 1).unwrap();
            assert!(one.input_triangles.get().is_none() && one.triangle_areas.get().is_none());
            assert_eq!(one.input_triangles(), t.input_triangles());
            assert_eq!(one.triangle_areas(), t.triangle_areas());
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
