//! [`GpuAlphaShape`]: the triangulation uploaded once, the filtration computed by the
//! `thresholds` kernel, and every α answered by one `classify` dispatch.

use alphashade_core::classification::{Class, Classification};
use alphashade_core::filtration::Filtration;
use alphashade_core::{Alpha, Mesh, MeshOptions, Mode, Shape, Triangulation};

use crate::classify::Classify;
use crate::compact::Compact;
use crate::context::GpuContext;
use crate::error::GpuError;
use crate::kernel;
use crate::radix_sort::RadixSort;
use crate::resident::Resident;
use crate::thresholds;

/// The α-filtration of a point set on the GPU. The same [`Shape`] as
/// `alphashade_core::AlphaShape` for every α (polygons are assembled on the CPU from the
/// GPU's classes).
///
/// ```no_run
/// use alphashade_core::{Alpha, Mode, Triangulation};
/// use alphashade_gpu::{ContextOptions, GpuAlphaShape, GpuContext};
/// let ctx = GpuContext::new(&ContextOptions::default())?;
/// let t = Triangulation::new(&alphashade_core::generate::uniform(10_000, 1))?;
/// let family = GpuAlphaShape::new(&ctx, t)?;
/// let shape = family.at(Alpha::radius(0.01)?, Mode::Regularized)?;
/// let boundary = family.regular_edge_ids(Alpha::radius(0.02)?, Mode::Regularized)?;
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug)]
pub struct GpuAlphaShape {
    ctx: GpuContext,
    triangulation: Triangulation,
    filtration: Filtration,
    resident: Resident,
    classify: Classify,
    compact: Compact,
    refined_edges: usize,
}

impl GpuAlphaShape {
    /// Uploads `triangulation` and computes its filtration on the GPU.
    pub fn new(ctx: &GpuContext, triangulation: Triangulation) -> Result<Self, GpuError> {
        ctx.scoped(|| {
            let resident = Resident::upload(ctx, &triangulation)?;
            let values = thresholds::run(ctx, &triangulation, &resident)?;
            let filtration = Filtration::from_values(
                &triangulation,
                values.triangle_squared,
                values.edge_squared,
                values.refined_triangles,
            );
            let precision = ctx.precision();
            let s2 = resident.scale * resident.scale;
            let first = kernel::real_bytes(
                filtration.vertex_first_triangle_squared().iter().copied(),
                precision,
                s2,
            );
            let last = kernel::real_bytes(
                filtration.vertex_last_triangle_squared().iter().copied(),
                precision,
                s2,
            );
            ctx.queue.write_buffer(&resident.vertex_first, 0, &first);
            ctx.queue.write_buffer(&resident.vertex_last, 0, &last);
            Ok(GpuAlphaShape {
                ctx: ctx.clone(),
                classify: Classify::new(ctx),
                compact: Compact::new(ctx),
                triangulation,
                filtration,
                resident,
                refined_edges: values.refined_edges,
            })
        })
    }

    /// Sorts the filtration on the GPU and installs the order in [`Self::filtration`] (so
    /// the spectrum and persistence use it); a no-op if it is already sorted.
    pub fn sort_on_gpu(&self) -> Result<(), GpuError> {
        if self.filtration.is_sorted() {
            return Ok(());
        }
        let order = self.ctx.scoped(|| {
            RadixSort::new(&self.ctx).filtration_order(
                &self.ctx,
                &self.compact,
                &self.resident,
                &self.filtration,
            )
        })?;
        self.filtration.install_order(order);
        Ok(())
    }

    /// The triangulation.
    pub fn triangulation(&self) -> &Triangulation {
        &self.triangulation
    }

    /// The filtration values (from the GPU, refined where flagged).
    pub fn filtration(&self) -> &Filtration {
        &self.filtration
    }

    /// The GPU buffers (layouts in [`Resident`]), for hosts that draw from them.
    pub fn resident(&self) -> &Resident {
        &self.resident
    }

    /// How many (triangle, edge) values the CPU refined.
    pub fn refined(&self) -> (usize, usize) {
        (self.filtration.refined_triangles(), self.refined_edges)
    }

    /// The context.
    pub fn context(&self) -> &GpuContext {
        &self.ctx
    }

    fn counts(&self) -> [u32; 3] {
        let t = &self.triangulation;
        [
            t.triangles().len() as u32,
            t.edges().len() as u32,
            t.unique_points() as u32,
        ]
    }

    /// Runs the classification at `alpha`, leaving the classes in the resident buffers
    /// (for a host that draws from them): no read-back.
    pub fn classify_on_gpu(&self, alpha: Alpha, mode: Mode) -> Result<(), GpuError> {
        self.ctx.scoped(|| {
            self.classify
                .run(&self.ctx, &self.resident, self.counts(), alpha, mode)
        })
    }

    /// Waits until the GPU has finished the submitted work (timing, or before a host reads the
    /// resident buffers from another queue).
    pub fn wait(&self) -> Result<(), GpuError> {
        self.ctx.wait()
    }

    /// The class of every simplex at `alpha`, classified on the GPU.
    pub fn classify(&self, alpha: Alpha, mode: Mode) -> Result<Classification, GpuError> {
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

    /// The α-shape at `alpha`: classified on the GPU, assembled on the CPU.
    pub fn at(&self, alpha: Alpha, mode: Mode) -> Result<Shape, GpuError> {
        let c = self.classify(alpha, mode)?;
        Ok(Shape::from_classification(
            &self.triangulation,
            &c,
            alpha,
            mode,
        ))
    }

    /// The REGULARIZED α-shape at `alpha` as a mesh after `options`: classified on the GPU,
    /// the options and the buffers on the CPU — bit for bit the mesh of
    /// `alphashade_core::AlphaShape::mesh`. (Hosts that draw straight from the GPU bind
    /// [`Self::resident`]'s `points`, `triangles` and `triangle_class` after
    /// [`Self::classify_on_gpu`] instead.)
    pub fn mesh(&self, alpha: Alpha, options: &MeshOptions) -> Result<Mesh, GpuError> {
        let mut c = self.classify(alpha, Mode::Regularized)?;
        c.apply_mesh_options(
            &self.triangulation,
            &self.filtration,
            Mode::Regularized,
            options,
        )
        .map_err(|e| GpuError::Validation(e.to_string()))?;
        Ok(Mesh::from_classification(&self.triangulation, &c))
    }

    /// Only the ids of the regular (boundary) edges at `alpha`, ascending: one classification
    /// and a compaction on the GPU, and a read-back of just those ids.
    pub fn regular_edge_ids(&self, alpha: Alpha, mode: Mode) -> Result<Vec<u32>, GpuError> {
        // Triangles and edges only: the vertices' classes are not needed for the boundary.
        let [nt, ne, _] = self.counts();
        let edges_only = [nt, ne, 0];
        self.ctx.scoped(|| {
            self.classify
                .run(&self.ctx, &self.resident, edges_only, alpha, mode)?;
            self.compact.run(
                &self.ctx,
                &self.resident.edge_class,
                self.counts()[1],
                Class::Regular as u32,
            )
        })
    }
}
