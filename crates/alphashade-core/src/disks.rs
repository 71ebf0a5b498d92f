//! The union of disks of radius `r` around the points (Edelsbrunner's survey §5; "The union
//! of balls and its dual shape", 1995): its area and perimeter by inclusion–exclusion over
//! the α-complex at `r`.
//!
//! The α-complex at `r` is the nerve of the disks clipped to their Voronoi cells, so the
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
//! terms integrate the three boundary arcs of `D_i ∩ D_j ∩ D_k` with Green's theorem.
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
    /// The disks' radius `r`.
    pub radius: f64,
    /// Area of the union.
    pub area: f64,
    /// Length of the union's boundary (outer boundary and the boundaries of its holes).
    pub perimeter: f64,
    /// Disks (distinct points: duplicates are one disk).
    pub vertices: usize,
    /// Edges of the α-complex at `r`: pairs of overlapping Voronoi-clipped disks.
    pub edges: usize,
    /// Triangles of the α-complex at `r`.
    pub triangles: usize,
}

/// The union of the disks of radius `alpha` (as a radius) around the vertices of `t`.
/// An infinite radius covers the plane: infinite area, no boundary.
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
    let r = alpha.as_radius();
    let r2 = alpha.as_squared();
    let vertices = t.vertices();
    if r2.is_infinite() {
        return DiskUnion {
            radius: r,
            area: f64::INFINITY,
            perimeter: 0.0,
            vertices: vertices.len(),
            edges: f.edge_squared().len(),
            triangles: f.triangle_squared().len(),
        };
    }
    let mut area = CompensatedSum::default();
    let mut perimeter = CompensatedSum::default();
    area.add(vertices.len() as f64 * PI * r * r);
    perimeter.add(vertices.len() as f64 * 2.0 * PI * r);

    let mut edges = 0;
    for (e, &[a, b]) in t.edges().iter().enumerate() {
        if f.edge_squared()[e] > r2 {
            continue;
        }
        edges += 1;
        let d = distance(vertices[a as usize], vertices[b as usize]);
        let half_angle = inside_half_angle(d, r);
        // The lens: two circular segments of angle 2·half_angle.
        area.add(-r * r * (2.0 * half_angle - (2.0 * half_angle).sin()));
        // Each circle loses its arc inside the other disk.
        perimeter.add(-2.0 * (2.0 * half_angle * r));
    }

    let mut triangles = 0;
    for (i, tri) in t.triangles().iter().enumerate() {
        if f.triangle_squared()[i] > r2 {
            continue;
        }
        triangles += 1;
        let (a, l) = triple_intersection(tri.map(|v| vertices[v as usize]), r);
        area.add(a);
        perimeter.add(l);
    }

    DiskUnion {
        radius: r,
        area: area.value(),
        perimeter: perimeter.value(),
        vertices: vertices.len(),
        edges,
        triangles,
    }
}

fn distance(a: [f64; 2], b: [f64; 2]) -> f64 {
    (b[0] - a[0]).hypot(b[1] - a[1])
}

/// Half the angle, seen from a circle's centre, of its arc inside an equal disk whose
/// centre is `d` away (`d ≤ 2r` in the complex; clamped against rounding).
fn inside_half_angle(d: f64, r: f64) -> f64 {
    (d / (2.0 * r)).clamp(0.0, 1.0).acos()
}

/// Area and boundary length of `D_a ∩ D_b ∩ D_c` for disks of radius `r` centred at the
/// corners of a triangle whose circumradius is at most `r` (so the intersection holds the
/// circumcentre and is not empty).
///
/// The boundary is made of the arcs of each circle inside the two other disks; on circle
/// `i`, the arc inside disk `j` is the angular interval of half-width `acos(d/2r) ≤ π/2`
/// around the direction to `j`, so the arc inside both is the intersection of two
/// intervals shorter than π: one interval or none. Green's theorem over the arcs,
/// traversed counter-clockwise, gives the area.
fn triple_intersection(corners: [[f64; 2]; 3], r: f64) -> (f64, f64) {
    // Relative to one corner: the area does not depend on the origin, and small
    // coordinates keep the Green terms from cancelling.
    let o = corners[0];
    let c = corners.map(|p| [p[0] - o[0], p[1] - o[1]]);
    let mut area = 0.0;
    let mut length = 0.0;
    for i in 0..3 {
        let (j, k) = ((i + 1) % 3, (i + 2) % 3);
        let toward = |m: usize| {
            let d = [c[m][0] - c[i][0], c[m][1] - c[i][1]];
            (d[1].atan2(d[0]), inside_half_angle(d[0].hypot(d[1]), r))
        };
        let (phi_j, h_j) = toward(j);
        let (phi_k, h_k) = toward(k);
        // Angles relative to the direction of j; δ in (−π, π].
        let mut delta = phi_k - phi_j;
        if delta > PI {
            delta -= 2.0 * PI;
        } else if delta <= -PI {
            delta += 2.0 * PI;
        }
        let lo = (-h_j).max(delta - h_k);
        let hi = h_j.min(delta + h_k);
        if hi <= lo {
            continue;
        }
        let (t1, t2) = (phi_j + lo, phi_j + hi);
        let [cx, cy] = c[i];
        // ½ ∮ (x dy − y dx) along x = cx + r cos θ, y = cy + r sin θ.
        area += 0.5
            * (r * r * (t2 - t1) + r * cx * (t2.sin() - t1.sin()) - r * cy * (t2.cos() - t1.cos()));
        length += r * (t2 - t1);
    }
    (area, length)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reuleaux_triangle_is_the_triple_intersection_of_an_equilateral_triangle() {
        let s = 2.0;
        let corners = [[0.0, 0.0], [s, 0.0], [s / 2.0, s * 3f64.sqrt() / 2.0]];
        let (area, length) = triple_intersection(corners, s);
        assert!((area - (PI - 3f64.sqrt()) * s * s / 2.0).abs() < 1e-14);
        assert!((length - PI * s).abs() < 1e-14);
    }

    #[test]
    fn a_disk_containing_the_other_two_s_lens_contributes_no_arc() {
        // c is near the middle of ab: disk c covers the lens of a and b, so the triple
        // intersection is that lens.
        let r = 1.0;
        let corners = [[-0.9, 0.0], [0.9, 0.0], [0.0, 0.05]];
        let (area, length) = triple_intersection(corners, r);
        let h = inside_half_angle(1.8, r);
        let lens = r * r * (2.0 * h - (2.0 * h).sin());
        assert!((area - lens).abs() < 1e-14, "{area} vs {lens}");
        assert!((length - 4.0 * h * r).abs() < 1e-14);
    }
}
