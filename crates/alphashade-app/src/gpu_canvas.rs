//! The shape drawn straight from the GPU buffers, through an egui wgpu paint callback.
//!
//! The triangulation and its filtration are uploaded once per data set (in
//! [`alphashade::gpu::GpuAlphaShape`], on eframe's own device); a change of α records one
//! classification pass into egui's encoder in [`CallbackTrait::prepare`](egui_wgpu::CallbackTrait::prepare),
//! then the coverage pass (`shaders/cover.wgsl`: interior triangles, boundary and singular
//! edges and points marked per pixel, one thread per simplex), and
//! [`paint`](egui_wgpu::CallbackTrait::paint) composites the coverage (`shaders/draw.wgsl`,
//! with the whole triangulation as lines under it when asked): no read-back, no re-upload,
//! no CPU tessellation (egui's painter needs ~85 ms for 9k segments on lavapipe).

use std::sync::{Arc, Mutex};

use alphashade::gpu::{GpuAlphaShape, GpuContext};
use alphashade::{Alpha, Mode};
use eframe::egui;
use eframe::egui_wgpu::{self, wgpu};
use wgpu::util::DeviceExt;

use crate::view::View;

/// What the render shader and the coverage kernel share (`#import canvas`).
pub const CANVAS: &str = include_str!("../shaders/canvas.wgsl");
/// The render shader, before [`compose`].
pub const DRAW_SOURCE: &str = include_str!("../shaders/draw.wgsl");
/// The coverage kernel, before [`compose`].
pub const COVER_SOURCE: &str = include_str!("../shaders/cover.wgsl");

/// An app shader's WGSL with its imports (the canvas, the pipeline's class codes) in place.
///
/// ```
/// use alphashade_app::gpu_canvas::{compose, COVER_SOURCE, DRAW_SOURCE};
/// for source in [DRAW_SOURCE, COVER_SOURCE] {
///     let text = compose(source);
///     assert!(text.contains("const INTERIOR = 3u;") && text.contains("struct View"));
///     assert!(text.lines().all(|l| !l.starts_with("#import")));
/// }
/// ```
pub fn compose(source: &str) -> String {
    // The drawing computes in f32 whatever the pipeline's tier.
    alphashade::gpu::wgsl::compose(
        source,
        alphashade::gpu::Precision::F32,
        &[("canvas", CANVAS)],
    )
}
/// Threads per workgroup of the coverage kernel.
const WORKGROUP: u32 = 256;

/// Which layers to draw besides the shape (bits of `View::layers` in the shader).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Layers {
    /// Every edge of the triangulation, in grey under the shape.
    pub triangulation: bool,
    /// The regular edges.
    pub boundary: bool,
    /// Every point.
    pub points: bool,
}

impl Layers {
    fn bits(self) -> u32 {
        u32::from(self.triangulation) | u32::from(self.boundary) << 1 | u32::from(self.points) << 2
    }
}

/// What one frame of the canvas shows: the shape at `alpha` in `mode` with `layers`, as
/// `view` sees the data, in `rect` (egui points; `pixels_per_point` as egui has it).
#[derive(Debug, Clone, Copy)]
pub struct Frame {
    pub rect: egui::Rect,
    pub pixels_per_point: f32,
    pub view: View,
    pub alpha: Alpha,
    pub mode: Mode,
    pub layers: Layers,
}

/// The pipelines, compiled once for eframe's device and target format.
pub struct Renderer {
    layout: wgpu::BindGroupLayout,
    composite: wgpu::RenderPipeline,
    opaque_composite: wgpu::RenderPipeline,
    edges: wgpu::RenderPipeline,
    cover_layout: wgpu::BindGroupLayout,
    cover_triangles: wgpu::ComputePipeline,
    cover_points: wgpu::ComputePipeline,
    cover_edges: wgpu::ComputePipeline,
}

/// A bind group layout entry for a buffer.
fn buffer_entry(
    binding: u32,
    visibility: wgpu::ShaderStages,
    ty: wgpu::BufferBindingType,
) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility,
        ty: wgpu::BindingType::Buffer {
            ty,
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    }
}

impl Renderer {
    /// Compiles the draw shader for `format` (eframe's `target_format`).
    pub fn new(ctx: &GpuContext, format: wgpu::TextureFormat) -> Result<Self, String> {
        ctx.scoped(|| Ok(Self::build(ctx.device(), format)))
            .map_err(|e| e.to_string())
    }

    fn build(device: &wgpu::Device, format: wgpu::TextureFormat) -> Self {
        use wgpu::BufferBindingType::{Storage, Uniform};
        use wgpu::ShaderStages as S;
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("draw"),
            source: wgpu::ShaderSource::Wgsl(compose(DRAW_SOURCE).into()),
        });
        let read = Storage { read_only: true };
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("draw"),
            entries: &[
                buffer_entry(0, S::VERTEX | S::FRAGMENT, Uniform),
                buffer_entry(1, S::VERTEX, read),
                buffer_entry(2, S::VERTEX, read),
                buffer_entry(3, S::FRAGMENT, read),
            ],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("draw"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let pipeline = |vertex: &str,
                        fragment: &str,
                        topology: wgpu::PrimitiveTopology,
                        blend: Option<wgpu::BlendState>| {
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(vertex),
                layout: Some(&pipeline_layout),
                vertex: wgpu::VertexState {
                    module: &module,
                    entry_point: Some(vertex),
                    compilation_options: Default::default(),
                    buffers: &[],
                },
                primitive: wgpu::PrimitiveState {
                    topology,
                    ..Default::default()
                },
                depth_stencil: None,
                multisample: wgpu::MultisampleState::default(),
                fragment: Some(wgpu::FragmentState {
                    module: &module,
                    entry_point: Some(fragment),
                    compilation_options: Default::default(),
                    targets: &[Some(wgpu::ColorTargetState {
                        format,
                        blend,
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                }),
                multiview_mask: None,
                cache: None,
            })
        };
        let cover_module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("cover"),
            source: wgpu::ShaderSource::Wgsl(compose(COVER_SOURCE).into()),
        });
        let cover_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("cover"),
            entries: &[
                buffer_entry(0, S::COMPUTE, Uniform),
                buffer_entry(1, S::COMPUTE, read),
                buffer_entry(2, S::COMPUTE, read),
                buffer_entry(3, S::COMPUTE, read),
                buffer_entry(4, S::COMPUTE, read),
                buffer_entry(5, S::COMPUTE, Storage { read_only: false }),
                buffer_entry(6, S::COMPUTE, Uniform),
                buffer_entry(7, S::COMPUTE, read),
                buffer_entry(8, S::COMPUTE, read),
            ],
        });
        let cover_pipeline_layout =
            device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("cover"),
                bind_group_layouts: &[Some(&cover_layout)],
                immediate_size: 0,
            });
        let compute = |entry: &str| {
            device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some(entry),
                layout: Some(&cover_pipeline_layout),
                module: &cover_module,
                entry_point: Some(entry),
                compilation_options: Default::default(),
                cache: None,
            })
        };
        Renderer {
            composite: pipeline(
                "composite_vertex",
                "composite_fragment",
                wgpu::PrimitiveTopology::TriangleList,
                Some(wgpu::BlendState::PREMULTIPLIED_ALPHA_BLENDING),
            ),
            // Without the triangulation under it the composite is opaque: no blending (a
            // read of every canvas pixel less on a software rasterizer).
            opaque_composite: pipeline(
                "composite_vertex",
                "composite_fragment",
                wgpu::PrimitiveTopology::TriangleList,
                None,
            ),
            edges: pipeline(
                "edge_vertex",
                "fragment",
                wgpu::PrimitiveTopology::LineList,
                Some(wgpu::BlendState::PREMULTIPLIED_ALPHA_BLENDING),
            ),
            layout,
            cover_triangles: compute("cover_triangles"),
            cover_points: compute("cover_points"),
            cover_edges: compute("cover_edges"),
            cover_layout,
        }
    }
}

/// One data set on the GPU: its resident buffers and f32 positions for drawing.
pub struct Scene {
    shape: Arc<GpuAlphaShape>,
    /// Positions are uploaded relative to this point (f32 keeps ~7 digits around it).
    origin: [f64; 2],
    positions: wgpu::Buffer,
    view: wgpu::Buffer,
    counts: wgpu::Buffer,
    simplices: [u32; 3],
    /// The coverage buffer and the bind groups over it, for the canvas' size in pixels.
    target: Mutex<Option<Target>>,
    /// The (α, mode) the class buffers hold, so an unchanged frame records no classification.
    classified: Mutex<Option<(Alpha, Mode)>>,
}

/// What depends on the canvas' size.
struct Target {
    size: [u32; 2],
    coverage: wgpu::Buffer,
    draw: wgpu::BindGroup,
    cover: wgpu::BindGroup,
}

/// `View` in the shaders: 32 bytes.
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct ViewUniform {
    scale: [f32; 2],
    offset: [f32; 2],
    size: [u32; 2],
    layers: u32,
    pad: u32,
}

impl Scene {
    /// Uploads `shape`'s positions once (the rest is its resident buffers; the bind groups
    /// are made per canvas size, see `Target`).
    pub fn new(ctx: &GpuContext, shape: Arc<GpuAlphaShape>) -> Result<Self, String> {
        ctx.scoped(|| Ok(Self::build(ctx, shape)))
            .map_err(|e| e.to_string())
    }

    fn build(ctx: &GpuContext, shape: Arc<GpuAlphaShape>) -> Self {
        let device = ctx.device();
        let t = shape.triangulation();
        let vertices = t.vertices();
        let origin = centre(vertices);
        let mut positions: Vec<[f32; 2]> = vertices
            .iter()
            .map(|p| [(p[0] - origin[0]) as f32, (p[1] - origin[1]) as f32])
            .collect();
        // An empty binding is not allowed: one dummy point for an empty set.
        if positions.is_empty() {
            positions.push([0.0; 2]);
        }
        let positions = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("draw positions"),
            contents: bytemuck::cast_slice(&positions),
            usage: wgpu::BufferUsages::STORAGE,
        });
        let uniform = |label: &str, size: usize| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: size as u64,
                usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            })
        };
        let simplices = [
            t.triangles().len() as u32,
            t.edges().len() as u32,
            t.unique_points() as u32,
        ];
        Scene {
            view: uniform("draw view", std::mem::size_of::<ViewUniform>()),
            counts: uniform("cover counts", 16),
            shape,
            origin,
            positions,
            simplices,
            target: Mutex::new(None),
            classified: Mutex::new(None),
        }
    }

    /// The coverage buffer and bind groups for `size`, made when the size changes.
    fn target(&self, device: &wgpu::Device, renderer: &Renderer, size: [u32; 2]) -> Target {
        let coverage = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("coverage"),
            size: 4 * u64::from(size[0]) * u64::from(size[1]),
            // COPY_SRC: the tests read it back.
            usage: wgpu::BufferUsages::STORAGE
                | wgpu::BufferUsages::COPY_DST
                | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        let r = self.shape.resident();
        let group = |layout: &wgpu::BindGroupLayout, buffers: &[&wgpu::Buffer]| {
            let entries: Vec<wgpu::BindGroupEntry> = buffers
                .iter()
                .enumerate()
                .map(|(binding, b)| wgpu::BindGroupEntry {
                    binding: binding as u32,
                    resource: b.as_entire_binding(),
                })
                .collect();
            device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: None,
                layout,
                entries: &entries,
            })
        };
        let draw = group(
            &renderer.layout,
            &[&self.view, &self.positions, &r.edges, &coverage],
        );
        let cover = group(
            &renderer.cover_layout,
            &[
                &self.view,
                &self.positions,
                &r.triangles,
                &r.triangle_class,
                &r.vertex_class,
                &coverage,
                &self.counts,
                &r.edges,
                &r.edge_class,
            ],
        );
        Target {
            size,
            coverage,
            draw,
            cover,
        }
    }

    /// The paint callback that classifies at the frame's α (if the buffers hold another α
    /// or mode) and draws the shape into its rectangle as its view shows it.
    pub fn callback(
        self: &Arc<Self>,
        renderer: &Arc<Renderer>,
        frame: &Frame,
    ) -> egui::PaintCallback {
        egui_wgpu::Callback::new_paint_callback(frame.rect, self.draw(renderer, frame))
    }

    /// One frame's draw (see [`Scene::callback`]).
    fn draw(self: &Arc<Self>, renderer: &Arc<Renderer>, frame: &Frame) -> Draw {
        let Frame {
            rect,
            pixels_per_point,
            view,
            alpha,
            mode,
            layers,
        } = *frame;
        // clip = (p − view centre) · scale · 2 / size, y up: affine in the uploaded p.
        let (w, h) = (rect.width().max(1.0) as f64, rect.height().max(1.0) as f64);
        // The coverage buffer has a pixel per screen pixel, up to 4096 a side (64 MiB, inside
        // every adapter's binding limit); a larger canvas gets it stretched.
        let pixels = |points: f32| ((points * pixels_per_point).round() as u32).clamp(1, 4096);
        let uniform = ViewUniform {
            scale: [(2.0 * view.scale / w) as f32, (2.0 * view.scale / h) as f32],
            offset: [
                ((self.origin[0] - view.centre[0]) * 2.0 * view.scale / w) as f32,
                ((self.origin[1] - view.centre[1]) * 2.0 * view.scale / h) as f32,
            ],
            size: [pixels(rect.width()), pixels(rect.height())],
            layers: layers.bits(),
            pad: 0,
        };
        Draw {
            scene: Arc::clone(self),
            renderer: Arc::clone(renderer),
            uniform,
            alpha,
            mode,
        }
    }
}

/// The middle of the bounding box.
fn centre(points: &[[f64; 2]]) -> [f64; 2] {
    match alphashade::internals::geometry::bounding_box(points) {
        Some((lo, hi)) => [0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1])],
        None => [0.0; 2],
    }
}

/// A 2-D grid of workgroups covering `count` threads (at most 65 535 per dimension).
fn grid(count: u32) -> (u32, u32) {
    let groups = count.div_ceil(WORKGROUP).max(1);
    let width = groups.min(65_535);
    (width, groups.div_ceil(width))
}

/// One frame's draw.
struct Draw {
    scene: Arc<Scene>,
    renderer: Arc<Renderer>,
    uniform: ViewUniform,
    alpha: Alpha,
    mode: Mode,
}

impl Draw {
    /// Records the classification (if α or the mode changed) and the coverage pass.
    fn record(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
    ) {
        let scene = &self.scene;
        queue.write_buffer(&scene.view, 0, bytemuck::bytes_of(&self.uniform));
        let mut classified = scene.classified.lock().unwrap_or_else(|e| e.into_inner());
        if *classified != Some((self.alpha, self.mode)) {
            scene
                .shape
                .record_classification(self.alpha, self.mode, encoder);
            *classified = Some((self.alpha, self.mode));
        }
        let mut target = scene.target.lock().unwrap_or_else(|e| e.into_inner());
        if target.as_ref().is_none_or(|t| t.size != self.uniform.size) {
            *target = Some(scene.target(device, &self.renderer, self.uniform.size));
        }
        let Some(target) = target.as_ref() else {
            return;
        };
        let [nt, ne, nv] = scene.simplices;
        // One grid width serves every dispatch: the widest one's.
        let width = grid(nt).0.max(grid(nv).0).max(grid(ne).0);
        let counts = [nt, nv, width, ne];
        queue.write_buffer(&scene.counts, 0, bytemuck::cast_slice(&counts));
        encoder.clear_buffer(&target.coverage, 0, None);
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("cover"),
            timestamp_writes: None,
        });
        pass.set_bind_group(0, &target.cover, &[]);
        for (pipeline, count) in [
            (&self.renderer.cover_triangles, nt),
            (&self.renderer.cover_points, nv),
            (&self.renderer.cover_edges, ne),
        ] {
            if count > 0 {
                let groups = count.div_ceil(WORKGROUP);
                pass.set_pipeline(pipeline);
                pass.dispatch_workgroups(width, groups.div_ceil(width), 1);
            }
        }
    }
}

impl egui_wgpu::CallbackTrait for Draw {
    fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        _screen: &egui_wgpu::ScreenDescriptor,
        encoder: &mut wgpu::CommandEncoder,
        _resources: &mut egui_wgpu::CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        self.record(device, queue, encoder);
        Vec::new()
    }

    fn paint(
        &self,
        _info: egui::PaintCallbackInfo,
        pass: &mut wgpu::RenderPass<'static>,
        _resources: &egui_wgpu::CallbackResources,
    ) {
        let target = self.scene.target.lock().unwrap_or_else(|e| e.into_inner());
        let Some(target) = target.as_ref() else {
            return;
        };
        let [_, ne, _] = self.scene.simplices;
        let r = &self.renderer;
        pass.set_bind_group(0, &target.draw, &[]);
        if self.uniform.layers & 1 != 0 {
            if ne > 0 {
                pass.set_pipeline(&r.edges);
                pass.draw(0..2 * ne, 0..1); // the triangulation, under the fill
            }
            pass.set_pipeline(&r.composite);
        } else {
            pass.set_pipeline(&r.opaque_composite);
        }
        pass.draw(0..3, 0..1); // the white, the fill, the boundary, the points
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// canvas.wgsl's coverage bits, mirrored for the tests.
    const BOUNDARY_BIT: u32 = 8;
    const SINGULAR_EDGE_BIT: u32 = 16;

    /// The shaders' class codes are the core's `Class` values, and the bits above theirs.
    #[test]
    fn shared_constants_match_the_shaders() {
        let canvas = &compose(CANVAS);
        use alphashade::Class;
        for (name, value) in [
            ("SINGULAR", Class::Singular as u32),
            ("REGULAR", Class::Regular as u32),
            ("INTERIOR", Class::Interior as u32),
            ("BOUNDARY_BIT", BOUNDARY_BIT),
            ("SINGULAR_EDGE_BIT", SINGULAR_EDGE_BIT),
        ] {
            assert!(
                canvas.contains(&format!("const {name} = {value}u;")),
                "canvas.wgsl: {name} is not {value}"
            );
        }
    }

    /// The draw and coverage shaders parse and validate (naga, as wgpu will), with every
    /// entry point the pipelines name.
    #[test]
    fn the_shaders_validate() {
        for (name, source, entries) in [
            (
                "draw.wgsl",
                DRAW_SOURCE,
                &[
                    "composite_vertex",
                    "composite_fragment",
                    "edge_vertex",
                    "fragment",
                ][..],
            ),
            (
                "cover.wgsl",
                COVER_SOURCE,
                &["cover_triangles", "cover_points", "cover_edges"][..],
            ),
        ] {
            let source = &compose(source);
            let module = naga::front::wgsl::parse_str(source)
                .unwrap_or_else(|e| panic!("{name}: {}", e.emit_to_string(source)));
            naga::valid::Validator::new(
                naga::valid::ValidationFlags::all(),
                naga::valid::Capabilities::empty(),
            )
            .validate(&module)
            .unwrap_or_else(|e| panic!("{name}: {}", e.emit_to_string(source)));
            for entry in entries {
                assert!(
                    module.entry_points.iter().any(|e| e.name == *entry),
                    "{name}: {entry}"
                );
            }
        }
    }

    /// The coverage kernel on the GPU (lavapipe in CI) against the CPU classification: every
    /// pixel it marks as a boundary (or singular) edge lies on a regular (singular) edge of
    /// the CPU's shape, every such edge has its middle marked, and nothing is marked as a
    /// boundary with that layer off. Edges leaving the canvas (zoomed in) are clipped.
    #[test]
    fn boundary_pixels_follow_the_cpu_edges() {
        use alphashade::gpu::ContextOptions;
        use alphashade::{AlphaShape, Class, Classification};
        let ctx = match GpuContext::new(&ContextOptions::default()) {
            Ok(ctx) => ctx,
            Err(e) if std::env::var("ALPHASHADE_REQUIRE_GPU").is_ok_and(|v| v == "1") => {
                panic!("ALPHASHADE_REQUIRE_GPU=1 but {e}")
            }
            Err(e) => {
                eprintln!(
                    "GPU test NOT RUN: {e} (set ALPHASHADE_REQUIRE_GPU=1 to make this a failure)"
                );
                return;
            }
        };
        let points = alphashade::generate::uniform(1500, 11);
        let family = AlphaShape::new(&points).unwrap();
        let (t, f) = (family.triangulation(), family.filtration());
        let shape = GpuAlphaShape::new(&ctx, t.clone()).unwrap();
        let renderer = Arc::new(Renderer::new(&ctx, wgpu::TextureFormat::Rgba8Unorm).unwrap());
        let scene = Arc::new(Scene::new(&ctx, Arc::new(shape)).unwrap());
        let rect = egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(203.0, 151.0));
        let fitted = View::fit(&points, rect);
        let zoomed = View {
            scale: fitted.scale * 3.0,
            ..fitted
        };
        let layers = |boundary| Layers {
            triangulation: false,
            boundary,
            points: false,
        };
        // Zoomed past f32's pixel precision (and to infinity): nothing wrong is marked, and
        // the kernel ends (no edge is stepped billions of times).
        let far = |factor: f64| View {
            scale: fitted.scale * factor,
            ..fitted
        };
        for (view, radius, mode, boundary) in [
            (fitted, 0.03, Mode::Regularized, true),
            (zoomed, 0.03, Mode::Regularized, true),
            (fitted, 0.018, Mode::General, true),
            (fitted, 0.03, Mode::Regularized, false),
            (far(1e9), 0.03, Mode::Regularized, true),
            (far(1e300), 0.018, Mode::General, true),
        ] {
            let usual = view.scale < fitted.scale * 10.0;
            let alpha = Alpha::radius(radius).unwrap();
            let frame = Frame {
                rect,
                pixels_per_point: 1.0,
                view,
                alpha,
                mode,
                layers: layers(boundary),
            };
            let draw = scene.draw(&renderer, &frame);
            let (device, queue) = (ctx.device(), ctx.queue());
            let mut encoder = device.create_command_encoder(&Default::default());
            draw.record(device, queue, &mut encoder);
            let [w, h] = draw.uniform.size;
            let bytes = 4 * u64::from(w) * u64::from(h);
            let staging = device.create_buffer(&wgpu::BufferDescriptor {
                label: None,
                size: bytes,
                usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            });
            {
                let target = scene.target.lock().unwrap();
                encoder.copy_buffer_to_buffer(
                    &target.as_ref().unwrap().coverage,
                    0,
                    &staging,
                    0,
                    bytes,
                );
            }
            queue.submit([encoder.finish()]);
            staging.map_async(wgpu::MapMode::Read, .., |r| r.unwrap());
            ctx.wait().unwrap();
            let coverage: Vec<u32> =
                bytemuck::cast_slice(&staging.get_mapped_range(..).unwrap()).to_vec();

            // The vertices in coverage pixels, as the kernel maps them (f64 here).
            let u = draw.uniform;
            let pixel = |v: u32| {
                let p = t.vertex(v);
                let clip = [0, 1].map(|k| {
                    (p[k] - scene.origin[k]) * f64::from(u.scale[k]) + f64::from(u.offset[k])
                });
                [
                    (clip[0] * 0.5 + 0.5) * f64::from(w),
                    (0.5 - clip[1] * 0.5) * f64::from(h),
                ]
            };
            let classes = Classification::new(t, f, alpha, mode);
            let segments = |class: Class| -> Vec<[[f64; 2]; 2]> {
                t.edges()
                    .iter()
                    .zip(&classes.edges)
                    .filter(|&(_, &c)| c == class)
                    .map(|(&[a, b], _)| [pixel(a), pixel(b)])
                    .collect()
            };
            let near = |q: [f64; 2], [a, b]: [[f64; 2]; 2]| {
                let (d, e) = ([b[0] - a[0], b[1] - a[1]], [q[0] - a[0], q[1] - a[1]]);
                let s = ((e[0] * d[0] + e[1] * d[1]) / (d[0] * d[0] + d[1] * d[1]).max(1e-300))
                    .clamp(0.0, 1.0);
                (e[0] - s * d[0]).hypot(e[1] - s * d[1]) <= 1.5
            };
            let inside = |q: [f64; 2]| {
                q[0] >= 1.0 && q[1] >= 1.0 && q[0] < f64::from(w) - 1.0 && q[1] < f64::from(h) - 1.0
            };
            for (bit, class, drawn) in [
                (BOUNDARY_BIT, Class::Regular, boundary),
                (SINGULAR_EDGE_BIT, Class::Singular, true),
            ] {
                let segments = segments(class);
                let marked: Vec<[f64; 2]> = (0..w * h)
                    .filter(|&i| coverage[i as usize] & bit != 0)
                    .map(|i| [f64::from(i % w) + 0.5, f64::from(i / w) + 0.5])
                    .collect();
                if !drawn {
                    assert!(
                        marked.is_empty(),
                        "{} boundary pixels with the layer off",
                        marked.len()
                    );
                    continue;
                }
                for q in &marked {
                    assert!(
                        segments.iter().any(|&s| near(*q, s)),
                        "{mode:?} r={radius}: pixel {q:?} is on no {class:?} edge"
                    );
                }
                let mut checked = 0;
                for [a, b] in &segments {
                    let middle = [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])];
                    if inside(middle) {
                        let [x, y] = middle.map(|c| c.floor() as i64);
                        let hit = (-1..=1).any(|dy| {
                            (-1..=1).any(|dx| {
                                coverage[((y + dy) * i64::from(w) + x + dx) as usize] & bit != 0
                            })
                        });
                        assert!(
                            hit,
                            "{mode:?} r={radius}: the {class:?} edge {a:?}–{b:?} is not drawn"
                        );
                        checked += 1;
                    }
                }
                if usual && (class == Class::Regular || mode == Mode::General) {
                    assert!(
                        checked > 20,
                        "{mode:?} r={radius}: only {checked} {class:?} edges checked"
                    );
                }
            }
        }
    }

    #[test]
    fn grids_cover_every_thread_within_the_dispatch_limit() {
        for count in [
            0,
            1,
            255,
            256,
            257,
            65_535 * 256,
            65_535 * 256 + 1,
            40_000_000,
        ] {
            let (w, h) = grid(count);
            assert!(w <= 65_535 && h <= 65_535);
            assert!(u64::from(w) * u64::from(h) * 256 >= u64::from(count));
        }
    }

    #[test]
    fn layer_bits_match_the_shader() {
        let all = Layers {
            triangulation: true,
            boundary: true,
            points: true,
        };
        assert_eq!(all.bits(), 7);
        let boundary = Layers {
            triangulation: false,
            boundary: true,
            points: false,
        };
        assert_eq!(boundary.bits(), 2);
    }
}
