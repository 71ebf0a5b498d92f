//! The window: a canvas with the shape, a side panel with α, the mode, the measures and
//! the Betti curves, and the commands (open, examples, automatic α, export).
//!
//! This first version classifies on the CPU and draws with egui's painter; drawing straight
//! from the GPU buffers through a wgpu paint callback is the next step (see the app issue).

use std::path::PathBuf;
use std::sync::mpsc::Receiver;

use alphashade::io::write::{write_file_atomically, write_shape, OutputFormat, ShapeDocument};
use alphashade::{Alpha, Mode, Shape};
use eframe::egui::{self, Color32, Pos2, Sense, Stroke};

use crate::dataset::{step, Dataset, Example, Source};
use crate::view::View;

/// What the user sees and chose.
pub struct AlphaShapeApp {
    data: Option<Dataset>,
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
    shape: Option<Shape>,
    open_path: String,
    adapter: String,
}

impl AlphaShapeApp {
    /// Starts loading `source` at `radius` (if given) in `mode`.
    pub fn new(
        ctx: &egui::Context,
        source: Source,
        radius: Option<f64>,
        mode: Mode,
        adapter: String,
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
            open_path: String::new(),
            adapter,
        };
        app.load(ctx, source);
        app
    }

    fn load(&mut self, ctx: &egui::Context, source: Source) {
        let wake = ctx.clone();
        let rx = Dataset::load_in_background(source.clone(), move || wake.request_repaint());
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
                        .map(|a| a.radius_value())
                        .unwrap_or_else(|| data.radius_range().1);
                }
                self.data = Some(data);
                self.view = None;
                self.shape = None;
                self.message = None;
            }
            Err(e) => self.message = Some(e),
        }
    }

    /// The shape at the current α and mode (recomputed when either changes).
    fn current_shape(&mut self) -> Option<&Shape> {
        cached_shape(&mut self.shape, self.data.as_ref()?, self.radius, self.mode)
    }

    fn export(&mut self, format: OutputFormat, ext: &str) {
        let (Some(data), Some(shape)) = (self.data.as_ref(), self.shape.as_ref()) else {
            return;
        };
        let path = PathBuf::from(format!("{}_r{}.{ext}", data.source.name(), self.radius));
        let doc = ShapeDocument::cpu(shape, &data.points, data.family.triangulation());
        let inputs: Vec<PathBuf> = match &data.source {
            Source::File(p) => vec![p.clone()],
            Source::Example(_) => Vec::new(),
        };
        self.message = Some(
            match write_file_atomically(&path, &inputs, |w| write_shape(&doc, format, w)) {
                Ok(()) => format!("wrote {}", path.display()),
                Err(e) => e.to_string(),
            },
        );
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
                    radius = a.radius_value();
                }
            }
            if let Some(a) = data.optimal.all_points {
                if ui.button("α: all points").clicked() {
                    radius = a.radius_value();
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
        if let Some(shape) = cached_shape(&mut self.shape, data, self.radius, self.mode) {
            ui.separator();
            egui::Grid::new("stats").num_columns(2).show(ui, |ui| {
                let rows = [
                    ("data", name),
                    ("points (unique)", format!("{points} ({unique})")),
                    ("area", format!("{:.6}", shape.area)),
                    ("perimeter", format!("{:.6}", shape.perimeter)),
                    ("regions", shape.regions.to_string()),
                    ("holes", shape.holes().to_string()),
                    ("b0, b1", format!("{}, {}", shape.betti[0], shape.betti[1])),
                    ("classification", "CPU".to_string()),
                    ("renderer", adapter),
                ];
                for (k, v) in rows {
                    ui.label(k);
                    ui.label(v);
                    ui.end_row();
                }
            });
        }
        ui.separator();
        ui.label("Betti curves (general): b0 blue, b1 orange");
        betti_plot(ui, &data.betti_curve, r);
        ui.separator();
        ui.horizontal(|ui| {
            ui.label("export:");
            for (label, format, ext) in [
                ("GeoJSON", OutputFormat::GeoJson, "geojson"),
                ("SVG", OutputFormat::Svg, "svg"),
                ("PNG", OutputFormat::Png, "png"),
            ] {
                if ui.button(label).clicked() {
                    self.export(format, ext);
                }
            }
        });
    }

    fn canvas(&mut self, ui: &mut egui::Ui) {
        let (response, painter) = ui.allocate_painter(ui.available_size(), Sense::click_and_drag());
        let rect = response.rect;
        painter.rect_filled(rect, 0.0, Color32::WHITE);
        self.current_shape();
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
        if let Some([x, y]) = pointer {
            painter.text(
                rect.left_bottom() + egui::vec2(8.0, -8.0),
                egui::Align2::LEFT_BOTTOM,
                format!("({x:.6}, {y:.6})"),
                egui::FontId::monospace(12.0),
                Color32::DARK_GRAY,
            );
        }
    }
}

/// The shape of `data` at `radius` and `mode`, from `cache` unless either changed (a free
/// function over the fields, so the panel can hold the data and the cache at once).
fn cached_shape<'a>(
    cache: &'a mut Option<Shape>,
    data: &Dataset,
    radius: f64,
    mode: Mode,
) -> Option<&'a Shape> {
    let alpha = Alpha::radius(radius).ok()?;
    if cache
        .as_ref()
        .is_none_or(|s| s.alpha != alpha || s.mode != mode)
    {
        *cache = Some(data.family.at(alpha, mode));
    }
    cache.as_ref()
}

/// b0 and b1 over log radius, with the current radius marked.
fn betti_plot(ui: &mut egui::Ui, curve: &[(f64, usize, usize)], radius: f64) {
    let (response, painter) =
        ui.allocate_painter(egui::vec2(ui.available_width(), 120.0), Sense::hover());
    let rect = response.rect;
    painter.rect_stroke(
        rect,
        2.0,
        Stroke::new(1.0, Color32::GRAY),
        egui::StrokeKind::Inside,
    );
    let positive: Vec<&(f64, usize, usize)> = curve.iter().filter(|c| c.0 > 0.0).collect();
    let (Some(first), Some(last)) = (positive.first(), positive.last()) else {
        return;
    };
    let (lo, hi) = (first.0.ln(), last.0.ln().max(first.0.ln() + 1e-9));
    let top = curve.iter().map(|c| c.1.max(c.2)).max().unwrap_or(1).max(1) as f32;
    let x = |r: f64| rect.left() + ((r.ln() - lo) / (hi - lo)) as f32 * rect.width();
    let y = |b: usize| rect.bottom() - (b as f32 / top) * rect.height();
    for (pick, color) in [
        (1usize, Color32::from_rgb(0x4a, 0x90, 0xd9)),
        (2, Color32::from_rgb(0xe6, 0x7e, 0x22)),
    ] {
        let mut line = Vec::with_capacity(2 * positive.len());
        for w in positive.windows(2) {
            let b = if pick == 1 { w[0].1 } else { w[0].2 };
            line.push(Pos2::new(x(w[0].0), y(b)));
            line.push(Pos2::new(x(w[1].0), y(b)));
        }
        painter.add(egui::Shape::line(line, Stroke::new(1.0, color)));
    }
    if radius > 0.0 {
        let cx = x(radius).clamp(rect.left(), rect.right());
        painter.line_segment(
            [Pos2::new(cx, rect.top()), Pos2::new(cx, rect.bottom())],
            Stroke::new(1.0, Color32::RED),
        );
    }
}

impl eframe::App for AlphaShapeApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        self.poll_loading();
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
        egui::CentralPanel::default().show(ui, |ui| self.canvas(ui));
    }
}
