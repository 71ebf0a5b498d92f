//! Building the triangulation: spade's bulk load (in strips, stitched, on large inputs),
//! collinear input directly, then the flat arrays in their canonical order — edges and
//! adjacency, the triangles' input form and areas — made once.

use spade::{HasPosition, Point2};

use super::flips::coord;
use super::input::merge_duplicates;
use super::spatial_order::spatial_order;
use super::{check_coordinate, strips, Triangulation, NONE};
use crate::error::{Error, Result};
use crate::parallel;

#[derive(Clone, Copy)]
pub(crate) struct InputVertex {
    pub(crate) position: Point2<f64>,
    pub(crate) input: u32,
}

impl HasPosition for InputVertex {
    type Scalar = f64;
    fn position(&self) -> Point2<f64> {
        self.position
    }
}

/// Refuses what no triangulation takes: no points, more than ids can number, a coordinate
/// outside the range of the exact predicates.
pub(super) fn check_points(points: &[[f64; 2]]) -> Result<()> {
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
    Ok(())
}

impl Triangulation {
    /// The strip count `new` uses: one bulk load for small sets, else at least two strips
    /// per thread and at most ~1.25M points a strip (where spade is still fast per point).
    /// Strips pay from about 10 000 points on two cores (1e5: 4 strips ≈ 20 % faster than
    /// one bulk load); below 50 000 the saving is a few milliseconds at most.
    pub(super) fn default_strips(points: usize) -> usize {
        if points < 50_000 {
            return 1;
        }
        (2 * parallel::threads())
            .max(points.div_ceil(1_250_000))
            .clamp(4, 64)
    }

    pub(super) fn build(points: &[[f64; 2]], strips: Option<usize>) -> Result<Self> {
        check_points(points)?;
        if let Some(line) = Self::collinear(points) {
            return Ok(line);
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
        let single = || -> Result<Self> {
            let raw = strips::single(input()).map_err(Error::Triangulation)?;
            Ok(Self::from_raw(raw, points))
        };
        let strips_asked = strips;
        let strips = strips.unwrap_or_else(|| Self::default_strips(points.len()));
        let mut t = if strips > 1 {
            let stitched = strips::in_strips(input(), strips)
                .map(|raw| Self::from_raw(raw, points))
                .and_then(|t| {
                    Self::is_whole(&t).then_some(t).ok_or_else(|| {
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
            t.canonical_order();
        }
        Ok(t)
    }

    /// Whether the triangles tile the convex hull once, with every vertex used: every edge
    /// appears once (the edges strictly in the canonical order) with its sides running
    /// opposite ways, and Euler's formula for a triangulated disk, `T = 2V − 2 − H` (`H`
    /// hull edges), holds.
    pub(super) fn is_whole(t: &Self) -> bool {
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
        Some(Self::along_a_line(
            vertices,
            vertex_input,
            points.len(),
            duplicate_groups,
        ))
    }

    /// The 1-D triangulation of `vertices` in their order along one line: an edge between
    /// each two in a row, no triangles.
    pub(super) fn along_a_line(
        vertices: Vec<[f64; 2]>,
        vertex_input: Vec<u32>,
        input_points: usize,
        duplicate_groups: Vec<Vec<u32>>,
    ) -> Self {
        let n = vertices.len() as u32;
        let edges: Vec<[u32; 2]> = (1..n).map(|v| [v - 1, v]).collect();
        Triangulation {
            edge_triangles: vec![[NONE, NONE]; edges.len()],
            edges,
            vertices,
            vertex_input,
            triangles: Vec::new(),
            triangle_edges: Vec::new(),
            input_points,
            duplicate_groups,
            twins: Vec::new(),
            input_triangles: Vec::new(),
            triangle_areas: Vec::new(),
            weights: Vec::new(),
            hidden: Vec::new(),
        }
    }

    /// The flattened triangulation in its canonical order (see [`Self::canonical_order`]),
    /// edges and adjacency from the triangles alone (each edge found under its smaller end,
    /// see below).
    ///
    /// Vertices are renumbered first, along a Hilbert curve, and the triangles sorted, so
    /// that every pass from here on — this one, the filtration, classification, regions,
    /// rings, Betti numbers, the GPU kernels — walks memory mostly in order instead of
    /// missing the cache on each neighbour (at 10M points that was most of the time).
    pub(super) fn from_raw(raw: strips::Raw, points: &[[f64; 2]]) -> Self {
        let merged = raw.vertices.len() < points.len();
        Self::from_parts(raw, points.len(), |vertex_input| {
            if merged {
                merge_duplicates(points, vertex_input)
            } else {
                Vec::new()
            }
        })
    }

    /// [`Self::from_raw`] with the duplicate groups given by `duplicates`, which may also
    /// rename the vertices' representatives (in the spatial order).
    pub(super) fn from_parts(
        raw: strips::Raw,
        input_points: usize,
        duplicates: impl FnOnce(&mut [u32]) -> Vec<Vec<u32>>,
    ) -> Self {
        let strips::Raw {
            vertices,
            vertex_input,
            triangles,
        } = raw;
        let (vertices, mut vertex_input, triangles) =
            spatial_order(vertices, &vertex_input, triangles);
        let duplicate_groups = duplicates(&mut vertex_input);
        let mut t = Triangulation {
            vertices,
            vertex_input,
            triangles,
            triangle_edges: Vec::new(),
            edges: Vec::new(),
            edge_triangles: Vec::new(),
            input_points,
            duplicate_groups,
            twins: Vec::new(),
            input_triangles: Vec::new(),
            triangle_areas: Vec::new(),
            weights: Vec::new(),
            hidden: Vec::new(),
        };
        t.find_edges();
        t
    }

    /// Makes the edges and adjacency from the triangles (see [`edges_of`]) and, beside
    /// that serial pass, the triangles' input form and areas.
    pub(super) fn find_edges(&mut self) {
        let this = &*self;
        let (edges, (inputs, areas)) = parallel::join(
            || edges_of(this.vertices.len(), &this.triangles),
            || {
                parallel::join(
                    || input_triangles_of(&this.triangles, &this.vertex_input),
                    || areas_of(&this.triangles, &this.vertices),
                )
            },
        );
        let (triangle_edges, edges, edge_triangles, twins) = edges;
        self.triangle_edges = triangle_edges;
        self.edges = edges;
        self.edge_triangles = edge_triangles;
        self.twins = twins;
        self.input_triangles = inputs;
        self.triangle_areas = areas;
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
pub(super) fn input_triangles_of(triangles: &[[u32; 3]], vertex_input: &[u32]) -> Vec<[u32; 3]> {
    parallel::map_indices(triangles.len(), |t| {
        start_at_smallest(triangles[t].map(|v| vertex_input[v as usize]))
    })
}

/// A triangle's three distinct corners, rotated (the orientation kept) to start at the
/// smallest.
#[inline]
pub(super) fn start_at_smallest([a, b, c]: [u32; 3]) -> [u32; 3] {
    if a < b && a < c {
        [a, b, c]
    } else if b < c {
        [b, c, a]
    } else {
        [c, a, b]
    }
}

/// Each triangle's area (see [`Triangulation::triangle_areas`]).
pub(super) fn areas_of(triangles: &[[u32; 3]], vertices: &[[f64; 2]]) -> Vec<f64> {
    parallel::map_indices(triangles.len(), |t| {
        let [a, b, c] = triangles[t].map(|v| vertices[v as usize]);
        0.5 * crate::geometry::orientation(a, b, c)
    })
}
