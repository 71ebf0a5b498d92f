//! `classify.wgsl`: the class of every simplex at one α, into the resident class buffers.
//! CPU mirror: `alphashade_core::classification`.

use alphashade_core::{Alpha, Mode};

use crate::context::{GpuContext, Precision};
use crate::error::GpuError;
use crate::kernel::{self, WORKGROUP};
use crate::resident::Resident;

/// The source of the kernel.
pub const SOURCE: &str = include_str!("../shaders/classify.wgsl");

/// The three classification pipelines, compiled once.
#[derive(Debug)]
pub struct Classify {
    triangles: wgpu::ComputePipeline,
    edges: wgpu::ComputePipeline,
    vertices: wgpu::ComputePipeline,
}

impl Classify {
    /// Compiles the kernel.
    pub fn new(ctx: &GpuContext) -> Self {
        let module = kernel::module(ctx, "classify", SOURCE);
        Classify {
            triangles: kernel::pipeline(ctx, &module, "classify_triangles"),
            edges: kernel::pipeline(ctx, &module, "classify_edges"),
            vertices: kernel::pipeline(ctx, &module, "classify_vertices"),
        }
    }

    /// Classifies the first `counts = [triangles, edges, vertices]` simplices at `alpha`
    /// (triangles first: edges read them; a zero count skips that kind).
    pub fn run(
        &self,
        ctx: &GpuContext,
        r: &Resident,
        counts: [u32; 3],
        alpha: Alpha,
        mode: Mode,
    ) -> Result<(), GpuError> {
        let r2 = alpha.squared_radius() * r.scale * r.scale;
        let general = u32::from(mode == Mode::General);
        let params = |count: u32, grid_width: u32| -> Vec<u8> {
            let mut b = match ctx.precision() {
                Precision::F64 => r2.to_le_bytes().to_vec(),
                // The nearest f32: the f32 tier is exact only away from ties (see Precision).
                Precision::F32 => (r2 as f32).to_le_bytes().to_vec(),
            };
            for w in [count, grid_width, general, 0] {
                b.extend_from_slice(&w.to_le_bytes());
            }
            b
        };
        let [nt, ne, nv] = counts;
        let jobs = [
            (
                &self.triangles,
                nt,
                vec![(1, &r.triangle_value), (6, &r.triangle_class)],
            ),
            (
                &self.edges,
                ne,
                vec![
                    (2, &r.edge_value),
                    (3, &r.edge_triangles),
                    (6, &r.triangle_class),
                    (7, &r.edge_class),
                ],
            ),
            (
                &self.vertices,
                nv,
                vec![
                    (4, &r.vertex_first),
                    (5, &r.vertex_last),
                    (8, &r.vertex_class),
                ],
            ),
        ];
        let mut prepared = Vec::new();
        for (pipeline, count, buffers) in &jobs {
            if *count == 0 {
                continue;
            }
            let grid = kernel::grid(ctx, *count, WORKGROUP);
            let p = kernel::uniform(ctx, &params(*count, grid.2));
            let mut entries: Vec<(u32, &wgpu::Buffer)> = vec![(0, &p)];
            entries.extend(buffers.iter().map(|&(b, buf)| (b, buf)));
            let bg = kernel::bind(ctx, pipeline, &entries);
            prepared.push((*pipeline, bg, grid, p));
        }
        kernel::submit(ctx, |pass| {
            for (pipeline, bg, grid, _) in &prepared {
                kernel::dispatch(pass, pipeline, bg, *grid);
            }
        });
        Ok(())
    }
}
