//! GeoJSON and WKT, through the `geojson` and `wkt` crates on geo-types: the polygons as
//! one MultiPolygon with the measures, and in GENERAL mode the singular edges and vertices.

use std::io::Write;

use super::document::ShapeDocument;
use crate::classification::Mode;
use crate::shape::Shape;

fn ring_coords(ring: &[u32], points: &[[f64; 2]]) -> geo_types::LineString<f64> {
    // geo-types closes the ring (repeats the first coordinate), as OGC wants.
    ring.iter()
        .map(|&i| {
            let p = points[i as usize];
            geo_types::coord! { x: p[0], y: p[1] }
        })
        .collect()
}

/// The polygons as a geo-types MultiPolygon (exterior counter-clockwise, holes clockwise).
///
/// ```
/// use alphashade_core::{io::geojson::to_multi_polygon, Alpha, AlphaShape, Mode};
/// let points = alphashade_core::generate::annulus(2000, 0.5, 1.0, 1);
/// let shape = AlphaShape::new(&points).unwrap().at(Alpha::radius(0.08).unwrap(), Mode::Regularized);
/// let multi = to_multi_polygon(&shape, &points);
/// assert_eq!((multi.0.len(), multi.0[0].interiors().len()), (1, 1)); // one polygon, one hole
/// let ring = &multi.0[0].exterior().0;
/// assert_eq!(ring.first(), ring.last()); // closed, as OGC wants
/// ```
pub fn to_multi_polygon(shape: &Shape, points: &[[f64; 2]]) -> geo_types::MultiPolygon<f64> {
    geo_types::MultiPolygon(
        shape
            .polygons
            .iter()
            .map(|p| {
                geo_types::Polygon::new(
                    ring_coords(&p.exterior, points),
                    p.holes.iter().map(|h| ring_coords(h, points)).collect(),
                )
            })
            .collect(),
    )
}

fn singular_lines(shape: &Shape, points: &[[f64; 2]]) -> geo_types::MultiLineString<f64> {
    geo_types::MultiLineString(
        shape
            .singular_edges
            .iter()
            .map(|e| ring_coords(e, points))
            .map(|mut l| {
                l.0.truncate(2);
                l
            })
            .collect(),
    )
}

fn singular_points(shape: &Shape, points: &[[f64; 2]]) -> geo_types::MultiPoint<f64> {
    shape
        .singular_vertices
        .iter()
        .map(|&i| geo_types::Point::new(points[i as usize][0], points[i as usize][1]))
        .collect()
}

pub(super) fn write_geojson<W: Write + ?Sized>(
    doc: &ShapeDocument<'_>,
    out: &mut W,
) -> std::io::Result<()> {
    let s = doc.shape;
    let mut properties = geojson::JsonObject::new();
    properties.insert("part".into(), "polygons".into());
    properties.insert("alpha_radius".into(), s.alpha.as_radius().into());
    properties.insert("alpha_squared".into(), s.alpha.as_squared().into());
    properties.insert("mode".into(), s.mode.name().into());
    properties.insert("area".into(), s.area.into());
    properties.insert("perimeter".into(), s.perimeter.into());
    properties.insert("regions".into(), s.regions.into());
    properties.insert("holes".into(), s.holes.into());
    properties.insert("betti".into(), serde_json::json!(s.betti));
    let feature = |value: geojson::Value, props: geojson::JsonObject| geojson::Feature {
        bbox: None,
        geometry: Some(geojson::Geometry::new(value)),
        id: None,
        properties: Some(props),
        foreign_members: None,
    };
    let mut features = vec![feature(
        geojson::Value::from(&to_multi_polygon(s, doc.points)),
        properties,
    )];
    if s.mode == Mode::General {
        let part = |name: &str| {
            let mut p = geojson::JsonObject::new();
            p.insert("part".into(), name.into());
            p
        };
        features.push(feature(
            geojson::Value::from(&singular_lines(s, doc.points)),
            part("singular_edges"),
        ));
        features.push(feature(
            geojson::Value::from(&singular_points(s, doc.points)),
            part("singular_vertices"),
        ));
    }
    // A CRS other than GeoJSON's own goes in the `crs` member, which GDAL and QGIS read.
    let foreign_members = doc.crs.and_then(|c| c.geojson_member()).map(|member| {
        let mut m = geojson::JsonObject::new();
        m.insert("crs".into(), member);
        m
    });
    let fc = geojson::FeatureCollection {
        bbox: None,
        features,
        foreign_members,
    };
    serde_json::to_writer(&mut *out, &fc)?;
    out.write_all(b"\n")
}

pub(super) fn write_wkt<W: Write + ?Sized>(
    doc: &ShapeDocument<'_>,
    out: &mut W,
) -> std::io::Result<()> {
    use wkt::ToWkt;
    let s = doc.shape;
    let mp = to_multi_polygon(s, doc.points);
    let text = if s.mode == Mode::General
        && (!s.singular_edges.is_empty() || !s.singular_vertices.is_empty())
    {
        geo_types::GeometryCollection::new_from(vec![
            geo_types::Geometry::MultiPolygon(mp),
            geo_types::Geometry::MultiLineString(singular_lines(s, doc.points)),
            geo_types::Geometry::MultiPoint(singular_points(s, doc.points)),
        ])
        .wkt_string()
    } else {
        mp.wkt_string()
    };
    out.write_all(text.as_bytes())?;
    out.write_all(b"\n")
}
