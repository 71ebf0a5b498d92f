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
