//! Hole and region control (MATLAB `alphaShape`'s `HoleThreshold` / `RegionThreshold`,
//! PostGIS `allow_holes`): fill the holes of the regularized shape whose area is below a
//! bound (or all of them), then drop the regions whose area is below another. Holes are the
//! bounded components of the complement, found by triangle adjacency like everything else.

use crate::classification::{Class, Classification, Mode};
use crate::error::{Error, Result};
use crate::geometry::orientation;
use crate::measure::CompensatedSum;
use crate::polygons;
use crate::triangulation::{Triangulation, NONE};
use crate::union_find::DisjointSets;

/// Area bounds for the regularized shape. The default changes nothing.
///
/// ```
/// use alphashade_core::{AreaFilter, Alpha, AlphaShape, Mode};
/// let points = alphashade_core::generate::annulus(2000, 0.5, 1.0, 1);
/// let family = AlphaShape::new(&points).unwrap();
/// let alpha = Alpha::radius(0.08).unwrap();
/// let no_holes = AreaFilter { fill_holes_below: f64::INFINITY, ..Default::default() };
/// assert_eq!(family.at(alpha, Mode::Regularized).holes, 1);
/// assert_eq!(family.at_filtered(alpha, Mode::Regularized, &no_holes).unwrap().holes, 0);
/// assert!(family.at_filtered(alpha, Mode::General, &no_holes).is_err()); // regularized only
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AreaFilter {
    /// Fill every hole of area below this (`f64::INFINITY`: no holes at all).
    pub fill_holes_below: f64,
    /// Then drop every region of area below this.
    pub drop_regions_below: f64,
}

impl Default for AreaFilter {
    fn default() -> Self {
        AreaFilter {
            fill_holes_below: 0.0,
            drop_regions_below: 0.0,
        }
    }
}

impl AreaFilter {
    /// True when it changes nothing.
    ///
    /// ```
    /// use alphashade_core::AreaFilter;
    /// assert!(AreaFilter::default().is_identity());
    /// assert!(!AreaFilter { drop_regions_below: 0.01, ..Default::default() }.is_identity());
    /// ```
    pub fn is_identity(&self) -> bool {
        self.fill_holes_below <= 0.0 && self.drop_regions_below <= 0.0
    }
}

fn triangle_area(t: &Triangulation, tri: usize) -> f64 {
    let [a, b, c] = t.triangle_points(tri as u32);
    0.5 * orientation(a, b, c)
}

impl Classification {
    /// Applies `filter` to a REGULARIZED classification: hole triangles become interior,
    /// dropped regions' triangles exterior, and the edges and vertices are classified again
    /// from their triangles (CGAL's rules by count).
    ///
    /// ```
    /// use alphashade_core::{AreaFilter, Alpha, AlphaShape, Mode, Shape};
    /// let points = alphashade_core::generate::annulus(2000, 0.5, 1.0, 1);
    /// let family = AlphaShape::new(&points).unwrap();
    /// let alpha = Alpha::radius(0.08).unwrap();
    /// let mut c = family.classify(alpha, Mode::Regularized);
    /// c.filter_areas(family.triangulation(), Mode::Regularized, &AreaFilter { fill_holes_below: f64::INFINITY, ..Default::default() }).unwrap();
    /// let filled = Shape::from_classification(family.triangulation(), &c, alpha, Mode::Regularized);
    /// assert_eq!((filled.holes, filled.betti), (0, [1, 0]));
    /// ```
    pub fn filter_areas(
        &mut self,
        t: &Triangulation,
        mode: Mode,
        filter: &AreaFilter,
    ) -> Result<()> {
        if filter.is_identity() {
            return Ok(());
        }
        if mode != Mode::Regularized {
            return Err(Error::Usage(
                "hole and region control applies to the regularized shape (--mode regularized)"
                    .into(),
            ));
        }
        if filter.fill_holes_below.is_nan() || filter.drop_regions_below.is_nan() {
            return Err(Error::Usage("area bounds must be numbers".into()));
        }
        let n = t.triangles().len();
        if filter.fill_holes_below > 0.0 {
            // Complement components: non-interior triangles and the outer face (id n),
            // joined across edges with no interior side.
            let mut sets = DisjointSets::new(n + 1);
            for sides in t.edge_triangles() {
                let [a, b] = sides.map(|s| if s == NONE { n as u32 } else { s });
                let open =
                    |s: u32| s as usize == n || self.triangles[s as usize] != Class::Interior;
                if open(a) && open(b) {
                    sets.union(a, b);
                }
            }
            let outer = sets.find(n as u32);
            let mut area = vec![CompensatedSum::default(); n + 1];
            for tri in 0..n {
                if self.triangles[tri] != Class::Interior {
                    let root = sets.find(tri as u32) as usize;
                    area[root].add(triangle_area(t, tri));
                }
            }
            for tri in 0..n {
                if self.triangles[tri] != Class::Interior {
                    let root = sets.find(tri as u32);
                    if root != outer && area[root as usize].value() < filter.fill_holes_below {
                        self.triangles[tri] = Class::Interior;
                    }
                }
            }
        }
        if filter.drop_regions_below > 0.0 {
            let interior: Vec<bool> = self
                .triangles
                .iter()
                .map(|&k| k == Class::Interior)
                .collect();
            let (region, regions) = polygons::regions(t, &interior);
            let mut area = vec![CompensatedSum::default(); regions];
            for tri in 0..n {
                if region[tri] != NONE {
                    area[region[tri] as usize].add(triangle_area(t, tri));
                }
            }
            for tri in 0..n {
                if region[tri] != NONE
                    && area[region[tri] as usize].value() < filter.drop_regions_below
                {
                    self.triangles[tri] = Class::Exterior;
                }
            }
        }
        self.reclassify_from_triangles(t);
        Ok(())
    }

    /// Edge and vertex classes of the regularized shape from the triangle classes alone.
    pub(crate) fn reclassify_from_triangles(&mut self, t: &Triangulation) {
        let interior = |s: u32| s != NONE && self.triangles[s as usize] == Class::Interior;
        let edges: Vec<Class> = t
            .edge_triangles()
            .iter()
            .map(|s| match interior(s[0]) as u8 + interior(s[1]) as u8 {
                2 => Class::Interior,
                1 => Class::Regular,
                _ => Class::Exterior,
            })
            .collect();
        let v = t.unique_points();
        let (mut inside, mut around, mut hull) = (vec![0u32; v], vec![0u32; v], vec![false; v]);
        for (tri, corners) in t.triangles().iter().enumerate() {
            for &c in corners {
                around[c as usize] += 1;
                if self.triangles[tri] == Class::Interior {
                    inside[c as usize] += 1;
                }
            }
        }
        for (ab, sides) in t.edges().iter().zip(t.edge_triangles()) {
            if sides.contains(&NONE) {
                hull[ab[0] as usize] = true;
                hull[ab[1] as usize] = true;
            }
        }
        self.vertices = (0..v)
            .map(|x| match (inside[x], hull[x] || inside[x] < around[x]) {
                (0, _) => Class::Exterior,
                (_, true) => Class::Regular,
                (_, false) => Class::Interior,
            })
            .collect();
        self.edges = edges;
    }
}
