//! Seeded point generators (ChaCha8: the same points on every platform and run) for
//! benchmarks, examples and property tests.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// `n` points uniform in the unit square `[0, 1)²`.
///
/// ```
/// let a = alphashade_core::generate::uniform(100, 7);
/// assert_eq!(a, alphashade_core::generate::uniform(100, 7));
/// assert!(a.iter().all(|p| (0.0..1.0).contains(&p[0]) && (0.0..1.0).contains(&p[1])));
/// ```
pub fn uniform(n: usize, seed: u64) -> Vec<[f64; 2]> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| [rng.random::<f64>(), rng.random::<f64>()])
        .collect()
}

/// `n` points uniform (by area) in the annulus `inner ≤ r ≤ outer` around the origin.
///
/// ```
/// use alphashade_core::generate::annulus;
/// let points = annulus(500, 0.5, 1.0, 3);
/// assert_eq!(points, annulus(500, 0.5, 1.0, 3)); // seeded
/// assert!(points.iter().all(|p| (0.5 - 1e-12..=1.0 + 1e-12).contains(&p[0].hypot(p[1]))));
/// ```
pub fn annulus(n: usize, inner: f64, outer: f64, seed: u64) -> Vec<[f64; 2]> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| {
            let u: f64 = rng.random();
            let r = (inner * inner + u * (outer * outer - inner * inner)).sqrt();
            let a = rng.random::<f64>() * std::f64::consts::TAU;
            [r * a.cos(), r * a.sin()]
        })
        .collect()
}

/// `n` points in `clusters` Gaussian-ish blobs (sum of uniforms) inside the unit square.
///
/// ```
/// use alphashade_core::generate::clusters;
/// let points = clusters(300, 3, 0.05, 2);
/// assert_eq!(points.len(), 300);
/// assert_eq!(points, clusters(300, 3, 0.05, 2)); // seeded
/// assert!(points.iter().flatten().all(|c| (0.0..1.0).contains(c)));
/// ```
pub fn clusters(n: usize, clusters: usize, spread: f64, seed: u64) -> Vec<[f64; 2]> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let centres: Vec<[f64; 2]> = (0..clusters.max(1))
        .map(|_| {
            [
                0.15 + 0.7 * rng.random::<f64>(),
                0.15 + 0.7 * rng.random::<f64>(),
            ]
        })
        .collect();
    (0..n)
        .map(|i| {
            let c = centres[i % centres.len()];
            let mut off = || (0..4).map(|_| rng.random::<f64>() - 0.5).sum::<f64>() * spread;
            [c[0] + off(), c[1] + off()]
        })
        .collect()
}

/// The outline of a capital "A" in the unit box (counter-clockwise), and its triangular hole.
///
/// ```
/// use alphashade_core::generate::LETTER_A_OUTLINE as ring;
/// // Counter-clockwise: the shoelace sum is positive.
/// let twice_area: f64 = (0..ring.len())
///     .map(|i| { let (p, q) = (ring[i], ring[(i + 1) % ring.len()]); p[0] * q[1] - q[0] * p[1] })
///     .sum();
/// assert!(twice_area > 0.0);
/// ```
pub const LETTER_A_OUTLINE: [[f64; 2]; 8] = [
    [0.0, 0.0],
    [0.18, 0.0],
    [0.29, 0.3],
    [0.71, 0.3],
    [0.82, 0.0],
    [1.0, 0.0],
    [0.6, 1.0],
    [0.4, 1.0],
];
/// The hole of the "A" (clockwise).
///
/// ```
/// use alphashade_core::generate::LETTER_A_HOLE as ring;
/// use alphashade_core::internals::geometry::orientation;
/// assert!(orientation(ring[0], ring[1], ring[2]) < 0.0); // clockwise
/// ```
pub const LETTER_A_HOLE: [[f64; 2]; 3] = [[0.36, 0.46], [0.5, 0.82], [0.64, 0.46]];

/// `n` points uniform inside a capital "A" (one region with one hole): the classic
/// reconstruction example of α-shapes (the BurstTriangulator blog's "letter A").
///
/// ```
/// let pts = alphashade_core::generate::letter_a(500, 1);
/// assert_eq!(pts.len(), 500);
/// ```
pub fn letter_a(n: usize, seed: u64) -> Vec<[f64; 2]> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut out = Vec::with_capacity(n);
    while out.len() < n {
        let p = [rng.random::<f64>(), rng.random::<f64>()];
        if inside(&LETTER_A_OUTLINE, p) && !inside(&LETTER_A_HOLE, p) {
            out.push(p);
        }
    }
    out
}

/// Even-odd point-in-polygon, for sampling only (shapes themselves never need it).
fn inside(ring: &[[f64; 2]], p: [f64; 2]) -> bool {
    let mut inside = false;
    for i in 0..ring.len() {
        let (a, b) = (ring[i], ring[(i + 1) % ring.len()]);
        if (a[1] > p[1]) != (b[1] > p[1])
            && p[0] < a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0])
        {
            inside = !inside;
        }
    }
    inside
}

/// A `side` × `side` integer grid (`(i % side, i / side)`): every square's four corners
/// cocircular, the triangulation CGAL's choice among many.
///
/// ```
/// let g = alphashade_core::generate::grid(3);
/// assert_eq!(g.len(), 9);
/// assert_eq!((g[0], g[4], g[8]), ([0.0, 0.0], [1.0, 1.0], [2.0, 2.0]));
/// ```
pub fn grid(side: usize) -> Vec<[f64; 2]> {
    (0..side * side)
        .map(|i| [(i % side) as f64, (i / side) as f64])
        .collect()
}

/// `n` points evenly spaced on the unit circle: all (nearly) cocircular, so every triangle's
/// circumcircle is about the circle itself.
///
/// ```
/// let c = alphashade_core::generate::circle(8);
/// assert!(c.iter().all(|p| (p[0].hypot(p[1]) - 1.0).abs() < 1e-15));
/// ```
pub fn circle(n: usize) -> Vec<[f64; 2]> {
    let step = std::f64::consts::TAU / n as f64;
    (0..n)
        .map(|i| [(i as f64 * step).cos(), (i as f64 * step).sin()])
        .collect()
}

/// `n` points on one line, `(i, 2i)`: no triangle at all.
///
/// ```
/// assert_eq!(alphashade_core::generate::collinear(3), vec![[0.0, 0.0], [1.0, 2.0], [2.0, 4.0]]);
/// ```
pub fn collinear(n: usize) -> Vec<[f64; 2]> {
    (0..n).map(|i| [i as f64, 2.0 * i as f64]).collect()
}

/// `n` points, copies of three: `(0, 0)`, `(1, 0)` and `(0.3, 0.8)` in turn.
///
/// ```
/// let p = alphashade_core::generate::copies(7);
/// assert_eq!((p[0], p[3], p[6]), (p[6], p[0], [0.0, 0.0]));
/// ```
pub fn copies(n: usize) -> Vec<[f64; 2]> {
    let three = [[0.0, 0.0], [1.0, 0.0], [0.3, 0.8]];
    (0..n).map(|i| three[i % 3]).collect()
}

/// `n` points: `n − 1` uniform in the unit square ([`uniform`], `seed`) and one outlier a
/// million units away.
///
/// ```
/// let p = alphashade_core::generate::outlier(100, 1);
/// assert_eq!((p.len(), p[99]), (100, [1e6, 1e6]));
/// ```
pub fn outlier(n: usize, seed: u64) -> Vec<[f64; 2]> {
    let mut points = uniform(n.saturating_sub(1).max(1), seed);
    points.push([1e6, 1e6]);
    points
}
