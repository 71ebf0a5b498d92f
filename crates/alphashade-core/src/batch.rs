//! [`Batch`]: the shapes of one family at several α known up front, made cheaper together.

use crate::alpha::Alpha;
use crate::alpha_shape::AlphaShape;
use crate::area_filter::AreaFilter;
use crate::classification::{finite_squared_radius, Classifier, Mode};
use crate::error::Result;
use crate::mesh_options::MeshOptions;
use crate::radius_steps::RadiusSteps;
use crate::region_forest::RegionForest;
use crate::shape::{EdgeSource, Shape, StepEdges};

/// The shapes of a family at several α known up front (a run over a list of α, an
/// animation's frames). Made once for all of them: the *step* of every simplex among their
/// squared radii ([`RadiusSteps`]: each α's classes are then a comparison of small
/// integers), the edges that are on a boundary at some step (each α's edge lists are a
/// pass over those), and a region forest for exactly these radii (about three labellings'
/// time; each shape then looks up the regions of its boundary's triangles only) — unless
/// the family has the whole filtration's forest already. It pays from a handful of α.
/// At an α that is not one of them, a batch answers as the family does. Its shapes may be
/// asked for side by side, from several threads.
///
/// ```
/// use alphashade_core::{Alpha, AlphaShape, Mode};
/// let family = AlphaShape::new(&alphashade_core::generate::clusters(4000, 4, 0.05, 3)).unwrap();
/// let alphas: Vec<Alpha> = [0.01, 0.02, 0.04, 0.08, 0.16].iter().map(|&r| Alpha::radius(r).unwrap()).collect();
/// let batch = family.batch(&alphas);
/// let shapes: Vec<_> = alphas.iter().map(|&a| batch.at(a, Mode::Regularized)).collect();
/// for (shape, &alpha) in shapes.iter().zip(&alphas) {
///     assert_eq!(*shape, family.at(alpha, Mode::Regularized));
/// }
/// assert!(shapes.windows(2).all(|w| w[0].area <= w[1].area)); // the filtration is nested
/// ```
#[derive(Debug)]
pub struct Batch<'f> {
    family: &'f AlphaShape,
    /// `None` with more distinct α than a set of steps holds.
    steps: Option<RadiusSteps>,
    edges: Option<StepEdges>,
    /// For these radii; `None` when the family has its whole forest (or there are no steps).
    forest: Option<RegionForest>,
}

impl<'f> Batch<'f> {
    /// The batch of `family` at `alphas` (any order, repeats allowed).
    pub(crate) fn new(family: &'f AlphaShape, alphas: &[Alpha]) -> Batch<'f> {
        let (t, f) = (family.triangulation(), family.filtration());
        let radii: Vec<f64> = alphas.iter().map(|&a| finite_squared_radius(a)).collect();
        let steps = RadiusSteps::new(t, f, &radii).filter(|s| !s.squared_radii().is_empty());
        let Some(steps) = steps else {
            return Batch {
                family,
                steps: None,
                edges: None,
                forest: None,
            };
        };
        // The forest's merge is one long chain on one core: the edges on the other.
        let wants_forest = family.region_forest().is_none();
        let (forest, edges) = crate::parallel::join(
            || {
                wants_forest.then(|| {
                    RegionForest::from_steps(t, steps.squared_radii(), steps.triangle_steps())
                })
            },
            || StepEdges::new(t, &steps),
        );
        Batch {
            family,
            steps: Some(steps),
            edges: Some(edges),
            forest,
        }
    }

    /// The family.
    ///
    /// ```
    /// use alphashade_core::{Alpha, AlphaShape};
    /// let family = AlphaShape::new(&alphashade_core::generate::uniform(100, 1)).unwrap();
    /// let batch = family.batch(&[Alpha::radius(0.1).unwrap()]);
    /// assert!(std::ptr::eq(batch.family(), &family));
    /// ```
    pub fn family(&self) -> &'f AlphaShape {
        self.family
    }

    /// The region forest that answers at squared radius `r2`, if any.
    fn forest_at(&self, r2: f64) -> Option<&RegionForest> {
        match &self.forest {
            Some(forest) if forest.answers(r2) => Some(forest),
            _ => self.family.region_forest(),
        }
    }

    /// The shape at `alpha` in `mode`: [`AlphaShape::at`]'s, from the batch's steps at one
    /// of its α.
    ///
    /// ```
    /// use alphashade_core::{Alpha, AlphaShape, Mode};
    /// let family = AlphaShape::new(&alphashade_core::generate::uniform(2000, 4)).unwrap();
    /// let batch = family.batch(&[Alpha::radius(0.02).unwrap(), Alpha::radius(0.03).unwrap()]);
    /// let other = Alpha::radius(0.025).unwrap(); // not one of the batch's: answered all the same
    /// assert_eq!(batch.at(other, Mode::Regularized), family.at(other, Mode::Regularized));
    /// ```
    pub fn at(&self, alpha: Alpha, mode: Mode) -> Shape {
        let none = (&AreaFilter::default(), &MeshOptions::default());
        match self.at_with(alpha, mode, none.0, none.1) {
            Ok(shape) => shape,
            // No options, nothing to refuse: the family's own answer.
            Err(_) => self.family.at(alpha, mode),
        }
    }

    /// The shape at `alpha` after the area filter and the mesh options (see
    /// [`AlphaShape::at_with`]).
    ///
    /// ```
    /// use alphashade_core::{AreaFilter, Alpha, AlphaShape, MeshOptions, Mode};
    /// let family = AlphaShape::new(&alphashade_core::generate::clusters(2000, 3, 0.1, 1)).unwrap();
    /// let alpha = Alpha::radius(0.03).unwrap();
    /// let batch = family.batch(&[alpha]);
    /// let big = AreaFilter { drop_regions_below: 0.1, ..Default::default() };
    /// let kept = batch.at_with(alpha, Mode::Regularized, &big, &MeshOptions::default()).unwrap();
    /// assert_eq!(kept, family.at_filtered(alpha, Mode::Regularized, &big).unwrap());
    /// ```
    pub fn at_with(
        &self,
        alpha: Alpha,
        mode: Mode,
        filter: &AreaFilter,
        mesh: &MeshOptions,
    ) -> Result<Shape> {
        let r2 = finite_squared_radius(alpha);
        let (Some(steps), Some(edges)) = (&self.steps, &self.edges) else {
            return self.family.at_with(alpha, mode, filter, mesh);
        };
        let Some(step) = steps.step_of(r2) else {
            return self.family.at_with(alpha, mode, filter, mesh);
        };
        let classes = steps.classify(step, mode);
        let source = EdgeSource::Steps(edges, step as u8);
        self.family.assemble(
            classes,
            alpha,
            mode,
            filter,
            mesh,
            self.forest_at(r2),
            source,
        )
    }

    /// The shape at `alpha` from `classifier`'s classes (a GPU's), after the options: the
    /// batch's forest labels them when they are the family's values' own.
    ///
    /// ```
    /// use alphashade_core::{AreaFilter, Alpha, AlphaShape, Cpu, MeshOptions, Mode};
    /// let family = AlphaShape::new(&alphashade_core::generate::uniform(1500, 5)).unwrap();
    /// let alpha = Alpha::radius(0.03).unwrap();
    /// let batch = family.batch(&[alpha, Alpha::radius(0.05).unwrap()]);
    /// let (none, plain) = (AreaFilter::default(), MeshOptions::default());
    /// let shape = batch.shape_with(&Cpu, alpha, Mode::General, &none, &plain).unwrap();
    /// assert_eq!(shape, family.at(alpha, Mode::General));
    /// ```
    pub fn shape_with<C: Classifier>(
        &self,
        classifier: &C,
        alpha: Alpha,
        mode: Mode,
        filter: &AreaFilter,
        mesh: &MeshOptions,
    ) -> std::result::Result<Shape, C::Error> {
        let classes = classifier.classify(self.family, alpha, mode)?;
        let r2 = finite_squared_radius(alpha);
        let forest = self
            .forest_at(r2)
            .filter(|_| classifier.mirrors_the_values());
        Ok(self.family.assemble(
            classes,
            alpha,
            mode,
            filter,
            mesh,
            forest,
            EdgeSource::Classes,
        )?)
    }

    /// Heap memory the batch holds (steps, edges, forest), in bytes.
    ///
    /// ```
    /// use alphashade_core::{Alpha, AlphaShape};
    /// let family = AlphaShape::new(&alphashade_core::generate::uniform(1000, 1)).unwrap();
    /// let batch = family.batch(&[Alpha::radius(0.05).unwrap()]);
    /// assert!(batch.heap_bytes() >= 7 * family.triangulation().triangles().len());
    /// ```
    pub fn heap_bytes(&self) -> usize {
        self.steps.as_ref().map_or(0, RadiusSteps::heap_bytes)
            + self.edges.as_ref().map_or(0, StepEdges::heap_bytes)
            + self.forest.as_ref().map_or(0, RegionForest::heap_bytes)
    }
}
