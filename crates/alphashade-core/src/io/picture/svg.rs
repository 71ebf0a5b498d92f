//! The shape as an SVG picture (y up, like the data).

use std::io::Write;

use super::{hex, View, FILL, OUTLINE, POINT, SINGULAR};
use crate::io::document::ShapeDocument;

pub(crate) fn write_svg<W: Write + ?Sized>(
    doc: &ShapeDocument<'_>,
    out: &mut W,
) -> std::io::Result<()> {
    let s = doc.shape;
    let pts = doc.points.all().ok_or_else(|| {
        std::io::Error::other(
            "a picture draws every input point: the document has only the shape's",
        )
    })?;
    let view = View::fit(pts, 1000.0, 20.0);
    let tx = |p: [f64; 2]| view.map(p);
    let (w, h, dot) = (view.width, view.height, view.dot);
    writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {w:.2} {h:.2}" width="{w:.0}" height="{h:.0}">"#
    )?;
    writeln!(
        out,
        "<title>alpha-shape, {} ({}), area {}, {} region{}, {} hole{}, betti {:?}</title>",
        doc.alpha_words(),
        s.mode.name(),
        s.area,
        s.regions,
        if s.regions == 1 { "" } else { "s" },
        s.holes,
        if s.holes == 1 { "" } else { "s" },
        s.betti
    )?;
    writeln!(
        out,
        r##"<rect width="100%" height="100%" fill="#ffffff"/>"##
    )?;
    writeln!(
        out,
        r#"<g fill="{}" fill-opacity="{:.2}" stroke="{}" stroke-width="1" stroke-linejoin="round" fill-rule="evenodd">"#,
        hex(FILL),
        FILL[3] as f64 / 255.0,
        hex(OUTLINE)
    )?;
    for poly in &s.polygons {
        out.write_all(b"<path d=\"")?;
        for ring in std::iter::once(&poly.exterior).chain(&poly.holes) {
            for (k, &i) in ring.iter().enumerate() {
                let (x, y) = tx(pts[i as usize]);
                write!(out, "{}{x:.2} {y:.2} ", if k == 0 { 'M' } else { 'L' })?;
            }
            out.write_all(b"Z ")?;
        }
        out.write_all(b"\"/>\n")?;
    }
    writeln!(out, "</g>")?;
    if !s.singular_edges.is_empty() {
        writeln!(out, r#"<g stroke="{}" stroke-width="1.2">"#, hex(SINGULAR))?;
        for e in &s.singular_edges {
            let (ax, ay) = tx(pts[e[0] as usize]);
            let (bx, by) = tx(pts[e[1] as usize]);
            writeln!(
                out,
                r#"<line x1="{ax:.2}" y1="{ay:.2}" x2="{bx:.2}" y2="{by:.2}"/>"#
            )?;
        }
        writeln!(out, "</g>")?;
    }
    writeln!(out, r#"<g fill="{}">"#, hex(POINT))?;
    for &p in pts {
        let (x, y) = tx(p);
        writeln!(out, r#"<circle cx="{x:.2}" cy="{y:.2}" r="{dot:.2}"/>"#)?;
    }
    writeln!(out, "</g>")?;
    if !s.singular_vertices.is_empty() {
        writeln!(out, r#"<g fill="{}">"#, hex(SINGULAR))?;
        for &i in &s.singular_vertices {
            let (x, y) = tx(pts[i as usize]);
            writeln!(
                out,
                r#"<circle cx="{x:.2}" cy="{y:.2}" r="{:.2}"/>"#,
                dot * 1.6
            )?;
        }
        writeln!(out, "</g>")?;
    }
    writeln!(out, "</svg>")
}
