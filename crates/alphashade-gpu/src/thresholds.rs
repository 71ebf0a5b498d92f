//! `thresholds.wgsl`: the α value of every triangle and edge on the GPU; the CPU refines
//! the flagged (ill-conditioned) ones with the exact reference (`alphashade_core::filtration`).

use alphashade_core::internals::filtration::{edge_value, triangle_value};
use alphashade_core::Triangulation;

use crate::context::GpuContext;
use crate::error::GpuError;
use crate::kernel::{self, WORKGROUP};
use crate::resident::Resident;

/// The source of the kernel (before [`crate::wgsl::compose`]).
///
/// ```
/// use alphashade_core::internals::geometry::ILL_CONDITIONED_RATIO;
/// use alphashade_gpu::{thresholds, wgsl::compose, Precision};
/// // In the f64 tier the kernel flags exactly what the CPU reference refines.
/// let line = format!("const ILL_CONDITIONED_RATIO = {ILL_CONDITIONED_RATIO};");
/// assert!(compose(thresholds::SOURCE, Precision::F64, &[]).contains(&line));
/// ```
pub const SOURCE: &str = include_str!("../shaders/thresholds.wgsl");

/// What [`run`] leaves: values in f64 units, equal to the CPU reference's (bit for bit on
/// adapters without contraction in the f64 tier), and how many were refined on the CPU.
///
/// ```
/// use alphashade_core::{internals::filtration::Filtration, Triangulation};
/// use alphashade_gpu::{thresholds, ContextOptions, GpuContext, Resident};
/// let Some(ctx) = GpuContext::for_examples() else { return };
/// let t = Triangulation::new(&alphashade_core::generate::uniform(1000, 2)).unwrap();
/// let v = thresholds::run(&ctx, &t, &Resident::upload(&ctx, &t).unwrap()).unwrap();
/// let cpu = Filtration::new(&t);
/// assert_eq!((v.triangle_squared.len(), v.edge_squared.len()), (t.triangles().len(), t.edges().len()));
/// // Bit for bit in the f64 tier on adapters without contraction; close in any tier.
/// let close = |gpu: &[f64], cpu: &[f64]| gpu.iter().zip(cpu).all(|(g, c)| (g - c).abs() <= 1e-3 * c);
/// assert!(close(&v.triangle_squared, cpu.triangle_squared()) && close(&v.edge_squared, cpu.edge_squared()));
/// ```
pub struct Values {
    /// Squared circumradius per triangle.
    pub triangle_squared: Vec<f64>,
    /// Value per edge.
    pub edge_squared: Vec<f64>,
    /// Triangles flagged and refined on the CPU.
    pub refined_triangles: usize,
    /// Edges flagged and refined on the CPU.
    pub refined_edges: usize,
}

fn params(count: u32, grid_width: u32, points_split: u32, values_split: u32) -> [u32; 4] {
    [count, grid_width, points_split, values_split]
}

/// Computes every value on the GPU into `r.triangle_value` / `r.edge_value`, refines the
/// flagged ones on the CPU (and writes them back), and returns them.
///
/// ```
/// use alphashade_core::{internals::filtration::Filtration, Triangulation};
/// use alphashade_gpu::{thresholds, ContextOptions, GpuContext, Resident};
/// let Some(ctx) = GpuContext::for_examples() else { return };
/// let t = Triangulation::new(&alphashade_core::generate::uniform(1000, 2)).unwrap();
/// let v = thresholds::run(&ctx, &t, &Resident::upload(&ctx, &t).unwrap()).unwrap();
/// let cpu = Filtration::new(&t);
/// let worst = v.triangle_squared.iter().zip(cpu.triangle_squared()).map(|(g, c)| ((g - c) / c).abs()).fold(0.0, f64::max);
/// assert!(worst <= 1e-3); // any tier
/// if ctx.precision() == alphashade_gpu::Precision::F64 && ctx.adapter_name().starts_with("llvmpipe") {
///     assert_eq!(v.triangle_squared, cpu.triangle_squared()); // no contraction: bit for bit
///     assert_eq!(v.edge_squared, cpu.edge_squared());
/// }
/// ```
pub fn run(ctx: &GpuContext, t: &Triangulation, r: &Resident) -> Result<Values, GpuError> {
    let module = kernel::module(ctx, "thresholds", SOURCE);
    let tri_pipeline = kernel::pipeline(ctx, &module, "triangle_thresholds");
    let edge_pipeline = kernel::pipeline(ctx, &module, "edge_thresholds");
    let n_tri = t.triangles().len() as u32;
    let n_edge = t.edges().len() as u32;
    let flags = kernel::scratch(ctx, "flags", 4 * n_tri.max(n_edge) as u64)?;
    let value_scale = r.scale * r.scale;
    let real = kernel::real_size(ctx.precision());
    let (points_low, points_high, points_split) =
        kernel::halves(ctx, t.unique_points() as u32, 2 * real);

    // Triangles: 3 corner ids (12 bytes) are the widest element.
    let dispatches = kernel::windows(ctx, n_tri, 12, kernel::GRANULE)
        .into_iter()
        .map(|w| {
            let grid = kernel::grid(ctx, w.len, WORKGROUP);
            let params = params(w.len, grid.2, points_split, 0);
            let p = kernel::uniform(ctx, bytemuck::cast_slice(&params));
            let bg = kernel::bind(
                ctx,
                &tri_pipeline,
                &[
                    (0, kernel::whole(&p)),
                    (1, kernel::window(&r.points, points_low, 2 * real)),
                    (9, kernel::window(&r.points, points_high, 2 * real)),
                    (2, kernel::window(&r.triangles, w, 12)),
                    (5, kernel::window(&r.triangle_value, w, real)),
                    (7, kernel::window(&flags, w, 4)),
                ],
            );
            (bg, grid)
        })
        .collect::<Vec<_>>();
    kernel::submit(ctx, |pass| {
        for (bg, grid) in &dispatches {
            kernel::dispatch(pass, &tri_pipeline, bg, *grid);
        }
    });
    let (triangle_squared, refined_triangles) =
        refine(ctx, &r.triangle_value, &flags, n_tri, value_scale, |tri| {
            triangle_value(t, tri as u32).0
        })?;

    // Edges: their ends and opposite corners (4 ids, 16 bytes) are the widest element,
    // uploaded for this pass only, so that it reads no triangle at random.
    let corners = kernel::storage(ctx, "edge_corners", bytemuck::cast_slice(&t.edge_corners()))?;
    let (values_low, values_high, values_split) = kernel::halves(ctx, n_tri, real);
    let dispatches = kernel::windows(ctx, n_edge, 16, kernel::GRANULE)
        .into_iter()
        .map(|w| {
            let grid = kernel::grid(ctx, w.len, WORKGROUP);
            let params = params(w.len, grid.2, points_split, values_split);
            let p = kernel::uniform(ctx, bytemuck::cast_slice(&params));
            let bg = kernel::bind(
                ctx,
                &edge_pipeline,
                &[
                    (0, kernel::whole(&p)),
                    (1, kernel::window(&r.points, points_low, 2 * real)),
                    (9, kernel::window(&r.points, points_high, 2 * real)),
                    (4, kernel::window(&r.edge_triangles, w, 8)),
                    (10, kernel::window(&r.triangle_value, values_low, real)),
                    (11, kernel::window(&r.triangle_value, values_high, real)),
                    (6, kernel::window(&r.edge_value, w, real)),
                    (7, kernel::window(&flags, w, 4)),
                    (8, kernel::window(&corners, w, 16)),
                ],
            );
            (bg, grid)
        })
        .collect::<Vec<_>>();
    kernel::submit(ctx, |pass| {
        for (bg, grid) in &dispatches {
            kernel::dispatch(pass, &edge_pipeline, bg, *grid);
        }
    });
    let (edge_squared, refined_edges) =
        refine(ctx, &r.edge_value, &flags, n_edge, value_scale, |e| {
            edge_value(t, &triangle_squared, e)
        })?;
    Ok(Values {
        triangle_squared,
        edge_squared,
        refined_triangles,
        refined_edges,
    })
}

/// Reads `count` values and their flags back, recomputes the flagged ones with `exact` (the
/// CPU reference) and, if any, writes the corrected values back for the passes that read them.
fn refine(
    ctx: &GpuContext,
    values: &wgpu::Buffer,
    flags: &wgpu::Buffer,
    count: u32,
    value_scale: f64,
    exact: impl Fn(usize) -> f64,
) -> Result<(Vec<f64>, usize), GpuError> {
    let precision = ctx.precision();
    let words = count as usize * (kernel::real_size(precision) / 4) as usize;
    let raw: Vec<u32> = kernel::read_back(ctx, values, words)?;
    let mut out = kernel::reals_from(&raw, precision, value_scale);
    let flagged: Vec<u32> = kernel::read_back(ctx, flags, count as usize)?;
    let mut refined = 0;
    for (i, &f) in flagged.iter().enumerate() {
        if f != 0 {
            out[i] = exact(i);
            refined += 1;
        }
    }
    if refined > 0 {
        let bytes = kernel::real_bytes(out.iter().copied(), precision, value_scale);
        ctx.queue.write_buffer(values, 0, &bytes);
    }
    Ok((out, refined))
}
