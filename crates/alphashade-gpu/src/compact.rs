//! `compact.wgsl`: the ascending ids of the simplices of one class (scan + scatter), so a new
//! α reads back only what it asks for. CPU mirror: [`compact_cpu`].

use crate::context::GpuContext;
use crate::error::GpuError;
use crate::kernel;

/// The source of the kernel.
///
/// ```
/// for entry in ["count_blocks", "scan_blocks", "scatter"] {
///     assert!(alphashade_gpu::compact::SOURCE.contains(&format!("fn {entry}(")));
/// }
/// ```
pub const SOURCE: &str = include_str!("../shaders/compact.wgsl");

const BLOCK: u32 = 4096;

/// The CPU reference: ids `i` with `classes[i] == wanted`, ascending.
///
/// ```
/// use alphashade_gpu::compact::compact_cpu;
/// assert_eq!(compact_cpu(&[2, 0, 2, 3, 2], 2), vec![0, 2, 4]);
/// assert!(compact_cpu(&[0, 1], 3).is_empty());
/// ```
pub fn compact_cpu(classes: &[u32], wanted: u32) -> Vec<u32> {
    (0..classes.len() as u32)
        .filter(|&i| classes[i as usize] == wanted)
        .collect()
}

/// The compaction pipelines, compiled once, and their scratch buffers, grown as needed and
/// reused by every α.
///
/// ```
/// # fn upload(ctx: &alphashade_gpu::GpuContext, words: &[u32]) -> wgpu::Buffer {
/// #     let bytes: Vec<u8> = words.iter().flat_map(|w| w.to_le_bytes()).collect();
/// #     let usage = wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC | wgpu::BufferUsages::COPY_DST;
/// #     let buffer = ctx.device().create_buffer(&wgpu::BufferDescriptor { label: None, size: bytes.len() as u64, usage, mapped_at_creation: false });
/// #     ctx.queue().write_buffer(&buffer, 0, &bytes);
/// #     buffer
/// # }
/// use alphashade_gpu::{compact::{compact_cpu, Compact}, ContextOptions, GpuContext};
/// let Some(ctx) = GpuContext::for_examples() else { return };
/// // Several blocks of 4096, so the block sums are scanned too.
/// let classes: Vec<u32> = (0..10_000u32).map(|i| i.wrapping_mul(2_654_435_761) >> 30).collect();
/// let buffer = upload(&ctx, &classes); // a storage buffer of u32 (hidden helper)
/// let compact = Compact::new(&ctx);
/// for wanted in 0..4 {
///     assert_eq!(compact.run(&ctx, &buffer, 10_000, wanted).unwrap(), compact_cpu(&classes, wanted));
/// }
/// ```
#[derive(Debug)]
pub struct Compact {
    count: wgpu::ComputePipeline,
    scan: wgpu::ComputePipeline,
    scatter: wgpu::ComputePipeline,
    pack: wgpu::ComputePipeline,
    scratch: std::sync::Mutex<Option<Scratch>>,
    mask: std::sync::Mutex<Option<(u32, wgpu::Buffer)>>,
}

#[derive(Debug)]
struct Scratch {
    elements: u32,
    sums: wgpu::Buffer,
    ids: wgpu::Buffer,
}

impl Compact {
    /// Compiles the kernel.
    ///
    /// ```
    /// # fn upload(ctx: &alphashade_gpu::GpuContext, words: &[u32]) -> wgpu::Buffer {
    /// #     let bytes: Vec<u8> = words.iter().flat_map(|w| w.to_le_bytes()).collect();
    /// #     let usage = wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC | wgpu::BufferUsages::COPY_DST;
    /// #     let buffer = ctx.device().create_buffer(&wgpu::BufferDescriptor { label: None, size: bytes.len() as u64, usage, mapped_at_creation: false });
    /// #     ctx.queue().write_buffer(&buffer, 0, &bytes);
    /// #     buffer
    /// # }
    /// use alphashade_gpu::{compact::Compact, ContextOptions, GpuContext};
    /// let Some(ctx) = GpuContext::for_examples() else { return };
    /// let compact = Compact::new(&ctx); // its scratch buffers grow on demand, then are reused
    /// let buffer = upload(&ctx, &[1, 2, 1]);
    /// assert_eq!(compact.run(&ctx, &buffer, 3, 1).unwrap(), vec![0, 2]);
    /// assert_eq!(compact.run(&ctx, &buffer, 2, 1).unwrap(), vec![0]); // only the first 2
    /// ```
    pub fn new(ctx: &GpuContext) -> Self {
        let module = kernel::module(ctx, "compact", SOURCE);
        Compact {
            count: kernel::pipeline(ctx, &module, "count_blocks"),
            scan: kernel::pipeline(ctx, &module, "scan_blocks"),
            scatter: kernel::pipeline(ctx, &module, "scatter"),
            pack: kernel::pipeline(ctx, &module, "pack_matches"),
            scratch: std::sync::Mutex::new(None),
            mask: std::sync::Mutex::new(None),
        }
    }

    /// Exclusive prefix sum of the first `len` words of `buffer`, in place, the total written
    /// at `[len]` (the radix sort's tile counts use this too).
    ///
    /// ```
    /// # fn upload(ctx: &alphashade_gpu::GpuContext, words: &[u32]) -> wgpu::Buffer {
    /// #     let bytes: Vec<u8> = words.iter().flat_map(|w| w.to_le_bytes()).collect();
    /// #     let usage = wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC | wgpu::BufferUsages::COPY_DST;
    /// #     let buffer = ctx.device().create_buffer(&wgpu::BufferDescriptor { label: None, size: bytes.len() as u64, usage, mapped_at_creation: false });
    /// #     ctx.queue().write_buffer(&buffer, 0, &bytes);
    /// #     buffer
    /// # }
    /// # fn read(ctx: &alphashade_gpu::GpuContext, buffer: &wgpu::Buffer, words: u64) -> Vec<u32> {
    /// #     let usage = wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST;
    /// #     let staging = ctx.device().create_buffer(&wgpu::BufferDescriptor { label: None, size: 4 * words, usage, mapped_at_creation: false });
    /// #     let mut encoder = ctx.device().create_command_encoder(&Default::default());
    /// #     encoder.copy_buffer_to_buffer(buffer, 0, &staging, 0, 4 * words);
    /// #     ctx.queue().submit([encoder.finish()]);
    /// #     staging.map_async(wgpu::MapMode::Read, .., |r| r.unwrap());
    /// #     ctx.device().poll(wgpu::PollType::wait_indefinitely()).unwrap();
    /// #     let view = staging.get_mapped_range(..).unwrap();
    /// #     view.chunks_exact(4).map(|w| u32::from_le_bytes([w[0], w[1], w[2], w[3]])).collect()
    /// # }
    /// use alphashade_gpu::{compact::Compact, ContextOptions, GpuContext};
    /// let Some(ctx) = GpuContext::for_examples() else { return };
    /// let buffer = upload(&ctx, &[3, 1, 4, 1, 5, 0]); // 5 words and room for the total
    /// Compact::new(&ctx).scan_in_place(&ctx, &buffer, 5).unwrap();
    /// assert_eq!(read(&ctx, &buffer, 6), vec![0, 3, 4, 8, 9, 14]); // (hidden read-back helper)
    /// ```
    pub fn scan_in_place(
        &self,
        ctx: &GpuContext,
        buffer: &wgpu::Buffer,
        len: u32,
    ) -> Result<(), GpuError> {
        let params = kernel::uniform(ctx, bytemuck::cast_slice(&[0, 1, 0, len, 0, 0, 0, 0]));
        let bg = kernel::bind(
            ctx,
            &self.scan,
            &[(0, kernel::whole(&params)), (2, kernel::whole(buffer))],
        );
        kernel::submit(ctx, |pass| {
            kernel::dispatch(pass, &self.scan, &bg, (1, 1, 1))
        });
        Ok(())
    }

    /// The ids of the first `count` entries of `classes` equal to `wanted`, ascending.
    ///
    /// ```
    /// # fn upload(ctx: &alphashade_gpu::GpuContext, words: &[u32]) -> wgpu::Buffer {
    /// #     let bytes: Vec<u8> = words.iter().flat_map(|w| w.to_le_bytes()).collect();
    /// #     let usage = wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC | wgpu::BufferUsages::COPY_DST;
    /// #     let buffer = ctx.device().create_buffer(&wgpu::BufferDescriptor { label: None, size: bytes.len() as u64, usage, mapped_at_creation: false });
    /// #     ctx.queue().write_buffer(&buffer, 0, &bytes);
    /// #     buffer
    /// # }
    /// use alphashade_gpu::{compact::Compact, ContextOptions, GpuContext};
    /// let Some(ctx) = GpuContext::for_examples() else { return };
    /// let buffer = upload(&ctx, &[2, 2, 0, 2, 3]); // hidden helper: a storage buffer of u32
    /// let compact = Compact::new(&ctx);
    /// assert_eq!(compact.run(&ctx, &buffer, 5, 2).unwrap(), vec![0, 1, 3]);
    /// assert!(compact.run(&ctx, &buffer, 5, 1).unwrap().is_empty());
    /// ```
    pub fn run(
        &self,
        ctx: &GpuContext,
        classes: &wgpu::Buffer,
        count: u32,
        wanted: u32,
    ) -> Result<Vec<u32>, GpuError> {
        let windows = kernel::windows(ctx, count, 4, kernel::GRANULE);
        let largest = windows.iter().map(|w| w.len).max().unwrap_or(0);
        let mut guard = self
            .scratch
            .lock()
            .map_err(|_| GpuError::Wait("a compaction panicked".into()))?;
        if guard.as_ref().is_none_or(|s| s.elements < largest) {
            *guard = Some(Scratch {
                elements: largest,
                sums: kernel::scratch(ctx, "block sums", 4 * (largest.div_ceil(BLOCK) as u64 + 1))?,
                ids: kernel::scratch(ctx, "ids", 4 * largest as u64)?,
            });
        }
        let Some(Scratch { sums, ids, .. }) = guard.as_ref() else {
            return Err(GpuError::Wait("no scratch".into()));
        };
        let mut out = Vec::new();
        for w in windows {
            let blocks = w.len.div_ceil(BLOCK);
            let grid = kernel::grid(ctx, w.len, BLOCK);
            let params = kernel::uniform(
                ctx,
                bytemuck::cast_slice(&[w.len, grid.2, wanted, blocks, w.first, 0, 0, 0]),
            );
            let entries = [
                (0, kernel::whole(&params)),
                (1, kernel::window(classes, w, 4)),
                (2, kernel::whole(sums)),
                (3, kernel::whole(ids)),
            ];
            let count_bg = kernel::bind(ctx, &self.count, &entries[..3]);
            let scan_bg = kernel::bind(ctx, &self.scan, &[entries[0].clone(), entries[2].clone()]);
            let scatter_bg = kernel::bind(ctx, &self.scatter, &entries);
            kernel::submit(ctx, |pass| {
                kernel::dispatch(pass, &self.count, &count_bg, grid);
                kernel::dispatch(pass, &self.scan, &scan_bg, (1, 1, 1));
                kernel::dispatch(pass, &self.scatter, &scatter_bg, grid);
            });
            // The total sits after the block offsets.
            let total = kernel::read_back_at::<u32>(ctx, sums, blocks as u64 * 4, 1)?[0];
            out.extend(kernel::read_back::<u32>(ctx, ids, total as usize)?);
        }
        Ok(out)
    }

    /// The same ids as [`Compact::run`], found another way: the GPU packs the matches into
    /// a bitmask (one bit an element, no scan, no barrier), the CPU reads it back (count / 8
    /// bytes) and expands it. Cheaper where barriers are dear (software rasterizers) or the
    /// matches many; [`GpuAlphaShape::regular_edge_ids`](crate::GpuAlphaShape::regular_edge_ids)
    /// uses it.
    ///
    /// ```
    /// # fn upload(ctx: &alphashade_gpu::GpuContext, words: &[u32]) -> wgpu::Buffer {
    /// #     let bytes: Vec<u8> = words.iter().flat_map(|w| w.to_le_bytes()).collect();
    /// #     let usage = wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC | wgpu::BufferUsages::COPY_DST;
    /// #     let buffer = ctx.device().create_buffer(&wgpu::BufferDescriptor { label: None, size: bytes.len() as u64, usage, mapped_at_creation: false });
    /// #     ctx.queue().write_buffer(&buffer, 0, &bytes);
    /// #     buffer
    /// # }
    /// use alphashade_gpu::{compact::{compact_cpu, Compact}, ContextOptions, GpuContext};
    /// let Some(ctx) = GpuContext::for_examples() else { return };
    /// let classes: Vec<u32> = (0..10_001u32).map(|i| i.wrapping_mul(2_654_435_761) >> 30).collect();
    /// let buffer = upload(&ctx, &classes); // a storage buffer of u32 (hidden helper)
    /// let compact = Compact::new(&ctx);
    /// for (count, wanted) in [(10_001, 0), (10_001, 3), (33, 1), (1, 2)] {
    ///     let want = compact_cpu(&classes[..count], wanted);
    ///     assert_eq!(compact.marked(&ctx, &buffer, count as u32, wanted).unwrap(), want);
    ///     assert_eq!(compact.run(&ctx, &buffer, count as u32, wanted).unwrap(), want);
    /// }
    /// ```
    pub fn marked(
        &self,
        ctx: &GpuContext,
        classes: &wgpu::Buffer,
        count: u32,
        wanted: u32,
    ) -> Result<Vec<u32>, GpuError> {
        if count == 0 {
            return Ok(Vec::new());
        }
        let words = count.div_ceil(32);
        // The mask is bound whole (count / 8 bytes: a billion elements a 128 MiB binding).
        if 4 * words as u64 > ctx.max_binding_bytes() {
            return Err(GpuError::TooLarge(format!(
                "a mask of {count} elements needs {} bytes in one binding, the adapter allows {}",
                4 * words as u64,
                ctx.max_binding_bytes()
            )));
        }
        let mut guard = self
            .mask
            .lock()
            .map_err(|_| GpuError::Wait("a compaction panicked".into()))?;
        if guard.as_ref().is_none_or(|(w, _)| *w < words) {
            *guard = Some((words, kernel::scratch(ctx, "mask", 4 * words as u64)?));
        }
        let Some((_, mask)) = guard.as_ref() else {
            return Err(GpuError::Wait("no scratch".into()));
        };
        // Windows start on a multiple of 64 elements: on a whole word.
        let dispatches: Vec<_> = kernel::windows(ctx, count, 4, kernel::GRANULE)
            .into_iter()
            .map(|w| {
                let grid = kernel::grid(ctx, w.len.div_ceil(32), kernel::WORKGROUP);
                let params = [w.len, grid.2, wanted, 0, w.first, 0, 0, 0];
                let p = kernel::uniform(ctx, bytemuck::cast_slice(&params));
                let bg = kernel::bind(
                    ctx,
                    &self.pack,
                    &[
                        (0, kernel::whole(&p)),
                        (1, kernel::window(classes, w, 4)),
                        (3, kernel::whole(mask)),
                    ],
                );
                (bg, grid)
            })
            .collect();
        kernel::submit(ctx, |pass| {
            for (bg, grid) in &dispatches {
                kernel::dispatch(pass, &self.pack, bg, *grid);
            }
        });
        let bits: Vec<u32> = kernel::read_back(ctx, mask, words as usize)?;
        let mut ids = Vec::new();
        for (w, &word) in (0u32..).zip(&bits) {
            let mut rest = word;
            while rest != 0 {
                ids.push(32 * w + rest.trailing_zeros());
                rest &= rest - 1;
            }
        }
        Ok(ids)
    }
}
