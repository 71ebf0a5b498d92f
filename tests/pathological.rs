//! Pathological inputs, each correct or a clear error (and each in bounded time: the test
//! runner's timeout; the full-size versions are `alphashade bench --case …`): an integer
//! grid where every square is cocircular, points on one circle, collinear points, copies of
//! three points, coordinates at the ends of the supported range, and a far outlier.

use alphashade::{Alpha, AlphaShape, Error, Mode};

fn r(radius: f64) -> Alpha {
    Alpha::radius(radius).unwrap()
}

#[test]
fn integer_grid_has_two_critical_radii() {
    let side = 150;
    let grid = alphashade::generate::grid(side);
    let family = AlphaShape::new(&grid).unwrap();
    let squares = (side - 1) * (side - 1);
    // Edges at half the spacing, every square's two triangles at √2/2.
    let spectrum = family.spectrum(Mode::General);
    assert_eq!(
        spectrum.len(),
        2,
        "{:?}",
        &spectrum[..spectrum.len().min(5)]
    );
    assert!((spectrum[0] - 0.5).abs() < 1e-15);
    assert!((spectrum[1] - 0.5f64.sqrt()).abs() < 1e-15);
    let edges = family.at(r(0.6), Mode::General);
    assert!(edges.triangles.is_empty());
    assert_eq!(edges.singular_edges.len(), 2 * side * (side - 1));
    assert_eq!(edges.betti, [1, squares]); // every square a hole
    let full = family.at(r(0.71), Mode::Regularized);
    assert_eq!(full.triangles.len(), 2 * squares);
    assert_eq!((full.regions, full.betti), (1, [1, 0]));
    assert_eq!(full.area, squares as f64);
}

#[test]
fn points_on_one_circle() {
    let n = 20_000;
    let circle = alphashade::generate::circle(n);
    let step = std::f64::consts::TAU / n as f64;
    let family = AlphaShape::new(&circle).unwrap();
    let t = family.triangulation();
    assert_eq!(
        t.triangles().len(),
        n - 2,
        "a triangulation of a convex polygon"
    );
    // Every triangle's circumcircle is (about) the circle itself.
    for &v in family.filtration().triangle_squared() {
        assert!((v - 1.0).abs() < 1e-6, "{v}");
    }
    // Just above the radius: the whole disk; the ring of chords below it.
    let disk = family.at(r(1.0 + 1e-6), Mode::Regularized);
    assert_eq!(
        (disk.regions, disk.betti, disk.triangles.len()),
        (1, [1, 0], n - 2)
    );
    let polygon_area = 0.5 * n as f64 * step.sin();
    assert!((disk.area - polygon_area).abs() < 1e-9);
    let ring = family.at(r(0.99), Mode::General);
    assert!(ring.triangles.is_empty());
    assert_eq!((ring.singular_edges.len(), ring.betti), (n, [1, 1]));
}

#[test]
fn collinear_points_have_edges_and_no_triangles() {
    let n = 200_000;
    let line = alphashade::generate::collinear(n);
    let family = AlphaShape::new(&line).unwrap();
    assert_eq!(family.triangulation().dimension(), 1);
    let shape = family.at(r(10.0), Mode::General);
    assert!(shape.triangles.is_empty());
    assert_eq!((shape.singular_edges.len(), shape.betti), (n - 1, [1, 0]));
    assert!(family.at(r(10.0), Mode::Regularized).polygons.is_empty());
    assert_eq!(family.spectrum(Mode::Regularized), Vec::<f64>::new());
}

#[test]
fn copies_of_three_points_are_three_points() {
    let copies = alphashade::generate::copies(300_000);
    let family = AlphaShape::new(&copies).unwrap();
    let t = family.triangulation();
    assert_eq!((t.input_points(), t.unique_points()), (300_000, 3));
    assert_eq!(t.duplicate_groups().len(), 3);
    assert!(t.duplicate_groups().iter().all(|g| g.len() == 100_000));
    let shape = family.at(r(1.0), Mode::Regularized);
    // Representatives are the smallest indices: 0, 1, 2.
    assert_eq!(shape.triangles, vec![[0, 1, 2]]);
}

#[test]
fn coordinates_outside_the_exact_range_are_clear_errors() {
    for (name, points) in [
        ("huge", vec![[1e300, 0.0], [0.0, 1e300], [-1e300, 0.0]]),
        ("tiny", vec![[1e-300, 0.0], [0.0, 1e-300], [0.0, 0.0]]),
        ("mixed", vec![[1e50, 0.0], [0.0, 1e-50], [0.0, 0.0]]),
    ] {
        let err = AlphaShape::new(&points).unwrap_err();
        assert!(matches!(err, Error::OutOfRange { .. }), "{name}: {err:?}");
        let text = err.to_string();
        assert!(
            text.contains("<points>:") && text.contains("out of range") && text.contains("2^201"),
            "{name}: {text}"
        );
        assert!(err.is_user_error());
    }
}

#[test]
fn the_ends_of_the_range_scale_exactly() {
    // The same shape at any scale within the range: powers of two scale exactly.
    let base = alphashade::generate::uniform(2000, 5);
    let reference = AlphaShape::new(&base).unwrap().at(r(0.03), Mode::General);
    for scale in [2f64.powi(190), 2f64.powi(-130)] {
        let scaled: Vec<[f64; 2]> = base.iter().map(|p| [p[0] * scale, p[1] * scale]).collect();
        let s = AlphaShape::new(&scaled)
            .unwrap()
            .at(r(0.03 * scale), Mode::General);
        assert!(s.triangles == reference.triangles, "scale {scale:e}");
        assert!(s.singular_edges == reference.singular_edges);
        assert_eq!(s.betti, reference.betti);
        assert!((s.area / (scale * scale) - reference.area).abs() < 1e-12);
    }
}

#[test]
fn a_far_outlier_changes_nothing_near_the_cluster() {
    let mut points = alphashade::generate::uniform(5000, 9);
    let plain = AlphaShape::new(&points).unwrap().at(r(0.02), Mode::General);
    points.push([1e6, -1e6]);
    let family = AlphaShape::new(&points).unwrap();
    let with = family.at(r(0.02), Mode::General);
    // The same simplices (the outlier changes the internal numbering, so the order).
    let sorted = |mut v: Vec<[u32; 3]>| {
        v.sort_unstable();
        v
    };
    assert!(sorted(with.triangles.clone()) == sorted(plain.triangles.clone()));
    let mut edges = with.singular_edges.clone();
    edges.sort_unstable();
    let mut plain_edges = plain.singular_edges.clone();
    plain_edges.sort_unstable();
    assert!(edges == plain_edges);
    assert_eq!(
        with.betti[0],
        plain.betti[0] + 1,
        "the outlier is its own component"
    );
    assert_eq!(with.singular_vertices.last(), Some(&5000));
    // Covering every point needs a radius of the outlier's distance.
    let all = family.optimal_alpha().all_points.unwrap().as_radius();
    assert!(all > 1e5, "{all}");
}
