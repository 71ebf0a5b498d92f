//! `thresholds.wgsl`: the α value of every triangle and edge on the GPU; the CPU refines
//! the flagged (ill-conditioned) ones with the exact reference (`alphashade_core::filtration`).

use alphashade_core::filtration::{edge_value, triangle_value};
use alphashade_core::Triangulation;

use crate::context::GpuContext;
use crate::error::GpuError;
use crate::kernel::{self, WORKGROUP};
use crate::resident::Resident;

/// The source of the kernel.
pub const SOURCE: &str = include_str!("../shaders/thresholds.wgsl");

/// What [`run`] leaves: values in f64 units, equal to the CPU reference's (bit for bit on
/// adapters without contraction in the f64 tier), and how many were refined on the CPU.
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

fn params(count: u32, grid_width: u32) -> [u32; 4] {
    [count, grid_width, 0, 0]
}

/// Computes every value on the GPU into `r.triangle_value` / `r.edge_value`, refines the
/// flagged ones on the CPU (and writes them back), and returns them.
pub fn run(ctx: &GpuContext, t: &Triangulation, r: &Resident) -> Result<Values, GpuError> {
    let precision = ctx.precision();
    let module = kernel::module(ctx, "thresholds", SOURCE);
    let tri_pipeline = kernel::pipeline(ctx, &module, "triangle_thresholds");
    let edge_pipeline = kernel::pipeline(ctx, &module, "edge_thresholds");
    let n_tri = t.triangles().len() as u32;
    let n_edge = t.edges().len() as u32;
    let flags = kernel::scratch(ctx, "flags", 4 * n_tri.max(n_edge) as u64)?;
    let value_scale = r.scale * r.scale;

    // Triangles.
    let grid = kernel::grid(ctx, n_tri, WORKGROUP);
    let p = kernel::uniform(ctx, bytemuck::cast_slice(&params(n_tri, grid.2)));
    let bg = kernel::bind(
        ctx,
        &tri_pipeline,
        &[
            (0, &p),
            (1, &r.points),
            (2, &r.triangles),
            (5, &r.triangle_value),
            (7, &flags),
        ],
    );
    if n_tri > 0 {
        kernel::submit(ctx, |pass| kernel::dispatch(pass, &tri_pipeline, &bg, grid));
    }
    let raw: Vec<u32> = kernel::read_back(
        ctx,
        &r.triangle_value,
        n_tri as usize * (kernel::real_size(precision) / 4) as usize,
    )?;
    let mut triangle_squared = kernel::reals_from(&raw, precision, value_scale);
    let tri_flags: Vec<u32> = kernel::read_back(ctx, &flags, n_tri as usize)?;
    let mut refined_triangles = 0;
    for (tri, &f) in tri_flags.iter().enumerate() {
        if f != 0 {
            triangle_squared[tri] = triangle_value(t, tri as u32).0;
            refined_triangles += 1;
        }
    }
    if refined_triangles > 0 {
        // The edge pass reads the triangle values: give it the refined ones.
        let bytes = kernel::real_bytes(triangle_squared.iter().copied(), precision, value_scale);
        ctx.queue.write_buffer(&r.triangle_value, 0, &bytes);
    }

    // Edges.
    let grid = kernel::grid(ctx, n_edge, WORKGROUP);
    let p = kernel::uniform(ctx, bytemuck::cast_slice(&params(n_edge, grid.2)));
    let bg = kernel::bind(
        ctx,
        &edge_pipeline,
        &[
            (0, &p),
            (1, &r.points),
            (2, &r.triangles),
            (3, &r.edges),
            (4, &r.edge_triangles),
            (5, &r.triangle_value),
            (6, &r.edge_value),
            (7, &flags),
        ],
    );
    if n_edge > 0 {
        kernel::submit(ctx, |pass| {
            kernel::dispatch(pass, &edge_pipeline, &bg, grid)
        });
    }
    let raw: Vec<u32> = kernel::read_back(
        ctx,
        &r.edge_value,
        n_edge as usize * (kernel::real_size(precision) / 4) as usize,
    )?;
    let mut edge_squared = kernel::reals_from(&raw, precision, value_scale);
    let edge_flags: Vec<u32> = kernel::read_back(ctx, &flags, n_edge as usize)?;
    let mut refined_edges = 0;
    for (e, &f) in edge_flags.iter().enumerate() {
        if f != 0 {
            edge_squared[e] = edge_value(t, &triangle_squared, e);
            refined_edges += 1;
        }
    }
    if refined_edges > 0 {
        let bytes = kernel::real_bytes(edge_squared.iter().copied(), precision, value_scale);
        ctx.queue.write_buffer(&r.edge_value, 0, &bytes);
    }
    Ok(Values {
        triangle_squared,
        edge_squared,
        refined_triangles,
        refined_edges,
    })
}
