#![allow(dead_code)] // each fuzz target uses one body
//! What each fuzz target checks, shared by the cargo-fuzz targets (`fuzz_targets/`) and by
//! the stable smoke test that replays the committed corpus in the normal test run
//! (`tests/fuzz_corpus.rs`). A body panics only on a broken invariant: bad input must come
//! back as an error.

use alphashade::io::read::{read_points, InputFormat};
use alphashade::{Alpha, AlphaShape, MeshOptions, Mode};

/// A reader on arbitrary bytes: points or a user error, never a panic; what it accepts is
/// finite and within the exact range.
pub fn read(data: &[u8], format: InputFormat) {
    match read_points(data, "fuzz", format) {
        Ok(points) => {
            assert!(!points.is_empty());
            for p in &points {
                for &c in p {
                    assert!(
                        alphashade::internals::triangulation::check_coordinate(c).is_ok(),
                        "{c}"
                    );
                }
            }
        }
        Err(e) => {
            assert!(e.is_user_error(), "not a user error: {e}");
            assert!(e.to_string().starts_with("fuzz"), "unnamed: {e}");
        }
    }
}

/// Points from the bytes: 16 bytes per point (two little-endian f64), with the first byte
/// choosing a coordinate style so that degenerate inputs (duplicates, grids, lines) are
/// common. The last 8 bytes, if any, pick the radius.
fn points_of(data: &[u8]) -> (Vec<[f64; 2]>, f64) {
    let style = data.first().copied().unwrap_or(0) % 4;
    let body = data.get(1..).unwrap_or(&[]);
    let mut points = Vec::new();
    for chunk in body.chunks_exact(16).take(400) {
        let x = f64::from_le_bytes(chunk[..8].try_into().unwrap());
        let y = f64::from_le_bytes(chunk[8..].try_into().unwrap());
        let p = match style {
            // Small integer grid: duplicates, collinear and cocircular sets.
            0 => [(chunk[0] % 8) as f64, (chunk[8] % 8) as f64],
            // Bytes as fractions: general position, near-degenerate.
            1 => [
                chunk[0] as f64 / 255.0 + chunk[1] as f64 / 65025.0,
                chunk[8] as f64 / 255.0,
            ],
            // On a line.
            2 => [chunk[0] as f64, 2.0 * chunk[0] as f64 + 1.0],
            // Raw doubles (the range checks must refuse what they cannot take).
            _ => [x, y],
        };
        points.push(p);
    }
    let radius = body
        .len()
        .checked_sub(8)
        .map(|k| u64::from_le_bytes(body[k..].try_into().unwrap()))
        .map_or(1.0, |bits| (bits % 10_000) as f64 / 1000.0);
    (points, radius)
}

/// The engine on arbitrary points: no panic, and the shape's invariants hold.
pub fn engine(data: &[u8]) {
    let (points, radius) = points_of(data);
    let family = match AlphaShape::new(&points) {
        Ok(f) => f,
        Err(e) => {
            assert!(e.is_user_error(), "{e}");
            return;
        }
    };
    let Ok(alpha) = Alpha::radius(radius) else {
        return;
    };
    let bigger = Alpha::radius(radius * 2.0 + 0.5).unwrap();
    for mode in [Mode::General, Mode::Regularized] {
        let (a, b) = (family.at(alpha, mode), family.at(bigger, mode));
        // Nested in α.
        let mut tb = b.triangles.clone();
        tb.sort_unstable();
        for t in &a.triangles {
            assert!(
                tb.binary_search(t).is_ok(),
                "{t:?} left the shape at a larger α"
            );
        }
        assert!(a.area <= b.area * (1.0 + 1e-12) + 1e-300);
        // Every regular edge is used once by the rings.
        let mut used = 0;
        for p in &a.polygons {
            for ring in std::iter::once(&p.exterior).chain(&p.holes) {
                used += ring.len();
            }
        }
        if mode == Mode::Regularized {
            assert_eq!(used, a.regular_edges.len());
            assert_eq!(a.polygons.len(), a.regions);
        }
    }
    let spectrum = family.spectrum(Mode::General);
    assert!(spectrum.windows(2).all(|w| w[0] < w[1]));
    for pair in family.persistence() {
        if let Some(d) = pair.death {
            assert!(pair.birth <= d);
        }
    }
    let every = MeshOptions {
        protect_points: true,
        prevent_windmills: true,
        largest_region_only: false,
    };
    let mesh = family.mesh(alpha, &every).unwrap();
    assert!(mesh.windmill_vertices().is_empty());
    if !family.triangulation().triangles().is_empty() {
        assert_eq!(mesh.vertices.len(), family.triangulation().unique_points());
    }
    let union = family.union_of_disks(alpha);
    let n = family.triangulation().unique_points() as f64;
    let disk = std::f64::consts::PI * radius * radius;
    assert!(
        union.area <= n * disk * (1.0 + 1e-9) + 1e-300,
        "{} > {}",
        union.area,
        n * disk
    );
    assert!(union.area >= disk * (1.0 - 1e-9) - 1e-300);
}

/// The text reader.
pub fn read_text(data: &[u8]) {
    read(data, InputFormat::Text);
}

/// The GeoJSON reader.
pub fn read_geojson(data: &[u8]) {
    read(data, InputFormat::GeoJson);
}

/// The PLY reader.
pub fn read_ply(data: &[u8]) {
    read(data, InputFormat::Ply);
}

/// LAS and LAZ (the `las` and `laz` crates): any header, VLR or compressed chunk.
pub fn read_las(data: &[u8]) {
    read(data, InputFormat::Las);
}
