//! `radix_sort.wgsl`: the filtration order on the GPU — every edge and triangle sorted by
//! value (f32 keys, 8 stable passes of 4 bits), then the few runs of equal f32 keys ordered by
//! their f64 values on the CPU, which makes it exactly `Filtration::order()`.

use alphashade_core::filtration::{Filtration, Simplex};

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
const TRIANGLE: u32 = 0x8000_0000;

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
/// let Ok(ctx) = GpuContext::new(&ContextOptions::default()) else { return };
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
}

impl RadixSort {
    /// Compiles the kernel.
    ///
    /// ```
    /// use alphashade_gpu::{compact::Compact, radix_sort::RadixSort, ContextOptions, GpuContext};
    /// let Ok(ctx) = GpuContext::new(&ContextOptions::default()) else { return };
    /// let (sort, scan) = (RadixSort::new(&ctx), Compact::new(&ctx)); // compiled once, reused
    /// assert_eq!(sort.sort_pairs(&ctx, &scan, &[(2, 0), (1, 1)]).unwrap(), vec![(1, 1), (2, 0)]);
    /// assert_eq!(sort.sort_pairs(&ctx, &scan, &[]).unwrap(), vec![]);
    /// ```
    pub fn new(ctx: &GpuContext) -> Self {
        let module = kernel::module(ctx, "radix_sort", SOURCE);
        RadixSort {
            make_keys: kernel::pipeline(ctx, &module, "make_keys"),
            count: kernel::pipeline(ctx, &module, "count"),
            scatter: kernel::pipeline(ctx, &module, "scatter"),
        }
    }

    /// Sorts `(key, payload)` pairs by key on the GPU (stable); returns the sorted pairs.
    ///
    /// ```
    /// use alphashade_gpu::{compact::Compact, radix_sort::RadixSort, ContextOptions, GpuContext};
    /// let Ok(ctx) = GpuContext::new(&ContextOptions::default()) else { return };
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

    /// The whole filtration order of the resident values, equal to [`Filtration::order`].
    ///
    /// ```
    /// use alphashade_core::{Filtration, Triangulation};
    /// use alphashade_gpu::{compact::Compact, radix_sort::RadixSort, thresholds, ContextOptions, GpuContext, Resident};
    /// let Ok(ctx) = GpuContext::new(&ContextOptions::default()) else { return };
    /// let t = Triangulation::new(&alphashade_core::generate::uniform(2000, 3)).unwrap();
    /// let r = Resident::upload(&ctx, &t).unwrap();
    /// let v = thresholds::run(&ctx, &t, &r).unwrap();
    /// let f = Filtration::from_values(&t, v.triangle_squared, v.edge_squared, v.refined_triangles);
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
        let edges = f.edge_squared().len() as u32;
        let n = edges + f.triangle_squared().len() as u32;
        if n == 0 {
            return Ok(Vec::new());
        }
        let k = kernel::scratch(ctx, "keys", 4 * n as u64)?;
        let v = kernel::scratch(ctx, "payloads", 4 * n as u64)?;
        let grid = kernel::grid(ctx, n, TILE);
        let p = kernel::uniform(
            ctx,
            bytemuck::cast_slice(&[n, grid.2, 0, 0, edges, 0, 0, 0]),
        );
        let bg = kernel::bind(
            ctx,
            &self.make_keys,
            &[
                (0, &p),
                (3, &k),
                (4, &v),
                (6, &r.edge_value),
                (7, &r.triangle_value),
            ],
        );
        kernel::submit(ctx, |pass| {
            kernel::dispatch(pass, &self.make_keys, &bg, grid)
        });
        let (k, v) = self.sort_buffers(ctx, scan, k, v, n)?;
        let keys: Vec<u32> = kernel::read_back(ctx, &k, n as usize)?;
        let payloads: Vec<u32> = kernel::read_back(ctx, &v, n as usize)?;
        let mut order: Vec<(f64, Simplex)> = payloads
            .iter()
            .map(|&p| {
                if p & TRIANGLE != 0 {
                    let t = p & !TRIANGLE;
                    (f.triangle_squared()[t as usize], Simplex::Triangle(t))
                } else {
                    (f.edge_squared()[p as usize], Simplex::Edge(p))
                }
            })
            .collect();
        // Equal f32 keys may hold different f64 values: order each such run exactly.
        let mut start = 0;
        while start < order.len() {
            let mut end = start + 1;
            while end < order.len() && keys[end] == keys[start] {
                end += 1;
            }
            if end - start > 1 {
                order[start..end].sort_unstable_by_key(|&(v, s)| (v.to_bits(), s));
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
        let grid = kernel::grid(ctx, n, TILE);
        let counts = kernel::scratch(ctx, "tile counts", 4 * (16 * tiles as u64 + 1))?;
        let mut keys_out = kernel::scratch(ctx, "keys", 4 * n as u64)?;
        let mut values_out = kernel::scratch(ctx, "payloads", 4 * n as u64)?;
        for pass in 0..8u32 {
            let p = kernel::uniform(
                ctx,
                bytemuck::cast_slice(&[n, grid.2, 4 * pass, tiles, 0, 0, 0, 0]),
            );
            let count_bg = kernel::bind(ctx, &self.count, &[(0, &p), (1, &keys), (5, &counts)]);
            let scatter_bg = kernel::bind(
                ctx,
                &self.scatter,
                &[
                    (0, &p),
                    (1, &keys),
                    (2, &values),
                    (3, &keys_out),
                    (4, &values_out),
                    (5, &counts),
                ],
            );
            kernel::submit(ctx, |pass| {
                kernel::dispatch(pass, &self.count, &count_bg, grid)
            });
            scan.scan_in_place(ctx, &counts, 16 * tiles)?;
            kernel::submit(ctx, |pass| {
                kernel::dispatch(pass, &self.scatter, &scatter_bg, grid)
            });
            std::mem::swap(&mut keys, &mut keys_out);
            std::mem::swap(&mut values, &mut values_out);
        }
        Ok((keys, values))
    }
}
