//! Coverage by antennas of different ranges: the union of their discs (weighted points,
//! weight = range²), its exact area and perimeter, and its coverage gaps — the holes of the
//! weighted α-complex, which has the union's shape (the nerve theorem) — as every range
//! grows: at `A` an antenna of range r covers the disc of squared radius r² + A.
//!
//! ```sh
//! cargo run --release --example coverage
//! ```

use alphashade::{Alpha, AlphaShape, Mode};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// One row: the coverage at `A`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coverage {
    /// Every squared range grown by this (negative: shrunk).
    pub a: f64,
    /// Area and perimeter of the covered region.
    pub area: f64,
    pub perimeter: f64,
    /// Separate covered pieces and the gaps inside them.
    pub pieces: usize,
    pub gaps: usize,
}

/// `n` antennas in the unit square (seeded), ranges between 0.03 and 0.12.
pub fn antennas(n: usize, seed: u64) -> (Vec<[f64; 2]>, Vec<f64>) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let points: Vec<[f64; 2]> = (0..n).map(|_| [rng.random(), rng.random()]).collect();
    let ranges: Vec<f64> = (0..n).map(|_| rng.random_range(0.03..0.12)).collect();
    (points, ranges)
}

/// The coverage of antennas at `points` with `ranges` at each `A` of `grown`.
pub fn coverage(
    points: &[[f64; 2]],
    ranges: &[f64],
    grown: &[f64],
) -> alphashade::Result<Vec<Coverage>> {
    let weights: Vec<f64> = ranges.iter().map(|r| r * r).collect();
    let family = AlphaShape::weighted(points, &weights)?;
    grown
        .iter()
        .map(|&a| {
            let alpha = Alpha::squared(a)?;
            let union = family.union_of_disks(alpha);
            // GENERAL: the whole complex, singular edges and vertices too.
            let complex = family.at(alpha, Mode::General);
            Ok(Coverage {
                a,
                area: union.area,
                perimeter: union.perimeter,
                pieces: complex.betti[0],
                gaps: complex.betti[1],
            })
        })
        .collect()
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let (points, ranges) = antennas(60, 7);
    let grown = [-0.0005, 0.0, 0.001, 0.002, 0.004, 0.008];
    println!(
        "{:>8} {:>9} {:>10} {:>7} {:>5}",
        "A", "area", "perimeter", "pieces", "gaps"
    );
    for c in coverage(&points, &ranges, &grown)? {
        println!(
            "{:>8} {:>9.5} {:>10.4} {:>7} {:>5}",
            c.a, c.area, c.perimeter, c.pieces, c.gaps
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The coverage grows with A and closes up into one piece without gaps; equal ranges
    /// give the union of equal discs.
    #[test]
    fn coverage_grows_and_closes_up() {
        let (points, ranges) = antennas(60, 7);
        let grown = [-0.0005, 0.0, 0.001, 0.002, 0.004, 0.008, 0.05];
        let rows = coverage(&points, &ranges, &grown).unwrap();
        assert!(rows.windows(2).all(|w| w[0].area < w[1].area));
        assert!(rows.iter().any(|c| c.gaps > 0), "{rows:?}");
        let last = rows.last().unwrap();
        assert_eq!((last.pieces, last.gaps), (1, 0));
        // Every range 0.05: the union of discs of radius √(0.05² + A).
        let equal = vec![0.05; points.len()];
        let weighted = coverage(&points, &equal, &[0.001]).unwrap()[0];
        let plain = AlphaShape::new(&points)
            .unwrap()
            .union_of_disks(Alpha::radius((0.0025f64 + 0.001).sqrt()).unwrap());
        assert!((weighted.area - plain.area).abs() < 1e-12);
        assert!((weighted.perimeter - plain.perimeter).abs() < 1e-12);
    }
}
