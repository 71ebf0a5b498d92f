//! Procedural maps, like the BurstTriangulator blog's animation: seeded random points in the
//! unit square → Delaunay → α filter with `protect_points` and `prevent_windmills` → one
//! continuous, manifold mesh per seed, written as SVG (triangles coloured by region) and
//! PNG frames.
//!
//! ```sh
//! cargo run --release --example procedural_map -- [OUT_DIR] [FRAMES]
//! ```

use std::io::Write;
use std::path::{Path, PathBuf};

use alphashade::io::output::write_file_atomically;
use alphashade::io::{write_shape, OutputFormat, ShapeDocument};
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

    let svg = out_dir.join(format!("map_{seed:03}.svg"));
    write_file_atomically(&svg, &[], |w| write_mesh_svg(&mesh, w))?;

    let shape = family.at_with(alpha, Mode::Regularized, &AreaFilter::default(), &options())?;
    let doc = ShapeDocument::cpu(&shape, &points, family.triangulation());
    let png = out_dir.join(format!("map_{seed:03}.png"));
    write_file_atomically(&png, &[], |w| write_shape(&doc, OutputFormat::Png, w))?;
    Ok(Frame {
        seed,
        mesh,
        svg,
        png,
    })
}

/// The mesh as an SVG of its triangles, one colour per region, boundary vertices marked:
/// what a game would upload as a vertex and an index buffer.
fn write_mesh_svg(mesh: &Mesh, w: &mut dyn Write) -> std::io::Result<()> {
    const PALETTE: [&str; 6] = [
        "#5b8c3a", "#c8a45a", "#4a90d9", "#9b59b6", "#d9534f", "#2e9e8f",
    ];
    let px = |p: [f64; 2]| (20.0 + p[0] * 560.0, 580.0 - p[1] * 560.0);
    writeln!(
        w,
        r##"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 600 600"><rect width="600" height="600" fill="#1b2b40"/>"##
    )?;
    for (t, region) in mesh.triangles().zip(&mesh.triangle_regions) {
        let [a, b, c] = t.map(|i| px(mesh.vertices[i as usize]));
        writeln!(
            w,
            r##"<path d="M{:.1} {:.1}L{:.1} {:.1}L{:.1} {:.1}Z" fill="{}" stroke="#203020" stroke-width="0.6"/>"##,
            a.0,
            a.1,
            b.0,
            b.1,
            c.0,
            c.1,
            PALETTE[*region as usize % PALETTE.len()]
        )?;
    }
    for (v, &boundary) in mesh.boundary_vertices.iter().enumerate() {
        if boundary {
            let (x, y) = px(mesh.vertices[v]);
            writeln!(
                w,
                r##"<circle cx="{x:.1}" cy="{y:.1}" r="2" fill="#f4e3b5"/>"##
            )?;
        }
    }
    writeln!(w, "</svg>")
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let out_dir = PathBuf::from(args.next().unwrap_or_else(|| "procedural_maps".into()));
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
            assert_eq!(svg.matches("<path").count(), f.mesh.triangle_count());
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
