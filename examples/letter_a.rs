//! Reconstruction of a sampled letter "A" (the BurstTriangulator blog's example): sweep α
//! over the critical radii, watch the topology settle — one region with one hole, the
//! letter's — and write the reconstruction.
//!
//! ```sh
//! cargo run --release --example letter_a -- [OUT.svg]
//! ```

use std::path::PathBuf;

use alphashade::generate::{LETTER_A_HOLE, LETTER_A_OUTLINE};
use alphashade::io::output::write_file_atomically;
use alphashade::io::{write_shape, OutputFormat, ShapeDocument};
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
            holes: shape.holes(),
            area: shape.area,
        });
        if found.is_none() && shape.regions == 1 && shape.holes() == 1 {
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

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = PathBuf::from(
        std::env::args()
            .nth(1)
            .unwrap_or_else(|| "letter_a.svg".into()),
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
        shape.alpha.radius_value(),
        shape.area,
        letter_area()
    );
    let doc = ShapeDocument {
        shape: &shape,
        points: &points,
        unique_points: points.len(),
        duplicates: &[],
        backend: "cpu",
        adapter: None,
        mesh: None,
    };
    let format = OutputFormat::from_path(&out).unwrap_or(OutputFormat::Svg);
    write_file_atomically(&out, &[], |w| write_shape(&doc, format, w))?;
    println!("wrote {}", out.display());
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
    }
}
