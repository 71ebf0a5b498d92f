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
use crate::radius_steps::RadiusSteps;
use crate::region_forest::RegionForest;
use crate::shape::{EdgeSource, Shape, StepEdges};
use crate::topology::{self, OptimalAlpha, PersistencePair};
use crate::triangulation::Triangulation;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, OnceLock, PoisonError};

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
    /// Built on demand or by the [`FOREST_AFTER_QUERIES`]th query (see [`Self::at`]).
    forest: OnceLock<RegionForest>,
    queries: AtomicUsize,
    /// A query has started building the forest: the others label their regions meanwhile.
    forest_started: AtomicBool,
    /// What [`Self::prepare_regions`] made for its α.
    prepared: Mutex<Option<Prepared>>,
}

/// The steps of the simplices at the α of [`AlphaShape::prepare_regions`], and, unless
/// the whole filtration's forest was built, the region forest for exactly those α (once
/// built: see [`AlphaShape::prepare_regions_beside`]).
#[derive(Debug, Clone)]
struct Prepared {
    steps: Arc<RadiusSteps>,
    /// The edges REGULAR or SINGULAR at some step, for the shapes' edge lists (made beside
    /// the forest, or before `work` when there is none to build; until then the lists come
    /// from the classes).
    edges: Option<Arc<StepEdges>>,
    forest: Option<Arc<RegionForest>>,
    /// The forest is being built: a query meanwhile labels its regions, uncounted.
    forest_pending: bool,
}

/// The number of queries answered without a [`RegionForest`] before [`AlphaShape::at`]
/// builds one. Building it costs about as much as ten queries save by using it (at 1M
/// points: ≈ 350 ms, against ≈ 35 ms saved a query), so this is the ski-rental rule: rent
/// until the rent has paid the price, then buy — never more than twice the cost of the
/// better choice made in hindsight, and nothing spent when a few α are all that is asked.
/// Queries at an α of [`AlphaShape::prepare_regions`] are not counted (they have a forest
/// of their own, or label their regions while it is built).
pub const FOREST_AFTER_QUERIES: usize = 10;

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
        Ok(Self::from_triangulation(Triangulation::new(points)?))
    }

    /// Computes the filtration of an existing triangulation.
    ///
    /// ```
    /// use alphashade_core::{Alpha, AlphaShape, Mode, Triangulation};
    /// let points = alphashade_core::generate::uniform(500, 1);
    /// let family = AlphaShape::from_triangulation(Triangulation::new(&points).unwrap());
    /// let alpha = Alpha::radius(0.05).unwrap();
    /// let direct = AlphaShape::new(&points).unwrap();
    /// assert_eq!(family.at(alpha, Mode::General), direct.at(alpha, Mode::General));
    /// ```
    pub fn from_triangulation(triangulation: Triangulation) -> Self {
        let filtration = Filtration::new(&triangulation);
        AlphaShape {
            triangulation,
            filtration,
            forest: OnceLock::new(),
            queries: AtomicUsize::new(0),
            forest_started: AtomicBool::new(false),
            prepared: Mutex::new(None),
        }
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

    /// The class of every simplex at `alpha`.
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
    ///
    /// At an α of [`Self::prepare_regions`] the classes come from its steps (the same
    /// classes, a few times faster).
    pub fn classify(&self, alpha: Alpha, mode: Mode) -> Classification {
        self.classes(self.prepared_step(alpha).as_ref(), alpha, mode)
    }

    /// What [`Self::prepare_regions`] made, if `alpha` is one of its α, with its step.
    fn prepared_step(&self, alpha: Alpha) -> Option<(Prepared, usize)> {
        let prepared = self
            .prepared
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .clone()?;
        let step = prepared.steps.step_of(alpha.squared_radius())?;
        Some((prepared, step))
    }

    /// [`Self::classify`] with what [`Self::prepared_step`] found.
    fn classes(
        &self,
        prepared: Option<&(Prepared, usize)>,
        alpha: Alpha,
        mode: Mode,
    ) -> Classification {
        match prepared {
            Some((prepared, step)) => prepared.steps.classify(*step, mode),
            None => Classification::new(&self.triangulation, &self.filtration, alpha, mode),
        }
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
    ///
    /// Regions come from a [`RegionForest`] when there is one that answers at `alpha` —
    /// the whole filtration's, built by [`Self::region_forest`] or here by the query after
    /// the first [`FOREST_AFTER_QUERIES`] that had none, or the one of
    /// [`Self::prepare_regions`] — looking up only the triangles on the boundary; without
    /// one (or while one is being built, by another query or beside
    /// [`Self::prepare_regions_beside`]'s work), every interior triangle is labelled. The
    /// shape is the same either way.
    pub fn at(&self, alpha: Alpha, mode: Mode) -> Shape {
        let prepared = self.prepared_step(alpha);
        let c = self.classes(prepared.as_ref(), alpha, mode);
        let edges = match &prepared {
            Some((Prepared { edges: Some(e), .. }, step)) => EdgeSource::Steps(e, *step as u8),
            _ => EdgeSource::Classes,
        };
        let assemble = |forest: Option<&RegionForest>| {
            Shape::assemble(&self.triangulation, &c, alpha, mode, forest, edges)
        };
        if let Some(forest) = self.forest.get() {
            return assemble(Some(forest));
        }
        if let Some((prepared, _)) = &prepared {
            if let Some(forest) = &prepared.forest {
                return assemble(Some(forest));
            }
            if prepared.forest_pending {
                return assemble(None);
            }
        }
        // One query builds the forest; the others, meanwhile, label.
        if self.queries.fetch_add(1, Ordering::Relaxed) >= FOREST_AFTER_QUERIES
            && !self.forest_started.swap(true, Ordering::Relaxed)
        {
            return assemble(Some(self.region_forest()));
        }
        assemble(None)
    }

    /// Makes the shapes at these α cheaper to ask for: the step of every simplex among them
    /// ([`RadiusSteps`]: each α's classes are then a comparison of small integers) and a
    /// region forest for them alone ([`RegionForest::at_squared_radii`], about three
    /// queries' labelling, against about ten for the whole filtration's forest), which
    /// [`Self::classify`] and [`Self::at`] then use at exactly these α — what a run that
    /// knows its α up front does (it pays from a handful of α). A later call replaces the
    /// set (none, or more than [`RadiusSteps::MAX_RADII`] distinct α: nothing prepared);
    /// with the whole filtration's forest built already, only the steps (and their
    /// boundary edges) are made.
    ///
    /// ```
    /// use alphashade_core::{alpha_shape::FOREST_AFTER_QUERIES, Alpha, AlphaShape, Mode};
    /// let points = alphashade_core::generate::annulus(3000, 0.5, 1.0, 2);
    /// let (plain, prepared) = (AlphaShape::new(&points).unwrap(), AlphaShape::new(&points).unwrap());
    /// let alphas: Vec<Alpha> = [0.03, 0.05, 0.1].iter().map(|&r| Alpha::radius(r).unwrap()).collect();
    /// prepared.prepare_regions(&alphas);
    /// for &alpha in &alphas {
    ///     assert_eq!(prepared.at(alpha, Mode::General), plain.at(alpha, Mode::General));
    /// }
    /// // Asked again and again at those α: the same shapes, from that forest — the whole
    /// // filtration's (12 bytes a triangle) is never built.
    /// let held = prepared.heap_bytes();
    /// for _ in 0..FOREST_AFTER_QUERIES {
    ///     for &alpha in &alphas {
    ///         assert_eq!(prepared.at(alpha, Mode::General), plain.at(alpha, Mode::General));
    ///     }
    /// }
    /// assert_eq!(prepared.heap_bytes(), held);
    /// // Another α is answered too, by labelling its regions.
    /// let other = Alpha::radius(0.04).unwrap();
    /// assert_eq!(prepared.at(other, Mode::Regularized), plain.at(other, Mode::Regularized));
    /// ```
    pub fn prepare_regions(&self, alphas: &[Alpha]) {
        self.prepare_regions_beside(alphas, || ());
    }

    /// [`Self::prepare_regions`], the region forest built side by side with `work` (whose
    /// result is returned): the forest's merge is one long chain on one core, and the
    /// shapes `work` asks for meanwhile — the classes from the steps, made first — label
    /// their own regions. What a batch of several α does; the shapes are the same either
    /// way.
    ///
    /// ```
    /// use alphashade_core::{Alpha, AlphaShape, Mode};
    /// let points = alphashade_core::generate::clusters(4000, 4, 0.05, 3);
    /// let (plain, prepared) = (AlphaShape::new(&points).unwrap(), AlphaShape::new(&points).unwrap());
    /// let alphas: Vec<Alpha> = [0.01, 0.02, 0.04].iter().map(|&r| Alpha::radius(r).unwrap()).collect();
    /// let shapes = prepared.prepare_regions_beside(&alphas, || {
    ///     alphas.iter().map(|&a| prepared.at(a, Mode::Regularized)).collect::<Vec<_>>()
    /// });
    /// for (shape, &alpha) in shapes.iter().zip(&alphas) {
    ///     assert_eq!(*shape, plain.at(alpha, Mode::Regularized));
    ///     assert_eq!(prepared.at(alpha, Mode::Regularized), *shape); // from the forest now
    /// }
    /// ```
    pub fn prepare_regions_beside<R: Send>(
        &self,
        alphas: &[Alpha],
        work: impl FnOnce() -> R + Send,
    ) -> R {
        let radii: Vec<f64> = alphas
            .iter()
            .map(|&a| crate::classification::finite_squared_radius(a))
            .collect();
        let steps = RadiusSteps::new(&self.triangulation, &self.filtration, &radii)
            .filter(|steps| !steps.squared_radii().is_empty())
            .map(Arc::new);
        let wanted = steps.is_some() && self.forest.get().is_none();
        *self.prepared.lock().unwrap_or_else(PoisonError::into_inner) =
            steps.as_ref().map(|steps| Prepared {
                steps: Arc::clone(steps),
                edges: None,
                forest: None,
                forest_pending: wanted,
            });
        // The edges of the steps, kept unless the set was replaced meanwhile.
        let attach_edges = |steps: &Arc<RadiusSteps>| {
            let edges = Arc::new(StepEdges::new(&self.triangulation, steps));
            let mut prepared = self.prepared.lock().unwrap_or_else(PoisonError::into_inner);
            if let Some(p) = prepared.as_mut().filter(|p| Arc::ptr_eq(&p.steps, steps)) {
                p.edges = Some(edges);
            }
        };
        let Some(steps) = steps else {
            return work();
        };
        if !wanted {
            attach_edges(&steps);
            return work();
        }
        // The forest, kept unless the set was replaced, or the whole forest came, meanwhile;
        // none (should its build fail) ends the wait all the same.
        let finish = |forest: Option<RegionForest>| {
            let mut prepared = self.prepared.lock().unwrap_or_else(PoisonError::into_inner);
            if let Some(p) = prepared.as_mut() {
                if Arc::ptr_eq(&p.steps, &steps) && p.forest_pending {
                    p.forest = forest.map(Arc::new);
                    p.forest_pending = false;
                }
            }
        };
        let build = || {
            let built = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                RegionForest::from_steps(
                    &self.triangulation,
                    steps.squared_radii(),
                    steps.triangle_steps(),
                )
            }));
            match built {
                Ok(forest) => finish(Some(forest)),
                Err(panic) => {
                    finish(None);
                    std::panic::resume_unwind(panic);
                }
            }
        };
        // Beside the forest (one long chain on one core), the edges of the steps, then
        // `work`: its first shapes then come when the forest is nearly there.
        let edges_then_work = || {
            attach_edges(&steps);
            work()
        };
        crate::parallel::join(build, edges_then_work).1
    }

    /// Which triangles (by id) the shape at `alpha` has — its interior ones, in both
    /// modes — for an α of [`Self::prepare_regions`] (`None` for any other): a look-up in
    /// the prepared steps, what [`crate::io::write::write_json_sharing`] needs.
    ///
    /// ```
    /// use alphashade_core::{Alpha, AlphaShape, Mode};
    /// let family = AlphaShape::new(&alphashade_core::generate::uniform(1000, 3)).unwrap();
    /// let alpha = Alpha::radius(0.03).unwrap();
    /// assert!(family.prepared_interior(alpha).is_none());
    /// family.prepare_regions(&[alpha]);
    /// let in_shape = family.prepared_interior(alpha).unwrap();
    /// let inputs = family.triangulation().input_triangles();
    /// let chosen: Vec<[u32; 3]> = (0..inputs.len()).filter(|&tri| in_shape(tri)).map(|tri| inputs[tri]).collect();
    /// assert_eq!(chosen, family.at(alpha, Mode::General).triangles);
    /// ```
    pub fn prepared_interior(&self, alpha: Alpha) -> Option<impl Fn(usize) -> bool + Send + Sync> {
        let (prepared, step) = self.prepared_step(alpha)?;
        let steps = prepared.steps;
        // (No triangle past the triangulation's: a text of another is then an error.)
        Some(move |tri: usize| {
            steps
                .triangle_steps()
                .get(tri)
                .is_some_and(|&s| usize::from(s) <= step)
        })
    }

    /// The merge forest of the triangles (built on first use): what makes a query at a
    /// new α look up regions only along the boundary. Call it ahead of time when many α
    /// will be asked (a slider, a sweep; on a loader thread, say). Built outside any lock:
    /// two threads asking at once may both build it (the first kept).
    ///
    /// ```
    /// use alphashade_core::{Alpha, AlphaShape, Mode};
    /// let family = AlphaShape::new(&alphashade_core::generate::uniform(1000, 1)).unwrap();
    /// let before = family.heap_bytes();
    /// family.region_forest();
    /// assert_eq!(family.heap_bytes(), before + 12 * family.triangulation().triangles().len());
    /// ```
    pub fn region_forest(&self) -> &RegionForest {
        crate::parallel::once(&self.forest, || {
            // It answers at every α: a prepared forest is of no more use (its steps are).
            if let Some(p) = self
                .prepared
                .lock()
                .unwrap_or_else(PoisonError::into_inner)
                .as_mut()
            {
                (p.forest, p.forest_pending) = (None, false);
            }
            RegionForest::new(&self.triangulation, self.filtration.triangle_squared())
        })
    }

    /// The regularized α-shape at `alpha` with small holes filled and small regions dropped
    /// (see [`AreaFilter`]); an error in GENERAL mode.
    ///
    /// ```
    /// use alphashade_core::{area_filter::AreaFilter, Alpha, AlphaShape, Mode};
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
        if filter.is_identity() && mesh.is_identity() {
            return Ok(self.at(alpha, mode));
        }
        let mut c = self.classify(alpha, mode);
        c.apply_options(&self.triangulation, &self.filtration, mode, filter, mesh)?;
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

    /// Heap memory held by the triangulation, the filtration and what was built for the
    /// queries so far (forests, steps), in bytes.
    ///
    /// ```
    /// use alphashade_core::AlphaShape;
    /// let family = AlphaShape::new(&alphashade_core::generate::uniform(1000, 1)).unwrap();
    /// let (t, f) = (family.triangulation(), family.filtration());
    /// assert!(family.heap_bytes() > 0);
    /// assert_eq!(family.heap_bytes(), t.heap_bytes() + f.heap_bytes()); // no forest yet
    /// assert!(family.heap_bytes() >= 16 * 1000); // at least the coordinates
    /// ```
    pub fn heap_bytes(&self) -> usize {
        self.triangulation.heap_bytes()
            + self.filtration.heap_bytes()
            + self.forest.get().map_or(0, RegionForest::heap_bytes)
            + self
                .prepared
                .lock()
                .unwrap_or_else(PoisonError::into_inner)
                .as_ref()
                .map_or(0, |p| {
                    p.steps.heap_bytes()
                        + p.edges.as_ref().map_or(0, |e| e.heap_bytes())
                        + p.forest.as_ref().map_or(0, |f| f.heap_bytes())
                })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::generate;

    fn prepared_of(family: &AlphaShape) -> Option<Prepared> {
        family.prepared.lock().unwrap().clone()
    }

    /// Queries made while the prepared forest is built label their regions and do not count
    /// towards the whole filtration's forest (more of them than would build it); every
    /// shape is the unprepared one's, and the prepared forest is there afterwards.
    #[test]
    fn queries_beside_the_forest() {
        let points = generate::clusters(3000, 5, 0.04, 2);
        let (plain, prepared) = (
            AlphaShape::new(&points).unwrap(),
            AlphaShape::new(&points).unwrap(),
        );
        let alphas: Vec<Alpha> = (1..=6)
            .map(|k| Alpha::radius(0.004 * k as f64).unwrap())
            .collect();
        let asked = || {
            (0..FOREST_AFTER_QUERIES)
                .flat_map(|_| alphas.iter())
                .map(|&a| (a, prepared.at(a, Mode::General)))
                .collect::<Vec<_>>()
        };
        for (alpha, shape) in prepared.prepare_regions_beside(&alphas, asked) {
            assert_eq!(shape, plain.at(alpha, Mode::General));
        }
        assert!(prepared.forest.get().is_none());
        let p = prepared_of(&prepared).unwrap();
        assert!(p.forest.is_some() && !p.forest_pending && p.edges.is_some());
        assert_eq!(p.steps.squared_radii().len(), alphas.len());
    }

    /// The whole filtration's forest asked for while the prepared one is built: the
    /// prepared forest is dropped (the steps stay), and shapes still match.
    #[test]
    fn the_whole_forest_replaces_a_pending_one() {
        let points = generate::uniform(2000, 8);
        let (plain, prepared) = (
            AlphaShape::new(&points).unwrap(),
            AlphaShape::new(&points).unwrap(),
        );
        let alphas: Vec<Alpha> = [0.02, 0.03]
            .iter()
            .map(|&r| Alpha::radius(r).unwrap())
            .collect();
        prepared.prepare_regions_beside(&alphas, || {
            prepared.region_forest();
        });
        let p = prepared_of(&prepared).unwrap();
        assert!(p.forest.is_none() && !p.forest_pending);
        for &alpha in &alphas {
            assert_eq!(
                prepared.at(alpha, Mode::Regularized),
                plain.at(alpha, Mode::Regularized)
            );
            assert_eq!(
                prepared.classify(alpha, Mode::General),
                plain.classify(alpha, Mode::General)
            );
        }
        // With the whole forest there, only the steps and their edges are made.
        prepared.prepare_regions(&alphas);
        let p = prepared_of(&prepared).unwrap();
        assert!(p.forest.is_none() && !p.forest_pending && p.edges.is_some());
        for &alpha in &alphas {
            assert_eq!(
                prepared.at(alpha, Mode::General),
                plain.at(alpha, Mode::General)
            );
        }
        // Nothing to prepare: nothing kept.
        prepared.prepare_regions(&[]);
        assert!(prepared_of(&prepared).is_none());
    }
}
