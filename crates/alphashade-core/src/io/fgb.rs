//! FlatGeobuf, feature `fgb`, through the `flatgeobuf` crate: one layer, a Polygon feature per
//! region with `part` ("region"), `region`, `alpha_radius`, `alpha_squared`, `mode`, `area`,
//! `perimeter` and `holes`; in GENERAL mode, as in GeoJSON, a MultiLineString feature of the
//! singular edges (a LineString when there is one) and a MultiPoint of the singular
//! vertices (`part` "singular_edges" and "singular_vertices", the layer's geometry type then
//! Unknown). With a spatial index, so the features are in its (Hilbert) order: `region`
//! names each. The CRS is the document's.

use std::io::Write;

use flatgeobuf::{ColumnType, FgbCrs, FgbWriter, FgbWriterOptions, GeometryType};
use geozero::{ColumnValue, PropertyProcessor};

use super::document::ShapeDocument;
use super::features;
use crate::classification::Mode;

pub(super) fn write_fgb<W: Write + ?Sized>(
    doc: &ShapeDocument<'_>,
    out: &mut W,
) -> std::io::Result<()> {
    let s = doc.shape;
    let wkt = doc.crs.and_then(|c| c.wkt());
    let title = doc.crs.map(|c| c.title());
    let crs = match doc.crs {
        None => FgbCrs::default(),
        Some(c) => FgbCrs {
            org: Some("EPSG"),
            // Code 0 is "unknown": a WKT of its own then says what the CRS is.
            code: c.epsg().and_then(|n| i32::try_from(n).ok()).unwrap_or(0),
            name: title.as_deref(),
            wkt: wkt.as_deref(),
            ..FgbCrs::default()
        },
    };
    let description = format!(
        "the α-shape at {}, {} mode",
        doc.alpha_words(),
        s.mode.name()
    );
    let general = s.mode == Mode::General;
    let regions = features::regions(doc);
    // Empty parts are left out: a feature without coordinates has no place in the index.
    let edges = general && !s.singular_edges.is_empty();
    let vertices = general && !s.singular_vertices.is_empty();
    let geometry_type = if general {
        GeometryType::Unknown
    } else {
        GeometryType::Polygon
    };
    let mut fgb = FgbWriter::create_with_options(
        "regions",
        geometry_type,
        FgbWriterOptions {
            // An index of nothing is a file GDAL refuses to open.
            write_index: !regions.is_empty() || edges || vertices,
            detect_type: false,
            promote_to_multi: false,
            crs,
            description: Some(&description),
            ..FgbWriterOptions::default()
        },
    )
    .map_err(fgb_error)?;
    const COLUMNS: [(&str, ColumnType, bool); 8] = [
        ("part", ColumnType::String, false),
        ("region", ColumnType::Long, true),
        // Null for a weighted family (its α is no radius).
        ("alpha_radius", ColumnType::Double, true),
        ("alpha_squared", ColumnType::Double, false),
        ("mode", ColumnType::String, false),
        ("area", ColumnType::Double, true),
        ("perimeter", ColumnType::Double, true),
        ("holes", ColumnType::Long, true),
    ];
    for (name, column_type, nullable) in COLUMNS {
        fgb.add_column(name, column_type, |_, column| column.nullable = nullable);
    }
    let mut failed = None;
    let mut add = |geometry: geo_types::Geometry<f64>,
                   part: &str,
                   region: Option<(usize, &features::Region)>| {
        fgb.add_feature_geom(geometry, |feature| {
            failed = failed
                .take()
                .or(properties(feature, doc, part, region).err());
        })
        .map_err(std::io::Error::other)
    };
    for (index, region) in features::regions(doc).iter().enumerate() {
        add(
            region.polygon.clone().into(),
            "region",
            Some((index, region)),
        )?;
    }
    // Empty parts are left out: a feature without coordinates has no place in the index.
    if edges {
        let mut lines = features::singular_edges(s, doc.points);
        // One line goes as a LineString: the writer leaves a single part's end out, and
        // GDAL does not read a MultiLineString without its ends.
        let edges: geo_types::Geometry<f64> = match lines.len() {
            1 => lines.remove(0).into(),
            _ => geo_types::MultiLineString(lines).into(),
        };
        add(edges, "singular_edges", None)?;
    }
    if vertices {
        let vertices = geo_types::MultiPoint(features::singular_vertices(s, doc.points));
        add(vertices.into(), "singular_vertices", None)?;
    }
    if let Some(e) = failed {
        return Err(std::io::Error::other(e));
    }
    fgb.write(out).map_err(fgb_error)
}

/// A feature's attributes: the shape's α and mode, and a region's own measures (null, that
/// is left out, for the other parts).
fn properties(
    feature: &mut impl PropertyProcessor,
    doc: &ShapeDocument<'_>,
    part: &str,
    region: Option<(usize, &features::Region)>,
) -> geozero::error::Result<()> {
    let s = doc.shape;
    // In the columns' order, as GDAL writes them.
    feature.property(0, "part", &ColumnValue::String(part))?;
    if let Some((index, _)) = region {
        feature.property(1, "region", &ColumnValue::Long(index as i64))?;
    }
    if let Some(radius) = doc.alpha_radius() {
        feature.property(2, "alpha_radius", &ColumnValue::Double(radius))?;
    }
    feature.property(
        3,
        "alpha_squared",
        &ColumnValue::Double(s.alpha.as_squared()),
    )?;
    feature.property(4, "mode", &ColumnValue::String(s.mode.name()))?;
    if let Some((_, region)) = region {
        feature.property(5, "area", &ColumnValue::Double(region.area))?;
        feature.property(6, "perimeter", &ColumnValue::Double(region.perimeter))?;
        feature.property(7, "holes", &ColumnValue::Long(region.holes as i64))?;
    }
    Ok(())
}

fn fgb_error(e: flatgeobuf::Error) -> std::io::Error {
    match e {
        flatgeobuf::Error::IO(e) => e,
        e => std::io::Error::other(e),
    }
}
