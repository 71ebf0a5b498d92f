//! The shape as a PNG picture: the same picture as the SVG writer, rasterised on the CPU
//! (tiny-skia, anti-aliased).

use std::io::Write;

use tiny_skia::{Color, FillRule, Paint, PathBuilder, Pixmap, Stroke, Transform};

use super::{View, FILL, OUTLINE, POINT, SINGULAR};
use crate::io::document::ShapeDocument;

/// Width (and height) in pixels of the data's bounding box in the picture.
///
/// ```
/// use alphashade_core::io::picture::png::{render, PNG_SIZE};
/// # use alphashade_core::{io::ShapeDocument, Alpha, AlphaShape, Mode};
/// # let points = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
/// # let shape = AlphaShape::new(&points).unwrap().at(Alpha::radius(1.0).unwrap(), Mode::Regularized);
/// # let doc = ShapeDocument { shape: &shape, points: (&points).into(), unique_points: 4, duplicates: &[], backend: "cpu", adapter: None, mesh: None, crs: None, per_region: false, hidden_vertices: None };
/// // The unit square spans PNG_SIZE pixels, plus a margin of 20 on each side.
/// assert_eq!(PNG_SIZE, 1000.0);
/// assert_eq!(render(&doc).unwrap().width(), 1040);
/// ```
pub const PNG_SIZE: f64 = 1000.0;

fn paint(rgba: [u8; 4]) -> Paint<'static> {
    let mut p = Paint::default();
    p.set_color(Color::from_rgba8(rgba[0], rgba[1], rgba[2], rgba[3]));
    p.anti_alias = true;
    p
}

/// Renders `doc` into a pixmap `PNG_SIZE` pixels across (plus a margin).
///
/// ```
/// use alphashade_core::{io::ShapeDocument, Alpha, AlphaShape, Mode};
/// let points = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
/// let shape = AlphaShape::new(&points).unwrap().at(Alpha::radius(1.0).unwrap(), Mode::Regularized);
/// let doc = ShapeDocument { shape: &shape, points: (&points).into(), unique_points: 4, duplicates: &[], backend: "cpu", adapter: None, mesh: None, crs: None, per_region: false, hidden_vertices: None };
/// let pixmap = alphashade_core::io::picture::png::render(&doc).unwrap();
/// assert_eq!((pixmap.width(), pixmap.height()), (1040, 1040));
/// assert_eq!(pixmap.pixel(5, 5).unwrap().red(), 255); // the white margin
/// assert!(pixmap.pixel(300, 300).unwrap().red() < 255); // the shape's fill
/// ```
pub fn render(doc: &ShapeDocument<'_>) -> std::io::Result<Pixmap> {
    let s = doc.shape;
    let pts = doc.points.all().ok_or_else(|| {
        std::io::Error::other(
            "a picture draws every input point: the document has only the shape's",
        )
    })?;
    let view = View::fit(pts, PNG_SIZE, 20.0);
    let mut pixmap = Pixmap::new(view.width.ceil() as u32, view.height.ceil() as u32)
        .ok_or_else(|| std::io::Error::other("picture size out of range"))?;
    pixmap.fill(Color::WHITE);
    let at = |i: u32| {
        let (x, y) = view.map(pts[i as usize]);
        (x as f32, y as f32)
    };
    let none = Transform::identity();
    for poly in &s.polygons {
        let mut pb = PathBuilder::new();
        for ring in std::iter::once(&poly.exterior).chain(&poly.holes) {
            for (k, &i) in ring.iter().enumerate() {
                let (x, y) = at(i);
                if k == 0 {
                    pb.move_to(x, y);
                } else {
                    pb.line_to(x, y);
                }
            }
            pb.close();
        }
        if let Some(path) = pb.finish() {
            pixmap.fill_path(&path, &paint(FILL), FillRule::EvenOdd, none, None);
            let stroke = Stroke {
                width: 1.0,
                line_join: tiny_skia::LineJoin::Round,
                ..Stroke::default()
            };
            pixmap.stroke_path(&path, &paint(OUTLINE), &stroke, none, None);
        }
    }
    if !s.singular_edges.is_empty() {
        let mut pb = PathBuilder::new();
        for e in &s.singular_edges {
            let ((ax, ay), (bx, by)) = (at(e[0]), at(e[1]));
            pb.move_to(ax, ay);
            pb.line_to(bx, by);
        }
        if let Some(path) = pb.finish() {
            let stroke = Stroke {
                width: 1.2,
                ..Stroke::default()
            };
            pixmap.stroke_path(&path, &paint(SINGULAR), &stroke, none, None);
        }
    }
    let dots = |pixmap: &mut Pixmap, ids: &mut dyn Iterator<Item = u32>, r: f32, rgba| {
        let mut pb = PathBuilder::new();
        for i in ids {
            let (x, y) = at(i);
            pb.push_circle(x, y, r);
        }
        if let Some(path) = pb.finish() {
            pixmap.fill_path(&path, &paint(rgba), FillRule::Winding, none, None);
        }
    };
    let dot = view.dot as f32;
    dots(&mut pixmap, &mut (0..pts.len() as u32), dot, POINT);
    dots(
        &mut pixmap,
        &mut s.singular_vertices.iter().copied(),
        dot * 1.6,
        SINGULAR,
    );
    Ok(pixmap)
}

/// Writes `doc` as a PNG.
///
/// ```
/// use alphashade_core::{io::ShapeDocument, Alpha, AlphaShape, Mode};
/// let points = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
/// let shape = AlphaShape::new(&points).unwrap().at(Alpha::radius(1.0).unwrap(), Mode::Regularized);
/// let doc = ShapeDocument { shape: &shape, points: (&points).into(), unique_points: 4, duplicates: &[], backend: "cpu", adapter: None, mesh: None, crs: None, per_region: false, hidden_vertices: None };
/// let mut bytes = Vec::new();
/// alphashade_core::io::picture::png::write_png(&doc, &mut bytes).unwrap();
/// assert!(bytes.starts_with(b"\x89PNG\r\n\x1a\n"));
/// ```
pub fn write_png<W: Write + ?Sized>(doc: &ShapeDocument<'_>, out: &mut W) -> std::io::Result<()> {
    let bytes = render(doc)?
        .encode_png()
        .map_err(|e| std::io::Error::other(format!("PNG encoding: {e}")))?;
    out.write_all(&bytes)
}
