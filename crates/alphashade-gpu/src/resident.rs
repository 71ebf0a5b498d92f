//! The triangulation and its filtration as GPU buffers, uploaded once; every α reuses them.

use alphashade_core::internals::filtration::Filtration;
use alphashade_core::Triangulation;

use crate::context::{GpuContext, Precision};
use crate::error::GpuError;
use crate::kernel;

/// The buffers of one triangulation on the GPU (layouts for hosts that bind them):
///
/// | buffer | WGSL type | per |
/// | --- | --- | --- |
/// | `points` | `array<vec2<real>>` | vertex (f32 tier: `(p − centre) · scale`) |
/// | `triangles` | `array<u32>`, 3 per triangle, counter-clockwise | triangle |
/// | `edges` | `array<u32>`, 2 per edge | edge |
/// | `edge_triangles` | `array<u32>`, 2 per edge, `0xffffffff` = outer face | edge |
/// | `triangle_value`, `edge_value` | `array<real>` (f32 tier: × scale²) | triangle, edge |
/// | `vertex_first`, `vertex_last` | `array<real>` | vertex |
/// | `vertex_own` (weighted families only) | `array<real>` | vertex |
/// | `triangle_class`, `edge_class`, `vertex_class` | `array<u32>`: 0 exterior, 1 singular, 2 regular, 3 interior | simplex |
///
/// ```
/// use alphashade_core::{internals::filtration::Filtration, Triangulation};
/// use alphashade_gpu::{ContextOptions, GpuContext, Precision, Resident};
/// let Some(ctx) = GpuContext::for_examples() else { return };
/// let t = Triangulation::new(&[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.5, 0.5]]).unwrap();
/// let r = Resident::upload(&ctx, &t, &Filtration::new(&t)).unwrap();
/// assert_eq!(r.triangles.size(), 4 * 3 * 4); // 4 triangles of 3 u32
/// assert_eq!(r.edge_triangles.size(), 8 * 2 * 4); // 8 edges of 2 u32
/// match ctx.precision() {
///     Precision::F64 => assert_eq!((r.centre, r.scale), ([0.0, 0.0], 1.0)),
///     Precision::F32 => assert_eq!((r.centre, r.scale), ([0.5, 0.5], 2.0)), // onto [-1, 1]²
/// }
/// ```
#[derive(Debug)]
pub struct Resident {
    /// Vertex coordinates.
    pub points: wgpu::Buffer,
    /// Triangle corners.
    pub triangles: wgpu::Buffer,
    /// Edge endpoints.
    pub edges: wgpu::Buffer,
    /// Triangles beside each edge.
    pub edge_triangles: wgpu::Buffer,
    /// Triangle values.
    pub triangle_value: wgpu::Buffer,
    /// Edge values.
    pub edge_value: wgpu::Buffer,
    /// Smallest triangle value per vertex.
    pub vertex_first: wgpu::Buffer,
    /// Largest triangle value per vertex (+∞ on the hull).
    pub vertex_last: wgpu::Buffer,
    /// A weighted family's vertex values (`Filtration::vertex_squared`); `None` when every
    /// vertex enters at 0.
    pub vertex_own: Option<wgpu::Buffer>,
    /// Class per triangle after a classification.
    pub triangle_class: wgpu::Buffer,
    /// Class per edge.
    pub edge_class: wgpu::Buffer,
    /// Class per vertex.
    pub vertex_class: wgpu::Buffer,
    /// The f32 tier's normalisation: GPU coordinates are `(p − centre) · scale`.
    pub centre: [f64; 2],
    /// See `centre` (1 in the f64 tier, where coordinates are uploaded as they are).
    pub scale: f64,
}

impl Resident {
    /// Uploads `t` (values are filled by the thresholds kernel).
    ///
    /// ```
    /// use alphashade_core::{internals::filtration::Filtration, Triangulation};
    /// use alphashade_gpu::{ContextOptions, GpuContext, Precision, Resident};
    /// let Some(ctx) = GpuContext::for_examples() else { return };
    /// let t = Triangulation::new(&alphashade_core::generate::uniform(1000, 1)).unwrap();
    /// let r = Resident::upload(&ctx, &t, &Filtration::new(&t)).unwrap();
    /// let real = if ctx.precision() == Precision::F64 { 8 } else { 4 };
    /// assert_eq!(r.points.size(), 2 * real * t.unique_points() as u64);
    /// assert_eq!(r.edge_value.size(), real * t.edges().len() as u64);
    /// ```
    pub fn upload(ctx: &GpuContext, t: &Triangulation, f: &Filtration) -> Result<Self, GpuError> {
        let precision = ctx.precision();
        let (centre, scale) = match precision {
            // The f64 kernels see the very doubles the CPU reference sees.
            Precision::F64 => ([0.0, 0.0], 1.0),
            Precision::F32 => normalisation(t.vertices()),
        };
        let points = kernel::real_bytes(
            t.vertices()
                .iter()
                .flat_map(|p| [p[0] - centre[0], p[1] - centre[1]]),
            precision,
            scale,
        );
        let flat = |v: &[[u32; 3]]| -> Vec<u8> { bytemuck::cast_slice(v).to_vec() };
        let real = kernel::real_size(precision);
        let (nt, ne, nv) = (
            t.triangles().len() as u64,
            t.edges().len() as u64,
            t.unique_points() as u64,
        );
        // Read at random by the kernels (by the ids in the triangles and edges), so bound
        // whole, in up to two bindings; every other array is walked in windows of one.
        kernel::check_random_access(ctx, "the coordinate array", nv, 2 * real)?;
        // (Implied by the coordinates' check — fewer than 2 triangles a point, half the
        // bytes each — and kept as the kernels' own precondition.)
        kernel::check_random_access(ctx, "the triangle-value array", nt, real)?;
        let values = |name: &str, v: &[f64]| {
            kernel::storage(
                ctx,
                name,
                &kernel::real_bytes(v.iter().copied(), precision, scale * scale),
            )
        };
        Ok(Resident {
            points: kernel::storage(ctx, "points", &points)?,
            triangles: kernel::storage(ctx, "triangles", &flat(t.triangles()))?,
            edges: kernel::storage(ctx, "edges", bytemuck::cast_slice(t.edges()))?,
            edge_triangles: kernel::storage(
                ctx,
                "edge_triangles",
                bytemuck::cast_slice(t.edge_triangles()),
            )?,
            triangle_value: values("triangle_value", f.triangle_squared())?,
            edge_value: values("edge_value", f.edge_squared())?,
            vertex_first: values("vertex_first", f.vertex_first_triangle_squared())?,
            vertex_last: values("vertex_last", f.vertex_last_triangle_squared())?,
            vertex_own: match f.vertex_squared() {
                Some(own) => Some(values("vertex_own", own)?),
                None => None,
            },
            triangle_class: kernel::scratch(ctx, "triangle_class", nt * 4)?,
            edge_class: kernel::scratch(ctx, "edge_class", ne * 4)?,
            vertex_class: kernel::scratch(ctx, "vertex_class", nv * 4)?,
            centre,
            scale,
        })
    }
}

impl Resident {
    /// Whether every buffer fits one storage binding of `ctx`: hosts that bind them whole
    /// (a draw shader pulling vertices) need it; the kernels walk larger ones in windows.
    ///
    /// ```
    /// use alphashade_core::{internals::filtration::Filtration, Triangulation};
    /// use alphashade_gpu::{ContextOptions, GpuContext, Resident};
    /// let Some(ctx) = GpuContext::for_examples() else { return };
    /// let t = Triangulation::new(&alphashade_core::generate::uniform(1000, 1)).unwrap();
    /// assert!(Resident::upload(&ctx, &t, &Filtration::new(&t)).unwrap().fits_one_binding(&ctx));
    /// // With 8 KiB bindings, 480 points' coordinates fit (7.7 KB in f64) but not the
    /// // corner ids of their ≈ 940 triangles (12 bytes each).
    /// let small = GpuContext::new(&ContextOptions { max_binding_bytes: Some(8192), ..Default::default() }).unwrap();
    /// let t = Triangulation::new(&alphashade_core::generate::uniform(480, 1)).unwrap();
    /// assert!(t.triangles().len() * 12 > 8192);
    /// assert!(!Resident::upload(&small, &t, &Filtration::new(&t)).unwrap().fits_one_binding(&small));
    /// ```
    pub fn fits_one_binding(&self, ctx: &GpuContext) -> bool {
        [
            &self.points,
            &self.triangles,
            &self.edges,
            &self.edge_triangles,
            &self.triangle_value,
            &self.edge_value,
            &self.vertex_first,
            &self.vertex_last,
            &self.triangle_class,
            &self.edge_class,
            &self.vertex_class,
        ]
        .iter()
        .all(|b| b.size() <= ctx.max_binding_bytes())
    }
}

/// Centre of the bounding box and the factor that maps it onto [-1, 1]².
fn normalisation(points: &[[f64; 2]]) -> ([f64; 2], f64) {
    let (lo, hi) =
        alphashade_core::internals::geometry::bounding_box(points).unwrap_or(([0.0; 2], [0.0; 2]));
    let half = 0.5 * (hi[0] - lo[0]).max(hi[1] - lo[1]);
    let centre = [0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1])];
    (centre, if half > 0.0 { 1.0 / half } else { 1.0 })
}
