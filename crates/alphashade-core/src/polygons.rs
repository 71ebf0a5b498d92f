//! Regions and polygons with holes, from the interior triangles by adjacency alone.
//!
//! A *region* is an edge-connected component of interior triangles. Its boundary is made of
//! the half-edges of its triangles whose other side is not in the region. Each boundary
//! half-edge has the region on its left, so rings come out counter-clockwise around the
//! region and clockwise around its holes.
//!
//! At a *pinch* vertex (several wedges of interior triangles meet at one vertex) a ring
//! continues with the first boundary edge of the same region found by turning
//! counter-clockwise through the complement — it stays in the same complement sector. So
//! every ring is simple (it visits each vertex once): a hole touching the exterior at a
//! vertex is its own ring, as valid OGC geometry requires, and two regions that touch at a
//! vertex never share a ring. The exterior ring of a region is the one through its
//! lexicographically smallest vertex that leaves it in the most clockwise direction (the
//! sector facing −x); the rest are its holes. No point-in-polygon test is involved.

use crate::geometry::orientation;
use crate::triangulation::{Triangulation, NONE};

/// A polygon: one counter-clockwise exterior ring and clockwise holes, each ring a list of
/// representative input indices, the first not repeated at the end.
///
/// ```
/// use alphashade_core::{Alpha, AlphaShape, Mode, Polygon};
/// let points = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.5, 0.5]];
/// let shape = AlphaShape::new(&points).unwrap().at(Alpha::radius(1.0).unwrap(), Mode::Regularized);
/// assert_eq!(shape.polygons, vec![Polygon { exterior: vec![0, 1, 2, 3], holes: vec![] }]);
/// ```
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Polygon {
    /// The outer ring, counter-clockwise.
    pub exterior: Vec<u32>,
    /// The holes, each clockwise.
    pub holes: Vec<Vec<u32>>,
}

/// The region of each triangle ([`NONE`] when not interior) and the number of regions.
/// Regions are joined across the edges between two interior triangles (INTERIOR edges);
/// region ids follow the smallest triangle id in each region.
///
/// ```
/// use alphashade_core::{polygons::regions, triangulation::NONE, Alpha, AlphaShape, Class, Mode};
/// // A bow tie: two triangles that touch at one vertex are two regions.
/// let points = [[0.0, 0.0], [1.0, 0.3], [1.0, -0.3], [-1.0, 0.3], [-1.0, -0.3]];
/// let family = AlphaShape::new(&points).unwrap();
/// let c = family.classify(Alpha::radius(1.0).unwrap(), Mode::Regularized);
/// let interior: Vec<bool> = c.triangles.iter().map(|&k| k == Class::Interior).collect();
/// let (region, count) = regions(family.triangulation(), &interior);
/// assert_eq!(count, 2);
/// assert_eq!(region.iter().filter(|&&r| r == NONE).count(), 2); // the two exterior triangles
/// ```
pub fn regions(t: &Triangulation, interior: &[bool]) -> (Vec<u32>, usize) {
    // A flood fill across the edges between interior triangles, started from each
    // unlabelled interior triangle in id order — so region ids follow the smallest
    // triangle id — stepping across edges through the twin table (one load per step).
    let twins = t.half_edge_twins();
    let mut region = vec![NONE; t.triangles().len()];
    let mut stack = Vec::new();
    let mut count = 0u32;
    for start in 0..t.triangles().len() {
        if !interior[start] || region[start] != NONE {
            continue;
        }
        region[start] = count;
        stack.push(start as u32);
        while let Some(tri) = stack.pop() {
            for &h in &twins[3 * tri as usize..3 * tri as usize + 3] {
                if h == NONE {
                    continue;
                }
                let other = (h / 3) as usize;
                if interior[other] && region[other] == NONE {
                    region[other] = count;
                    stack.push(other as u32);
                }
            }
        }
        count += 1;
    }
    (region, count as usize)
}

/// Half-edge `3·t + k` runs from corner `k` of triangle `t` to corner `k + 1`.
struct HalfEdges<'a> {
    t: &'a Triangulation,
    twins: &'a [u32],
}

impl HalfEdges<'_> {
    #[inline]
    fn triangle(h: u32) -> u32 {
        h / 3
    }
    #[inline]
    fn next(h: u32) -> u32 {
        h - h % 3 + (h % 3 + 1) % 3
    }
    #[inline]
    fn prev(h: u32) -> u32 {
        h - h % 3 + (h % 3 + 2) % 3
    }
    #[inline]
    fn tail(&self, h: u32) -> u32 {
        self.t.triangles()[(h / 3) as usize][(h % 3) as usize]
    }
    #[inline]
    fn head(&self, h: u32) -> u32 {
        self.tail(Self::next(h))
    }
    /// The opposite half-edge in the neighbouring triangle, [`NONE`] on the hull.
    #[inline]
    fn twin(&self, h: u32) -> u32 {
        self.twins[h as usize]
    }
}

/// The half-edge of interior triangle `tri` that runs along edge `e` (`3·tri + k`).
///
/// ```
/// use alphashade_core::{polygons::half_edge_of, Triangulation};
/// let t = Triangulation::new(&[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]).unwrap();
/// for (tri, edges) in t.triangle_edges().iter().enumerate() {
///     for (k, &e) in edges.iter().enumerate() {
///         assert_eq!(half_edge_of(&t, tri as u32, e), (3 * tri + k) as u32);
///     }
/// }
/// ```
pub fn half_edge_of(t: &Triangulation, tri: u32, e: u32) -> u32 {
    let k = t.triangle_edges()[tri as usize]
        .iter()
        .position(|&x| x == e)
        .unwrap_or(0);
    3 * tri + k as u32
}

/// The polygons of every region, traced from the boundary half-edges (one per regular edge,
/// in the interior triangle, see [`half_edge_of`]); sorted by exterior ring, holes sorted,
/// each ring starting at its smallest index.
///
/// ```
/// use alphashade_core::polygons::{half_edge_of, polygons, polygons_by_region, regions};
/// use alphashade_core::{triangulation::NONE, Alpha, AlphaShape, Class, Mode};
/// let points = [[0.0, 0.0], [1.0, 0.3], [1.0, -0.3], [-1.0, 0.3], [-1.0, -0.3]];
/// let family = AlphaShape::new(&points).unwrap();
/// let (t, alpha) = (family.triangulation(), Alpha::radius(1.0).unwrap());
/// let c = family.classify(alpha, Mode::Regularized);
/// let interior: Vec<bool> = c.triangles.iter().map(|&k| k == Class::Interior).collect();
/// let (region, n) = regions(t, &interior);
/// // One half-edge per regular edge, in its interior triangle.
/// let boundary: Vec<u32> = (0..t.edges().len() as u32)
///     .filter(|&e| c.edges[e as usize] == Class::Regular)
///     .map(|e| {
///         let [l, r] = t.edge_triangles()[e as usize];
///         half_edge_of(t, if l != NONE && interior[l as usize] { l } else { r }, e)
///     })
///     .collect();
/// let rings = polygons(t, &region, n, &boundary);
/// assert_eq!(rings, family.at(alpha, Mode::Regularized).polygons);
/// assert!(rings.iter().all(|p| p.exterior.len() == 3 && p.exterior[0] == 0)); // from the pinch
/// ```
pub fn polygons(
    t: &Triangulation,
    region: &[u32],
    regions: usize,
    boundary: &[u32],
) -> Vec<Polygon> {
    polygons_by_region(t, region, regions, boundary).0
}

/// [`polygons`], and for each region id the index of its polygon.
///
/// ```
/// # use alphashade_core::polygons::{half_edge_of, polygons, polygons_by_region, regions};
/// # use alphashade_core::{triangulation::NONE, Alpha, AlphaShape, Class, Mode};
/// # let points = [[0.0, 0.0], [1.0, 0.3], [1.0, -0.3], [-1.0, 0.3], [-1.0, -0.3]];
/// # let family = AlphaShape::new(&points).unwrap();
/// # let (t, alpha) = (family.triangulation(), Alpha::radius(1.0).unwrap());
/// # let c = family.classify(alpha, Mode::Regularized);
/// # let interior: Vec<bool> = c.triangles.iter().map(|&k| k == Class::Interior).collect();
/// # let (region, n) = regions(t, &interior);
/// # // One half-edge per regular edge, in its interior triangle.
/// # let boundary: Vec<u32> = (0..t.edges().len() as u32)
/// #     .filter(|&e| c.edges[e as usize] == Class::Regular)
/// #     .map(|e| {
/// #         let [l, r] = t.edge_triangles()[e as usize];
/// #         half_edge_of(t, if l != NONE && interior[l as usize] { l } else { r }, e)
/// #     })
/// #     .collect();
/// // (the setup of `polygons`: a bow tie of two regions)
/// let (rings, polygon_of_region) = polygons_by_region(t, &region, n, &boundary);
/// assert_eq!(rings, polygons(t, &region, n, &boundary));
/// let mut ids = polygon_of_region.clone();
/// ids.sort();
/// assert_eq!(ids, vec![0, 1]);
/// ```
pub fn polygons_by_region(
    t: &Triangulation,
    region: &[u32],
    regions: usize,
    boundary: &[u32],
) -> (Vec<Polygon>, Vec<u32>) {
    let he = HalfEdges {
        t,
        twins: t.half_edge_twins(),
    };
    let in_region = |h: u32, r: u32| h != NONE && region[HalfEdges::triangle(h) as usize] == r;
    // The boundary half-edge that follows `h` around its region (see the module docs).
    let next_boundary = |h: u32| -> u32 {
        let r = region[HalfEdges::triangle(h) as usize];
        let mut c = he.twin(h);
        loop {
            if c == NONE {
                // Past the hull: wrap round the outer face to v's clockwise-most corner.
                let mut cur = HalfEdges::next(h);
                loop {
                    let tw = he.twin(cur);
                    if tw == NONE {
                        break;
                    }
                    cur = HalfEdges::next(tw);
                }
                c = cur;
            }
            if in_region(c, r) {
                return c;
            }
            c = he.twin(HalfEdges::prev(c));
        }
    };
    let edge_of = |h: u32| t.triangle_edges()[(h / 3) as usize][(h % 3) as usize];

    let mut visited = vec![false; t.edges().len()];
    let mut rings_of: Vec<Vec<Vec<u32>>> = vec![Vec::new(); regions];
    for &h0 in boundary {
        if visited[edge_of(h0) as usize] {
            continue;
        }
        let mut ring = Vec::new();
        let mut h = h0;
        loop {
            visited[edge_of(h) as usize] = true;
            ring.push(h);
            h = next_boundary(h);
            if h == h0 {
                break;
            }
        }
        rings_of[region[HalfEdges::triangle(h0) as usize] as usize].push(ring);
    }

    let reps = t.vertex_input();
    let as_indices = |ring: &[u32]| -> Vec<u32> {
        let mut v: Vec<u32> = ring.iter().map(|&h| reps[he.tail(h) as usize]).collect();
        if let Some(start) = (0..v.len()).min_by_key(|&i| v[i]) {
            v.rotate_left(start);
        }
        v
    };
    let mut out: Vec<(Polygon, u32)> = rings_of
        .iter()
        .enumerate()
        .filter(|(_, rings)| !rings.is_empty())
        .map(|(region, rings)| {
            let outer = exterior_ring(&he, rings);
            let mut holes: Vec<Vec<u32>> = rings
                .iter()
                .enumerate()
                .filter(|&(i, _)| i != outer)
                .map(|(_, r)| as_indices(r))
                .collect();
            holes.sort_unstable();
            let polygon = Polygon {
                exterior: as_indices(&rings[outer]),
                holes,
            };
            (polygon, region as u32)
        })
        .collect();
    out.sort_unstable();
    let mut polygon_of_region = vec![NONE; regions];
    for (k, (_, region)) in out.iter().enumerate() {
        polygon_of_region[*region as usize] = k as u32;
    }
    (out.into_iter().map(|(p, _)| p).collect(), polygon_of_region)
}

/// Which of a region's rings is its exterior: the one leaving the region's lexicographically
/// smallest vertex in the most clockwise direction.
fn exterior_ring(he: &HalfEdges<'_>, rings: &[Vec<u32>]) -> usize {
    if rings.len() == 1 {
        return 0;
    }
    let t = he.t;
    let lex = |v: u32| {
        let p = t.vertex(v);
        (p[0], p[1])
    };
    let mut lowest = he.tail(rings[0][0]);
    for ring in rings {
        for &h in ring {
            let v = he.tail(h);
            if lex(v).partial_cmp(&lex(lowest)) == Some(std::cmp::Ordering::Less) {
                lowest = v;
            }
        }
    }
    let origin = t.vertex(lowest);
    let mut best: Option<(usize, u32)> = None;
    for (i, ring) in rings.iter().enumerate() {
        for &h in ring {
            if he.tail(h) != lowest {
                continue;
            }
            let candidate = t.vertex(he.head(h));
            best = match best {
                // All directions from the lowest vertex lie in a half-plane, where
                // "clockwise of" is a strict order decided by an exact orientation.
                Some((_, b)) if orientation(origin, candidate, t.vertex(b)) <= 0.0 => best,
                _ => Some((i, he.head(h))),
            };
        }
    }
    best.map_or(0, |(i, _)| i)
}
