//! The window: a canvas with the shape, a side panel with α, the mode, the measures, the
//! Betti curves and the persistence diagram, and the commands (open, examples, automatic α,
//! export). With the discs on, the canvas shows the discs whose union the α-complex is the
//! nerve of (radius r, or √(w + A) for weighted points) and the panel their union's measures.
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
use alphashade::io::read::WeightColumn;
use alphashade::io::{write_shape, OutputFormat, ShapeDocument};
use alphashade::{Alpha, DiskUnion, Mode, Shape};
use eframe::egui::{self, Color32, Sense, Stroke};

use crate::dataset::{step, Dataset, Example, PlotScale, Source};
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
    /// α as the slider holds it: a radius, or A for weighted data (see [`Dataset::alpha`]).
    value: f64,
    /// The α asked for on the command line, until the first data set arrives.
    initial: Option<Alpha>,
    mode: Mode,
    snap: bool,
    show_points: bool,
    show_triangulation: bool,
    show_boundary: bool,
    /// `None` until data arrives: then on for weighted data, off otherwise.
    show_discs: Option<bool>,
    /// What the third column of a file opened from the panel holds.
    third_column: ThirdColumn,
    view: Option<View>,
    /// The latest shape the CPU finished (for the measures and the painter), with the union
    /// of its discs, and the one it is working on: the CPU shape never holds up a frame.
    shape: Option<Shape>,
    discs: Option<DiskUnion>,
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
    /// Starts loading `source` at `alpha` (if given) in `mode`.
    pub fn new(
        ctx: &egui::Context,
        source: Source,
        alpha: Option<Alpha>,
        mode: Mode,
        adapter: String,
        gpu: Option<Gpu>,
        script: Script,
    ) -> Self {
        let mut app = AlphaShapeApp {
            data: None,
            loading: None,
            message: None,
            value: f64::NAN,
            initial: alpha,
            mode,
            snap: false,
            show_points: true,
            show_triangulation: false,
            show_boundary: true,
            show_discs: None,
            third_column: ThirdColumn::None,
            view: None,
            shape: None,
            discs: None,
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
                // The α asked for on the command line, else the first one-region α.
                let alpha = self.initial.take().or(data.optimal.one_region);
                self.value = alpha.map_or_else(|| data.slider_range().1, |a| data.value(a));
                self.show_discs = Some(data.is_weighted());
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
                self.discs = None;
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

    /// α as the slider holds it: a radius, or A for weighted data.
    pub fn slider_value(&self) -> f64 {
        self.value
    }

    /// The α on screen (`None` before data arrives).
    pub fn alpha(&self) -> Option<Alpha> {
        self.data.as_ref()?.alpha(self.value)
    }

    /// The union of the discs at the current α, once computed, if the discs are shown.
    pub fn current_discs(&self) -> Option<&DiskUnion> {
        self.discs.as_ref().filter(|_| self.shape_is_current())
    }

    /// Whether the discs are drawn.
    pub fn shows_discs(&self) -> bool {
        self.show_discs == Some(true)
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
        let (Some(data), Some(alpha)) = (&self.data, self.alpha()) else {
            return;
        };
        if let Some(job) = &self.shape_job {
            match job.result.try_recv() {
                Ok((shape, discs)) => {
                    self.shape = Some(shape);
                    self.discs = discs;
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
            let discs = self.shows_discs();
            std::thread::spawn(move || {
                let union = discs.then(|| family.union_of_disks(alpha));
                let _ = send.send((family.at(alpha, mode), union));
                wake.request_repaint();
            });
            self.shape_job = Some(ShapeJob { result });
        }
    }

    /// Whether `shape` is the shape at the current α and mode (and, with the discs on,
    /// comes with their union).
    fn shape_is_current(&self) -> bool {
        let alpha = self.alpha();
        self.shape.as_ref().is_some_and(|s| {
            Some(s.alpha) == alpha
                && s.mode == self.mode
                && (!self.shows_discs() || self.discs.is_some())
        })
    }

    fn export(&mut self, format: OutputFormat) {
        let (Some(data), Some(alpha)) = (self.data.clone(), self.alpha()) else {
            return;
        };
        // Exactly the α on screen, even while the panel's shape is catching up.
        let shape = match self.shape.take() {
            Some(s) if s.alpha == alpha && s.mode == self.mode => s,
            _ => data.family.at(alpha, self.mode),
        };
        let path = PathBuf::from(format!(
            "{}_{}{}.{}",
            data.source.name(),
            if data.is_weighted() { "A" } else { "r" },
            self.value,
            format.extension()
        ));
        let doc =
            ShapeDocument::cpu(&shape, &data.points, &data.family).with_crs(data.crs.as_ref());
        let inputs: Vec<PathBuf> = match &data.source {
            Source::File(p) | Source::Weighted(p, _) => vec![p.clone()],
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
                let source = self.third_column.source(path);
                self.load(ui.ctx(), source);
            }
        });
        egui::ComboBox::from_label("third column (text files)")
            .selected_text(self.third_column.label())
            .show_ui(ui, |ui| {
                for choice in ThirdColumn::ALL {
                    ui.selectable_value(&mut self.third_column, choice, choice.label());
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
        let (lo, hi) = data.slider_range();
        let spectrum = data.spectrum(self.mode);
        let weighted = data.is_weighted();
        let mut radius = self.value;
        ui.add(
            egui::Slider::new(&mut radius, lo..=hi)
                .logarithmic(true)
                .smallest_positive(data.smallest_positive())
                .text(if weighted { SLIDER_A } else { SLIDER_RADIUS }),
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
        ui.checkbox(&mut self.snap, "snap to critical values");
        ui.horizontal(|ui| {
            ui.radio_value(&mut self.mode, Mode::Regularized, "regularized");
            ui.radio_value(&mut self.mode, Mode::General, "general");
        });
        ui.horizontal(|ui| {
            if let Some(a) = data.optimal.one_region {
                if ui.button("α: one region").clicked() {
                    radius = data.value(a);
                }
            }
            if let Some(a) = data.optimal.all_points {
                if ui.button("α: all points").clicked() {
                    radius = data.value(a);
                }
            }
        });
        self.value = radius;
        let mut discs = self.shows_discs();
        ui.horizontal(|ui| {
            ui.checkbox(&mut self.show_points, "points");
            ui.checkbox(&mut self.show_triangulation, "triangulation");
            ui.checkbox(&mut self.show_boundary, "boundary");
            ui.checkbox(&mut discs, "discs");
        });
        self.show_discs = Some(discs);
        ui.separator();
        let r = self.value;
        let rows: Vec<(&str, f64)> = if weighted {
            // A is CGAL's and GUDHI's α for weighted points: no radius of its own.
            vec![("A (a disc: r² = w + A)", r)]
        } else {
            vec![
                ("radius r", r),
                ("r² (CGAL, GUDHI)", r * r),
                ("1/r", 1.0 / r),
                ("1/r² (BurstTriangulator)", 1.0 / (r * r)),
            ]
        };
        egui::Grid::new("alpha").num_columns(2).show(ui, |ui| {
            for (name, value) in rows {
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
                let at = match weighted {
                    true => format!("A = {:.6e}", shape.alpha.as_squared()),
                    false => format!("r = {:.6e}", shape.alpha.as_radius()),
                };
                let hidden = data.family.triangulation().hidden_vertices().len();
                let mut rows = vec![
                    ("data", name),
                    (
                        "measures at",
                        if current { at } else { "(updating …)".into() },
                    ),
                    ("points (unique)", format!("{points} ({unique})")),
                    ("area", format!("{:.6}", shape.area)),
                    ("perimeter", format!("{:.6}", shape.perimeter)),
                    ("regions", shape.regions.to_string()),
                    ("holes", shape.holes.to_string()),
                    ("b0, b1", format!("{}, {}", shape.betti[0], shape.betti[1])),
                ];
                if weighted {
                    rows.push(("hidden points", hidden.to_string()));
                }
                if let Some(union) = self.discs.as_ref().filter(|_| discs) {
                    rows.push(("discs: area", format!("{:.6}", union.area)));
                    rows.push(("discs: perimeter", format!("{:.6}", union.perimeter)));
                }
                rows.push(("classification", drawing.to_string()));
                rows.push(("adapter", adapter));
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
        let alpha = self.alpha();
        let gpu_draws = self.scene.is_some() && self.gpu.is_some() && alpha.is_some();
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
        if let (Some(scene), Some(gpu), Some(alpha)) = (&self.scene, &self.gpu, alpha) {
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
            if self.shows_discs() {
                draw_discs(&painter, rect, &view, data, alpha);
            }
            if let Some(pointer) = pointer {
                pointer_label(&painter, rect, pointer);
            }
            return;
        }
        if let (true, Some(alpha)) = (self.shows_discs(), alpha) {
            draw_discs(&painter, rect, &view, data, alpha);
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

/// Axis marks that name the value at each mark (a radius or A, not its logarithm).
fn axis_marks(
    scale: PlotScale,
) -> impl Fn(egui_plot::GridMark, &std::ops::RangeInclusive<f64>) -> String {
    move |mark, _| format!("{:.1e}", scale.value(mark.value))
}

/// Discs drawn at most (each is tessellated every frame); past it the canvas asks to zoom in.
pub const MAX_DISCS: usize = 20_000;
const SLIDER_RADIUS: &str = "α radius";
const SLIDER_A: &str = "α: A (added to every weight)";

/// The discs at `alpha` around the vertices (radius r, or √(w + A) for weighted points: a
/// hidden point's disc lies inside the others'), those that reach into the canvas.
fn draw_discs(
    painter: &egui::Painter,
    rect: egui::Rect,
    view: &View,
    data: &Dataset,
    alpha: Alpha,
) {
    let t = data.family.triangulation();
    let weights = t.weights();
    let (corner_a, corner_b) = (view.to_data(rect, rect.min), view.to_data(rect, rect.max));
    let (x0, x1) = (corner_a[0].min(corner_b[0]), corner_a[0].max(corner_b[0]));
    let (y0, y1) = (corner_a[1].min(corner_b[1]), corner_a[1].max(corner_b[1]));
    let discs: Vec<([f64; 2], f64)> = (0..t.unique_points() as u32)
        .filter_map(|v| {
            let squared = weights.map_or(0.0, |w| w[v as usize]) + alpha.as_squared();
            let p = t.vertex(v);
            let r = squared.max(0.0).sqrt();
            let seen = p[0] + r >= x0 && p[0] - r <= x1 && p[1] + r >= y0 && p[1] - r <= y1;
            (squared > 0.0 && seen).then_some((p, r))
        })
        .collect();
    if discs.len() > MAX_DISCS {
        painter.text(
            rect.right_top() + egui::vec2(-8.0, 8.0),
            egui::Align2::RIGHT_TOP,
            format!("{} discs in view: zoom in to draw them", discs.len()),
            egui::FontId::proportional(13.0),
            Color32::DARK_GRAY,
        );
        return;
    }
    let fill = Color32::from_rgba_unmultiplied(0x2a, 0x9d, 0x8f, 28);
    let stroke = Stroke::new(1.0, Color32::from_rgb(0x2a, 0x9d, 0x8f));
    for (p, r) in discs {
        let radius = (r * view.scale) as f32;
        painter.circle(view.to_screen(rect, p), radius, fill, stroke);
    }
}

/// What the third column of a text file opened from the panel holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ThirdColumn {
    /// Nothing read: the points are plain.
    None,
    /// A weight (the `w`/`weight` column, else the third).
    Weight,
    /// A radius r (the `r`/`radius` column, else the third): the weight is r².
    Radius,
}

impl ThirdColumn {
    const ALL: [ThirdColumn; 3] = [ThirdColumn::None, ThirdColumn::Weight, ThirdColumn::Radius];

    fn label(self) -> &'static str {
        match self {
            ThirdColumn::None => "not read",
            ThirdColumn::Weight => "weights",
            ThirdColumn::Radius => "radii (w = r²)",
        }
    }

    /// The source of `path` read this way.
    fn source(self, path: PathBuf) -> Source {
        let column = |radius| WeightColumn { name: None, radius };
        match self {
            ThirdColumn::None => Source::File(path),
            ThirdColumn::Weight => Source::Weighted(path, column(false)),
            ThirdColumn::Radius => Source::Weighted(path, column(true)),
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

/// A CPU shape (and the union of its discs, when they are shown) being computed off the UI
/// thread.
struct ShapeJob {
    result: Receiver<(Shape, Option<DiskUnion>)>,
}

const B0: Color32 = Color32::from_rgb(0x4a, 0x90, 0xd9);
const B1: Color32 = Color32::from_rgb(0xe6, 0x7e, 0x22);

/// b0 and b1 as step functions of log₁₀ radius, or of A for weighted data (from
/// [`Dataset::betti_plot`]), with the current α marked.
fn betti_plot(ui: &mut egui::Ui, data: &Dataset, value: f64) {
    let [b0, b1] = data.betti_plot.clone();
    let weighted = data.is_weighted();
    let at = (weighted || value > 0.0).then(|| data.plot_x(value));
    egui_plot::Plot::new("betti")
        .height(130.0)
        .legend(egui_plot::Legend::default())
        .x_axis_label(if weighted {
            "A (symmetric log)"
        } else {
            "radius (log)"
        })
        .x_axis_formatter(axis_marks(data.plot_scale()))
        .allow_scroll(false)
        .show(ui, |plot| {
            plot.line(egui_plot::Line::new("b0", b0).color(B0));
            plot.line(egui_plot::Line::new("b1", b1).color(B1));
            if let Some(x) = at {
                plot.vline(egui_plot::VLine::new("α", x).color(Color32::RED));
            }
        });
}

/// Birth against death (radii, or A for weighted data) of the most persistent finite pairs
/// (from [`Dataset::diagram`]); the current α as a vertical and a horizontal line (a class
/// alive at α lies left of the first and above the second).
fn persistence_plot(ui: &mut egui::Ui, data: &Dataset, value: f64) {
    let [h0, h1] = data.diagram.clone();
    let weighted = data.is_weighted();
    let top = h0.iter().chain(&h1).map(|p| p[1]).fold(0.0, f64::max);
    let bottom = match weighted {
        true => h0.iter().chain(&h1).map(|p| p[0]).fold(0.0, f64::min),
        false => 0.0,
    };
    // Weighted: A through the symmetric logarithm on both axes.
    let (value, label) = match weighted {
        true => (data.plot_x(value), "birth A (symmetric log)"),
        false => (value, "birth radius"),
    };
    let plot = egui_plot::Plot::new("persistence")
        .height(160.0)
        .data_aspect(1.0)
        .legend(egui_plot::Legend::default())
        .x_axis_label(label)
        .allow_scroll(false);
    let plot = match weighted {
        true => plot
            .x_axis_formatter(axis_marks(data.plot_scale()))
            .y_axis_formatter(axis_marks(data.plot_scale())),
        false => plot,
    };
    plot.show(ui, |plot| {
        plot.line(
            egui_plot::Line::new("birth = death", vec![[bottom, bottom], [top, top]])
                .color(Color32::GRAY),
        );
        plot.points(egui_plot::Points::new("H0", h0).color(B0).radius(2.0));
        plot.points(egui_plot::Points::new("H1", h1).color(B1).radius(2.0));
        if weighted || value > 0.0 {
            plot.vline(egui_plot::VLine::new("α", value).color(Color32::RED));
            plot.hline(egui_plot::HLine::new("α ", value).color(Color32::RED));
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
            let data = self.data.clone();
            let sweep = move |k: f64| data.as_ref().map_or(1e-3, |d| d.sweep(k));
            let label = self.data.as_ref().map_or(String::new(), |d| {
                let path = if self.scene.is_some() { "GPU" } else { "CPU" };
                format!(
                    "{} points, drawn on the {path}, {}",
                    d.points.len(),
                    self.adapter
                )
            });
            if let Step::Value(v) = self.script.frame(ui.ctx(), loaded, &sweep, &label) {
                self.value = v;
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
            let source = self.third_column.source(path);
            self.load(ui.ctx(), source);
        }
        // Keyboard: ←/→ step to the previous/next critical value.
        if let Some(data) = &self.data {
            let spectrum = data.spectrum(self.mode);
            let (left, right) = ui.input(|i| {
                (
                    i.key_pressed(egui::Key::ArrowLeft),
                    i.key_pressed(egui::Key::ArrowRight),
                )
            });
            if left {
                self.value = step(spectrum, self.value, false).unwrap_or(self.value);
            }
            if right {
                self.value = step(spectrum, self.value, true).unwrap_or(self.value);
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
