//! The triangulation built in strips and stitched equals one bulk load, triangle for
//! triangle and edge for edge — on every data set of the goldens, on odd strip counts, and
//! on the inputs that stress the seams: cocircular grids cut through their columns, equal
//! x values across a cut, duplicates, strips that are one vertical line, huge offsets, and
//! strips with fewer than three points.

mod support;

use alphashade::{generate, Triangulation};

/// Asserts `with_strips(points, k)` equals the single bulk load for each `k`.
fn assert_strips_agree(name: &str, points: &[[f64; 2]], strips: &[usize]) {
    let one = Triangulation::with_strips(points, 1).expect("one bulk load");
    for &k in strips {
        let t = Triangulation::with_strips(points, k)
            .unwrap_or_else(|e| panic!("{name}, {k} strips: {e}"));
        assert!(
            t.vertices() == one.vertices(),
            "{name}, {k} strips: vertices"
        );
        assert!(
            t.vertex_input() == one.vertex_input(),
            "{name}, {k} strips: inputs"
        );
        assert!(
            t.triangles() == one.triangles(),
            "{name}, {k} strips: triangles"
        );
        assert!(t.edges() == one.edges(), "{name}, {k} strips: edges");
        assert!(
            t.triangle_edges() == one.triangle_edges(),
            "{name}, {k} strips: triangle edges"
        );
        assert!(
            t.edge_triangles() == one.edge_triangles(),
            "{name}, {k} strips: edge triangles"
        );
        assert_eq!(
            t.duplicate_groups(),
            one.duplicate_groups(),
            "{name}, {k} strips"
        );
    }
}

#[test]
fn golden_data_sets() {
    for dataset in [
        "annulus_2e4",
        "cgal_fin",
        "duplicates_1e3x",
        "grid_300x300",
        "offset_1e6_uniform_1e4",
        "tiny_1e-6_uniform_1e4",
        "uniform_1e3",
        "uniform_1e4",
        "three_points",
    ] {
        let points = support::load_points(dataset);
        assert_strips_agree(dataset, &points, &[2, 3, 7, 16]);
    }
}

#[test]
fn uniform_clusters_and_annulus() {
    assert_strips_agree("uniform", &generate::uniform(20_001, 3), &[2, 4, 5, 13, 64]);
    assert_strips_agree(
        "clusters",
        &generate::clusters(15_071, 9, 0.01, 4),
        &[2, 3, 8],
    );
    assert_strips_agree("annulus", &generate::annulus(9_999, 0.5, 1.0, 5), &[2, 6]);
}

#[test]
fn integer_grids_cut_through_columns() {
    // Every square cocircular; every cut falls on a column of equal x.
    for (w, h) in [(97, 101), (40, 400), (400, 3)] {
        let grid: Vec<[f64; 2]> = (0..w * h)
            .map(|i| [(i % w) as f64, (i / w) as f64])
            .collect();
        assert_strips_agree(&format!("grid {w}×{h}"), &grid, &[2, 3, 9, 50]);
    }
    // A rotated lattice: cocircular squares whose circles straddle every cut.
    let lattice: Vec<[f64; 2]> = (0..120 * 120)
        .map(|i| {
            let (x, y) = ((i % 120) as f64, (i / 120) as f64);
            [x + y, y - x]
        })
        .collect();
    assert_strips_agree("rotated lattice", &lattice, &[2, 5, 11]);
}

#[test]
fn degenerate_strips() {
    // Few points: strips of one or two points, or none.
    for n in 3..12 {
        assert_strips_agree(
            &format!("{n} points"),
            &generate::uniform(n, n as u64),
            &[2, 3, 8],
        );
    }
    // A few vertical lines: each strip may be a single line (collinear, no triangles).
    let lines: Vec<[f64; 2]> = (0..3000)
        .map(|i| [(i % 5) as f64 * 10.0, ((i * 7919) % 3000) as f64 * 0.01])
        .collect();
    assert_strips_agree("five vertical lines", &lines, &[2, 5, 12]);
    // Strips that are one vertical line with repeated points (found by a random search:
    // the line's copies reached the seam twice), and a grid of repeated points whose
    // strips are single columns.
    let repeated_lines: Vec<[f64; 2]> = (0..1855)
        .map(|i| [(i % 7) as f64 * 3.0, ((i * 7919) % 400) as f64 * 0.01])
        .collect();
    assert_strips_agree(
        "vertical lines with repeats",
        &repeated_lines,
        &[2, 5, 9, 17],
    );
    let repeated_grid: Vec<[f64; 2]> = (0..2000)
        .map(|i| [((i * 13) % 20) as f64, ((i * 7) % 20) as f64])
        .collect();
    assert_strips_agree("grid with repeats", &repeated_grid, &[2, 9, 17, 40]);
    // Duplicates on both sides of where the cuts fall, and -0.0 beside 0.0.
    let mut copies = generate::uniform(4000, 8);
    copies.extend_from_within(..2000);
    copies.push([-0.0, 0.5]);
    copies.push([0.0, 0.5]);
    assert_strips_agree("copies", &copies, &[2, 3, 10]);
    // Far from the origin: the circumcentre test must stay conservative.
    let far: Vec<[f64; 2]> = generate::uniform(10_000, 9)
        .into_iter()
        .map(|[x, y]| [1e9 + x * 1e-3, -1e9 + y * 1e-3])
        .collect();
    assert_strips_agree("far offset", &far, &[2, 6]);
    // One circle: every triangle shares one circumcircle, none is final.
    let circle: Vec<[f64; 2]> = (0..2000)
        .map(|k| {
            let a = k as f64 * std::f64::consts::TAU / 2000.0;
            [a.cos(), a.sin()]
        })
        .collect();
    let one = Triangulation::with_strips(&circle, 1).unwrap();
    let four = Triangulation::with_strips(&circle, 4).unwrap();
    assert_eq!(one.triangles().len(), four.triangles().len());
}

#[test]
fn the_default_at_a_size_that_uses_strips() {
    // `new` cuts 50 000 points and more into strips: the same triangulation.
    let points = generate::uniform(60_000, 11);
    let one = Triangulation::with_strips(&points, 1).unwrap();
    let t = Triangulation::new(&points).unwrap();
    assert!(t.triangles() == one.triangles() && t.edges() == one.edges());
    assert!(t.edge_triangles() == one.edge_triangles() && t.vertices() == one.vertices());
}

/// Arbitrary point sets of the kinds that stress the seams — integer grids with repeats
/// (cocircular squares, equal x across every cut), points on a few vertical lines, circles,
/// uniform doubles far from the origin — built in 2 to 17 strips: always the single bulk load.
mod arbitrary {
    use super::assert_strips_agree;
    use proptest::collection::vec;
    use proptest::prelude::*;
    use proptest::test_runner::{Config, RngAlgorithm, RngSeed};

    fn points() -> BoxedStrategy<Vec<[f64; 2]>> {
        let grid = vec((0..20i32, 0..20i32), 3..600).prop_map(|v| {
            v.into_iter()
                .map(|(x, y)| [f64::from(x), f64::from(y)])
                .collect()
        });
        let lines = vec((0..5i32, 0..1000i32), 3..600).prop_map(|v| {
            v.into_iter()
                .map(|(x, y)| [f64::from(x) * 3.0, f64::from(y) * 0.01])
                .collect()
        });
        let circles = vec((0..3i32, 0..1000i32), 3..600).prop_map(|v| {
            v.into_iter()
                .map(|(ring, a)| {
                    let (r, t) = (1.0 + f64::from(ring), f64::from(a) * 0.00628);
                    [r * t.cos(), r * t.sin()]
                })
                .collect()
        });
        let offset = vec((0.0..1.0f64, 0.0..1.0f64), 3..600).prop_map(|v| {
            v.into_iter()
                .map(|(x, y)| [1e7 + x * 0.1, -3e6 + y * 0.1])
                .collect()
        });
        prop_oneof![grid, lines, circles, offset].boxed()
    }

    proptest! {
        #![proptest_config(Config {
            cases: 256,
            failure_persistence: None,
            rng_algorithm: RngAlgorithm::ChaCha,
            rng_seed: RngSeed::Fixed(0x0571_21b5),
            max_shrink_iters: 2048,
            ..Config::default()
        })]

        #[test]
        fn strips_equal_one_bulk_load(points in points(), k in 2usize..18) {
            assert_strips_agree("arbitrary", &points, &[k]);
        }
    }
}
