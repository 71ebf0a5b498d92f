//! GeoJSON input: Point and MultiPoint geometries, features or collections of them.

use std::io::Read;

use super::{checked, parse_error, skip_byte_order_mark, PointFile, MAX_GEOJSON_BYTES};
use crate::error::{Error, Result};
use crate::io::crs::Crs;

/// The points of a GeoJSON document, and the CRS of its `crs` member unless `crs_stated`.
pub(super) fn read_geojson<R: Read>(
    reader: R,
    source_name: &str,
    crs_stated: bool,
) -> Result<PointFile> {
    let mut bytes = Vec::new();
    reader
        .take(MAX_GEOJSON_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| Error::io(source_name, e))?;
    if bytes.len() as u64 > MAX_GEOJSON_BYTES {
        return Err(parse_error(
            source_name,
            1,
            format!("a GeoJSON document larger than {MAX_GEOJSON_BYTES} bytes: give so many points as text or PLY"),
        ));
    }
    skip_byte_order_mark(&mut bytes, source_name)?;
    let value: serde_json::Value = serde_json::from_slice(&bytes).map_err(|e| {
        // The parser's line, not the message's tail.
        let message = e.to_string();
        let message = message
            .rsplit_once(" at line ")
            .map_or(message.as_str(), |(m, _)| m)
            .to_string();
        parse_error(
            source_name,
            e.line().max(1),
            format!("invalid JSON at column {}: {message}", e.column()),
        )
    })?;
    let crs = match value.get("crs") {
        Some(member) if !crs_stated => Crs::from_geojson_member(member)
            .map_err(|e| parse_error(source_name, 1, format!("its crs member: {e}")))?,
        _ => None,
    };
    let gj = geojson::GeoJson::from_json_value(value)
        .map_err(|e| parse_error(source_name, 1, format!("not GeoJSON: {e}")))?;
    let mut points = Vec::new();
    let push_geometry = |g: &geojson::Geometry,
                         item: usize,
                         points: &mut Vec<[f64; 2]>|
     -> Result<()> {
        let position = |p: &Vec<f64>, points: &mut Vec<[f64; 2]>| -> Result<()> {
            if p.len() < 2 {
                return Err(parse_error(
                    source_name,
                    item,
                    "a position needs two coordinates",
                ));
            }
            points.push(checked(source_name, item, p[0], p[1])?);
            Ok(())
        };
        match &g.value {
            geojson::Value::Point(p) => position(p, points),
            geojson::Value::MultiPoint(ps) => ps.iter().try_for_each(|p| position(p, points)),
            other => Err(parse_error(
                source_name,
                item,
                format!(
                    "feature {item}: geometry type {} is not supported (expected Point or MultiPoint)",
                    other.type_name()
                ),
            )),
        }
    };
    match &gj {
        geojson::GeoJson::Geometry(g) => push_geometry(g, 1, &mut points)?,
        geojson::GeoJson::Feature(f) => {
            if let Some(g) = &f.geometry {
                push_geometry(g, 1, &mut points)?;
            }
        }
        geojson::GeoJson::FeatureCollection(fc) => {
            for (i, f) in fc.features.iter().enumerate() {
                if let Some(g) = &f.geometry {
                    push_geometry(g, i + 1, &mut points)?;
                }
            }
        }
    }
    Ok(PointFile {
        points,
        crs,
        weights: None,
    })
}

#[cfg(test)]
mod tests {
    use super::super::{read_points, InputFormat};

    #[test]
    fn geojson_points() {
        let gj = r#"{"type":"FeatureCollection","features":[
            {"type":"Feature","geometry":{"type":"Point","coordinates":[1,2]},"properties":{}},
            {"type":"Feature","geometry":{"type":"MultiPoint","coordinates":[[3,4],[5,6]]},"properties":{}}]}"#;
        let p = read_points(gj.as_bytes(), "g", InputFormat::GeoJson).unwrap();
        assert_eq!(p, vec![[1.0, 2.0], [3.0, 4.0], [5.0, 6.0]]);
        let bad = r#"{"type":"FeatureCollection","features":[
            {"type":"Feature","geometry":{"type":"LineString","coordinates":[[1,2],[3,4]]},"properties":{}}]}"#;
        let e = read_points(bad.as_bytes(), "g", InputFormat::GeoJson)
            .unwrap_err()
            .to_string();
        assert!(e.contains("LineString"), "{e}");
        assert!(read_points("{".as_bytes(), "g", InputFormat::GeoJson).is_err());
        // The parser's line.
        let e = read_points(
            "{\n\"type\": \"Point\",\n\"coordinates\": [1, 2,]\n}".as_bytes(),
            "g",
            InputFormat::GeoJson,
        )
        .unwrap_err()
        .to_string();
        assert!(e.starts_with("g:3: invalid JSON at column"), "{e}");
        let e = read_points(&b"\xff\xfe{"[..], "g", InputFormat::GeoJson)
            .unwrap_err()
            .to_string();
        assert!(e.contains("UTF-16"), "{e}");
    }

    /// Coordinates are the nearest doubles to the decimals written, as the text reader
    /// reads them (a fast parser can be an ulp off on long decimals).
    #[test]
    fn coordinates_are_read_exactly() {
        let decimals = [
            "0.014872376221524975",
            "1.8000000000000001e-40",
            "0.30000000000000004",
            "123456.78901234567",
            "9007199254740993",
            "-3.1999999999999999e60",
        ];
        let mut rng = 0x9e37_79b9_7f4a_7c15u64;
        let mut random: Vec<String> = (0..2000)
            .map(|_| {
                rng ^= rng << 13;
                rng ^= rng >> 7;
                rng ^= rng << 17;
                format!("0.{:019}", rng % 10_000_000_000_000_000_000)
            })
            .collect();
        random.extend(decimals.iter().map(|d| d.to_string()));
        let coordinates: Vec<String> = random.iter().map(|d| format!("[{d},{d}]")).collect();
        let gj = format!(
            r#"{{"type":"MultiPoint","coordinates":[{}]}}"#,
            coordinates.join(",")
        );
        let p = read_points(gj.as_bytes(), "g", InputFormat::GeoJson).unwrap();
        for (point, d) in p.iter().zip(&random) {
            assert_eq!(point[0], d.parse::<f64>().unwrap(), "{d}");
        }
    }
}
