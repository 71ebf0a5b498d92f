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
use crate::union_find::unite_smallest;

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
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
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
/// use alphashade_core::{internals::polygons::regions, internals::triangulation::NONE, Alpha, AlphaShape, Class, Mode};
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
    // Union-find across the edges between interior triangles, every set represented by its
    // smallest triangle id (so region ids follow it, whatever the order of the unions):
    // ranges of triangle ids are united side by side — triangles are in spatial order, so
    // few neighbours fall outside a range — then the pairs across ranges, then one pass in
    // id order labels each triangle after its parent.
    const RANGE: usize = 1 << 16;
    let twins = t.half_edge_twins();
    let mut parent: Vec<u32> = (0..t.triangles().len() as u32).collect();
    let unite_range = |(k, parent): (usize, &mut [u32])| -> Vec<[u32; 2]> {
        let base = (k * RANGE) as u32;
        let mut across = Vec::new();
        for (i, _) in interior[base as usize..base as usize + parent.len()]
            .iter()
            .enumerate()
            .filter(|(_, &inside)| inside)
        {
            let tri = base + i as u32;
            for &h in &twins[3 * tri as usize..3 * tri as usize + 3] {
                let other = h / 3; // NONE / 3 is past every triangle
                if other >= tri || !interior[other as usize] {
                    continue; // each pair once, from its larger triangle
                }
                if other >= base {
                    unite_smallest(parent, base, tri, other);
                } else {
                    across.push([tri, other]);
                }
            }
        }
        across
    };
    let across = crate::parallel::map_chunks_mut(&mut parent, RANGE, unite_range);
    for &[a, b] in across.iter().flatten() {
        unite_smallest(&mut parent, 0, a, b);
    }
    let mut count = 0u32;
    let mut region = parent; // relabelled in place: parent[x] ≤ x is labelled before x
    for tri in 0..region.len() {
        if !interior[tri] {
            region[tri] = NONE;
        } else if region[tri] == tri as u32 {
            region[tri] = count;
            count += 1;
        } else {
            region[tri] = region[region[tri] as usize];
        }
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
/// use alphashade_core::{internals::polygons::half_edge_of, Triangulation};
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

/// The polygons of every region, traced from the boundary half-edges — all of them, one
/// per regular edge, in the interior triangle (see [`half_edge_of`]); sorted by exterior
/// ring, holes sorted, each ring starting at its smallest index.
///
/// ```
/// use alphashade_core::internals::polygons::{half_edge_of, polygons, polygons_by_region, regions};
/// use alphashade_core::{internals::triangulation::NONE, Alpha, AlphaShape, Class, Mode};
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
/// # use alphashade_core::internals::polygons::{half_edge_of, polygons, polygons_by_region, regions};
/// # use alphashade_core::{internals::triangulation::NONE, Alpha, AlphaShape, Class, Mode};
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

    // The rings are traced over the boundary's own indices: each step of a ring is then a
    // load from a few small arrays by index (the successor of a boundary half-edge found
    // beforehand, side by side, where its loads overlap), not a chain of dependent loads
    // through the triangles and the vertices — at 1M points those missed the cache at
    // every step.
    use std::sync::atomic::{AtomicU32, Ordering::Relaxed};
    let count = boundary.len();
    // Each boundary half-edge's ends (its triangles are near in memory: the boundary comes
    // in edge order).
    let ends: Vec<[u32; 2]> = crate::parallel::map_each(boundary, |&h| [he.tail(h), he.head(h)]);
    // The boundary half-edge leaving each vertex (its index), or PINCH where several do: at
    // a vertex with one, it is the only way on; at a pinch the way on is found by turning
    // through the complement (`next_boundary`).
    const PINCH: u32 = NONE - 1;
    let leaving: Vec<AtomicU32> = (0..t.unique_points())
        .map(|_| AtomicU32::new(NONE))
        .collect();
    const CHUNK: usize = 1 << 14;
    let chunks = count.div_ceil(CHUNK);
    let chunk_range = |k: usize| k * CHUNK..((k + 1) * CHUNK).min(count);
    crate::parallel::map_items((0..chunks).collect(), |k| {
        for i in chunk_range(k) {
            let v = &leaving[ends[i][0] as usize];
            if v.compare_exchange(NONE, i as u32, Relaxed, Relaxed)
                .is_err()
            {
                v.store(PINCH, Relaxed);
            }
        }
    });
    // The half-edges leaving pinches, by half-edge, with their index: where a turn ends.
    let mut at_pinches: Vec<[u32; 2]> = crate::parallel::map_items((0..chunks).collect(), |k| {
        chunk_range(k)
            .filter(|&i| leaving[ends[i][0] as usize].load(Relaxed) == PINCH)
            .map(|i| [boundary[i], i as u32])
            .collect::<Vec<_>>()
    })
    .concat();
    at_pinches.sort_unstable();
    let index_of = |h: u32| match at_pinches.binary_search_by_key(&h, |&[x, _]| x) {
        Ok(k) => at_pinches[k][1],
        Err(_) => NONE, // (only for a boundary given incomplete: the ring ends there)
    };
    let successor: Vec<u32> = crate::parallel::map_indices(count, |i| {
        match leaving[ends[i][1] as usize].load(Relaxed) {
            NONE | PINCH => index_of(next_boundary(boundary[i])),
            next => next,
        }
    });
    drop(leaving);
    let reps = t.vertex_input();
    rings_into_polygons(
        &ends,
        &successor,
        |i| region[HalfEdges::triangle(boundary[i]) as usize],
        regions,
        |v| t.vertex(v),
        |v| reps[v as usize],
    )
}

/// The polygons of traced boundary rings: boundary edge `i` runs `ends[i]` (vertex ids) with
/// its region on the left, is followed by edge `successor[i]` on its ring and belongs to region
/// `region_of(i)` (of `regions`); `point` gives a vertex's coordinates and `input` its input
/// index. Rings start at their smallest input index, each region's exterior is the ring
/// leaving its lexicographically smallest vertex most clockwise, polygons come sorted — the
/// canonical form, whatever the order of the edges (one machine's and the tiles' merge).
pub(crate) fn rings_into_polygons(
    ends: &[[u32; 2]],
    successor: &[u32],
    region_of: impl Fn(usize) -> u32 + Sync,
    regions: usize,
    point: impl Fn(u32) -> [f64; 2] + Sync,
    input: impl Fn(u32) -> u32 + Sync,
) -> (Vec<Polygon>, Vec<u32>) {
    use std::sync::atomic::{AtomicU64, Ordering::Relaxed};
    let count = ends.len();
    const CHUNK: usize = 1 << 14;
    let chunks = count.div_ceil(CHUNK);
    let chunk_range = |k: usize| k * CHUNK..((k + 1) * CHUNK).min(count);

    // Rings traced side by side from chunks of the boundary, each straight into its input
    // indices with the corner that decides the exterior. A chunk skips the boundary
    // half-edges already on a ring it (or, as it happens, another chunk) traced — one bit
    // an index;
    // two chunks may still trace one ring at the same time, so each ring is keyed by its
    // smallest index and kept once. Which chunk traces a ring changes nothing: rings come
    // out in their canonical form.
    let visited: Vec<AtomicU64> = (0..count.div_ceil(64)).map(|_| AtomicU64::new(0)).collect();
    let seen = |i: usize| (visited[i / 64].load(Relaxed) >> (i % 64)) & 1 == 1;
    // A load and a store, not a read-modify-write (which costs a locked instruction a
    // step): a bit another chunk set in the same word at the same moment may be lost, and
    // then its ring is traced twice — which the keys already allow for.
    let mark = |i: usize| {
        let word = &visited[i / 64];
        word.store(word.load(Relaxed) | 1 << (i % 64), Relaxed);
    };
    let lex_less = |a: u32, b: u32| {
        let (p, q) = (point(a), point(b));
        (p[0], p[1]) < (q[0], q[1])
    };
    // Whether `candidate` leaves `origin` clockwise of `head` (exact).
    let clockwise_of = |origin: u32, candidate: u32, head: u32| {
        orientation(point(origin), point(candidate), point(head)) > 0.0
    };
    let trace_chunk = |k: usize| -> Vec<Ring> {
        let mut rings = Vec::new();
        let mut tails: Vec<u32> = Vec::new();
        for i0 in chunk_range(k) {
            if seen(i0) {
                continue;
            }
            tails.clear();
            let (mut key, mut corner) = (i0 as u32, ends[i0]);
            let mut i = i0;
            loop {
                mark(i);
                let [v, head] = ends[i];
                tails.push(input(v));
                key = key.min(i as u32);
                if lex_less(v, corner[0]) {
                    corner = [v, head];
                } else if v == corner[0] && head != corner[1] && clockwise_of(v, head, corner[1]) {
                    // A ring through one vertex twice. (Not asked of the corner itself, the
                    // ring's first step: three points of which two are one are an exact
                    // zero, which only the slow exact test can tell.)
                    corner[1] = head;
                }
                let next = successor[i];
                // (A ring is never longer than the whole boundary, and every step has a
                // successor: the checks only stop a boundary given incomplete.)
                if next as usize == i0 || next == NONE || tails.len() > count {
                    break;
                }
                i = next as usize;
            }
            // Start at the smallest index: one exact allocation, already rotated.
            let start = (0..tails.len()).min_by_key(|&i| tails[i]).unwrap_or(0);
            let mut indices = Vec::with_capacity(tails.len());
            indices.extend_from_slice(&tails[start..]);
            indices.extend_from_slice(&tails[..start]);
            rings.push(Ring {
                key,
                region: region_of(i0),
                corner,
                indices,
            });
        }
        rings
    };
    let mut traced: Vec<Ring> = crate::parallel::map_items((0..chunks).collect(), trace_chunk)
        .into_iter()
        .flatten()
        .collect();
    traced.sort_unstable_by_key(|r| r.key);
    traced.dedup_by_key(|r| r.key);
    let mut rings_of: Vec<Vec<Ring>> = (0..regions).map(|_| Vec::new()).collect();
    for ring in traced {
        rings_of[ring.region as usize].push(ring);
    }

    let assemble = |(region, mut rings): (usize, Vec<Ring>)| -> (Polygon, u32) {
        if rings.len() == 1 {
            let exterior = rings.pop().map(|r| r.indices).unwrap_or_default();
            let holes = Vec::new();
            return (Polygon { exterior, holes }, region as u32);
        }
        let outer = exterior_ring(&point, &rings);
        let mut holes: Vec<Vec<u32>> = rings.into_iter().map(|r| r.indices).collect();
        let exterior = holes.swap_remove(outer);
        sort_by_ring(&mut holes, |h| h);
        (Polygon { exterior, holes }, region as u32)
    };
    let nonempty: Vec<(usize, Vec<Ring>)> = rings_of
        .into_iter()
        .enumerate()
        .filter(|(_, rings)| !rings.is_empty())
        .collect();
    let mut out: Vec<(Polygon, u32)> = crate::parallel::map_items(nonempty, assemble);
    sort_by_ring(&mut out, |(p, _)| &p.exterior);
    let mut polygon_of_region = vec![NONE; regions];
    for (k, (_, region)) in out.iter().enumerate() {
        polygon_of_region[*region as usize] = k as u32;
    }
    (out.into_iter().map(|(p, _)| p).collect(), polygon_of_region)
}

/// One traced ring: its smallest boundary index (its key), its region, where it leaves its
/// lexicographically smallest vertex (`[vertex, next vertex]`), and its input indices.
struct Ring {
    key: u32,
    region: u32,
    corner: [u32; 2],
    indices: Vec<u32>,
}

/// Sorts `items` in their `Ord` order, which starts with the ring `ring` gives: by the
/// ring's first two indices (kept beside the items, so most comparisons read no ring), and
/// by the whole items only where those tie. Tens of thousands of holes in one region made
/// the plain sort — a pointer chase per comparison — a large part of a new α.
fn sort_by_ring<T: Ord>(items: &mut Vec<T>, ring: impl Fn(&T) -> &Vec<u32>) {
    let start = |r: &Vec<u32>| {
        (u64::from(r.first().copied().unwrap_or(0)) << 32)
            | u64::from(r.get(1).copied().unwrap_or(0))
    };
    let mut keyed: Vec<(u64, u32)> = items
        .iter()
        .enumerate()
        .map(|(i, item)| (start(ring(item)), i as u32))
        .collect();
    keyed.sort_unstable_by(|a, b| {
        a.0.cmp(&b.0)
            .then_with(|| items[a.1 as usize].cmp(&items[b.1 as usize]))
    });
    let mut slots: Vec<Option<T>> = std::mem::take(items).into_iter().map(Some).collect();
    *items = keyed
        .iter()
        .filter_map(|&(_, i)| slots[i as usize].take())
        .collect();
}

/// Which of a region's rings is its exterior: the one leaving the region's lexicographically
/// smallest vertex in the most clockwise direction (several rings leave it at a pinch).
fn exterior_ring(point: &impl Fn(u32) -> [f64; 2], rings: &[Ring]) -> usize {
    let lex = |v: u32| {
        let p = point(v);
        (p[0], p[1])
    };
    let mut lowest = rings[0].corner[0];
    for ring in rings {
        if lex(ring.corner[0]) < lex(lowest) {
            lowest = ring.corner[0];
        }
    }
    let origin = point(lowest);
    let mut best: Option<(usize, u32)> = None;
    for (i, ring) in rings.iter().enumerate() {
        let [tail, head] = ring.corner;
        if tail != lowest {
            continue;
        }
        best = match best {
            // All directions from the lowest vertex lie in a half-plane, where "clockwise
            // of" is a strict order decided by an exact orientation.
            Some((_, b)) if orientation(origin, point(head), point(b)) <= 0.0 => best,
            _ => Some((i, head)),
        };
    }
    best.map_or(0, |(i, _)| i)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{generate, Alpha, AlphaShape, Class, Mode};

    /// Given only part of the boundary (against the contract), the tracing still ends and
    /// does not panic, whatever rings come out; given all of it, the shape's polygons.
    #[test]
    fn an_incomplete_boundary_ends() {
        let family = AlphaShape::new(&generate::uniform(3000, 4)).unwrap();
        let (t, alpha) = (family.triangulation(), Alpha::radius(0.012).unwrap());
        let c = family.classify(alpha, Mode::Regularized);
        let interior: Vec<bool> = c.triangles.iter().map(|&k| k == Class::Interior).collect();
        let (region, n) = regions(t, &interior);
        let boundary: Vec<u32> = (0..t.edges().len() as u32)
            .filter(|&e| c.edges[e as usize] == Class::Regular)
            .map(|e| {
                let [l, r] = t.edge_triangles()[e as usize];
                half_edge_of(
                    t,
                    if l != NONE && interior[l as usize] {
                        l
                    } else {
                        r
                    },
                    e,
                )
            })
            .collect();
        let shape = family.at(alpha, Mode::Regularized);
        assert!(shape.regions > 1 && shape.holes > 0);
        assert_eq!(polygons(t, &region, n, &boundary), shape.polygons);
        for keep in [2, 3, 7] {
            let part: Vec<u32> = boundary.iter().copied().step_by(keep).collect();
            let _ = polygons(t, &region, n, &part);
        }
    }
}
