//! Reading point sets and writing shapes, a module a format: [`read`] (text, GeoJSON, PLY,
//! LAS/LAZ), [`crs`] (the points' CRS), [`json`] (the command line's document), [`geojson`]
//! (GeoJSON and WKT), `gpkg` (GeoPackage) and `fgb` (FlatGeobuf), both through
//! [`write_shape`], [`picture`] (SVG and PNG), [`mesh`] (OBJ and PLY), [`table`] (the Betti
//! curve as CSV), and [`output`] (files written whole or not at all). Every writer streams to
//! a `Write`.

pub mod crs;
pub mod document;
mod features;
#[cfg(feature = "fgb")]
mod fgb;
pub mod geojson;
#[cfg(feature = "gpkg")]
mod gpkg;
pub mod json;
pub mod mesh;
pub mod output;
pub mod picture;
pub mod read;
pub mod table;

use std::io::Write;

pub use crs::Crs;
pub use document::{DocumentPoints, OutputFormat, ShapeDocument};
pub use read::{read_points_file, read_points_file_with};

/// Writes `doc` in `format` (OBJ and PLY: the document's mesh).
///
/// ```
/// use alphashade_core::io::{write_shape, OutputFormat, ShapeDocument};
/// use alphashade_core::{Alpha, AlphaShape, Mode};
/// let points = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
/// let family = AlphaShape::new(&points).unwrap();
/// let shape = family.at(Alpha::radius(1.0).unwrap(), Mode::Regularized);
/// let doc = ShapeDocument::cpu(&shape, &points, &family);
/// let mut wkt = Vec::new();
/// write_shape(&doc, OutputFormat::Wkt, &mut wkt).unwrap();
/// assert_eq!(String::from_utf8(wkt).unwrap(), "MULTIPOLYGON(((0 0,1 0,1 1,0 1,0 0)))\n");
/// ```
pub fn write_shape<W: Write + ?Sized>(
    doc: &ShapeDocument<'_>,
    format: OutputFormat,
    out: &mut W,
) -> std::io::Result<()> {
    let mesh = || {
        doc.mesh.ok_or_else(|| {
            std::io::Error::other("OBJ and PLY are written from a mesh: the document has none")
        })
    };
    let comment = || {
        format!(
            "alphashade: alpha {}, {} mode",
            doc.alpha_words(),
            doc.shape.mode.name()
        )
    };
    doc.check_points(format)?;
    match format {
        OutputFormat::Json => json::write_json(doc, out),
        OutputFormat::GeoJson => geojson::write_geojson(doc, out),
        OutputFormat::Wkt => geojson::write_wkt(doc, out),
        OutputFormat::Svg => picture::svg::write_svg(doc, out),
        OutputFormat::Obj => mesh::write_obj(mesh()?, &comment(), out),
        OutputFormat::Ply => mesh::write_ply(mesh()?, &comment(), out),
        #[cfg(feature = "png")]
        OutputFormat::Png => picture::png::write_png(doc, out),
        #[cfg(feature = "gpkg")]
        OutputFormat::Gpkg => gpkg::write_gpkg(doc, out),
        #[cfg(feature = "fgb")]
        OutputFormat::Fgb => fgb::write_fgb(doc, out),
        #[allow(unreachable_patterns)] // with every format's feature on
        missing => Err(std::io::Error::other(format!(
            "{} output needs alphashade's `{}` feature",
            missing.name(),
            missing.extension()
        ))),
    }
}
