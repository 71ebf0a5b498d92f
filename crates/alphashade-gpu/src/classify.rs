//! `classify.wgsl`: the class of every simplex at one α, into the resident class buffers.
//! CPU mirror: `alphashade_core::classification`.

use alphashade_core::{Alpha, Mode};

use crate::context::{GpuContext, Precision};
use crate::error::GpuError;
use crate::kernel::{self, WORKGROUP};
use crate::resident::Resident;

/// The source of the kernel.
///
/// ```
/// for entry in ["classify_triangles", "classify_edges", "classify_vertices"] {
///     assert!(alphashade_gpu::classify::SOURCE.contains(&format!("fn {entry}(")));
/// }
/// ```
pub const SOURCE: &str = include_str!("../shaders/classify.wgsl");

/// The three classification pipelines, compiled once.
///
/// ```
/// use alphashade_core::{internals::filtration::Filtration, Alpha, AlphaShape, Class, Mode, Triangulation};
/// use alphashade_gpu::{classify::Classify, compact::{compact_cpu, Compact}, ContextOptions, GpuContext, Resident};
/// let Some(ctx) = GpuContext::for_examples() else { return };
/// // A unit square with its centre (four triangles of r² = 0.25) and a far point (r² ≈ 1.13).
/// let points = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.5, 0.5], [3.0, 0.5]];
/// let t = Triangulation::new(&points).unwrap();
/// let r = Resident::upload(&ctx, &t, &Filtration::new(&t)).unwrap();
/// let (nt, alpha) = (t.triangles().len() as u32, Alpha::radius(1.0).unwrap());
/// // Triangles only.
/// Classify::new(&ctx).run(&ctx, &r, [nt, 0, 0], alpha, Mode::Regularized).unwrap();
/// let interior = Compact::new(&ctx).run(&ctx, &r.triangle_class, nt, Class::Interior as u32).unwrap();
/// let cpu = AlphaShape::from_triangulation(t).unwrap().classify(alpha, Mode::Regularized);
/// let cpu_classes: Vec<u32> = cpu.triangles.iter().map(|&c| c as u32).collect();
/// assert_eq!(interior, compact_cpu(&cpu_classes, Class::Interior as u32));
/// assert_eq!(interior.len(), 4);
/// ```
#[derive(Debug)]
pub struct Classify {
    triangles: wgpu::ComputePipeline,
    edges: wgpu::ComputePipeline,
    vertices: wgpu::ComputePipeline,
}

impl Classify {
    /// Compiles the kernel.
    ///
    /// ```
    /// # use alphashade_core::{internals::filtration::Filtration, Alpha, AlphaShape, Class, Mode, Triangulation};
    /// # use alphashade_gpu::{classify::Classify, compact::{compact_cpu, Compact}, ContextOptions, GpuContext, Resident};
    /// # let Some(ctx) = GpuContext::for_examples() else { return };
    /// # // A unit square with its centre (four triangles of r² = 0.25) and a far point (r² ≈ 1.13).
    /// # let points = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.5, 0.5], [3.0, 0.5]];
    /// # let t = Triangulation::new(&points).unwrap();
    /// # let r = Resident::upload(&ctx, &t, &Filtration::new(&t)).unwrap();
    /// # let (nt, alpha) = (t.triangles().len() as u32, Alpha::radius(1.0).unwrap());
    /// // (the setup of `Classify`: the uploaded values of six points)
    /// let (classify, compact) = (Classify::new(&ctx), Compact::new(&ctx)); // compiled once
    /// for (radius, interior) in [(0.1, 0), (1.0, 4), (2.0, 5)] {
    ///     classify.run(&ctx, &r, [nt, 0, 0], Alpha::radius(radius).unwrap(), Mode::Regularized).unwrap();
    ///     let ids = compact.run(&ctx, &r.triangle_class, nt, Class::Interior as u32).unwrap();
    ///     assert_eq!(ids.len(), interior);
    /// }
    /// ```
    pub fn new(ctx: &GpuContext) -> Self {
        let module = kernel::module(ctx, "classify", SOURCE);
        Classify {
            triangles: kernel::pipeline(ctx, &module, "classify_triangles"),
            edges: kernel::pipeline(ctx, &module, "classify_edges"),
            vertices: kernel::pipeline(ctx, &module, "classify_vertices"),
        }
    }

    /// Classifies the first `counts = [triangles, edges, vertices]` simplices at `alpha`
    /// (each kind on its own: a zero count skips it).
    ///
    /// ```
    /// # use alphashade_core::{internals::filtration::Filtration, Alpha, AlphaShape, Class, Mode, Triangulation};
    /// # use alphashade_gpu::{classify::Classify, compact::{compact_cpu, Compact}, ContextOptions, GpuContext, Resident};
    /// # let Some(ctx) = GpuContext::for_examples() else { return };
    /// # // A unit square with its centre (four triangles of r² = 0.25) and a far point (r² ≈ 1.13).
    /// # let points = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.5, 0.5], [3.0, 0.5]];
    /// # let t = Triangulation::new(&points).unwrap();
    /// # let r = Resident::upload(&ctx, &t, &Filtration::new(&t)).unwrap();
    /// # let (nt, alpha) = (t.triangles().len() as u32, Alpha::radius(1.0).unwrap());
    /// // (the setup of `Classify`: the uploaded values of six points)
    /// let ne = t.edges().len() as u32; // the edges alone: no triangle pass needed
    /// Classify::new(&ctx).run(&ctx, &r, [0, ne, 0], alpha, Mode::Regularized).unwrap();
    /// let regular = Compact::new(&ctx).run(&ctx, &r.edge_class, ne, Class::Regular as u32).unwrap();
    /// let cpu = AlphaShape::from_triangulation(t).unwrap().classify(alpha, Mode::Regularized);
    /// let cpu_edges: Vec<u32> = cpu.edges.iter().map(|&c| c as u32).collect();
    /// assert_eq!(regular, compact_cpu(&cpu_edges, Class::Regular as u32));
    /// assert_eq!(regular.len(), 4); // the square's sides
    /// ```
    pub fn run(
        &self,
        ctx: &GpuContext,
        r: &Resident,
        counts: [u32; 3],
        alpha: Alpha,
        mode: Mode,
    ) -> Result<(), GpuError> {
        let mut encoder = ctx.device().create_command_encoder(&Default::default());
        self.record(ctx, r, counts, alpha, mode, &mut encoder);
        ctx.queue().submit([encoder.finish()]);
        Ok(())
    }

    /// [`Classify::run`] recorded into the caller's `encoder` instead of submitted: a host
    /// that draws from the class buffers (the app's paint callback) classifies and draws in
    /// one submission, with no wait and no read-back.
    ///
    /// ```
    /// # use alphashade_core::{internals::filtration::Filtration, Alpha, AlphaShape, Class, Mode, Triangulation};
    /// # use alphashade_gpu::{classify::Classify, compact::{compact_cpu, Compact}, ContextOptions, GpuContext, Resident};
    /// # let Some(ctx) = GpuContext::for_examples() else { return };
    /// # let points = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.5, 0.5], [3.0, 0.5]];
    /// # let t = Triangulation::new(&points).unwrap();
    /// # let r = Resident::upload(&ctx, &t, &Filtration::new(&t)).unwrap();
    /// let nt = t.triangles().len() as u32;
    /// let mut encoder = ctx.device().create_command_encoder(&Default::default());
    /// Classify::new(&ctx).record(&ctx, &r, [nt, 0, 0], Alpha::radius(1.0).unwrap(), Mode::Regularized, &mut encoder);
    /// ctx.queue().submit([encoder.finish()]); // the host's own submission
    /// let inside = Compact::new(&ctx).run(&ctx, &r.triangle_class, nt, Class::Interior as u32).unwrap();
    /// assert_eq!(inside.len(), 4);
    /// ```
    pub fn record(
        &self,
        ctx: &GpuContext,
        r: &Resident,
        counts: [u32; 3],
        alpha: Alpha,
        mode: Mode,
        encoder: &mut wgpu::CommandEncoder,
    ) {
        let r2 = alpha.as_squared() * r.scale * r.scale;
        let general = u32::from(mode == Mode::General);
        let real = kernel::real_size(ctx.precision());
        // The triangle values the edges read at random: in up to two bindings.
        let triangles = (r.triangle_value.size() / real) as u32;
        let (values_low, values_high, values_split) = kernel::halves(ctx, triangles, real);
        let params = |count: u32, grid_width: u32| -> Vec<u8> {
            // α = ∞ is compared as the largest finite value: every finite value is in, while
            // the +∞ markers (a vertex with no triangle, a vertex on the hull) stay out, as on
            // the CPU (`classification::finite_squared_radius`).
            let mut b = match ctx.precision() {
                Precision::F64 => r2.min(f64::MAX).to_le_bytes().to_vec(),
                // The nearest f32: the f32 tier is exact only away from ties (see Precision).
                Precision::F32 => (r2 as f32).min(f32::MAX).to_le_bytes().to_vec(),
            };
            let weighted = u32::from(r.vertex_own.is_some());
            for w in [count, grid_width, general, values_split, weighted] {
                b.extend_from_slice(&w.to_le_bytes());
            }
            b
        };
        let [nt, ne, nv] = counts;
        // Per kind: the pipeline, how many, the widest element, and the bindings of one
        // window (the triangle values the edges read at random are bound whole, in halves).
        type Bindings<'a> = Box<dyn Fn(kernel::Window) -> Vec<(u32, wgpu::BufferBinding<'a>)> + 'a>;
        let jobs: [(&wgpu::ComputePipeline, u32, u64, Bindings<'_>); 3] = [
            (
                &self.triangles,
                nt,
                real,
                Box::new(|w| {
                    vec![
                        (1, kernel::window(&r.triangle_value, w, real)),
                        (6, kernel::window(&r.triangle_class, w, 4)),
                    ]
                }),
            ),
            (
                &self.edges,
                ne,
                8,
                Box::new(|w| {
                    vec![
                        (2, kernel::window(&r.edge_value, w, real)),
                        (1, kernel::window(&r.triangle_value, values_low, real)),
                        (9, kernel::window(&r.triangle_value, values_high, real)),
                        (3, kernel::window(&r.edge_triangles, w, 8)),
                        (7, kernel::window(&r.edge_class, w, 4)),
                    ]
                }),
            ),
            (
                &self.vertices,
                nv,
                real,
                Box::new(|w| {
                    vec![
                        (4, kernel::window(&r.vertex_first, w, real)),
                        (5, kernel::window(&r.vertex_last, w, real)),
                        (8, kernel::window(&r.vertex_class, w, 4)),
                        // Unweighted: never read (any buffer of the window's size).
                        (
                            10,
                            kernel::window(
                                r.vertex_own.as_ref().unwrap_or(&r.vertex_first),
                                w,
                                real,
                            ),
                        ),
                    ]
                }),
            ),
        ];
        let mut prepared = Vec::new();
        for (pipeline, count, element_bytes, bindings) in &jobs {
            for w in kernel::windows(ctx, *count, *element_bytes, kernel::GRANULE) {
                let grid = kernel::grid(ctx, w.len, WORKGROUP);
                let p = kernel::uniform(ctx, &params(w.len, grid.2));
                let mut entries = vec![(0, kernel::whole(&p))];
                entries.extend(bindings(w));
                let bg = kernel::bind(ctx, pipeline, &entries);
                prepared.push((*pipeline, bg, grid));
            }
        }
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("classify"),
            timestamp_writes: None,
        });
        for (pipeline, bg, grid) in &prepared {
            kernel::dispatch(&mut pass, pipeline, bg, *grid);
        }
    }
}
