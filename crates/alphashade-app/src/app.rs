//! The window: a canvas with the shape, a side panel with α, the mode, the measures, the
//! Betti curves and the persistence diagram, and the commands (open, examples, automatic α,
//! export).
//!
//! With eframe's wgpu device the canvas is drawn straight from the GPU buffers (see
//! [`crate::gpu_canvas`]): moving the slider records one classification pass and a draw.
//! Without one (or if the upload failed) the CPU classifies and egui's painter draws; the
//! panel says which.

use std::path::PathBuf;
use std::sync::mpsc::{channel, Receiver, TryRecvError};
use std::sync::Arc;

use alphashade::gpu::GpuContext;
use alphashade::io::output::write_file_atomically;
use alphashade::io::{write_shape, OutputFormat, ShapeDocument};
use alphashade::{Alpha, Mode, Shape};
use eframe::egui::{self, Color32, Sense, Stroke};

use crate::dataset::{step, Dataset, Example, Source};
use crate::gpu_canvas::{Frame, Layers, Renderer, Scene};
use crate::script::{Script, Step};
use crate::view::View;

/// eframe's device as the app uses it: the compute context and the draw pipelines.
#[derive(Clone)]
pub struct Gpu {
    /// alphashade-gpu over eframe's device and queue.
    pub ctx: GpuContext,
    /// The draw pipelines for eframe's target format.
    pub renderer: Arc<Renderer>,
    /// The adapter's name and backend, for the panel.
    pub adapter: String,
}

impl Gpu {
    /// The app's GPU over eframe's (or a test harness') render state; `Err` when the draw
    /// pipelines cannot be made there.
    pub fn from_render_state(state: &eframe::egui_wgpu::RenderState) -> Result<Self, String> {
        let info = state.adapter.get_info();
        let adapter = format!("{} / {:?}", info.name, info.backend);
        let ctx = GpuContext::from_device(&state.device, &state.queue, info);
        let renderer = Renderer::new(&ctx, state.target_format)?;
        Ok(Gpu {
            ctx,
            renderer: Arc::new(renderer),
            adapter,
        })
    }
}

/// What the user sees and chose.
pub struct AlphaShapeApp {
    data: Option<Arc<Dataset>>,
    loading: Option<(Source, Receiver<Result<Dataset, String>>)>,
    /// The last error (a bad file): shown until the next action; the data stays as it was.
    message: Option<String>,
    radius: f64,
    mode: Mode,
    snap: bool,
    show_points: bool,
    show_triangulation: bool,
    show_boundary: bool,
    view: Option<View>,
    /// The latest shape the CPU finished (for the measures and the painter), and the one it
    /// is working on: the CPU shape never holds up a frame.
    shape: Option<Shape>,
    shape_job: Option<ShapeJob>,
    open_path: String,
    adapter: String,
    gpu: Option<Gpu>,
    /// The data set's buffers bound for drawing (with `gpu` and data on it).
    scene: Option<Arc<Scene>>,
    /// What `--screenshot` / `--bench-frames` asked for.
    script: Script,
}

impl AlphaShapeApp {
    /// Starts loading `source` at `radius` (if given) in `mode`.
    pub fn new(
        ctx: &egui::Context,
        source: Source,
        radius: Option<f64>,
        mode: Mode,
        adapter: String,
        gpu: Option<Gpu>,
        script: Script,
    ) -> Self {
        let mut app = AlphaShapeApp {
            data: None,
            loading: None,
            message: None,
            radius: radius.unwrap_or(f64::NAN),
            mode,
            snap: false,
            show_points: true,
            show_triangulation: false,
            show_boundary: true,
            view: None,
            shape: None,
            shape_job: None,
            open_path: String::new(),
            adapter,
            gpu,
            scene: None,
            script,
        };
        app.load(ctx, source);
        app
    }

    fn load(&mut self, ctx: &egui::Context, source: Source) {
        let wake = ctx.clone();
        let gpu = self.gpu.as_ref().map(|g| g.ctx.clone());
        let rx = Dataset::load_in_background(source.clone(), gpu, move || wake.request_repaint());
        self.loading = Some((source, rx));
    }

    /// Takes a finished load: the new data replaces the old, an error leaves it alone.
    fn poll_loading(&mut self) {
        let Some((_, rx)) = &self.loading else { return };
        let Ok(result) = rx.try_recv() else { return };
        self.loading = None;
        match result {
            Ok(data) => {
                if !self.radius.is_finite() || self.data.is_some() {
                    self.radius = data
                        .optimal
                        .one_region
                        .map(|a| a.as_radius())
                        .unwrap_or_else(|| data.radius_range().1);
                }
                let scene = match (&self.gpu, &data.gpu) {
                    (Some(gpu), Some(shape)) => Some(Scene::new(&gpu.ctx, Arc::clone(shape))),
                    _ => None,
                };
                let gpu_error = match &scene {
                    Some(Err(e)) => Some(e.clone()),
                    _ => data.gpu_error.clone(),
                };
                self.scene = scene.and_then(Result::ok).map(Arc::new);
                self.message = gpu_error
                    .map(|e| format!("the GPU cannot draw this ({e}): drawing on the CPU"));
                self.data = Some(Arc::new(data));
                self.view = None;
                self.shape = None;
                self.shape_job = None;
            }
            Err(e) => self.message = Some(e),
        }
    }

    /// The loaded data set, once it has arrived.
    pub fn data(&self) -> Option<&Dataset> {
        self.data.as_deref()
    }

    /// The shape the measures show, if it is the one at the current α and mode.
    pub fn current_shape(&self) -> Option<&Shape> {
        self.shape.as_ref().filter(|_| self.shape_is_current())
    }

    /// The α radius on screen.
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// The canvas' pan and zoom (after its first frame).
    pub fn view(&self) -> Option<View> {
        self.view
    }

    /// Whether the canvas is drawn from the GPU buffers.
    pub fn draws_on_gpu(&self) -> bool {
        self.scene.is_some()
    }

    /// Keeps `shape` following α and the mode: takes a finished CPU shape, and starts the
    /// next one on a worker thread when the current one is out of date (one at a time; the
    /// newest α wins).
    fn update_shape(&mut self, ctx: &egui::Context) {
        let (Some(data), Ok(alpha)) = (&self.data, Alpha::radius(self.radius)) else {
            return;
        };
        if let Some(job) = &self.shape_job {
            match job.result.try_recv() {
                Ok(shape) => {
                    self.shape = Some(shape);
                    self.shape_job = None;
                }
                Err(TryRecvError::Empty) => return,
                Err(TryRecvError::Disconnected) => {
                    self.shape_job = None;
                    self.message = Some("internal error computing the shape".into());
                    return;
                }
            }
        }
        if !self.shape_is_current() {
            let (send, result) = channel();
            // The worker holds the CPU filtration only: if it is the last owner when the app
            // closes, it drops no GPU resource from its thread while the process exits (a
            // crash in the Vulkan driver's teardown seen in CI).
            let (family, mode, wake) = (Arc::clone(&data.family), self.mode, ctx.clone());
            std::thread::spawn(move || {
                let _ = send.send(family.at(alpha, mode));
                wake.request_repaint();
            });
            self.shape_job = Some(ShapeJob { result });
        }
    }

    /// Whether `shape` is the shape at the current α and mode.
    fn shape_is_current(&self) -> bool {
        let alpha = Alpha::radius(self.radius).ok();
        self.shape
            .as_ref()
            .is_some_and(|s| Some(s.alpha) == alpha && s.mode == self.mode)
    }

    fn export(&mut self, format: OutputFormat) {
        let (Some(data), Ok(alpha)) = (self.data.clone(), Alpha::radius(self.radius)) else {
            return;
        };
        // Exactly the α on screen, even while the panel's shape is catching up.
        let shape = match self.shape.take() {
            Some(s) if s.alpha == alpha && s.mode == self.mode => s,
            _ => data.family.at(alpha, self.mode),
        };
        let path = PathBuf::from(format!(
            "{}_r{}.{}",
            data.source.name(),
            self.radius,
            format.extension()
        ));
        let doc =
            ShapeDocument::cpu(&shape, &data.points, &data.family).with_crs(data.crs.as_ref());
        let inputs: Vec<PathBuf> = match &data.source {
            Source::File(p) => vec![p.clone()],
            Source::Example(_) => Vec::new(),
        };
        let written = write_file_atomically(&path, &inputs, |w| write_shape(&doc, format, w))
            .and_then(|()| match doc.prj_beside(&path, format) {
                // A WKT file's CRS goes in a .prj beside it.
                Some((prj, text)) => {
                    write_file_atomically(&prj, &inputs, |w| w.write_all(text.as_bytes()))?;
                    Ok(format!("wrote {} and {}", path.display(), prj.display()))
                }
                None => Ok(format!("wrote {}", path.display())),
            });
        self.message = Some(written.unwrap_or_else(|e| e.to_string()));
        self.shape = Some(shape);
    }

    fn side_panel(&mut self, ui: &mut egui::Ui) {
        ui.heading("alphashade");
        ui.horizontal(|ui| {
            ui.menu_button("Examples", |ui| {
                for e in Example::ALL {
                    if ui.button(e.label()).clicked() {
                        self.load(ui.ctx(), Source::Example(e));
                        ui.close();
                    }
                }
            });
            ui.text_edit_singleline(&mut self.open_path);
            if ui.button("Open").clicked() && !self.open_path.trim().is_empty() {
                let path = PathBuf::from(self.open_path.trim());
                self.load(ui.ctx(), Source::File(path));
            }
        });
        if let Some((source, _)) = &self.loading {
            ui.horizontal(|ui| {
                ui.spinner();
                ui.label(format!("loading {} …", source.name()));
            });
        }
        if let Some(m) = &self.message {
            ui.colored_label(Color32::from_rgb(0xd9, 0x53, 0x4f), m);
        }
        let Some(data) = &self.data else {
            return;
        };
        ui.separator();
        let (lo, hi) = data.radius_range();
        let spectrum = data.spectrum(self.mode);
        let mut radius = self.radius;
        ui.add(
            egui::Slider::new(&mut radius, lo..=hi)
                .logarithmic(true)
                .text("α radius"),
        );
        if self.snap {
            if let Some(&nearest) = spectrum
                .iter()
                .min_by(|a, b| (**a - radius).abs().total_cmp(&(**b - radius).abs()))
            {
                radius = nearest;
            }
        }
        ui.horizontal(|ui| {
            if ui.button("< previous critical").clicked() {
                radius = step(spectrum, radius, false).unwrap_or(radius);
            }
            if ui.button("next critical >").clicked() {
                radius = step(spectrum, radius, true).unwrap_or(radius);
            }
        });
        ui.checkbox(&mut self.snap, "snap to critical radii");
        ui.horizontal(|ui| {
            ui.radio_value(&mut self.mode, Mode::Regularized, "regularized");
            ui.radio_value(&mut self.mode, Mode::General, "general");
        });
        ui.horizontal(|ui| {
            if let Some(a) = data.optimal.one_region {
                if ui.button("α: one region").clicked() {
                    radius = a.as_radius();
                }
            }
            if let Some(a) = data.optimal.all_points {
                if ui.button("α: all points").clicked() {
                    radius = a.as_radius();
                }
            }
        });
        self.radius = radius;
        ui.horizontal(|ui| {
            ui.checkbox(&mut self.show_points, "points");
            ui.checkbox(&mut self.show_triangulation, "triangulation");
            ui.checkbox(&mut self.show_boundary, "boundary");
        });
        ui.separator();
        let r = self.radius;
        egui::Grid::new("alpha").num_columns(2).show(ui, |ui| {
            for (name, value) in [
                ("radius r", r),
                ("r² (CGAL, GUDHI)", r * r),
                ("1/r", 1.0 / r),
                ("1/r² (BurstTriangulator)", 1.0 / (r * r)),
            ] {
                ui.label(name);
                ui.label(format!("{value:.6e}"));
                ui.end_row();
            }
        });
        if ui.button("copy α").clicked() {
            ui.ctx().copy_text(format!("{r:?}"));
        }
        let (points, unique) = (
            data.points.len(),
            data.family.triangulation().unique_points(),
        );
        let name = data.source.name();
        let adapter = self.adapter.clone();
        let drawing = if self.scene.is_some() {
            "GPU (drawn from its buffers)"
        } else {
            "CPU (egui painter)"
        };
        let current = self.shape_is_current();
        if let Some(shape) = &self.shape {
            ui.separator();
            egui::Grid::new("stats").num_columns(2).show(ui, |ui| {
                let rows = [
                    ("data", name),
                    (
                        "measures at",
                        if current {
                            format!("r = {:.6e}", shape.alpha.as_radius())
                        } else {
                            "(updating …)".into()
                        },
                    ),
                    ("points (unique)", format!("{points} ({unique})")),
                    ("area", format!("{:.6}", shape.area)),
                    ("perimeter", format!("{:.6}", shape.perimeter)),
                    ("regions", shape.regions.to_string()),
                    ("holes", shape.holes.to_string()),
                    ("b0, b1", format!("{}, {}", shape.betti[0], shape.betti[1])),
                    ("classification", drawing.to_string()),
                    ("adapter", adapter),
                ];
                for (k, v) in rows {
                    ui.label(k);
                    ui.label(v);
                    ui.end_row();
                }
            });
        }
        ui.separator();
        ui.label("Betti curves (general)");
        betti_plot(ui, data, r);
        ui.label("persistence diagram (general)");
        persistence_plot(ui, data, r);
        ui.separator();
        ui.horizontal_wrapped(|ui| {
            ui.label("export:");
            for (label, format) in [
                ("GeoJSON", OutputFormat::GeoJson),
                ("GeoPackage", OutputFormat::Gpkg),
                ("FlatGeobuf", OutputFormat::Fgb),
                ("SVG", OutputFormat::Svg),
                ("PNG", OutputFormat::Png),
            ] {
                if ui.button(label).clicked() {
                    self.export(format);
                }
            }
        });
    }

    fn canvas(&mut self, ui: &mut egui::Ui) {
        let (response, painter) = ui.allocate_painter(ui.available_size(), Sense::click_and_drag());
        let rect = response.rect;
        let gpu_draws =
            self.scene.is_some() && self.gpu.is_some() && Alpha::radius(self.radius).is_ok();
        // White under the painter's drawing and under the triangulation's lines; otherwise
        // the GPU composite paints the white itself (see `clear_color`).
        if !gpu_draws || self.show_triangulation {
            painter.rect_filled(rect, 0.0, Color32::WHITE);
        }
        let Some(data) = &self.data else {
            painter.text(
                rect.center(),
                egui::Align2::CENTER_CENTER,
                "loading …",
                egui::FontId::proportional(18.0),
                Color32::GRAY,
            );
            return;
        };
        let view = self
            .view
            .get_or_insert_with(|| View::fit(&data.points, rect));
        // Pan with a drag, zoom with the wheel (or pinch) around the pointer, F fits.
        if response.dragged() {
            view.pan(response.drag_delta());
        }
        if let Some(pointer) = response.hover_pos() {
            let (scroll, zoom) = ui.input(|i| (i.smooth_scroll_delta.y, i.zoom_delta()));
            let factor = zoom as f64 * (scroll as f64 / 200.0).exp();
            if (factor - 1.0).abs() > 1e-6 {
                view.zoom(rect, pointer, factor);
            }
        }
        if ui.input(|i| i.key_pressed(egui::Key::F)) {
            *view = View::fit(&data.points, rect);
        }
        let view = *view;
        let pointer = response.hover_pos().map(|p| view.to_data(rect, p));
        if let (Some(scene), Some(gpu), Ok(alpha)) =
            (&self.scene, &self.gpu, Alpha::radius(self.radius))
        {
            let frame = Frame {
                rect,
                pixels_per_point: ui.ctx().pixels_per_point(),
                view,
                alpha,
                mode: self.mode,
                layers: Layers {
                    triangulation: self.show_triangulation,
                    boundary: self.show_boundary,
                    points: self.show_points,
                },
            };
            painter.add(scene.callback(&gpu.renderer, &frame));
            // After the callback: its composite paints every canvas pixel.
            if let Some(pointer) = pointer {
                pointer_label(&painter, rect, pointer);
            }
            return;
        }
        if let Some(pointer) = pointer {
            pointer_label(&painter, rect, pointer);
        }
        let t = data.family.triangulation();
        let at = |v: u32| view.to_screen(rect, t.vertex(v));
        let at_input = |i: u32| view.to_screen(rect, data.points[i as usize]);

        if self.show_triangulation {
            let stroke = Stroke::new(0.5, Color32::from_gray(200));
            for &[a, b] in t.edges() {
                painter.line_segment([at(a), at(b)], stroke);
            }
        }
        let (show_boundary, show_points) = (self.show_boundary, self.show_points);
        let points_len = data.points.len();
        let Some(shape) = self.shape.as_ref() else {
            return;
        };
        let mut mesh = egui::Mesh::default();
        for tri in &shape.triangles {
            let base = mesh.vertices.len() as u32;
            for &i in tri {
                mesh.colored_vertex(
                    at_input(i),
                    Color32::from_rgba_unmultiplied(0x4a, 0x90, 0xd9, 140),
                );
            }
            mesh.add_triangle(base, base + 1, base + 2);
        }
        painter.add(egui::Shape::mesh(mesh));
        if show_boundary {
            let stroke = Stroke::new(1.2, Color32::from_rgb(0x1d, 0x4f, 0x91));
            for &[a, b] in &shape.regular_edges {
                painter.line_segment([at_input(a), at_input(b)], stroke);
            }
        }
        let singular = Stroke::new(1.2, Color32::from_rgb(0xd9, 0x53, 0x4f));
        for &[a, b] in &shape.singular_edges {
            painter.line_segment([at_input(a), at_input(b)], singular);
        }
        if show_points {
            let r = (600.0 / (points_len as f32).sqrt()).clamp(0.6, 2.5);
            for &p in &data.points {
                painter.circle_filled(view.to_screen(rect, p), r, Color32::from_gray(50));
            }
        }
        for &v in &shape.singular_vertices {
            painter.circle_filled(at_input(v), 3.0, Color32::from_rgb(0xd9, 0x53, 0x4f));
        }
    }
}

/// The pointer's data coordinates in the canvas' corner.
fn pointer_label(painter: &egui::Painter, rect: egui::Rect, [x, y]: [f64; 2]) {
    painter.text(
        rect.left_bottom() + egui::vec2(8.0, -8.0),
        egui::Align2::LEFT_BOTTOM,
        format!("({x:.6}, {y:.6})"),
        egui::FontId::monospace(12.0),
        Color32::DARK_GRAY,
    );
}

/// A CPU shape being computed off the UI thread.
struct ShapeJob {
    result: Receiver<Shape>,
}

const B0: Color32 = Color32::from_rgb(0x4a, 0x90, 0xd9);
const B1: Color32 = Color32::from_rgb(0xe6, 0x7e, 0x22);

/// b0 and b1 as step functions of log₁₀ radius (from [`Dataset::betti_plot`]), with the
/// current radius marked.
fn betti_plot(ui: &mut egui::Ui, data: &Dataset, radius: f64) {
    let [b0, b1] = data.betti_plot.clone();
    egui_plot::Plot::new("betti")
        .height(130.0)
        .legend(egui_plot::Legend::default())
        .x_axis_label("log₁₀ radius")
        .allow_scroll(false)
        .show(ui, |plot| {
            plot.line(egui_plot::Line::new("b0", b0).color(B0));
            plot.line(egui_plot::Line::new("b1", b1).color(B1));
            if radius > 0.0 {
                plot.vline(egui_plot::VLine::new("α", radius.log10()).color(Color32::RED));
            }
        });
}

/// Birth against death (radii) of the most persistent finite pairs (from
/// [`Dataset::diagram`]); the current radius as a vertical and a horizontal line (a class
/// alive at α lies left of the first and above the second).
fn persistence_plot(ui: &mut egui::Ui, data: &Dataset, radius: f64) {
    let [h0, h1] = data.diagram.clone();
    let top = h0.iter().chain(&h1).map(|p| p[1]).fold(0.0, f64::max);
    egui_plot::Plot::new("persistence")
        .height(160.0)
        .data_aspect(1.0)
        .legend(egui_plot::Legend::default())
        .x_axis_label("birth radius")
        .allow_scroll(false)
        .show(ui, |plot| {
            plot.line(
                egui_plot::Line::new("birth = death", vec![[0.0, 0.0], [top, top]])
                    .color(Color32::GRAY),
            );
            plot.points(egui_plot::Points::new("H0", h0).color(B0).radius(2.0));
            plot.points(egui_plot::Points::new("H1", h1).color(B1).radius(2.0));
            if radius > 0.0 {
                plot.vline(egui_plot::VLine::new("α", radius).color(Color32::RED));
                plot.hline(egui_plot::HLine::new("α ", radius).color(Color32::RED));
            }
        });
}

impl eframe::App for AlphaShapeApp {
    /// The panels' colour as the frame's clear colour: the central panel is left unfilled
    /// (its margin shows this) and the GPU composite paints the canvas' white itself, so
    /// each canvas pixel is shaded once instead of three times (panel fill, white
    /// rectangle, composite) — on a software rasterizer (lavapipe) that was most of an
    /// almost empty frame.
    fn clear_color(&self, visuals: &egui::Visuals) -> [f32; 4] {
        visuals.panel_fill.to_normalized_gamma_f32()
    }

    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        self.poll_loading();
        self.update_shape(ui.ctx());
        if self.script.active() {
            let loaded = match (&self.data, &self.loading, &self.message) {
                (Some(_), None, _) => {
                    Ok(self.shape_is_current() || self.script.bench_frames.is_some())
                }
                (None, None, Some(e)) => Err(e.as_str()),
                _ => Ok(false),
            };
            let range = self.data.as_ref().map_or((1e-3, 1.0), |d| d.radius_range());
            let label = self.data.as_ref().map_or(String::new(), |d| {
                let path = if self.scene.is_some() { "GPU" } else { "CPU" };
                format!(
                    "{} points, drawn on the {path}, {}",
                    d.points.len(),
                    self.adapter
                )
            });
            if let Step::Radius(r) = self.script.frame(ui.ctx(), loaded, range, &label) {
                self.radius = r;
            }
        }
        // A file dropped on the window is opened.
        let dropped = ui.input(|i| {
            i.raw
                .dropped_files
                .iter()
                .map(|f| f.path().to_path_buf())
                .find(|p| !p.as_os_str().is_empty())
        });
        if let Some(path) = dropped {
            self.load(ui.ctx(), Source::File(path));
        }
        // Keyboard: ←/→ step to the previous/next critical radius.
        if let Some(data) = &self.data {
            let spectrum = data.spectrum(self.mode);
            let (left, right) = ui.input(|i| {
                (
                    i.key_pressed(egui::Key::ArrowLeft),
                    i.key_pressed(egui::Key::ArrowRight),
                )
            });
            if left {
                self.radius = step(spectrum, self.radius, false).unwrap_or(self.radius);
            }
            if right {
                self.radius = step(spectrum, self.radius, true).unwrap_or(self.radius);
            }
        }
        egui::Panel::left("controls")
            .min_size(300.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| self.side_panel(ui));
            });
        let canvas_frame = egui::Frame::central_panel(ui.style()).fill(Color32::TRANSPARENT);
        egui::CentralPanel::default()
            .frame(canvas_frame)
            .show(ui, |ui| self.canvas(ui));
    }
}
