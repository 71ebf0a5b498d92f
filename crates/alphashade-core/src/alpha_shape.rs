//! [`AlphaShape`]: the whole family of α-shapes of a point set (CGAL's model: every simplex
//! knows the α at which it enters), queried at any α without redoing the triangulation or
//! the filtration.

use crate::alpha::Alpha;
use crate::area_filter::AreaFilter;
use crate::classification::{Classification, Mode};
use crate::disks::{self, DiskUnion};
use crate::error::Result;
use crate::filtration::Filtration;
use crate::mesh::Mesh;
use crate::mesh_options::MeshOptions;
use crate::shape::Shape;
use crate::topology::{self, OptimalAlpha, PersistencePair};
use crate::triangulation::Triangulation;

/// The α-filtration of a point set: build once, then ask for the shape at any α.
///
/// ```
/// use alphashade_core::{Alpha, AlphaShape, Mode};
/// // A unit square with its centre.
/// let points = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.5, 0.5]];
/// let family = AlphaShape::new(&points).unwrap();
/// let shape = family.at(Alpha::radius(1.0).unwrap(), Mode::Regularized);
/// assert_eq!(shape.triangles.len(), 4);
/// assert!((shape.area - 1.0).abs() < 1e-15);
/// assert_eq!(shape.polygons[0].exterior, vec![0, 1, 2, 3]);
/// // Below the smallest circumradius (0.5) nothing is left in this mode.
/// assert!(family.at(Alpha::radius(0.4).unwrap(), Mode::Regularized).triangles.is_empty());
/// ```
#[derive(Debug)]
pub struct AlphaShape {
    triangulation: Triangulation,
    filtration: Filtration,
}

impl AlphaShape {
    /// Triangulates `points` (input order; duplicates merged) and computes the filtration.
    pub fn new(points: &[[f64; 2]]) -> Result<Self> {
        Ok(Self::from_triangulation(Triangulation::new(points)?))
    }

    /// Computes the filtration of an existing triangulation.
    pub fn from_triangulation(triangulation: Triangulation) -> Self {
        let filtration = Filtration::new(&triangulation);
        AlphaShape {
            triangulation,
            filtration,
        }
    }

    /// The triangulation.
    pub fn triangulation(&self) -> &Triangulation {
        &self.triangulation
    }

    /// The filtration values.
    pub fn filtration(&self) -> &Filtration {
        &self.filtration
    }

    /// The class of every simplex at `alpha`.
    pub fn classify(&self, alpha: Alpha, mode: Mode) -> Classification {
        Classification::new(&self.triangulation, &self.filtration, alpha, mode)
    }

    /// The α-shape at `alpha` in `mode`.
    pub fn at(&self, alpha: Alpha, mode: Mode) -> Shape {
        let c = self.classify(alpha, mode);
        Shape::from_classification(&self.triangulation, &c, alpha, mode)
    }

    /// The regularized α-shape at `alpha` with small holes filled and small regions dropped
    /// (see [`AreaFilter`]); an error in GENERAL mode.
    pub fn at_filtered(&self, alpha: Alpha, mode: Mode, filter: &AreaFilter) -> Result<Shape> {
        self.at_with(alpha, mode, filter, &MeshOptions::default())
    }

    /// The regularized α-shape at `alpha` after the area filter, then the mesh options
    /// (see [`MeshOptions`]): the shape whose triangles are [`Self::mesh`]'s, with its
    /// polygons, measures and Betti numbers. An error in GENERAL mode unless both change
    /// nothing.
    ///
    /// ```
    /// use alphashade_core::{area_filter::AreaFilter, Alpha, AlphaShape, MeshOptions, Mode};
    /// let points = alphashade_core::generate::clusters(2000, 3, 0.1, 1);
    /// let family = AlphaShape::new(&points).unwrap();
    /// let alpha = Alpha::radius(0.03).unwrap();
    /// let one = MeshOptions { largest_region_only: true, ..Default::default() };
    /// let shape = family.at_with(alpha, Mode::Regularized, &AreaFilter::default(), &one).unwrap();
    /// assert_eq!(shape.regions, 1);
    /// ```
    pub fn at_with(
        &self,
        alpha: Alpha,
        mode: Mode,
        filter: &AreaFilter,
        mesh: &MeshOptions,
    ) -> Result<Shape> {
        let mut c = self.classify(alpha, mode);
        c.filter_areas(&self.triangulation, mode, filter)?;
        c.apply_mesh_options(&self.triangulation, &self.filtration, mode, mesh)?;
        Ok(Shape::from_classification(
            &self.triangulation,
            &c,
            alpha,
            mode,
        ))
    }

    /// The REGULARIZED α-shape at `alpha` as a triangle mesh, after the BurstTriangulator-style
    /// `options` (see [`MeshOptions`]).
    ///
    /// ```
    /// use alphashade_core::{Alpha, AlphaShape, MeshOptions};
    /// let points = alphashade_core::generate::clusters(2000, 3, 0.1, 1);
    /// let family = AlphaShape::new(&points).unwrap();
    /// let options = MeshOptions { largest_region_only: true, ..Default::default() };
    /// let mesh = family.mesh(Alpha::radius(0.03).unwrap(), &options).unwrap();
    /// assert_eq!(mesh.regions, 1);
    /// assert!(mesh.triangle_regions.iter().all(|&r| r == 0));
    /// ```
    pub fn mesh(&self, alpha: Alpha, options: &MeshOptions) -> Result<Mesh> {
        let mut c = self.classify(alpha, Mode::Regularized);
        c.apply_mesh_options(
            &self.triangulation,
            &self.filtration,
            Mode::Regularized,
            options,
        )?;
        Ok(Mesh::from_classification(&self.triangulation, &c))
    }

    /// The ascending distinct positive critical **radii** at which the shape in `mode`
    /// changes: GENERAL, the triangle and edge values; REGULARIZED, the triangle values.
    /// Values that differ by no more than 4 ulps are one value (exactly equal values, such
    /// as the two triangles of a cocircular square, come out of the circumradius formula as
    /// neighbouring doubles).
    pub fn spectrum(&self, mode: Mode) -> Vec<f64> {
        self.filtration.spectrum(mode)
    }

    /// Persistence pairs (dimensions 0 and 1) of the GENERAL filtration, as radii.
    pub fn persistence(&self) -> Vec<PersistencePair> {
        topology::persistence(&self.triangulation, &self.filtration)
    }

    /// The automatic α values: every point covered, and one region.
    pub fn optimal_alpha(&self) -> OptimalAlpha {
        topology::optimal_alpha(&self.triangulation, &self.filtration)
    }

    /// The smallest α at which the regularized shape covers every point in at most `k`
    /// regions (`None` if it never does).
    pub fn optimal_alpha_for_components(&self, k: usize) -> Option<Alpha> {
        topology::optimal_alpha_for_components(&self.triangulation, &self.filtration, k)
    }

    /// Area and perimeter of the union of the disks of radius `alpha` (as a radius) around
    /// the points, exact by inclusion–exclusion over the α-complex (see [`disks`]).
    ///
    /// ```
    /// use alphashade_core::{Alpha, AlphaShape};
    /// let family = AlphaShape::new(&[[0.0, 0.0], [10.0, 0.0]]).unwrap();
    /// // Disjoint disks: the complex has no edge.
    /// let union = family.union_of_disks(Alpha::radius(1.0).unwrap());
    /// assert!((union.area - 2.0 * std::f64::consts::PI).abs() < 1e-15);
    /// assert_eq!(union.edges, 0);
    /// ```
    pub fn union_of_disks(&self, alpha: Alpha) -> DiskUnion {
        disks::union_of_disks(&self.triangulation, &self.filtration, alpha)
    }

    /// Heap memory held by the triangulation and filtration, in bytes.
    pub fn heap_bytes(&self) -> usize {
        self.triangulation.heap_bytes() + self.filtration.heap_bytes()
    }
}
