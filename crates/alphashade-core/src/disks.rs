//! The union of disks of radius `r` around the points (Edelsbrunner's survey §5; "The union
//! of balls and its dual shape", 1995): its area and perimeter by inclusion–exclusion over
//! the α-complex at `r`. For weighted points the disks differ: at `A` point `i`'s has
//! squared radius `wᵢ + A`, and the weighted α-complex at `A` is their nerve.
//!
//! The α-complex at `r` is the nerve of the disks clipped to their Voronoi (power) cells, so the
//! short inclusion–exclusion formula over its simplices is exact — no sampling, no
//! arrangement:
//!
//! ```text
//! area(∪ D) = Σ_vertices |D_i| − Σ_edges |D_i ∩ D_j| + Σ_triangles |D_i ∩ D_j ∩ D_k|
//! ```
//!
//! and the same with boundary lengths for the perimeter: circle `i` contributes its length,
//! minus its arcs inside each neighbour in the complex, plus its arcs inside each pair of
//! neighbours that span a triangle of the complex. Pair terms are lens formulas; the triple
//! terms integrate the boundary arcs of `D_i ∩ D_j ∩ D_k` with Green's theorem.
//! The sums are compensated.
//!
//! ```
//! use alphashade_core::{Alpha, AlphaShape};
//! // Two unit disks whose centres are one radius apart.
//! let family = AlphaShape::new(&[[0.0, 0.0], [1.0, 0.0]]).unwrap();
//! let union = family.union_of_disks(Alpha::radius(1.0).unwrap());
//! let lens = 2.0 * std::f64::consts::PI / 3.0 - 3f64.sqrt() / 2.0;
//! assert!((union.area - (2.0 * std::f64::consts::PI - lens)).abs() < 1e-14);
//! assert!((union.perimeter - 8.0 * std::f64::consts::PI / 3.0).abs() < 1e-14);
//! assert_eq!((union.edges, union.triangles), (1, 0));
//! ```

use std::f64::consts::PI;

use crate::alpha::Alpha;
use crate::filtration::Filtration;
use crate::measure::CompensatedSum;
use crate::triangulation::Triangulation;

/// Area and perimeter of the union of the disks of one radius around the points.
///
/// ```
/// use alphashade_core::{Alpha, AlphaShape};
/// use std::f64::consts::PI;
/// let union = AlphaShape::new(&[[0.0, 0.0]]).unwrap().union_of_disks(Alpha::radius(2.0).unwrap());
/// assert_eq!((union.radius, union.vertices, union.edges, union.triangles), (2.0, 1, 0, 0));
/// assert!((union.area - 4.0 * PI).abs() < 1e-14);
/// assert!((union.perimeter - 4.0 * PI).abs() < 1e-14);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DiskUnion {
    /// The disks' radius `r` (a weighted family's disks have radii `√(wᵢ + A)`: see
    /// `squared`).
    pub radius: f64,
    /// The α as a squared value: `r²`, or for weighted points the `A` of every disk's
    /// squared radius `wᵢ + A`.
    pub squared: f64,
    /// Area of the union.
    pub area: f64,
    /// Length of the union's boundary (outer boundary and the boundaries of its holes).
    pub perimeter: f64,
    /// Disks (distinct points: duplicates are one disk; of weighted points, those in the
    /// complex at `A` — the others are covered by their neighbours').
    pub vertices: usize,
    /// Edges of the α-complex at `r`: pairs of overlapping Voronoi-clipped disks.
    pub edges: usize,
    /// Triangles of the α-complex at `r`.
    pub triangles: usize,
}

/// The union of the disks of radius `alpha` (as a radius) around the vertices of `t` — of a
/// weighted `t`, the disks of squared radius `wᵢ + A` (`A = alpha.as_squared()`). An
/// infinite radius covers the plane: infinite area, no boundary.
///
/// ```
/// use alphashade_core::{internals::disks::union_of_disks, Alpha, internals::filtration::Filtration, Triangulation};
/// let t = Triangulation::new(&[[0.0, 0.0], [1.0, 0.0], [0.5, 0.8]]).unwrap();
/// let f = Filtration::new(&t);
/// let apart = union_of_disks(&t, &f, Alpha::radius(0.1).unwrap()); // three separate disks
/// assert_eq!(apart.edges, 0);
/// assert!((apart.area - 3.0 * std::f64::consts::PI * 0.01).abs() < 1e-15);
/// let plane = union_of_disks(&t, &f, Alpha::radius(f64::INFINITY).unwrap());
/// assert_eq!((plane.area, plane.perimeter), (f64::INFINITY, 0.0));
/// ```
pub fn union_of_disks(t: &Triangulation, f: &Filtration, alpha: Alpha) -> DiskUnion {
    let (r, a) = (alpha.as_radius(), alpha.as_squared());
    let vertices = t.vertices();
    if a.is_infinite() {
        return DiskUnion {
            radius: r,
            squared: a,
            area: f64::INFINITY,
            perimeter: 0.0,
            vertices: vertices.len(),
            edges: f.edge_squared().len(),
            triangles: f.triangle_squared().len(),
        };
    }
    // Each disk's radius: the α's, or √(wᵢ + A).
    let radius = |v: u32| match t.weights() {
        None => r,
        Some(w) => (w[v as usize] + a).max(0.0).sqrt(),
    };
    let mut area = CompensatedSum::default();
    let mut perimeter = CompensatedSum::default();
    let mut disks = 0;
    for v in 0..vertices.len() {
        if f.vertex_value(v) <= a {
            disks += 1;
            let r = radius(v as u32);
            area.add(PI * r * r);
            perimeter.add(2.0 * PI * r);
        }
    }

    let mut edges = 0;
    for (e, &[p, q]) in t.edges().iter().enumerate() {
        if f.edge_squared()[e] > a {
            continue;
        }
        edges += 1;
        let d = distance(vertices[p as usize], vertices[q as usize]);
        let (rp, rq) = (radius(p), radius(q));
        let (hp, hq) = (inside_half_angle(d, rp, rq), inside_half_angle(d, rq, rp));
        // The lens: a circular segment of each disk, of angle 2·h.
        area.add(-segment(rp, hp) - segment(rq, hq));
        // Each circle loses its arc inside the other disk.
        perimeter.add(-2.0 * (hp * rp + hq * rq));
    }

    let mut triangles = 0;
    for (i, tri) in t.triangles().iter().enumerate() {
        if f.triangle_squared()[i] > a {
            continue;
        }
        triangles += 1;
        let corners = tri.map(|v| vertices[v as usize]);
        let (area_in, length) = triple_intersection(corners, tri.map(radius));
        area.add(area_in);
        perimeter.add(length);
    }

    DiskUnion {
        radius: r,
        squared: a,
        area: area.value(),
        perimeter: perimeter.value(),
        vertices: disks,
        edges,
        triangles,
    }
}

fn distance(a: [f64; 2], b: [f64; 2]) -> f64 {
    (b[0] - a[0]).hypot(b[1] - a[1])
}

/// The area of the circular segment of a disk of radius `r` cut off by a chord seen at
/// angle `2h` from its centre (`h` up to π: more than half the disk).
fn segment(r: f64, h: f64) -> f64 {
    0.5 * r * r * (2.0 * h - (2.0 * h).sin())
}

/// Half the angle, seen from the centre of a circle of radius `r`, of its arc inside a disk
/// of radius `other` whose centre is `d` away: 0 when they do not meet, π when the disk
/// holds the whole circle (clamped against rounding).
fn inside_half_angle(d: f64, r: f64, other: f64) -> f64 {
    if r == 0.0 {
        return 0.0; // a disc shrunk to its centre (A = −w) has no boundary to cover
    }
    // (d² + r² − other²) / 2dr, written so equal radii give d / 2r exactly (r² − other²
    // would drop a tiny d² against r²).
    (d / (2.0 * r) + (r - other) * (r + other) / (2.0 * d * r))
        .clamp(-1.0, 1.0)
        .acos()
}

/// Area and boundary length of `D_a ∩ D_b ∩ D_c` for disks of radii `radii` centred at the
/// corners of a triangle of the complex (so the intersection is not empty).
///
/// The boundary is made of the arcs of each circle inside the two other disks; on circle
/// `i`, the arc inside disk `j` is the angular interval of half-width `h_ij` around the
/// direction to `j`, so the arc inside both is the intersection of two intervals: none, one
/// or (disks of different radii) two pieces. Green's theorem over the arcs, traversed
/// counter-clockwise, gives the area.
fn triple_intersection(corners: [[f64; 2]; 3], radii: [f64; 3]) -> (f64, f64) {
    // Relative to one corner: the area does not depend on the origin, and small
    // coordinates keep the Green terms from cancelling.
    let o = corners[0];
    let c = corners.map(|p| [p[0] - o[0], p[1] - o[1]]);
    let mut area = 0.0;
    let mut length = 0.0;
    for i in 0..3 {
        let (j, k) = ((i + 1) % 3, (i + 2) % 3);
        let r = radii[i];
        let toward = |m: usize| {
            let d = [c[m][0] - c[i][0], c[m][1] - c[i][1]];
            (
                d[1].atan2(d[0]),
                inside_half_angle(d[0].hypot(d[1]), r, radii[m]),
            )
        };
        let [cx, cy] = c[i];
        for (t1, t2) in arcs_in_both(toward(j), toward(k)) {
            // ½ ∮ (x dy − y dx) along x = cx + r cos θ, y = cy + r sin θ.
            area += 0.5
                * (r * r * (t2 - t1) + r * cx * (t2.sin() - t1.sin())
                    - r * cy * (t2.cos() - t1.cos()));
            length += r * (t2 - t1);
        }
    }
    (area, length)
}

/// The pieces `(from, to)` of the intersection of two arcs of a circle, each given as
/// (direction, half-width ≤ π).
fn arcs_in_both((phi_j, h_j): (f64, f64), (phi_k, h_k): (f64, f64)) -> Vec<(f64, f64)> {
    if h_j >= PI && h_k >= PI {
        return vec![(phi_j - PI, phi_j + PI)];
    }
    if h_k >= PI {
        return vec![(phi_j - h_j, phi_j + h_j)];
    }
    if h_j >= PI {
        return vec![(phi_k - h_k, phi_k + h_k)];
    }
    // Angles relative to the direction of j; δ in (−π, π]. Both arcs are shorter than the
    // circle: the copies of k's a turn apart meet j's in disjoint pieces.
    let mut delta = phi_k - phi_j;
    if delta > PI {
        delta -= 2.0 * PI;
    } else if delta <= -PI {
        delta += 2.0 * PI;
    }
    [-2.0 * PI, 0.0, 2.0 * PI]
        .into_iter()
        .filter_map(|turn| {
            let lo = (-h_j).max(delta + turn - h_k);
            let hi = h_j.min(delta + turn + h_k);
            (hi > lo).then_some((phi_j + lo, phi_j + hi))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reuleaux_triangle_is_the_triple_intersection_of_an_equilateral_triangle() {
        let s = 2.0;
        let corners = [[0.0, 0.0], [s, 0.0], [s / 2.0, s * 3f64.sqrt() / 2.0]];
        let (area, length) = triple_intersection(corners, [s; 3]);
        assert!((area - (PI - 3f64.sqrt()) * s * s / 2.0).abs() < 1e-14);
        assert!((length - PI * s).abs() < 1e-14);
    }

    #[test]
    fn a_disk_containing_the_other_two_s_lens_contributes_no_arc() {
        // c is near the middle of ab: disk c covers the lens of a and b, so the triple
        // intersection is that lens.
        let r = 1.0;
        let corners = [[-0.9, 0.0], [0.9, 0.0], [0.0, 0.05]];
        let (area, length) = triple_intersection(corners, [r; 3]);
        let h = inside_half_angle(1.8, r, r);
        let lens = 2.0 * segment(r, h);
        assert!((area - lens).abs() < 1e-14, "{area} vs {lens}");
        assert!((length - 4.0 * h * r).abs() < 1e-14);
    }
}
