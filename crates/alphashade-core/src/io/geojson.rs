//! GeoJSON and WKT, through the `geojson` and `wkt` crates on geo-types: the polygons as
//! one MultiPolygon with the measures, and in GENERAL mode the singular edges and vertices.

use std::io::Write;

use super::document::ShapeDocument;
use crate::classification::Mode;
use crate::shape::Shape;

use crate::geo::{ring_coords, to_multi_polygon};
use crate::measure::CompensatedSum;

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
    let mut features = if doc.per_region {
        regions(doc, &properties)
            .into_iter()
            .map(|(polygon, props)| feature(geojson::Value::from(&polygon), props))
            .collect()
    } else {
        vec![feature(
            geojson::Value::from(&to_multi_polygon(s, doc.points)),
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

/// One polygon per region with its own measures (area and perimeter from its rings) beside
/// the shape's α and mode.
fn regions(
    doc: &ShapeDocument<'_>,
    shape_properties: &geojson::JsonObject,
) -> Vec<(geo_types::Polygon<f64>, geojson::JsonObject)> {
    let ring_measures = |ring: &[u32]| {
        let (mut twice_area, mut length) = (CompensatedSum::default(), CompensatedSum::default());
        // Relative to the ring's first vertex: far from the origin, the products of absolute
        // coordinates would cancel the area away.
        let o = doc.points[ring[0] as usize];
        let local = |i: u32| {
            let p = doc.points[i as usize];
            [p[0] - o[0], p[1] - o[1]]
        };
        for (k, &i) in ring.iter().enumerate() {
            let (a, b) = (local(i), local(ring[(k + 1) % ring.len()]));
            twice_area.add(a[0] * b[1] - a[1] * b[0]);
            length.add((b[0] - a[0]).hypot(b[1] - a[1]));
        }
        (0.5 * twice_area.value().abs(), length.value())
    };
    to_multi_polygon(doc.shape, doc.points)
        .0
        .into_iter()
        .zip(&doc.shape.polygons)
        .enumerate()
        .map(|(region, (polygon, rings))| {
            let (mut area, mut perimeter) = ring_measures(&rings.exterior);
            for hole in &rings.holes {
                let (a, p) = ring_measures(hole);
                area -= a;
                perimeter += p;
            }
            let mut props = geojson::JsonObject::new();
            props.insert("part".into(), "region".into());
            props.insert("region".into(), region.into());
            for key in ["alpha_radius", "alpha_squared", "mode"] {
                props.insert(key.into(), shape_properties[key].clone());
            }
            props.insert("area".into(), area.into());
            props.insert("perimeter".into(), perimeter.into());
            props.insert("holes".into(), rings.holes.len().into());
            (polygon, props)
        })
        .collect()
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
