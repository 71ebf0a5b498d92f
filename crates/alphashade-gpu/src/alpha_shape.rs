//! [`GpuAlphaShape`]: the triangulation and its filtration's values uploaded once, and every
//! α answered by one `classify` dispatch — a [`Classifier`]
//! whose classes go through the core's one shape pipeline.

use alphashade_core::internals::classification::{Class, Classification};
use alphashade_core::internals::filtration::Filtration;
use alphashade_core::AreaFilter;
use alphashade_core::{
    Alpha, AlphaShape, Classifier, Mesh, MeshOptions, Mode, Shape, Triangulation,
};
use std::sync::{Mutex, MutexGuard, PoisonError};

use crate::classify::Classify;
use crate::compact::Compact;
use crate::context::GpuContext;
use crate::error::GpuError;
use crate::kernel;
use crate::radix_sort::RadixSort;
use crate::resident::Resident;

/// The α-filtration of a point set on the GPU. The same [`Shape`] as
/// `alphashade_core::AlphaShape` for every α (polygons are assembled on the CPU from the
/// GPU's classes).
///
/// ```
/// use alphashade_core::{Alpha, AlphaShape, Mode, Triangulation};
/// use alphashade_gpu::{ContextOptions, GpuAlphaShape, GpuContext};
/// let Some(ctx) = GpuContext::for_examples() else { return };
/// let points = alphashade_core::generate::annulus(2000, 0.5, 1.0, 1);
/// let family = GpuAlphaShape::new(&ctx, Triangulation::new(&points).unwrap()).unwrap();
/// let alpha = Alpha::radius(0.06).unwrap();
/// let shape = family.at(alpha, Mode::Regularized).unwrap();
/// assert_eq!(shape, AlphaShape::new(&points).unwrap().at(alpha, Mode::Regularized));
/// let boundary = family.regular_edge_ids(alpha, Mode::Regularized).unwrap();
/// assert_eq!(boundary.len(), shape.regular_edges.len());
/// ```
#[derive(Debug)]
pub struct GpuAlphaShape {
    ctx: GpuContext,
    /// The triangulation and the GPU's filtration values, as the core's family.
    family: AlphaShape,
    resident: Resident,
    classify: Classify,
    compact: Compact,
    /// The resident class buffers hold one α at a time: a classification holds this from its
    /// dispatch until it has read them (two α asked side by side, as a batch does, would
    /// otherwise read each other's classes).
    classes: Mutex<()>,
}

impl GpuAlphaShape {
    /// Computes the filtration of `triangulation` (on the CPU: its values rounded up
    /// exactly) and uploads both. Refused, as [`AlphaShape::from_triangulation`] refuses,
    /// when a value is beyond the doubles.
    ///
    /// ```
    /// use alphashade_core::{internals::filtration::Filtration, Triangulation};
    /// use alphashade_gpu::{ContextOptions, GpuAlphaShape, GpuContext};
    /// let Some(ctx) = GpuContext::for_examples() else { return };
    /// let t = Triangulation::new(&alphashade_core::generate::uniform(2000, 1)).unwrap();
    /// let cpu = Filtration::new(&t);
    /// let gpu = GpuAlphaShape::new(&ctx, t).unwrap();
    /// assert_eq!(gpu.filtration().triangle_squared(), cpu.triangle_squared());
    /// let sliver = Triangulation::new(&[[-1e60, 0.0], [1e60, 0.0], [0.0, 1e-40]]).unwrap();
    /// assert!(GpuAlphaShape::new(&ctx, sliver).is_err());
    /// ```
    pub fn new(ctx: &GpuContext, triangulation: Triangulation) -> Result<Self, GpuError> {
        let filtration = Filtration::new(&triangulation);
        ctx.scoped(|| {
            let resident = Resident::upload(ctx, &triangulation, &filtration)?;
            Ok(GpuAlphaShape {
                ctx: ctx.clone(),
                classify: Classify::new(ctx),
                compact: Compact::new(ctx),
                family: AlphaShape::from_parts(triangulation, filtration)?,
                resident,
                classes: Mutex::new(()),
            })
        })
    }

    /// Sorts the filtration on the GPU and installs the order in [`Self::filtration`] (so
    /// the spectrum and persistence use it); a no-op if it is already sorted.
    ///
    /// ```
    /// use alphashade_core::{internals::filtration::Filtration, Triangulation};
    /// use alphashade_gpu::{ContextOptions, GpuAlphaShape, GpuContext};
    /// let Some(ctx) = GpuContext::for_examples() else { return };
    /// let t = Triangulation::new(&alphashade_core::generate::uniform(2000, 2)).unwrap();
    /// let gpu = GpuAlphaShape::new(&ctx, t.clone()).unwrap();
    /// assert!(!gpu.filtration().is_sorted());
    /// gpu.sort_on_gpu().unwrap();
    /// assert!(gpu.filtration().is_sorted());
    /// assert_eq!(gpu.filtration().order(), Filtration::new(&t).order()); // the CPU's sort
    /// ```
    pub fn sort_on_gpu(&self) -> Result<(), GpuError> {
        if self.filtration().is_sorted() {
            return Ok(());
        }
        let order = self.ctx.scoped(|| {
            RadixSort::new(&self.ctx).filtration_order(
                &self.ctx,
                &self.compact,
                &self.resident,
                self.filtration(),
            )
        })?;
        self.filtration().install_order(order);
        Ok(())
    }

    /// The triangulation.
    ///
    /// ```
    /// use alphashade_core::Triangulation;
    /// use alphashade_gpu::{ContextOptions, GpuAlphaShape, GpuContext};
    /// let Some(ctx) = GpuContext::for_examples() else { return };
    /// let t = Triangulation::new(&alphashade_core::generate::uniform(1000, 3)).unwrap();
    /// let gpu = GpuAlphaShape::new(&ctx, t.clone()).unwrap();
    /// assert_eq!(gpu.triangulation().triangles(), t.triangles());
    /// assert_eq!(gpu.triangulation().unique_points(), 1000);
    /// ```
    pub fn triangulation(&self) -> &Triangulation {
        self.family.triangulation()
    }

    /// The core's family of this triangulation with the GPU's values: what the spectrum,
    /// persistence and the CPU's classes (at the same values) come from.
    ///
    /// ```
    /// use alphashade_core::{Alpha, Mode, Triangulation};
    /// use alphashade_gpu::{ContextOptions, GpuAlphaShape, GpuContext};
    /// let Some(ctx) = GpuContext::for_examples() else { return };
    /// let gpu = GpuAlphaShape::new(&ctx, Triangulation::new(&alphashade_core::generate::uniform(800, 5)).unwrap()).unwrap();
    /// let alpha = Alpha::radius(0.05).unwrap();
    /// assert_eq!(gpu.family().at(alpha, Mode::General), gpu.at(alpha, Mode::General).unwrap());
    /// ```
    pub fn family(&self) -> &AlphaShape {
        &self.family
    }

    /// The filtration values the GPU classifies with (in the f64 tier; the f32 tier holds
    /// their f32 roundings).
    ///
    /// ```
    /// use alphashade_core::{internals::topology::optimal_alpha, AlphaShape, Triangulation};
    /// use alphashade_gpu::{ContextOptions, GpuAlphaShape, GpuContext};
    /// let Some(ctx) = GpuContext::for_examples() else { return };
    /// let points = alphashade_core::generate::annulus(2000, 0.5, 1.0, 1);
    /// let gpu = GpuAlphaShape::new(&ctx, Triangulation::new(&points).unwrap()).unwrap();
    /// let best = optimal_alpha(gpu.triangulation(), gpu.filtration()).all_points.unwrap();
    /// let cpu = AlphaShape::new(&points).unwrap().optimal_alpha().all_points.unwrap();
    /// assert_eq!(best, cpu);
    /// ```
    pub fn filtration(&self) -> &Filtration {
        self.family.filtration()
    }

    /// The GPU buffers (layouts in [`Resident`]), for hosts that draw from them.
    ///
    /// ```
    /// use alphashade_core::Triangulation;
    /// use alphashade_gpu::{ContextOptions, GpuAlphaShape, GpuContext};
    /// let Some(ctx) = GpuContext::for_examples() else { return };
    /// let gpu = GpuAlphaShape::new(&ctx, Triangulation::new(&alphashade_core::generate::uniform(1000, 4)).unwrap()).unwrap();
    /// let (r, t) = (gpu.resident(), gpu.triangulation());
    /// assert_eq!(r.triangles.size(), 3 * 4 * t.triangles().len() as u64); // 3 u32 each
    /// assert_eq!(r.edge_class.size(), 4 * t.edges().len() as u64); // one u32 class each
    /// assert_eq!(r.vertex_class.size(), 4 * t.unique_points() as u64);
    /// ```
    pub fn resident(&self) -> &Resident {
        &self.resident
    }

    /// The context.
    ///
    /// ```
    /// use alphashade_core::Triangulation;
    /// use alphashade_gpu::{ContextOptions, GpuAlphaShape, GpuContext};
    /// let Some(ctx) = GpuContext::for_examples() else { return };
    /// let gpu = GpuAlphaShape::new(&ctx, Triangulation::new(&[[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]).unwrap()).unwrap();
    /// assert_eq!(gpu.context().adapter_name(), ctx.adapter_name());
    /// assert_eq!(gpu.context().precision(), ctx.precision());
    /// ```
    pub fn context(&self) -> &GpuContext {
        &self.ctx
    }

    /// The resident classes, for one classification and its read-back (a panic elsewhere
    /// leaves nothing half-done here: the next dispatch overwrites the classes).
    fn hold_classes(&self) -> MutexGuard<'_, ()> {
        self.classes.lock().unwrap_or_else(PoisonError::into_inner)
    }

    fn counts(&self) -> [u32; 3] {
        let t = self.triangulation();
        [
            t.triangles().len() as u32,
            t.edges().len() as u32,
            t.unique_points() as u32,
        ]
    }

    /// Runs the classification at `alpha`, leaving the classes in the resident buffers
    /// (for a host that draws from them): no read-back. They stay this α's until the next
    /// classification of this family: a host that reads them must not classify from
    /// another thread meanwhile (the methods that read the classes back hold them).
    ///
    /// ```
    /// use alphashade_core::{Alpha, AlphaShape, Class, Mode, Triangulation};
    /// use alphashade_gpu::{compact::Compact, ContextOptions, GpuAlphaShape, GpuContext};
    /// let Some(ctx) = GpuContext::for_examples() else { return };
    /// let points = alphashade_core::generate::annulus(2000, 0.5, 1.0, 1);
    /// let gpu = GpuAlphaShape::new(&ctx, Triangulation::new(&points).unwrap()).unwrap();
    /// let alpha = Alpha::radius(0.06).unwrap();
    /// gpu.classify_on_gpu(alpha, Mode::Regularized).unwrap();
    /// // The classes stay on the GPU; compact them there to see which triangles are in.
    /// let n = gpu.triangulation().triangles().len() as u32;
    /// let inside = Compact::new(&ctx).run(&ctx, &gpu.resident().triangle_class, n, Class::Interior as u32).unwrap();
    /// assert_eq!(inside.len(), AlphaShape::new(&points).unwrap().at(alpha, Mode::Regularized).triangles.len());
    /// ```
    pub fn classify_on_gpu(&self, alpha: Alpha, mode: Mode) -> Result<(), GpuError> {
        let _classes = self.hold_classes();
        self.ctx.scoped(|| {
            self.classify
                .run(&self.ctx, &self.resident, self.counts(), alpha, mode)
        })
    }

    /// [`Self::classify_on_gpu`] recorded into the host's `encoder` (egui's, in a paint
    /// callback's `prepare`): the classes are ready for whatever the host records after it
    /// in the same submission (which no other classification can split).
    ///
    /// ```
    /// use alphashade_core::{Alpha, AlphaShape, Class, Mode, Triangulation};
    /// use alphashade_gpu::{compact::Compact, ContextOptions, GpuAlphaShape, GpuContext};
    /// let Some(ctx) = GpuContext::for_examples() else { return };
    /// let points = alphashade_core::generate::annulus(2000, 0.5, 1.0, 1);
    /// let gpu = GpuAlphaShape::new(&ctx, Triangulation::new(&points).unwrap()).unwrap();
    /// let alpha = Alpha::radius(0.06).unwrap();
    /// let mut encoder = ctx.device().create_command_encoder(&Default::default());
    /// gpu.record_classification(alpha, Mode::General, &mut encoder);
    /// ctx.queue().submit([encoder.finish()]);
    /// let n = gpu.triangulation().triangles().len() as u32;
    /// let inside = Compact::new(&ctx).run(&ctx, &gpu.resident().triangle_class, n, Class::Interior as u32).unwrap();
    /// assert_eq!(inside.len(), AlphaShape::new(&points).unwrap().at(alpha, Mode::General).triangles.len());
    /// ```
    pub fn record_classification(
        &self,
        alpha: Alpha,
        mode: Mode,
        encoder: &mut wgpu::CommandEncoder,
    ) {
        self.classify.record(
            &self.ctx,
            &self.resident,
            self.counts(),
            alpha,
            mode,
            encoder,
        );
    }

    /// Waits until the GPU has finished the submitted work (timing, or before a host reads the
    /// resident buffers from another queue).
    ///
    /// ```
    /// use alphashade_core::{Alpha, Mode, Triangulation};
    /// use alphashade_gpu::{ContextOptions, GpuAlphaShape, GpuContext};
    /// let Some(ctx) = GpuContext::for_examples() else { return };
    /// let gpu = GpuAlphaShape::new(&ctx, Triangulation::new(&alphashade_core::generate::uniform(5000, 1)).unwrap()).unwrap();
    /// gpu.wait().unwrap(); // nothing in flight: returns at once
    /// let start = std::time::Instant::now();
    /// gpu.classify_on_gpu(Alpha::radius(0.02).unwrap(), Mode::General).unwrap();
    /// gpu.wait().unwrap(); // the dispatch has finished: `start.elapsed()` times it
    /// assert!(start.elapsed() < std::time::Duration::from_secs(120)); // within the timeout
    /// ```
    pub fn wait(&self) -> Result<(), GpuError> {
        self.ctx.wait()
    }

    /// The class of every simplex at `alpha`, classified on the GPU.
    ///
    /// ```
    /// use alphashade_core::{Alpha, AlphaShape, Mode, Triangulation};
    /// use alphashade_gpu::{ContextOptions, GpuAlphaShape, GpuContext};
    /// let Some(ctx) = GpuContext::for_examples() else { return };
    /// let points = alphashade_core::generate::annulus(2000, 0.5, 1.0, 1);
    /// let gpu = GpuAlphaShape::new(&ctx, Triangulation::new(&points).unwrap()).unwrap();
    /// let cpu = AlphaShape::new(&points).unwrap();
    /// let alpha = Alpha::radius(0.06).unwrap();
    /// for mode in [Mode::General, Mode::Regularized] {
    ///     assert_eq!(gpu.classify(alpha, mode).unwrap(), cpu.classify(alpha, mode));
    /// }
    /// ```
    pub fn classify(&self, alpha: Alpha, mode: Mode) -> Result<Classification, GpuError> {
        let _classes = self.hold_classes();
        self.ctx.scoped(|| {
            self.classify
                .run(&self.ctx, &self.resident, self.counts(), alpha, mode)?;
            let [nt, ne, nv] = self.counts().map(|c| c as usize);
            let read = |b: &wgpu::Buffer, n: usize| -> Result<Vec<Class>, GpuError> {
                Ok(kernel::read_back::<u32>(&self.ctx, b, n)?
                    .into_iter()
                    .map(|c| Class::from_u8(c as u8))
                    .collect())
            };
            Ok(Classification {
                triangles: read(&self.resident.triangle_class, nt)?,
                edges: read(&self.resident.edge_class, ne)?,
                vertices: read(&self.resident.vertex_class, nv)?,
            })
        })
    }

    /// The α-shape at `alpha`: classified on the GPU, assembled on the CPU by the core's
    /// pipeline.
    ///
    /// ```
    /// use alphashade_core::{Alpha, AlphaShape, Mode, Triangulation};
    /// use alphashade_gpu::{ContextOptions, GpuAlphaShape, GpuContext};
    /// let Some(ctx) = GpuContext::for_examples() else { return };
    /// let points = alphashade_core::generate::annulus(2000, 0.5, 1.0, 1);
    /// let gpu = GpuAlphaShape::new(&ctx, Triangulation::new(&points).unwrap()).unwrap();
    /// let alpha = Alpha::radius(0.06).unwrap();
    /// let shape = gpu.at(alpha, Mode::General).unwrap();
    /// assert_eq!(shape, AlphaShape::new(&points).unwrap().at(alpha, Mode::General));
    /// assert_eq!(shape.betti, [1, 1]); // one ring around the annulus' hole
    /// ```
    pub fn at(&self, alpha: Alpha, mode: Mode) -> Result<Shape, GpuError> {
        self.at_with(alpha, mode, &AreaFilter::default(), &MeshOptions::default())
    }

    /// The shape at `alpha` after the area filter and the mesh options (see
    /// `alphashade_core::AlphaShape::at_with`), classified on the GPU.
    ///
    /// ```
    /// use alphashade_core::{AreaFilter, Alpha, AlphaShape, MeshOptions, Mode, Triangulation};
    /// use alphashade_gpu::{ContextOptions, GpuAlphaShape, GpuContext};
    /// let Some(ctx) = GpuContext::for_examples() else { return };
    /// let points = alphashade_core::generate::clusters(2000, 3, 0.1, 1);
    /// let gpu = GpuAlphaShape::new(&ctx, Triangulation::new(&points).unwrap()).unwrap();
    /// let (alpha, big) = (Alpha::radius(0.03).unwrap(), AreaFilter { drop_regions_below: 0.1, ..Default::default() });
    /// let kept = gpu.at_with(alpha, Mode::Regularized, &big, &MeshOptions::default()).unwrap();
    /// assert_eq!(kept, AlphaShape::new(&points).unwrap().at_filtered(alpha, Mode::Regularized, &big).unwrap());
    /// ```
    pub fn at_with(
        &self,
        alpha: Alpha,
        mode: Mode,
        filter: &AreaFilter,
        mesh: &MeshOptions,
    ) -> Result<Shape, GpuError> {
        self.family.shape_with(self, alpha, mode, filter, mesh)
    }

    /// The REGULARIZED α-shape at `alpha` as a mesh after `options`: classified on the GPU,
    /// the options and the buffers on the CPU — bit for bit the mesh of
    /// `alphashade_core::AlphaShape::mesh`. (Hosts that draw straight from the GPU bind
    /// [`Self::resident`]'s `points`, `triangles` and `triangle_class` after
    /// [`Self::classify_on_gpu`] instead.)
    ///
    /// ```
    /// use alphashade_core::{Alpha, AlphaShape, MeshOptions, Triangulation};
    /// use alphashade_gpu::{ContextOptions, GpuAlphaShape, GpuContext};
    /// let Some(ctx) = GpuContext::for_examples() else { return };
    /// // A unit square with its centre: four triangles of circumradius 0.5.
    /// let points = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.5, 0.5]];
    /// let gpu = GpuAlphaShape::new(&ctx, Triangulation::new(&points).unwrap()).unwrap();
    /// let (alpha, options) = (Alpha::radius(1.0).unwrap(), MeshOptions::default());
    /// let mesh = gpu.mesh(alpha, &options).unwrap();
    /// assert_eq!(mesh.triangle_count(), 4);
    /// assert_eq!(mesh, AlphaShape::new(&points).unwrap().mesh(alpha, &options).unwrap());
    /// ```
    pub fn mesh(&self, alpha: Alpha, options: &MeshOptions) -> Result<Mesh, GpuError> {
        self.family.mesh_with(self, alpha, options)
    }

    /// Only the ids of the regular (boundary) edges at `alpha`, ascending: the edges'
    /// classification on the GPU, their regular ones packed into a bitmask there, and a
    /// read-back of just that (one bit an edge, expanded on the CPU: see
    /// [`Compact::marked`](crate::compact::Compact::marked)). The resident edge classes are
    /// this α's afterwards; the triangle and vertex classes are left as they were (a host
    /// that draws them calls [`Self::classify_on_gpu`] or [`Self::record_classification`]).
    ///
    /// ```
    /// use alphashade_core::{Alpha, AlphaShape, Class, Mode, Triangulation};
    /// use alphashade_gpu::{ContextOptions, GpuAlphaShape, GpuContext};
    /// let Some(ctx) = GpuContext::for_examples() else { return };
    /// let points = alphashade_core::generate::annulus(2000, 0.5, 1.0, 1);
    /// let gpu = GpuAlphaShape::new(&ctx, Triangulation::new(&points).unwrap()).unwrap();
    /// let alpha = Alpha::radius(0.06).unwrap();
    /// let ids = gpu.regular_edge_ids(alpha, Mode::Regularized).unwrap();
    /// let cpu = AlphaShape::from_triangulation(gpu.triangulation().clone()).unwrap().classify(alpha, Mode::Regularized);
    /// let expected: Vec<u32> = (0..).zip(&cpu.edges).filter(|(_, &k)| k == Class::Regular).map(|(e, _)| e).collect();
    /// assert_eq!(ids, expected); // ascending
    /// ```
    pub fn regular_edge_ids(&self, alpha: Alpha, mode: Mode) -> Result<Vec<u32>, GpuError> {
        // The edges only: they decide their triangles from the values, and neither the
        // triangles' nor the vertices' classes are needed for the boundary (those resident
        // classes are left as they were).
        let [_, ne, _] = self.counts();
        let edges_only = [0, ne, 0];
        let _classes = self.hold_classes();
        self.ctx.scoped(|| {
            self.classify
                .run(&self.ctx, &self.resident, edges_only, alpha, mode)?;
            self.compact.marked(
                &self.ctx,
                &self.resident.edge_class,
                self.counts()[1],
                Class::Regular as u32,
            )
        })
    }
}

/// The GPU as the core's [`Classifier`]: each classification one dispatch, read back.
impl Classifier for GpuAlphaShape {
    type Error = GpuError;

    fn classify(
        &self,
        _family: &AlphaShape,
        alpha: Alpha,
        mode: Mode,
    ) -> Result<Classification, GpuError> {
        GpuAlphaShape::classify(self, alpha, mode)
    }

    /// In the f64 tier the kernel compares the very values the family holds (read back
    /// from the GPU) as the CPU does; the f32 tier compares their f32 roundings.
    fn mirrors_the_values(&self) -> bool {
        self.ctx.precision() == crate::context::Precision::F64
    }
}
