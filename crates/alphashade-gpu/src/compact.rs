//! `compact.wgsl`: the ascending ids of the simplices of one class (scan + scatter), so a new
//! α reads back only what it asks for. CPU mirror: [`compact_cpu`].

use crate::context::GpuContext;
use crate::error::GpuError;
use crate::kernel;

/// The source of the kernel.
pub const SOURCE: &str = include_str!("../shaders/compact.wgsl");

const BLOCK: u32 = 4096;

/// The CPU reference: ids `i` with `classes[i] == wanted`, ascending.
pub fn compact_cpu(classes: &[u32], wanted: u32) -> Vec<u32> {
    (0..classes.len() as u32)
        .filter(|&i| classes[i as usize] == wanted)
        .collect()
}

/// The compaction pipelines, compiled once, and their scratch buffers, grown as needed and
/// reused by every α.
#[derive(Debug)]
pub struct Compact {
    count: wgpu::ComputePipeline,
    scan: wgpu::ComputePipeline,
    scatter: wgpu::ComputePipeline,
    scratch: std::sync::Mutex<Option<Scratch>>,
}

#[derive(Debug)]
struct Scratch {
    elements: u32,
    sums: wgpu::Buffer,
    ids: wgpu::Buffer,
}

impl Compact {
    /// Compiles the kernel.
    pub fn new(ctx: &GpuContext) -> Self {
        let module = kernel::module(ctx, "compact", SOURCE);
        Compact {
            count: kernel::pipeline(ctx, &module, "count_blocks"),
            scan: kernel::pipeline(ctx, &module, "scan_blocks"),
            scatter: kernel::pipeline(ctx, &module, "scatter"),
            scratch: std::sync::Mutex::new(None),
        }
    }

    /// Exclusive prefix sum of the first `len` words of `buffer`, in place, the total written
    /// at `[len]` (the radix sort's tile counts use this too).
    pub fn scan_in_place(
        &self,
        ctx: &GpuContext,
        buffer: &wgpu::Buffer,
        len: u32,
    ) -> Result<(), GpuError> {
        let params = kernel::uniform(ctx, bytemuck::cast_slice(&[0, 1, 0, len]));
        let bg = kernel::bind(ctx, &self.scan, &[(0, &params), (2, buffer)]);
        kernel::submit(ctx, |pass| {
            kernel::dispatch(pass, &self.scan, &bg, (1, 1, 1))
        });
        Ok(())
    }

    /// The ids of the first `count` entries of `classes` equal to `wanted`, ascending.
    pub fn run(
        &self,
        ctx: &GpuContext,
        classes: &wgpu::Buffer,
        count: u32,
        wanted: u32,
    ) -> Result<Vec<u32>, GpuError> {
        if count == 0 {
            return Ok(Vec::new());
        }
        let blocks = count.div_ceil(BLOCK);
        let grid = kernel::grid(ctx, count, BLOCK);
        let params = kernel::uniform(ctx, bytemuck::cast_slice(&[count, grid.2, wanted, blocks]));
        let mut guard = self
            .scratch
            .lock()
            .map_err(|_| GpuError::Wait("a compaction panicked".into()))?;
        if guard.as_ref().is_none_or(|s| s.elements < count) {
            *guard = Some(Scratch {
                elements: count,
                sums: kernel::scratch(ctx, "block sums", 4 * (blocks as u64 + 1))?,
                ids: kernel::scratch(ctx, "ids", 4 * count as u64)?,
            });
        }
        let Some(Scratch { sums, ids, .. }) = guard.as_ref() else {
            return Err(GpuError::Wait("no scratch".into()));
        };
        let entries = [(0, &params), (1, classes), (2, sums), (3, ids)];
        let count_bg = kernel::bind(ctx, &self.count, &entries[..3]);
        let scan_entries = [(0, &params), (2, sums)];
        let scan_bg = kernel::bind(ctx, &self.scan, &scan_entries);
        let scatter_bg = kernel::bind(ctx, &self.scatter, &entries);
        kernel::submit(ctx, |pass| {
            kernel::dispatch(pass, &self.count, &count_bg, grid);
            kernel::dispatch(pass, &self.scan, &scan_bg, (1, 1, 1));
            kernel::dispatch(pass, &self.scatter, &scatter_bg, grid);
        });
        // The total sits after the block offsets.
        let total = kernel::read_back_at::<u32>(ctx, sums, blocks as u64 * 4, 1)?[0];
        kernel::read_back(ctx, ids, total as usize)
    }
}
