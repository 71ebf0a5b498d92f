//! Procedural maps, like the BurstTriangulator blog's animation: seeded random points in the
//! unit square → Delaunay → α filter with `protect_points` and `prevent_windmills` → per
//! seed a manifold mesh over every point, in several regions (the islands of the map),
//! written as an SVG and a PNG frame of the same picture.
//!
//! ```sh
//! cargo run --release --example procedural_map -- [OUT_DIR] [FRAMES]
//! ```
//!
//! OUT_DIR defaults to `target/examples/procedural_map` in this checkout.

use std::path::{Path, PathBuf};

use alphashade::io::ShapeDocument;
use alphashade::AreaFilter;
use alphashade::{Alpha, AlphaShape, Mesh, MeshOptions, Mode};

/// Points per map and the blog's α: BurstTriangulator's α is 1/r².
const POINTS: usize = 128;
const ALPHA_INVERSE_SQUARED: f64 = 500.0;

/// What one frame holds.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    pub seed: u64,
    pub mesh: Mesh,
    pub svg: PathBuf,
    pub png: PathBuf,
}

pub fn options() -> MeshOptions {
    MeshOptions {
        protect_points: true,
        prevent_windmills: true,
        largest_region_only: false,
    }
}

/// One map: its mesh, and its pictures in `out_dir`.
pub fn frame(seed: u64, out_dir: &Path) -> alphashade::Result<Frame> {
    // ChaCha8: the same map from the same seed on every machine.
    let points = alphashade::generate::uniform(POINTS, seed);
    let family = AlphaShape::new(&points)?;
    let alpha = Alpha::inverse_squared(ALPHA_INVERSE_SQUARED)?;
    let mesh = family.mesh(alpha, &options())?;

    // The shape whose triangles are the mesh's: both frames are its picture.
    let shape = family.at_with(alpha, Mode::Regularized, &AreaFilter::default(), &options())?;
    let doc = ShapeDocument::cpu(&shape, &points, &family);
    let svg = out_dir.join(format!("map_{seed:03}.svg"));
    let png = out_dir.join(format!("map_{seed:03}.png"));
    doc.write_file(&svg)?;
    doc.write_file(&png)?;
    Ok(Frame {
        seed,
        mesh,
        svg,
        png,
    })
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let out_dir = args.next().map_or_else(
        || Path::new(env!("CARGO_MANIFEST_DIR")).join("target/examples/procedural_map"),
        PathBuf::from,
    );
    let frames: u64 = match args.next() {
        Some(n) => n.parse().map_err(|e| format!("FRAMES '{n}': {e}"))?,
        None => 8,
    };
    std::fs::create_dir_all(&out_dir)?;
    for seed in 0..frames {
        let f = frame(seed, &out_dir)?;
        println!(
            "seed {seed:3}: {:4} triangles, {} region(s), {} vertices ({} on the boundary) → {}",
            f.mesh.triangle_count(),
            f.mesh.regions,
            f.mesh.vertices.len(),
            f.mesh.boundary_vertices.iter().filter(|&&b| b).count(),
            f.png.display()
        );
    }
    println!("frames in {}", out_dir.display());
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_map_is_a_manifold_mesh_over_every_point_and_reproducible() {
        let dir = tempfile::tempdir().unwrap();
        for seed in 0..4 {
            let f = frame(seed, dir.path()).unwrap();
            assert_eq!(
                f.mesh.vertices.len(),
                POINTS,
                "seed {seed}: a point left out"
            );
            assert!(
                f.mesh.windmill_vertices().is_empty(),
                "seed {seed}: a windmill"
            );
            assert!(f.mesh.triangle_count() > POINTS / 2);
            let png = std::fs::read(&f.png).unwrap();
            assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
            let svg = std::fs::read_to_string(&f.svg).unwrap();
            assert!(
                svg.contains(&format!("{} region", f.mesh.regions)),
                "{svg:.300}"
            );
            if seed == 0 {
                let committed =
                    Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/images/map_000.svg");
                assert!(
                    std::fs::read_to_string(&committed).unwrap() == svg,
                    "{} is not what the example draws: run scripts/images",
                    committed.display()
                );
            }
            // The same seed, the same bytes.
            let again = frame(seed, dir.path()).unwrap();
            assert_eq!(again.mesh, f.mesh);
            assert_eq!(std::fs::read(&f.png).unwrap(), png);
        }
        // Without the options the same maps leave points out or pinch.
        let plain = (0..4).any(|seed| {
            let points = alphashade::generate::uniform(POINTS, seed);
            let alpha = Alpha::inverse_squared(ALPHA_INVERSE_SQUARED).unwrap();
            let m = AlphaShape::new(&points)
                .unwrap()
                .mesh(alpha, &MeshOptions::default())
                .unwrap();
            m.vertices.len() < POINTS || !m.windmill_vertices().is_empty()
        });
        assert!(plain);
    }
}
