//! The plateaus of the regularized shape: the intervals of radius over which its regions
//! and its cycles (b1) stay the same — the answer to "which α?". A long plateau (long in log radius:
//! the same shape from r to 3r is more stable than from 10r to 11r) is a shape the data
//! holds at many scales; the longest with one region is the outline most users want.
//!
//! One sweep over the triangles in filtration order: the regions are the edge-connected
//! components of the triangles in (a union-find over triangles), b1 the first Betti number
//! of the union of the closed triangles (its vertex components, by a union-find over
//! vertices, less its Euler characteristic `V − E + T`). The polygons' holes equal b1 but
//! where a hole touches the outline or another hole at one vertex; figures of a shape are
//! best taken from the shape at the plateau's middle.

use crate::alpha::{covering_radius, Alpha};
use crate::filtration::{Filtration, Simplex};
use crate::triangulation::{Triangulation, NONE};
use crate::union_find::DisjointSets;

/// An interval of radius `[from_radius, to_radius)` over which the regularized shape keeps
/// its regions and its b1 (`to_radius` is `+∞` for the last: the convex hull).
///
/// ```
/// use alphashade_core::AlphaShape;
/// let family = AlphaShape::new(&alphashade_core::generate::annulus(2000, 0.5, 1.0, 1)).unwrap();
/// let plateaus = family.plateaus();
/// let last = plateaus.last().unwrap();
/// assert_eq!((last.regions, last.b1, last.to_radius), (1, 0, f64::INFINITY)); // the hull
/// // The ring: one region with its hole, over a long stretch of radii.
/// let ring = plateaus.iter().filter(|p| (p.regions, p.b1) == (1, 1)).max_by(|a, b| a.lifetime().total_cmp(&b.lifetime())).unwrap();
/// assert!(ring.to_radius / ring.from_radius > 2.0);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plateau {
    /// The smallest radius of the plateau (a critical radius: the shape steps here).
    pub from_radius: f64,
    /// The radius where the next plateau starts.
    pub to_radius: f64,
    /// Edge-connected components of the shape's triangles.
    pub regions: usize,
    /// The first Betti number of the union of the shape's triangles: its holes, a hole
    /// pinched at a vertex counted as the cycles it makes.
    pub b1: usize,
    /// Points on the shape's triangles (the others are left out).
    pub points: usize,
}

impl Plateau {
    /// The length in log radius, `ln(to / from)` (`+∞` for the last).
    ///
    /// ```
    /// let p = alphashade_core::Plateau { from_radius: 1.0, to_radius: std::f64::consts::E, regions: 1, b1: 0, points: 3 };
    /// assert!((p.lifetime() - 1.0).abs() < 1e-15);
    /// ```
    pub fn lifetime(&self) -> f64 {
        (self.to_radius / self.from_radius).ln()
    }

    /// Whether the plateau's shape takes in at least half of `unique_points`: the plateaus
    /// of a few early triangles can be long in log radius, but are no shape of the data.
    pub fn is_substantial(&self, unique_points: usize) -> bool {
        2 * self.points >= unique_points
    }

    /// The plateau of an outline among `plateaus` (ascending, as
    /// [`crate::AlphaShape::plateaus`] gives them): the longest with one region that takes
    /// in at least half the points, else the last (the convex hull).
    ///
    /// ```
    /// use alphashade_core::Plateau;
    /// let p = |from, to, regions, points| Plateau { from_radius: from, to_radius: to, regions, b1: 0, points };
    /// let plateaus = [p(0.1, 0.9, 1, 3), p(1.0, 2.0, 3, 9), p(2.0, 3.0, 1, 9), p(3.0, 9.0, 1, 10), p(9.0, f64::INFINITY, 1, 10)];
    /// assert_eq!(Plateau::outline(&plateaus, 10), Some(plateaus[3]));
    /// ```
    pub fn outline(plateaus: &[Plateau], unique_points: usize) -> Option<Plateau> {
        plateaus
            .iter()
            .filter(|p| {
                p.regions == 1 && p.to_radius.is_finite() && p.is_substantial(unique_points)
            })
            .max_by(|a, b| a.lifetime().total_cmp(&b.lifetime()))
            .or(plateaus.last())
            .copied()
    }

    /// A radius well inside the plateau: the geometric middle (its start for the last).
    ///
    /// ```
    /// let p = alphashade_core::Plateau { from_radius: 1.0, to_radius: 4.0, regions: 1, b1: 0, points: 3 };
    /// assert_eq!(p.middle().as_radius(), 2.0);
    /// ```
    pub fn middle(&self) -> Alpha {
        let r = if self.to_radius.is_finite() {
            (self.from_radius * self.to_radius).sqrt()
        } else {
            self.from_radius
        };
        Alpha::radius(r.max(self.from_radius)).expect("a non-negative radius")
    }
}

/// Every plateau of the regularized shape with at least one triangle, ascending.
pub fn plateaus(t: &Triangulation, f: &Filtration) -> Vec<Plateau> {
    let (nt, nv) = (t.triangles().len(), t.unique_points());
    let mut regions_of = DisjointSets::new(nt);
    let mut vertex_sets = DisjointSets::new(nv);
    let mut present = vec![false; nt];
    let mut vertex_seen = vec![false; nv];
    let mut edge_seen = vec![false; t.edges().len()];
    let (mut regions, mut components) = (0usize, 0usize);
    let (mut vertices, mut edges, mut triangles) = (0usize, 0usize, 0usize);
    let mut out: Vec<Plateau> = Vec::new();
    let order: Vec<(f64, u32)> = f
        .order()
        .iter()
        .filter_map(|&(v, s)| match s {
            Simplex::Triangle(tri) => Some((v, tri)),
            Simplex::Vertex(_) | Simplex::Edge(_) => None,
        })
        .collect();
    let mut i = 0;
    while i < order.len() {
        // A step: every triangle with this covering radius enters together (the values up
        // to the radius's own α²).
        let radius = covering_radius(order[i].0);
        let reach = Alpha::radius(radius).map_or(f64::INFINITY, |a| a.as_squared());
        while i < order.len() && order[i].0 <= reach {
            let tri = order[i].1;
            present[tri as usize] = true;
            triangles += 1;
            regions += 1;
            for &v in &t.triangles()[tri as usize] {
                if !vertex_seen[v as usize] {
                    vertex_seen[v as usize] = true;
                    vertices += 1;
                    components += 1;
                }
            }
            let [a, b, c] = t.triangles()[tri as usize];
            for (x, y) in [(a, b), (b, c)] {
                if vertex_sets.union(x, y).is_some() {
                    components -= 1;
                }
            }
            for &e in &t.triangle_edges()[tri as usize] {
                if !edge_seen[e as usize] {
                    edge_seen[e as usize] = true;
                    edges += 1;
                }
                for side in t.edge_triangles()[e as usize] {
                    if side != NONE
                        && side != tri
                        && present[side as usize]
                        && regions_of.union(tri, side).is_some()
                    {
                        regions -= 1;
                    }
                }
            }
            i += 1;
        }
        // b1 = b0 − χ, χ = V − E + T.
        let b1 = (components + edges) - (vertices + triangles);
        match out.last_mut() {
            Some(last) if (last.regions, last.b1) == (regions, b1) => last.points = vertices,
            previous => {
                if let Some(last) = previous {
                    last.to_radius = radius;
                }
                out.push(Plateau {
                    from_radius: radius,
                    to_radius: f64::INFINITY,
                    regions,
                    b1,
                    points: vertices,
                });
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use crate::{generate, AlphaShape, Mode};

    /// At the start and in the middle of every plateau, a shape has the plateau's regions
    /// and b1.
    #[test]
    fn plateaus_agree_with_shapes() {
        for points in [
            generate::annulus(1500, 0.5, 1.0, 3),
            generate::clusters(1200, 4, 0.05, 5),
            generate::uniform(800, 9),
        ] {
            let family = AlphaShape::new(&points).unwrap();
            let plateaus = family.plateaus();
            assert!(plateaus
                .windows(2)
                .all(|w| w[0].to_radius == w[1].from_radius));
            for p in plateaus.iter().step_by(7) {
                for alpha in [crate::Alpha::radius(p.from_radius).unwrap(), p.middle()] {
                    let shape = family.at(alpha, Mode::Regularized);
                    assert_eq!(shape.regions, p.regions, "{p:?}");
                    assert_eq!(shape.betti[1], p.b1, "{p:?}");
                    let mut covered: Vec<u32> = shape.triangles.iter().flatten().copied().collect();
                    covered.sort_unstable();
                    covered.dedup();
                    if alpha.as_radius() == p.from_radius {
                        assert!(covered.len() <= p.points);
                    }
                }
            }
        }
    }
}
