//! The tiled α-shape (docs/TILES.md) against one machine's: on every golden case, with one
//! tile, a few, many, and tiles smaller than the radius — the same polygons, regions, holes,
//! Betti numbers and lists, the golden's shape; points on tile borders and corners, a grid's
//! cocircular squares across borders, duplicates across borders, empty tiles; and what is
//! refused.

mod support;

use alphashade::tiles::{merge, tile_pieces, tiled_shape, TileGrid};
use alphashade::{Alpha, AlphaShape, Mode, Shape};

/// One machine's shape with its lists sorted, as the merge writes them.
fn sorted(mut s: Shape) -> Shape {
    s.triangles.sort_unstable();
    s.regular_edges.sort_unstable();
    s.singular_edges.sort_unstable();
    s.singular_vertices.sort_unstable();
    s
}

fn assert_same(what: &str, tiled: &Shape, whole: &Shape) {
    let whole = sorted(whole.clone());
    assert_eq!(tiled.polygons, whole.polygons, "{what}: polygons");
    assert_eq!(
        (tiled.regions, tiled.holes, tiled.betti),
        (whole.regions, whole.holes, whole.betti),
        "{what}: regions, holes, Betti"
    );
    assert_eq!(tiled.triangles, whole.triangles, "{what}: triangles");
    assert_eq!(
        tiled.regular_edges, whole.regular_edges,
        "{what}: regular edges"
    );
    assert_eq!(
        tiled.singular_edges, whole.singular_edges,
        "{what}: singular edges"
    );
    assert_eq!(
        tiled.singular_vertices, whole.singular_vertices,
        "{what}: singular vertices"
    );
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * a.abs().max(b.abs()).max(1e-300);
    assert!(
        close(tiled.area, whole.area),
        "{what}: area {} vs {}",
        tiled.area,
        whole.area
    );
    assert!(
        close(tiled.perimeter, whole.perimeter),
        "{what}: perimeter {} vs {}",
        tiled.perimeter,
        whole.perimeter
    );
}

/// Tile sides for a point set of bounding-box side `span` at radius `r`: one tile, a few,
/// many, and (for the smaller sets) tiles smaller than the radius — at most 900 cells.
fn tile_sizes(n: usize, span: f64, r: f64) -> Vec<f64> {
    let mut sizes = vec![2.0 * span.max(1e-300), span / 3.0, span / 8.0];
    if n <= 20_000 && r > 0.0 && r.is_finite() {
        sizes.push(0.9 * r);
    }
    sizes.retain(|&s| s > 0.0 && (span / s).ceil().powi(2) <= 900.0);
    sizes
}

#[test]
fn tiled_is_one_machine_on_every_golden_case() {
    let mut runs = 0;
    for case in support::shape_cases() {
        let (points, family, whole) = support::golden_shape(&case);
        let alpha = Alpha::radius(case.radius).unwrap();
        let (lo, hi) = bounds(&points);
        let span = (hi[0] - lo[0]).max(hi[1] - lo[1]);
        for size in tile_sizes(points.len(), span, case.radius) {
            let what = format!("{} in tiles of {size}", case.name);
            let tiled = tiled_shape(&points, alpha, case.mode, size)
                .unwrap_or_else(|e| panic!("{what}: {e}"));
            assert_same(&what, &tiled, &whole);
            let d = support::shape_diffs(&tiled, family.triangulation(), &points, &case.golden);
            assert!(d.is_empty(), "{what}: {}", d.join("; "));
            runs += 1;
        }
    }
    assert!(runs >= 150, "{runs} tiled runs");
}

fn bounds(points: &[[f64; 2]]) -> ([f64; 2], [f64; 2]) {
    points.iter().fold(
        ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]),
        |(lo, hi), p| {
            (
                [lo[0].min(p[0]), lo[1].min(p[1])],
                [hi[0].max(p[0]), hi[1].max(p[1])],
            )
        },
    )
}

/// An integer grid cut on integer lines: points on tile borders and corners, squares whose
/// four corners are cocircular straddling the borders (at and just past their radius √2/2),
/// with duplicates of border points given later indices.
#[test]
fn borders_corners_cocircular_squares_and_duplicates() {
    let mut points = alphashade::generate::grid(24);
    let copies: Vec<[f64; 2]> = points.iter().copied().filter(|p| p[0] == 8.0).collect();
    points.extend(copies);
    let whole_family = AlphaShape::new(&points).unwrap();
    for r in [0.5, std::f64::consts::FRAC_1_SQRT_2, 0.75, 1.2, 3.0] {
        for mode in [Mode::General, Mode::Regularized] {
            let alpha = Alpha::radius(r).unwrap();
            let whole = whole_family.at(alpha, mode);
            for size in [4.0, 8.0, 5.5, 1.0] {
                let tiled = tiled_shape(&points, alpha, mode, size).unwrap();
                assert_same(
                    &format!("grid r={r} {mode:?} tiles of {size}"),
                    &tiled,
                    &whole,
                );
            }
        }
    }
}

/// Clusters far apart: most tiles hold no point; holes and several regions cross tiles.
#[test]
fn clusters_leave_tiles_empty() {
    let points = alphashade::generate::clusters(6000, 5, 0.05, 3);
    let family = AlphaShape::new(&points).unwrap();
    for r in [0.004, 0.01, 0.03] {
        for mode in [Mode::General, Mode::Regularized] {
            let alpha = Alpha::radius(r).unwrap();
            let whole = family.at(alpha, mode);
            let tiled = tiled_shape(&points, alpha, mode, 0.04).unwrap();
            assert_same(&format!("clusters r={r} {mode:?}"), &tiled, &whole);
        }
    }
    let annulus = alphashade::generate::annulus(5000, 0.3, 1.0, 9);
    let family = AlphaShape::new(&annulus).unwrap();
    let alpha = Alpha::radius(0.05).unwrap();
    let whole = family.at(alpha, Mode::Regularized);
    assert!(whole.holes >= 1);
    let tiled = tiled_shape(&annulus, alpha, Mode::Regularized, 0.17).unwrap();
    assert_same("annulus", &tiled, &whole);
}

/// Several α share one tiling: the kernel answers each, the merges are each α's shape.
#[test]
fn several_alpha_share_the_tiles() {
    let points = alphashade::generate::uniform(4000, 12);
    let family = AlphaShape::new(&points).unwrap();
    let alphas: Vec<Alpha> = [0.005, 0.012, 0.02, 0.04]
        .iter()
        .map(|&r| Alpha::radius(r).unwrap())
        .collect();
    let grid = TileGrid::over(&points, 0.2).unwrap();
    let margin = grid.margin(0.04);
    let mut by_alpha: Vec<Vec<_>> = alphas.iter().map(|_| Vec::new()).collect();
    for (cell, ids) in grid.split(&points, margin) {
        let tile: Vec<[f64; 2]> = ids.iter().map(|&i| points[i as usize]).collect();
        let pieces = tile_pieces(&tile, &ids, &grid, cell, margin, &alphas, Mode::General).unwrap();
        for (k, p) in pieces.into_iter().enumerate() {
            by_alpha[k].push(p);
        }
    }
    for (alpha, pieces) in alphas.iter().zip(by_alpha) {
        let merged = merge(pieces).unwrap();
        // Every ring vertex has its coordinates.
        for p in &merged.shape.polygons {
            for ring in std::iter::once(&p.exterior).chain(&p.holes) {
                let xy = merged.ring_coordinates(ring).unwrap();
                assert!(xy
                    .iter()
                    .zip(ring)
                    .all(|(xy, &i)| *xy == points[i as usize]));
            }
        }
        let tiled = merged.shape;
        let whole = family.at(*alpha, Mode::General);
        assert_same(&format!("r={}", alpha.as_radius()), &tiled, &whole);
    }
}

/// A halo too thin for an α, a missing tile, an infinite α and a point that is not finite are
/// errors, never a wrong shape.
#[test]
fn what_is_refused() {
    let points = alphashade::generate::uniform(3000, 5);
    let grid = TileGrid::over(&points, 0.25).unwrap();
    let alpha = Alpha::radius(0.05).unwrap();
    let thin = grid.margin(0.02);
    let (cell, ids) = grid.split(&points, thin).remove(0);
    let tile: Vec<[f64; 2]> = ids.iter().map(|&i| points[i as usize]).collect();
    let e = tile_pieces(&tile, &ids, &grid, cell, thin, &[alpha], Mode::General).unwrap_err();
    assert!(e.to_string().contains("needs a halo"), "{e}");

    let margin = grid.margin(0.05);
    let mut pieces = Vec::new();
    for (cell, ids) in grid.split(&points, margin).into_iter().skip(1) {
        let tile: Vec<[f64; 2]> = ids.iter().map(|&i| points[i as usize]).collect();
        pieces.extend(
            tile_pieces(&tile, &ids, &grid, cell, margin, &[alpha], Mode::General).unwrap(),
        );
    }
    let e = merge(pieces).unwrap_err();
    assert!(e.to_string().contains("seen from 1 side"), "{e}");
    assert!(merge(Vec::new()).is_err());

    let e = tiled_shape(
        &points,
        Alpha::radius(f64::INFINITY).unwrap(),
        Mode::General,
        0.5,
    );
    assert!(e.unwrap_err().to_string().contains("infinite"));
    let mut bad = points.clone();
    bad[7] = [f64::NAN, 0.5];
    let e = tiled_shape(&bad, alpha, Mode::General, 0.5).unwrap_err();
    assert_eq!(
        e.to_string(),
        "<points>:8: coordinate NaN is not a finite number"
    );
    assert!(TileGrid::over(&points, -1.0).is_err());
    // Tiles far smaller than the radius: every point in thousands of tiles.
    let e = tiled_shape(&points, Alpha::radius(0.05).unwrap(), Mode::General, 0.001).unwrap_err();
    assert!(e.to_string().contains("choose tiles larger"), "{e}");
    // A tile given twice, or naming a component it has not.
    let margin = grid.margin(0.05);
    let (cell, ids) = grid.split(&points, margin).remove(5);
    let tile: Vec<[f64; 2]> = ids.iter().map(|&i| points[i as usize]).collect();
    let one = tile_pieces(&tile, &ids, &grid, cell, margin, &[alpha], Mode::General).unwrap();
    let e = merge(vec![one[0].clone(), one[0].clone()]).unwrap_err();
    assert!(e.to_string().contains("given twice"), "{e}");
    let mut wrong = one[0].clone();
    wrong.components = 0;
    assert!(merge(vec![wrong])
        .unwrap_err()
        .to_string()
        .contains("does not have"));
}
