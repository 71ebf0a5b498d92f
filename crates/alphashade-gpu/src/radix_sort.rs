//! `radix_sort.wgsl`: the filtration order on the GPU — every vertex (weighted families),
//! edge and triangle sorted by value (order-preserving keys of the f32 values, negative ones
//! included; 8 stable passes of 4 bits), then the few runs of equal keys ordered by their f64
//! values on the CPU, which makes it exactly `Filtration::order()`.

use alphashade_core::internals::filtration::{sort_key, Filtration, Simplex};

use crate::compact::Compact;
use crate::context::GpuContext;
use crate::error::GpuError;
use crate::kernel;
use crate::resident::Resident;

/// The source of the kernel.
///
/// ```
/// for entry in ["make_keys", "count", "scatter"] {
///     assert!(alphashade_gpu::radix_sort::SOURCE.contains(&format!("fn {entry}(")));
/// }
/// ```
pub const SOURCE: &str = include_str!("../shaders/radix_sort.wgsl");

const TILE: u32 = 1024;

/// What a section of the keys holds.
#[derive(Clone, Copy)]
enum Kind {
    Vertex,
    Edge,
    Triangle,
}

/// One kind of simplex in the keys: its values and the position of its first key.
struct Section<'a> {
    values: &'a wgpu::Buffer,
    first: u32,
    count: u32,
    kind: Kind,
}

fn too_many(f: &Filtration) -> GpuError {
    GpuError::TooLarge(format!(
        "{} edges and {} triangles are more simplices than the sort indexes",
        f.edge_squared().len(),
        f.triangle_squared().len()
    ))
}

/// The parameters of one dispatch (the shader's `Params`).
#[derive(Default, Clone, Copy)]
struct Params {
    count: u32,
    grid_width: u32,
    shift: u32,
    tiles: u32,
    first_tile: u32,
    dst_first: u32,
    dst_count: u32,
    valid: u32,
    payload: u32,
}

impl Params {
    fn bytes(self) -> [u32; 12] {
        [
            self.count,
            self.grid_width,
            self.shift,
            self.tiles,
            self.first_tile,
            self.dst_first,
            self.dst_count,
            self.valid,
            self.payload,
            0,
            0,
            0,
        ]
    }
}

/// The CPU reference of the GPU passes: a stable sort of `(key, payload)` by key.
///
/// ```
/// let mut pairs = [(3, 0), (1, 1), (3, 2), (0, 3)];
/// alphashade_gpu::radix_sort::sort_cpu(&mut pairs);
/// assert_eq!(pairs, [(0, 3), (1, 1), (3, 0), (3, 2)]); // stable: (3, 0) stays before (3, 2)
/// ```
pub fn sort_cpu(pairs: &mut [(u32, u32)]) {
    pairs.sort_by_key(|p| p.0);
}

/// The radix sort pipelines, compiled once.
///
/// ```
/// use alphashade_gpu::{compact::Compact, radix_sort::{sort_cpu, RadixSort}, ContextOptions, GpuContext};
/// let Some(ctx) = GpuContext::for_examples() else { return };
/// // Keys over all 32 bits, with repeats.
/// let pairs: Vec<(u32, u32)> = (0..5000u32).map(|i| ((i % 1000).wrapping_mul(2_654_435_761), i)).collect();
/// let sorted = RadixSort::new(&ctx).sort_pairs(&ctx, &Compact::new(&ctx), &pairs).unwrap();
/// let mut expected = pairs.clone();
/// sort_cpu(&mut expected);
/// assert_eq!(sorted, expected);
/// ```
#[derive(Debug)]
pub struct RadixSort {
    make_keys: wgpu::ComputePipeline,
    count: wgpu::ComputePipeline,
    scatter: wgpu::ComputePipeline,
    /// Compiled on the first sort whose keys take more than one window.
    scatter_windowed: std::sync::OnceLock<wgpu::ComputePipeline>,
    module: wgpu::ShaderModule,
}

impl RadixSort {
    /// Compiles the kernel.
    ///
    /// ```
    /// use alphashade_gpu::{compact::Compact, radix_sort::RadixSort, ContextOptions, GpuContext};
    /// let Some(ctx) = GpuContext::for_examples() else { return };
    /// let (sort, scan) = (RadixSort::new(&ctx), Compact::new(&ctx)); // compiled once, reused
    /// assert_eq!(sort.sort_pairs(&ctx, &scan, &[(2, 0), (1, 1)]).unwrap(), vec![(1, 1), (2, 0)]);
    /// assert_eq!(sort.sort_pairs(&ctx, &scan, &[]).unwrap(), vec![]);
    /// ```
    pub fn new(ctx: &GpuContext) -> Self {
        let module = kernel::module(ctx, "radix_sort", SOURCE);
        RadixSort {
            make_keys: kernel::pipeline(ctx, &module, "make_keys"),
            count: kernel::pipeline(ctx, &module, "count"),
            scatter: kernel::pipeline_with(ctx, &module, "scatter", &[("windowed", 0.0)]),
            scatter_windowed: std::sync::OnceLock::new(),
            module,
        }
    }

    /// Sorts `(key, payload)` pairs by key on the GPU (stable); returns the sorted pairs.
    ///
    /// ```
    /// use alphashade_gpu::{compact::Compact, radix_sort::RadixSort, ContextOptions, GpuContext};
    /// let Some(ctx) = GpuContext::for_examples() else { return };
    /// let pairs = [(u32::MAX, 0), (5, 1), (0, 2), (5, 3)];
    /// let sorted = RadixSort::new(&ctx).sort_pairs(&ctx, &Compact::new(&ctx), &pairs).unwrap();
    /// assert_eq!(sorted, vec![(0, 2), (5, 1), (5, 3), (u32::MAX, 0)]); // stable
    /// ```
    pub fn sort_pairs(
        &self,
        ctx: &GpuContext,
        scan: &Compact,
        pairs: &[(u32, u32)],
    ) -> Result<Vec<(u32, u32)>, GpuError> {
        let keys: Vec<u32> = pairs.iter().map(|p| p.0).collect();
        let values: Vec<u32> = pairs.iter().map(|p| p.1).collect();
        let k = kernel::storage(ctx, "keys", bytemuck::cast_slice(&keys))?;
        let v = kernel::storage(ctx, "payloads", bytemuck::cast_slice(&values))?;
        let (k, v) = self.sort_buffers(ctx, scan, k, v, pairs.len() as u32)?;
        let keys: Vec<u32> = kernel::read_back(ctx, &k, pairs.len())?;
        let values: Vec<u32> = kernel::read_back(ctx, &v, pairs.len())?;
        Ok(keys.into_iter().zip(values).collect())
    }

    /// The whole filtration order of the resident values, equal to [`Filtration::order`]
    /// (a weighted family's vertices and negative values included).
    ///
    /// ```
    /// use alphashade_core::{internals::filtration::Filtration, Triangulation};
    /// use alphashade_gpu::{compact::Compact, radix_sort::RadixSort, ContextOptions, GpuContext, Resident};
    /// let Some(ctx) = GpuContext::for_examples() else { return };
    /// let t = Triangulation::new(&alphashade_core::generate::uniform(2000, 3)).unwrap();
    /// let f = Filtration::new(&t);
    /// let r = Resident::upload(&ctx, &t, &f).unwrap();
    /// let order = RadixSort::new(&ctx).filtration_order(&ctx, &Compact::new(&ctx), &r, &f).unwrap();
    /// assert_eq!(order, f.order()); // the CPU sort of the same values
    /// ```
    pub fn filtration_order(
        &self,
        ctx: &GpuContext,
        scan: &Compact,
        r: &Resident,
        f: &Filtration,
    ) -> Result<Vec<(f64, Simplex)>, GpuError> {
        let vertices = f.vertex_squared().unwrap_or_default();
        // The sections of the keys, faces first (a stable sort keeps them first at equal
        // keys, as on the CPU), each padded to a whole tile so that every window starts on one.
        let mut sections: Vec<Section> = Vec::new();
        let mut next = 0u32;
        let parts = [
            (r.vertex_own.as_ref(), vertices.len(), Kind::Vertex),
            (Some(&r.edge_value), f.edge_squared().len(), Kind::Edge),
            (
                Some(&r.triangle_value),
                f.triangle_squared().len(),
                Kind::Triangle,
            ),
        ];
        for (values, count, kind) in parts {
            // An unweighted family has no vertex values (and uploads none).
            let Some(values) = values.filter(|_| count > 0) else {
                continue;
            };
            let count = u32::try_from(count).map_err(|_| too_many(f))?;
            sections.push(Section {
                values,
                first: next,
                count,
                kind,
            });
            next = next
                .checked_add(count.next_multiple_of(TILE))
                .ok_or_else(|| too_many(f))?;
        }
        let n = next;
        if n == 0 {
            return Ok(Vec::new());
        }
        let k = kernel::scratch(ctx, "keys", 4 * n as u64)?;
        let v = kernel::scratch(ctx, "payloads", 4 * n as u64)?;
        let real = kernel::real_size(ctx.precision());
        let mut dispatches = Vec::new();
        for s in &sections {
            for w in kernel::windows(ctx, s.count.next_multiple_of(TILE), real, TILE) {
                let valid = w.len.min(s.count - w.first);
                let grid = kernel::grid(ctx, w.len, TILE);
                let params = Params {
                    count: w.len,
                    grid_width: grid.2,
                    valid,
                    payload: s.first + w.first,
                    ..Default::default()
                };
                let p = kernel::uniform(ctx, bytemuck::cast_slice(&params.bytes()));
                let keys = kernel::Window {
                    first: s.first + w.first,
                    len: w.len,
                };
                let values = kernel::Window {
                    first: w.first,
                    len: valid,
                };
                let bg = kernel::bind(
                    ctx,
                    &self.make_keys,
                    &[
                        (0, kernel::whole(&p)),
                        (3, kernel::window(&k, keys, 4)),
                        (4, kernel::window(&v, keys, 4)),
                        (6, kernel::window(s.values, values, real)),
                    ],
                );
                dispatches.push((bg, grid));
            }
        }
        kernel::submit(ctx, |pass| {
            for (bg, grid) in &dispatches {
                kernel::dispatch(pass, &self.make_keys, bg, *grid);
            }
        });
        let (k, v) = self.sort_buffers(ctx, scan, k, v, n)?;
        let keys: Vec<u32> = kernel::read_back(ctx, &k, n as usize)?;
        let positions: Vec<u32> = kernel::read_back(ctx, &v, n as usize)?;
        // A position names its section and index there; the padding's positions name none.
        let mut order = Vec::with_capacity(n as usize);
        let mut order_keys = Vec::with_capacity(n as usize);
        for (&key, &p) in keys.iter().zip(&positions) {
            let Some(s) = sections
                .iter()
                .find(|s| p >= s.first && p - s.first < s.count)
            else {
                continue;
            };
            let i = p - s.first;
            order.push(match s.kind {
                Kind::Vertex => (vertices[i as usize], Simplex::Vertex(i)),
                Kind::Edge => (f.edge_squared()[i as usize], Simplex::Edge(i)),
                Kind::Triangle => (f.triangle_squared()[i as usize], Simplex::Triangle(i)),
            });
            order_keys.push(key);
        }
        // Equal f32 keys may hold different f64 values: order each such run exactly, as the
        // CPU does (by value, then faces first).
        let mut start = 0;
        while start < order.len() {
            let mut end = start + 1;
            while end < order.len() && order_keys[end] == order_keys[start] {
                end += 1;
            }
            if end - start > 1 {
                order[start..end].sort_unstable_by_key(|&(v, s)| (sort_key(v), s));
            }
            start = end;
        }
        Ok(order)
    }

    fn sort_buffers(
        &self,
        ctx: &GpuContext,
        scan: &Compact,
        mut keys: wgpu::Buffer,
        mut values: wgpu::Buffer,
        n: u32,
    ) -> Result<(wgpu::Buffer, wgpu::Buffer), GpuError> {
        if n == 0 {
            return Ok((keys, values));
        }
        let tiles = n.div_ceil(TILE);
        // The tile counts are bound whole (16 words a tile: n / 16 bytes).
        let counts_bytes = 4 * (16 * tiles as u64 + 1);
        if counts_bytes > ctx.max_binding_bytes() {
            return Err(GpuError::TooLarge(format!(
                "sorting {n} keys needs {counts_bytes} bytes of tile counts in one binding, \
                 the adapter allows {}",
                ctx.max_binding_bytes()
            )));
        }
        let windows = kernel::windows(ctx, n, 4, TILE);
        let scatter_pipeline = if windows.len() > 1 {
            self.scatter_windowed
                .get_or_init(|| kernel::pipeline(ctx, &self.module, "scatter"))
        } else {
            &self.scatter
        };
        let counts = kernel::scratch(ctx, "tile counts", 4 * (16 * tiles as u64 + 1))?;
        let mut keys_out = kernel::scratch(ctx, "keys", 4 * n as u64)?;
        let mut values_out = kernel::scratch(ctx, "payloads", 4 * n as u64)?;
        for pass in 0..8u32 {
            let mut count = Vec::new();
            let mut scatter = Vec::new();
            for &from in &windows {
                let grid = kernel::grid(ctx, from.len, TILE);
                let params = Params {
                    count: from.len,
                    grid_width: grid.2,
                    shift: 4 * pass,
                    tiles,
                    first_tile: from.first / TILE,
                    ..Default::default()
                };
                let p = kernel::uniform(ctx, bytemuck::cast_slice(&params.bytes()));
                let bg = kernel::bind(
                    ctx,
                    &self.count,
                    &[
                        (0, kernel::whole(&p)),
                        (1, kernel::window(&keys, from, 4)),
                        (5, kernel::whole(&counts)),
                    ],
                );
                count.push((bg, grid));
                for &to in &windows {
                    let params = Params {
                        dst_first: to.first,
                        dst_count: to.len,
                        ..params
                    };
                    let p = kernel::uniform(ctx, bytemuck::cast_slice(&params.bytes()));
                    let bg = kernel::bind(
                        ctx,
                        scatter_pipeline,
                        &[
                            (0, kernel::whole(&p)),
                            (1, kernel::window(&keys, from, 4)),
                            (2, kernel::window(&values, from, 4)),
                            (3, kernel::window(&keys_out, to, 4)),
                            (4, kernel::window(&values_out, to, 4)),
                            (5, kernel::whole(&counts)),
                        ],
                    );
                    scatter.push((bg, grid));
                }
            }
            kernel::submit(ctx, |pass| {
                for (bg, grid) in &count {
                    kernel::dispatch(pass, &self.count, bg, *grid);
                }
            });
            scan.scan_in_place(ctx, &counts, 16 * tiles)?;
            kernel::submit(ctx, |pass| {
                for (bg, grid) in &scatter {
                    kernel::dispatch(pass, scatter_pipeline, bg, *grid);
                }
            });
            std::mem::swap(&mut keys, &mut keys_out);
            std::mem::swap(&mut values, &mut values_out);
        }
        Ok((keys, values))
    }
}
