//! Reconstruction of a sampled letter "A" (the BurstTriangulator blog's example): sweep α
//! over the critical radii, watch the topology settle — one region with one hole, the
//! letter's — and write the reconstruction.
//!
//! ```sh
//! cargo run --release --example letter_a -- [OUT_DIR]
//! ```
//!
//! It writes `letter_a.svg` into OUT_DIR, by default `target/examples/letter_a` in this
//! checkout.

use std::path::{Path, PathBuf};

use alphashade::generate::{LETTER_A_HOLE, LETTER_A_OUTLINE};
use alphashade::io::ShapeDocument;
use alphashade::{Alpha, AlphaShape, Mode, Shape};

/// One step of the sweep.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Step {
    pub radius: f64,
    pub regions: usize,
    pub holes: usize,
    pub area: f64,
}

/// The sweep over `steps` radii spaced geometrically from the smallest to the largest
/// critical radius, and the reconstruction: the smallest swept radius whose shape is one
/// region with one hole.
pub fn reconstruct(
    points: &[[f64; 2]],
    steps: usize,
) -> alphashade::Result<(Vec<Step>, Option<Shape>)> {
    let family = AlphaShape::new(points)?;
    let spectrum = family.spectrum(Mode::Regularized);
    let (Some(&first), Some(&last)) = (spectrum.first(), spectrum.last()) else {
        return Ok((Vec::new(), None));
    };
    let mut sweep = Vec::new();
    let mut found = None;
    for k in 0..steps {
        let t = k as f64 / (steps.max(2) - 1) as f64;
        let radius = first * (last / first).powf(t);
        let shape = family.at(Alpha::radius(radius)?, Mode::Regularized);
        sweep.push(Step {
            radius,
            regions: shape.regions,
            holes: shape.holes,
            area: shape.area,
        });
        if found.is_none() && shape.regions == 1 && shape.holes == 1 {
            found = Some(shape);
        }
    }
    Ok((sweep, found))
}

/// The area of the letter the points were sampled from.
pub fn letter_area() -> f64 {
    let ring_area = |ring: &[[f64; 2]]| {
        0.5 * (0..ring.len())
            .map(|i| {
                let (a, b) = (ring[i], ring[(i + 1) % ring.len()]);
                a[0] * b[1] - a[1] * b[0]
            })
            .sum::<f64>()
            .abs()
    };
    ring_area(&LETTER_A_OUTLINE) - ring_area(&LETTER_A_HOLE)
}

/// Writes the reconstruction's picture into `out_dir` as `letter_a.svg`.
pub fn write_picture(
    shape: &Shape,
    points: &[[f64; 2]],
    out_dir: &Path,
) -> alphashade::Result<PathBuf> {
    let doc = ShapeDocument {
        shape,
        points: points.into(),
        unique_points: points.len(),
        duplicates: &[],
        backend: "cpu",
        adapter: None,
        mesh: None,
        crs: None,
        per_region: false,
        hidden_vertices: None,
    };
    let path = out_dir.join("letter_a.svg");
    doc.write_file(&path)?;
    Ok(path)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out_dir = std::env::args().nth(1).map_or_else(
        || Path::new(env!("CARGO_MANIFEST_DIR")).join("target/examples/letter_a"),
        PathBuf::from,
    );
    let points = alphashade::generate::letter_a(3000, 1);
    let (sweep, found) = reconstruct(&points, 24)?;
    println!(
        "{:>12} {:>8} {:>6} {:>8}",
        "radius", "regions", "holes", "area"
    );
    for s in &sweep {
        println!(
            "{:12.6} {:8} {:6} {:8.4}",
            s.radius, s.regions, s.holes, s.area
        );
    }
    let shape = found.ok_or("no swept radius gives one region with one hole")?;
    println!(
        "reconstructed at radius {:.6}: area {:.4} (the letter: {:.4})",
        shape.alpha.as_radius(),
        shape.area,
        letter_area()
    );
    std::fs::create_dir_all(&out_dir)?;
    println!(
        "wrote {}",
        write_picture(&shape, &points, &out_dir)?.display()
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_sweep_recovers_the_letter() {
        let points = alphashade::generate::letter_a(3000, 1);
        let (sweep, found) = reconstruct(&points, 24).unwrap();
        assert_eq!(sweep.len(), 24);
        // Radii ascend, and the area grows with them (the shapes are nested).
        assert!(sweep
            .windows(2)
            .all(|w| w[0].radius < w[1].radius && w[0].area <= w[1].area));
        // Small radii: dust; the largest: the convex hull, no hole.
        assert!(sweep.iter().map(|s| s.regions).max().unwrap() > 100);
        assert_eq!((sweep[23].regions, sweep[23].holes), (1, 0));
        let shape = found.expect("one region with one hole");
        assert_eq!(shape.betti, [1, 1]);
        // Within 10 % of the letter's area (the samples' hull is inside the letter).
        let truth = letter_area();
        assert!(
            shape.area < truth && shape.area > 0.9 * truth,
            "{} vs {truth}",
            shape.area
        );
        // The README's picture is this one.
        let dir = tempfile::tempdir().unwrap();
        let drawn =
            std::fs::read_to_string(write_picture(&shape, &points, dir.path()).unwrap()).unwrap();
        let committed = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/images/letter_a.svg");
        assert!(
            std::fs::read_to_string(&committed).unwrap() == drawn,
            "{} is not what the example draws: run scripts/images",
            committed.display()
        );
    }
}
