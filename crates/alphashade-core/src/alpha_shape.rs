//! [`AlphaShape`]: the whole family of α-shapes of a point set (CGAL's model: every simplex
//! knows the α at which it enters), queried at any α without redoing the triangulation or
//! the filtration. Every shape comes out of one pipeline — classes from a [`Classifier`],
//! then the area filter and mesh options, then the assembly — whether the CPU or a GPU
//! classified ([`AlphaShape::shape_with`]).

use crate::alpha::Alpha;
use crate::area_filter::AreaFilter;
use crate::batch::Batch;
use crate::classification::{Classification, Classifier, Cpu, Mode};
use crate::disks::{self, DiskUnion};
use crate::error::{Error, Result};
use crate::filtration::Filtration;
use crate::mesh::Mesh;
use crate::mesh_options::MeshOptions;
use crate::plateau::{self, Plateau};
use crate::region_forest::RegionForest;
use crate::shape::{EdgeSource, Shape};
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
    /// The whole filtration's region forest, when asked for ([`Self::with_region_forest`]).
    forest: Option<RegionForest>,
}

impl AlphaShape {
    /// Triangulates `points` (input order; duplicates merged) and computes the filtration.
    ///
    /// ```
    /// use alphashade_core::AlphaShape;
    /// // The last point repeats the first: one vertex.
    /// let family = AlphaShape::new(&[[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [0.0, 0.0]]).unwrap();
    /// assert_eq!(family.triangulation().input_points(), 4);
    /// assert_eq!(family.triangulation().unique_points(), 3);
    /// assert_eq!(family.triangulation().triangles().len(), 1);
    /// assert!(AlphaShape::new(&[]).is_err());
    /// ```
    pub fn new(points: &[[f64; 2]]) -> Result<Self> {
        Self::from_triangulation(Triangulation::new(points)?)
    }

    /// The **weighted** α-shapes of `points` with `weights` (one each, any finite real): at
    /// the squared value `A` the disk of point `i` has squared radius `wᵢ + A` (CGAL's and
    /// GUDHI's α; [`Alpha::squared`] takes negative values). Built on the regular
    /// triangulation ([`Triangulation::weighted`]): points whose power cell is empty are
    /// hidden, and of identical positions the heaviest is kept. With all weights equal to
    /// `w` it is the unweighted family with every value shifted by `−w`.
    ///
    /// ```
    /// use alphashade_core::{Alpha, AlphaShape, Mode};
    /// let points = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.5, 0.5]];
    /// let family = AlphaShape::weighted(&points, &[0.75, 0.75, 0.75, 0.75, 0.0]).unwrap();
    /// // The light centre lies in the corners' power cells, not its own: hidden.
    /// assert_eq!(family.triangulation().hidden_vertices(), &[4]);
    /// // At A = −0.25 the corners' disks (r² = 0.75 + A) meet at the centre: the square.
    /// let shape = family.at(Alpha::squared(-0.25).unwrap(), Mode::Regularized);
    /// assert_eq!((shape.triangles.len(), shape.area), (2, 1.0));
    /// assert!(family.at(Alpha::squared(-0.3).unwrap(), Mode::Regularized).triangles.is_empty());
    /// // At A = −0.75 the disks have shrunk to points: they are in, as singular vertices.
    /// let points_only = family.at(Alpha::squared(-0.75).unwrap(), Mode::General);
    /// assert_eq!(points_only.singular_vertices, vec![0, 1, 2, 3]);
    /// assert!(family.at(Alpha::squared(-0.8).unwrap(), Mode::General).singular_vertices.is_empty());
    /// assert!(AlphaShape::weighted(&points, &[0.0; 4]).is_err()); // one weight a point
    /// ```
    pub fn weighted(points: &[[f64; 2]], weights: &[f64]) -> Result<Self> {
        Self::from_triangulation(Triangulation::weighted(points, weights)?)
    }

    /// True for a [weighted](Self::weighted) family.
    ///
    /// ```
    /// use alphashade_core::AlphaShape;
    /// let points = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]];
    /// assert!(!AlphaShape::new(&points).unwrap().is_weighted());
    /// assert!(AlphaShape::weighted(&points, &[1.0, 2.0, 3.0]).unwrap().is_weighted());
    /// ```
    pub fn is_weighted(&self) -> bool {
        self.triangulation.weights().is_some()
    }

    /// Computes the filtration of an existing triangulation.
    ///
    /// ```
    /// use alphashade_core::{Alpha, AlphaShape, Mode, Triangulation};
    /// let points = alphashade_core::generate::uniform(500, 1);
    /// let family = AlphaShape::from_triangulation(Triangulation::new(&points).unwrap()).unwrap();
    /// let alpha = Alpha::radius(0.05).unwrap();
    /// let direct = AlphaShape::new(&points).unwrap();
    /// assert_eq!(family.at(alpha, Mode::General), direct.at(alpha, Mode::General));
    /// // A sliver across 2e60, 1e-40 high: its squared circumradius is beyond the doubles.
    /// let sliver = Triangulation::new(&[[-1e60, 0.0], [1e60, 0.0], [0.0, 1e-40]]).unwrap();
    /// assert!(AlphaShape::from_triangulation(sliver).is_err());
    /// ```
    pub fn from_triangulation(triangulation: Triangulation) -> Result<Self> {
        let filtration = Filtration::new(&triangulation);
        Self::from_parts(triangulation, filtration)
    }

    /// The family of a triangulation and its filtration (what `alphashade_gpu` builds its
    /// family from). Refused when a value is beyond the doubles: no α could then be
    /// compared with it exactly, and at α = ∞ the shape would not be the whole triangulation.
    #[doc(hidden)]
    pub fn from_parts(triangulation: Triangulation, filtration: Filtration) -> Result<Self> {
        let beyond = filtration
            .triangle_squared()
            .iter()
            .position(|v| v.is_infinite());
        if let Some(tri) = beyond {
            let [a, b, c] = triangulation.triangle_points(tri as u32);
            return Err(Error::ValueBeyondRange(format!(
                "the triangle ({}, {}), ({}, {}), ({}, {}) is so thin across so large a span \
                 that its squared circumradius exceeds the largest double (about 1.8e308): \
                 its α-filtration cannot be represented; remove the far points or scale the data",
                a[0], a[1], b[0], b[1], c[0], c[1]
            )));
        }
        // Weighted discs of very different sizes can make an edge's or a vertex's value
        // overflow as well.
        let edges = filtration.edge_squared().iter();
        let vertices = filtration.vertex_squared().unwrap_or_default().iter();
        if let Some(v) = edges.chain(vertices).find(|v| v.is_infinite()) {
            return Err(Error::ValueBeyondRange(format!(
                "a value of the weighted filtration is {v}: the weights differ by more than \
                 the squared distances can hold in a double; scale the weights and the data"
            )));
        }
        Ok(AlphaShape {
            triangulation,
            filtration,
            forest: None,
        })
    }

    /// The same family with the whole filtration's region forest built (12 bytes a
    /// triangle; about ten labellings' time): then every shape looks up the regions of the
    /// triangles on its boundary only, instead of labelling all its interior ones. For a
    /// family asked at many α that are not known up front — a slider, a sweep. (For α known
    /// up front: [`Self::batch`].)
    ///
    /// ```
    /// use alphashade_core::{Alpha, AlphaShape, Mode};
    /// let points = alphashade_core::generate::uniform(1000, 1);
    /// let plain = AlphaShape::new(&points).unwrap();
    /// let family = AlphaShape::new(&points).unwrap().with_region_forest();
    /// assert_eq!(family.heap_bytes(), plain.heap_bytes() + 12 * family.triangulation().triangles().len());
    /// let alpha = Alpha::radius(0.03).unwrap();
    /// assert_eq!(family.at(alpha, Mode::Regularized), plain.at(alpha, Mode::Regularized));
    /// ```
    pub fn with_region_forest(mut self) -> Self {
        if self.forest.is_none() {
            let forest = RegionForest::new(&self.triangulation, self.filtration.triangle_squared());
            self.forest = Some(forest);
        }
        self
    }

    /// The whole filtration's region forest, if [`Self::with_region_forest`] built it.
    pub(crate) fn region_forest(&self) -> Option<&RegionForest> {
        self.forest.as_ref()
    }

    /// The triangulation.
    ///
    /// ```
    /// use alphashade_core::AlphaShape;
    /// // A unit square with its centre: four triangles around the centre.
    /// let points = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.5, 0.5]];
    /// let family = AlphaShape::new(&points).unwrap();
    /// let t = family.triangulation();
    /// assert_eq!((t.triangles().len(), t.edges().len()), (4, 8));
    /// // Every triangle has the centre as a corner.
    /// assert!(t.triangles().iter().all(|tri| tri.iter().any(|&v| t.vertex(v) == [0.5, 0.5])));
    /// ```
    pub fn triangulation(&self) -> &Triangulation {
        &self.triangulation
    }

    /// The filtration values.
    ///
    /// ```
    /// use alphashade_core::AlphaShape;
    /// // A unit square with its centre: four right triangles of circumradius 0.5.
    /// let points = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.5, 0.5]];
    /// let family = AlphaShape::new(&points).unwrap();
    /// let f = family.filtration();
    /// assert_eq!(f.triangle_squared().len(), family.triangulation().triangles().len());
    /// assert!(f.triangle_squared().iter().all(|&v| (v - 0.25).abs() < 1e-15));
    /// ```
    pub fn filtration(&self) -> &Filtration {
        &self.filtration
    }

    /// The class of every simplex at `alpha`, from the filtration's values.
    ///
    /// ```
    /// use alphashade_core::{Alpha, AlphaShape, Class, Mode};
    /// let points = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.5, 0.5]];
    /// let c = AlphaShape::new(&points).unwrap().classify(Alpha::radius(1.0).unwrap(), Mode::Regularized);
    /// assert!(c.triangles.iter().all(|&k| k == Class::Interior));
    /// let count = |classes: &[Class], k: Class| classes.iter().filter(|&&c| c == k).count();
    /// assert_eq!(count(&c.edges, Class::Regular), 4); // the sides of the square
    /// assert_eq!(count(&c.edges, Class::Interior), 4); // the spokes to the centre
    /// assert_eq!(count(&c.vertices, Class::Interior), 1); // the centre
    /// ```
    pub fn classify(&self, alpha: Alpha, mode: Mode) -> Classification {
        Classification::new(&self.triangulation, &self.filtration, alpha, mode)
    }

    /// The α-shape at `alpha` in `mode`.
    ///
    /// ```
    /// use alphashade_core::{Alpha, AlphaShape, Mode};
    /// let family = AlphaShape::new(&[[0.0, 0.0], [1.0, 0.0]]).unwrap();
    /// let alpha = Alpha::radius(0.6).unwrap(); // the edge enters at radius 0.5
    /// let general = family.at(alpha, Mode::General);
    /// assert_eq!(general.singular_edges, vec![[0, 1]]);
    /// assert!(general.triangles.is_empty() && general.area == 0.0);
    /// // No triangle, so nothing at all in the regularized shape.
    /// assert!(family.at(alpha, Mode::Regularized).singular_edges.is_empty());
    /// ```
    pub fn at(&self, alpha: Alpha, mode: Mode) -> Shape {
        let c = self.classify(alpha, mode);
        Shape::assemble(
            &self.triangulation,
            &c,
            alpha,
            mode,
            self.region_forest(),
            EdgeSource::Classes,
        )
    }

    /// The regularized α-shape at `alpha` with small holes filled and small regions dropped
    /// (see [`AreaFilter`]); an error in GENERAL mode.
    ///
    /// ```
    /// use alphashade_core::{AreaFilter, Alpha, AlphaShape, Mode};
    /// let family = AlphaShape::new(&alphashade_core::generate::clusters(2000, 3, 0.1, 1)).unwrap();
    /// let alpha = Alpha::radius(0.03).unwrap();
    /// let shape = family.at(alpha, Mode::Regularized);
    /// assert_eq!(shape.regions, 2); // of areas about 0.115 and 0.063
    /// let big_only = AreaFilter { drop_regions_below: 0.1, ..Default::default() };
    /// let kept = family.at_filtered(alpha, Mode::Regularized, &big_only).unwrap();
    /// assert!(kept.regions == 1 && kept.area > 0.1 && kept.area < shape.area);
    /// let unchanged = family.at_filtered(alpha, Mode::Regularized, &AreaFilter::default());
    /// assert_eq!(unchanged.unwrap(), shape);
    /// ```
    pub fn at_filtered(&self, alpha: Alpha, mode: Mode, filter: &AreaFilter) -> Result<Shape> {
        self.at_with(alpha, mode, filter, &MeshOptions::default())
    }

    /// The regularized α-shape at `alpha` after the area filter and the mesh options, in
    /// the order of [`Classification::apply_options`]: with the mesh options alone, the
    /// shape whose triangles are [`Self::mesh`]'s, with its polygons, measures and Betti
    /// numbers. An error in GENERAL mode unless both change nothing.
    ///
    /// ```
    /// use alphashade_core::{AreaFilter, Alpha, AlphaShape, MeshOptions, Mode};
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
        self.shape_with(&Cpu, alpha, mode, filter, mesh)
    }

    /// The shape at `alpha` from `classifier`'s classes, after the area filter and the mesh
    /// options: the one pipeline every shape goes through, whoever classifies (the CPU,
    /// [`Cpu`], or a GPU holding this family resident). The family's region forest labels
    /// the regions when the classes are its own values' and no option changed them.
    ///
    /// ```
    /// use alphashade_core::{AreaFilter, Alpha, AlphaShape, Classification, Classifier, Cpu, MeshOptions, Mode};
    /// // A classifier of one's own: the CPU's classes, counted.
    /// struct Counting(std::sync::atomic::AtomicUsize);
    /// impl Classifier for Counting {
    ///     type Error = alphashade_core::Error;
    ///     fn classify(&self, family: &AlphaShape, alpha: Alpha, mode: Mode) -> Result<Classification, Self::Error> {
    ///         self.0.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    ///         Cpu.classify(family, alpha, mode)
    ///     }
    /// }
    /// let family = AlphaShape::new(&alphashade_core::generate::uniform(500, 2)).unwrap();
    /// let counting = Counting(Default::default());
    /// let alpha = Alpha::radius(0.05).unwrap();
    /// let (none, plain) = (AreaFilter::default(), MeshOptions::default());
    /// let shape = family.shape_with(&counting, alpha, Mode::General, &none, &plain).unwrap();
    /// assert_eq!(shape, family.at(alpha, Mode::General));
    /// assert_eq!(counting.0.into_inner(), 1);
    /// ```
    pub fn shape_with<C: Classifier>(
        &self,
        classifier: &C,
        alpha: Alpha,
        mode: Mode,
        filter: &AreaFilter,
        mesh: &MeshOptions,
    ) -> std::result::Result<Shape, C::Error> {
        let classes = classifier.classify(self, alpha, mode)?;
        let forest = self
            .region_forest()
            .filter(|_| classifier.mirrors_the_values());
        Ok(self.assemble(
            classes,
            alpha,
            mode,
            filter,
            mesh,
            forest,
            EdgeSource::Classes,
        )?)
    }

    /// The classes `classifier` gives at `alpha` after the area filter and the mesh options
    /// (those of [`Self::shape_with`]'s shape): what a mesh of that shape is made from.
    ///
    /// ```
    /// use alphashade_core::{AreaFilter, Alpha, AlphaShape, Cpu, Mesh, MeshOptions, Mode};
    /// let family = AlphaShape::new(&alphashade_core::generate::clusters(2000, 3, 0.1, 1)).unwrap();
    /// let (alpha, big) = (Alpha::radius(0.03).unwrap(), AreaFilter { drop_regions_below: 0.1, ..Default::default() });
    /// let c = family.classes_with(&Cpu, alpha, Mode::Regularized, &big, &MeshOptions::default()).unwrap();
    /// let mesh = Mesh::from_classification(family.triangulation(), &c);
    /// assert_eq!(mesh.regions, family.at_filtered(alpha, Mode::Regularized, &big).unwrap().regions);
    /// ```
    pub fn classes_with<C: Classifier>(
        &self,
        classifier: &C,
        alpha: Alpha,
        mode: Mode,
        filter: &AreaFilter,
        mesh: &MeshOptions,
    ) -> std::result::Result<Classification, C::Error> {
        let mut classes = classifier.classify(self, alpha, mode)?;
        classes.apply_options(&self.triangulation, &self.filtration, mode, filter, mesh)?;
        Ok(classes)
    }

    /// The shape from `classes` after the options; `forest` and `edges` are used only when
    /// the options change nothing (they answer for `classes` as classified).
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn assemble(
        &self,
        mut classes: Classification,
        alpha: Alpha,
        mode: Mode,
        filter: &AreaFilter,
        mesh: &MeshOptions,
        forest: Option<&RegionForest>,
        edges: EdgeSource<'_>,
    ) -> Result<Shape> {
        let t = &self.triangulation;
        if filter.is_identity() && mesh.is_identity() {
            return Ok(Shape::assemble(t, &classes, alpha, mode, forest, edges));
        }
        classes.apply_options(t, &self.filtration, mode, filter, mesh)?;
        Ok(Shape::assemble(
            t,
            &classes,
            alpha,
            mode,
            None,
            EdgeSource::Classes,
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
        self.mesh_with(&Cpu, alpha, options)
    }

    /// [`Self::mesh`] from `classifier`'s classes.
    ///
    /// ```
    /// use alphashade_core::{Alpha, AlphaShape, Cpu, MeshOptions};
    /// let family = AlphaShape::new(&alphashade_core::generate::uniform(400, 3)).unwrap();
    /// let (alpha, options) = (Alpha::radius(0.06).unwrap(), MeshOptions::default());
    /// assert_eq!(family.mesh_with(&Cpu, alpha, &options).unwrap(), family.mesh(alpha, &options).unwrap());
    /// ```
    pub fn mesh_with<C: Classifier>(
        &self,
        classifier: &C,
        alpha: Alpha,
        options: &MeshOptions,
    ) -> std::result::Result<Mesh, C::Error> {
        let mut c = classifier.classify(self, alpha, Mode::Regularized)?;
        c.apply_mesh_options(
            &self.triangulation,
            &self.filtration,
            Mode::Regularized,
            options,
        )
        .map_err(C::Error::from)?;
        Ok(Mesh::from_classification(&self.triangulation, &c))
    }

    /// The shapes at several α known up front, made cheaper together: see [`Batch`].
    ///
    /// ```
    /// use alphashade_core::{Alpha, AlphaShape, Mode};
    /// let family = AlphaShape::new(&alphashade_core::generate::annulus(3000, 0.5, 1.0, 2)).unwrap();
    /// let alphas: Vec<Alpha> = [0.03, 0.05, 0.1].iter().map(|&r| Alpha::radius(r).unwrap()).collect();
    /// let batch = family.batch(&alphas);
    /// for &alpha in &alphas {
    ///     assert_eq!(batch.at(alpha, Mode::General), family.at(alpha, Mode::General));
    /// }
    /// ```
    pub fn batch(&self, alphas: &[Alpha]) -> Batch<'_> {
        Batch::new(self, alphas)
    }

    /// The ascending distinct positive critical **radii** at which the shape in `mode`
    /// changes: GENERAL, the triangle and edge values; REGULARIZED, the triangle values.
    /// Each is the smallest radius whose α includes its value, so a radius read off the
    /// spectrum and given back as α selects exactly that step (values are exact, rounded up:
    /// the two triangles of a cocircular square are one value).
    ///
    /// ```
    /// use alphashade_core::{Alpha, AlphaShape, Mode};
    /// let family = AlphaShape::new(&alphashade_core::generate::uniform(300, 1)).unwrap();
    /// let radii = family.spectrum(Mode::Regularized);
    /// assert!(radii.windows(2).all(|w| w[0] < w[1]));
    /// assert!(radii.len() < family.spectrum(Mode::General).len()); // plus the edges
    /// // The first value is where the first triangle enters.
    /// let at = |r: f64| family.at(Alpha::radius(r).unwrap(), Mode::Regularized).triangles.len();
    /// assert_eq!((at(radii[0] * (1.0 - 1e-9)), at(radii[0])), (0, 1));
    /// ```
    pub fn spectrum(&self, mode: Mode) -> Vec<f64> {
        self.filtration.spectrum(mode)
    }

    /// The ascending distinct **squared** values at which the shape in `mode` changes,
    /// signed: a weighted family's spectrum in CGAL's and GUDHI's unit, every value —
    /// vertices', and the negative ones — included (GENERAL; REGULARIZED: the triangles').
    ///
    /// ```
    /// use alphashade_core::{AlphaShape, Mode};
    /// let points = [[0.0, 0.0], [1.0, 0.0], [0.25, 0.75]];
    /// let family = AlphaShape::weighted(&points, &[0.1, 0.05, 0.0]).unwrap();
    /// let values = family.spectrum_squared(Mode::General);
    /// assert_eq!(values[..3], [-0.1, -0.05, 0.0]); // the points enter at −w
    /// assert_eq!(values.len(), 7); // and three edges and the triangle
    /// assert_eq!(family.spectrum_squared(Mode::Regularized).len(), 1);
    /// ```
    pub fn spectrum_squared(&self, mode: Mode) -> Vec<f64> {
        self.filtration.spectrum_squared(mode)
    }

    /// Persistence pairs (dimensions 0 and 1) of the GENERAL filtration, as radii.
    ///
    /// ```
    /// use alphashade_core::AlphaShape;
    /// let pairs = AlphaShape::new(&alphashade_core::generate::uniform(300, 1)).unwrap().persistence();
    /// assert!(pairs.iter().all(|p| p.death.is_none_or(|d| p.birth <= d)));
    /// // Every point is a component; all but one die when they merge.
    /// assert_eq!(pairs.iter().filter(|p| p.dimension == 0).count(), 300);
    /// assert_eq!(pairs.iter().filter(|p| p.death.is_none()).count(), 1);
    /// assert!(pairs.iter().any(|p| p.dimension == 1)); // and some holes
    /// ```
    pub fn persistence(&self) -> Vec<PersistencePair> {
        topology::persistence(&self.triangulation, &self.filtration)
    }

    /// Persistence pairs of the GENERAL filtration as **squared** values (signed for a
    /// weighted family: GUDHI's pairs).
    ///
    /// ```
    /// use alphashade_core::AlphaShape;
    /// let points = [[0.0, 0.0], [1.0, 0.0], [0.25, 0.75]];
    /// let family = AlphaShape::weighted(&points, &[0.1, 0.05, 0.0]).unwrap();
    /// let pairs = family.persistence_squared();
    /// // The heaviest point is born first and lives on.
    /// assert!(pairs.iter().any(|p| p.dimension == 0 && p.birth == -0.1 && p.death.is_none()));
    /// assert_eq!(pairs.iter().filter(|p| p.dimension == 0).count(), 3);
    /// ```
    pub fn persistence_squared(&self) -> Vec<PersistencePair> {
        topology::persistence_squared(&self.triangulation, &self.filtration)
    }

    /// The Betti numbers of the GENERAL filtration at every critical radius: `(radius, b0,
    /// b1)` rows, ascending, one per radius at which they change.
    ///
    /// ```
    /// use alphashade_core::AlphaShape;
    /// let family = AlphaShape::new(&alphashade_core::generate::annulus(1000, 0.5, 1.0, 3)).unwrap();
    /// let curve = family.betti_curve();
    /// assert!(curve.windows(2).all(|w| w[0].0 < w[1].0));
    /// assert_eq!(curve.last().map(|row| (row.1, row.2)), Some((1, 0))); // the hull: one piece
    /// ```
    pub fn betti_curve(&self) -> Vec<(f64, usize, usize)> {
        topology::betti_curve(&self.triangulation, &self.filtration)
    }

    /// The Betti numbers of the GENERAL filtration in squared values: `(A, b0, b1)` rows,
    /// one per distinct value of the filtration (a weighted family's negative ones
    /// included), each after every value up to A.
    ///
    /// ```
    /// use alphashade_core::AlphaShape;
    /// let points = alphashade_core::generate::annulus(500, 0.5, 1.0, 3);
    /// let weights: Vec<f64> = (0..500).map(|i| (i % 4) as f64 * 1e-3).collect();
    /// let curve = AlphaShape::weighted(&points, &weights).unwrap().betti_curve_squared();
    /// assert_eq!(curve[0].0, -3e-3); // the heaviest points enter first
    /// assert!(curve.windows(2).all(|w| w[0].0 < w[1].0));
    /// assert_eq!(curve.last().map(|row| (row.1, row.2)), Some((1, 0)));
    /// ```
    pub fn betti_curve_squared(&self) -> Vec<(f64, usize, usize)> {
        topology::betti_curve_squared(&self.triangulation, &self.filtration)
    }

    /// The automatic α values: every point covered, and one region.
    ///
    /// ```
    /// use alphashade_core::{AlphaShape, Mode};
    /// let points = alphashade_core::generate::annulus(1000, 0.5, 1.0, 2);
    /// let family = AlphaShape::new(&points).unwrap();
    /// let best = family.optimal_alpha();
    /// let solid = family.at(best.all_points.unwrap(), Mode::Regularized);
    /// let covered: std::collections::HashSet<u32> = solid.triangles.iter().flatten().copied().collect();
    /// assert_eq!(covered.len(), points.len()); // every point on a triangle
    /// assert_eq!(family.at(best.one_region.unwrap(), Mode::Regularized).regions, 1);
    /// ```
    pub fn optimal_alpha(&self) -> OptimalAlpha {
        topology::optimal_alpha(&self.triangulation, &self.filtration)
    }

    /// The plateaus of the regularized shape, ascending: the intervals of radius over which
    /// its regions and b1 stay the same (see [`Plateau`]).
    ///
    /// ```
    /// use alphashade_core::AlphaShape;
    /// let family = AlphaShape::new(&alphashade_core::generate::letter_a(3000, 1)).unwrap();
    /// let plateaus = family.plateaus();
    /// assert!(plateaus.windows(2).all(|w| w[0].to_radius == w[1].from_radius));
    /// ```
    pub fn plateaus(&self) -> Vec<Plateau> {
        plateau::plateaus(&self.triangulation, &self.filtration)
    }

    /// The α of an **outline**: the middle (in log radius) of the longest plateau with one
    /// region that takes in at least half the points — the shape the data keeps over the
    /// widest range of scales — or the start of the convex hull where no shorter plateau
    /// qualifies. `None` without triangles.
    ///
    /// ```
    /// use alphashade_core::{AlphaShape, Mode};
    /// let family = AlphaShape::new(&alphashade_core::generate::letter_a(3000, 1)).unwrap();
    /// let shape = family.at(family.outline_alpha().unwrap(), Mode::Regularized);
    /// assert_eq!((shape.regions, shape.holes), (1, 1)); // the letter and its counter
    /// ```
    pub fn outline_alpha(&self) -> Option<Alpha> {
        Plateau::outline(&self.plateaus(), self.triangulation.unique_points()).map(|p| p.middle())
    }

    /// The smallest α at which the regularized shape covers every point in at most `k`
    /// regions (`None` if it never does).
    ///
    /// ```
    /// use alphashade_core::{AlphaShape, Mode};
    /// let family = AlphaShape::new(&alphashade_core::generate::clusters(900, 3, 0.05, 2)).unwrap();
    /// let three = family.optimal_alpha_for_components(3).unwrap();
    /// assert!(family.at(three, Mode::Regularized).regions <= 3);
    /// let one = family.optimal_alpha_for_components(1);
    /// assert!(three <= one.unwrap() && one == family.optimal_alpha().one_region);
    /// assert_eq!(family.optimal_alpha_for_components(0), None); // never no region
    /// ```
    pub fn optimal_alpha_for_components(&self, k: usize) -> Option<Alpha> {
        topology::optimal_alpha_for_components(&self.triangulation, &self.filtration, k)
    }

    /// Area and perimeter of the union of the disks of radius `alpha` (as a radius) around
    /// the points, exact by inclusion–exclusion over the α-complex (see [`DiskUnion`]).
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

    /// Heap memory held by the triangulation, the filtration and the region forest, in
    /// bytes.
    ///
    /// ```
    /// use alphashade_core::AlphaShape;
    /// let family = AlphaShape::new(&alphashade_core::generate::uniform(1000, 1)).unwrap();
    /// let (t, f) = (family.triangulation(), family.filtration());
    /// assert!(family.heap_bytes() > 0);
    /// assert_eq!(family.heap_bytes(), t.heap_bytes() + f.heap_bytes()); // no forest
    /// assert!(family.heap_bytes() >= 16 * 1000); // at least the coordinates
    /// ```
    pub fn heap_bytes(&self) -> usize {
        self.triangulation.heap_bytes()
            + self.filtration.heap_bytes()
            + self.forest.as_ref().map_or(0, RegionForest::heap_bytes)
    }
}
