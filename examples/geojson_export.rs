//! GIS export: read a point file, pick α automatically (the smallest radius giving one
//! region that covers every point), and write the shape as GeoJSON — a MultiPolygon with
//! holes and the measures as properties, valid OGC geometry for QGIS, PostGIS or shapely.
//!
//! ```sh
//! cargo run --release --example geojson_export -- [POINTS] [OUT.geojson]
//! ```
//!
//! POINTS defaults to `examples/data/letter_a.txt`, OUT to
//! `target/examples/geojson_export/shape.geojson` in this checkout.

use std::path::{Path, PathBuf};

use alphashade::io::output::write_file_atomically;
use alphashade::io::read::read_points_file;
use alphashade::io::{write_shape, OutputFormat, ShapeDocument};
use alphashade::{AlphaShape, Mode, Shape};

/// Reads `input`, computes the one-region shape and writes it to `output` as GeoJSON.
pub fn export(input: &Path, output: &Path) -> alphashade::Result<Shape> {
    let points = read_points_file(input)?;
    let family = AlphaShape::new(&points)?;
    let alpha = family.optimal_alpha().one_region.ok_or_else(|| {
        alphashade::Error::Usage(format!(
            "{}: no α gives one region (collinear or too few points)",
            input.display()
        ))
    })?;
    let shape = family.at(alpha, Mode::Regularized);
    let doc = ShapeDocument::cpu(&shape, &points, &family);
    // Atomic, and never over the input.
    write_file_atomically(output, &[input.to_path_buf()], |w| {
        write_shape(&doc, OutputFormat::GeoJson, w)
    })?;
    Ok(shape)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let input = PathBuf::from(args.next().unwrap_or_else(|| {
        concat!(env!("CARGO_MANIFEST_DIR"), "/examples/data/letter_a.txt").into()
    }));
    let output = match args.next() {
        Some(path) => PathBuf::from(path),
        None => {
            let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/examples/geojson_export");
            std::fs::create_dir_all(&dir)?;
            dir.join("shape.geojson")
        }
    };
    let shape = export(&input, &output)?;
    println!(
        "{} → {}: radius {:.6}, {} polygon(s), {} hole(s), area {:.6}",
        input.display(),
        output.display(),
        shape.alpha.as_radius(),
        shape.polygons.len(),
        shape.holes,
        shape.area
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_export_is_one_polygon_with_the_letter_s_hole() {
        let dir = tempfile::tempdir().unwrap();
        let input = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/data/letter_a.txt");
        let output = dir.path().join("a.geojson");
        let shape = export(&input, &output).unwrap();
        let doc: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&output).unwrap()).unwrap();
        assert_eq!(doc["type"], "FeatureCollection");
        let geometry = &doc["features"][0]["geometry"];
        assert_eq!(geometry["type"], "MultiPolygon");
        let polygons = geometry["coordinates"].as_array().unwrap();
        assert_eq!((polygons.len(), shape.regions), (1, 1));
        // Rings are closed: first position repeated last.
        let exterior = polygons[0][0].as_array().unwrap();
        assert_eq!(exterior.first(), exterior.last());
        assert_eq!(polygons[0].as_array().unwrap().len() - 1, shape.holes);
        // A bad input is an error naming the file, and writes nothing.
        let bad = dir.path().join("bad.txt");
        std::fs::write(&bad, "0 0\n1 x\n").unwrap();
        let err = export(&bad, &dir.path().join("b.geojson")).unwrap_err();
        assert!(err.to_string().contains("bad.txt"), "{err}");
        assert!(!dir.path().join("b.geojson").exists());
    }
}
