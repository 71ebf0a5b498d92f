//! Cocircular points: the triangulation made CGAL's, where the Delaunay condition alone
//! leaves a choice (four or more points on one circle, every square of a grid).

use super::build::start_at_smallest;
use super::spatial_order::order_by;
use super::{Triangulation, NONE};
use crate::parallel;

impl Triangulation {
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
    pub(super) fn resolve_cocircular(&mut self) -> bool {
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
    pub(super) fn canonical_order(&mut self) {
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
        self.find_edges();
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

pub(super) fn coord(p: [f64; 2]) -> robust::Coord<f64> {
    robust::Coord { x: p[0], y: p[1] }
}

/// CGAL's perturbed `side_of_oriented_circle(p0, p1, p2, p) == ON_POSITIVE_SIDE` for
/// counter-clockwise `p0 p1 p2` and `p` exactly on their circle: the points are ranked
/// lexicographically (x, then y) and the leading non-zero minor of the perturbed
/// determinant decides (CGAL `Delaunay_triangulation_2.h`).
pub(super) fn perturbed_in_circle(p0: [f64; 2], p1: [f64; 2], p2: [f64; 2], p: [f64; 2]) -> bool {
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
