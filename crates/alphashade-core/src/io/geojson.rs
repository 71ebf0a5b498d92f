//! GeoJSON and WKT, through the `geojson` and `wkt` crates on geo-types: the polygons as
//! one MultiPolygon with the measures, and in GENERAL mode the singular edges and vertices.

use std::io::Write;

use super::document::{DocumentPoints, ShapeDocument};
use crate::classification::Mode;
use crate::shape::Shape;

use super::features;
use crate::geo::multi_polygon;

fn singular_lines(shape: &Shape, points: DocumentPoints<'_>) -> geo_types::MultiLineString<f64> {
    geo_types::MultiLineString(features::singular_edges(shape, points))
}

fn singular_points(shape: &Shape, points: DocumentPoints<'_>) -> geo_types::MultiPoint<f64> {
    geo_types::MultiPoint(features::singular_vertices(shape, points))
}

pub(super) fn write_geojson<W: Write + ?Sized>(
    doc: &ShapeDocument<'_>,
    out: &mut W,
) -> std::io::Result<()> {
    let s = doc.shape;
    let mut properties = geojson::JsonObject::new();
    properties.insert("part".into(), "polygons".into());
    // Weighted discs have radii of their own: no one radius.
    let radius = doc.alpha_radius();
    properties.insert("alpha_radius".into(), radius.into());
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
    let mut features = if doc.per_region {
        regions(doc, &properties)
            .into_iter()
            .map(|(polygon, props)| feature(geojson::Value::from(&polygon), props))
            .collect()
    } else {
        vec![feature(
            geojson::Value::from(&multi_polygon(s, |i| doc.points.at(i))),
            properties,
        )]
    };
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

/// One polygon per region with its own measures beside the shape's α and mode.
fn regions(
    doc: &ShapeDocument<'_>,
    shape_properties: &geojson::JsonObject,
) -> Vec<(geo_types::Polygon<f64>, geojson::JsonObject)> {
    features::regions(doc)
        .into_iter()
        .enumerate()
        .map(|(index, region)| {
            let mut props = geojson::JsonObject::new();
            props.insert("part".into(), "region".into());
            props.insert("region".into(), index.into());
            for key in ["alpha_radius", "alpha_squared", "mode"] {
                props.insert(key.into(), shape_properties[key].clone());
            }
            props.insert("area".into(), region.area.into());
            props.insert("perimeter".into(), region.perimeter.into());
            props.insert("holes".into(), region.holes.into());
            (region.polygon, props)
        })
        .collect()
}

pub(super) fn write_wkt<W: Write + ?Sized>(
    doc: &ShapeDocument<'_>,
    out: &mut W,
) -> std::io::Result<()> {
    use wkt::ToWkt;
    let s = doc.shape;
    let mp = multi_polygon(s, |i| doc.points.at(i));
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
