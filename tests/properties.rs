//! Invariants of the CPU reference on seeded point sets: nesting in α, Betti numbers
//! against an independent count (Alexander duality), valid rings, areas, invariance under
//! translation and scaling, and the degenerate inputs.

mod support;

use std::collections::BTreeSet;

use alphashade::internals::triangulation::NONE;
use alphashade::{Alpha, AlphaShape, Class, Mode, Shape};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn point_sets() -> Vec<(&'static str, Vec<[f64; 2]>)> {
    let mut rng = ChaCha8Rng::seed_from_u64(42);
    let mut with_dups = alphashade::generate::uniform(300, 5);
    for i in 0..60 {
        with_dups.push(with_dups[i * 3]);
    }
    let jittered_grid: Vec<[f64; 2]> = (0..400)
        .map(|i| {
            [
                (i % 20) as f64 + 0.01 * rng.random::<f64>(),
                (i / 20) as f64 + 0.01 * rng.random::<f64>(),
            ]
        })
        .collect();
    let exact_grid = alphashade::generate::grid(15);
    vec![
        ("uniform", alphashade::generate::uniform(1000, 1)),
        ("clusters", alphashade::generate::clusters(800, 5, 0.1, 2)),
        ("annulus", alphashade::generate::annulus(900, 0.4, 1.0, 3)),
        ("duplicates", with_dups),
        ("jittered_grid", jittered_grid),
        ("exact_grid", exact_grid),
    ]
}

/// Radii spread over a family's whole spectrum, each in the middle of a gap.
fn radii(family: &AlphaShape) -> Vec<f64> {
    let s = family.spectrum(Mode::General);
    let mut out = Vec::new();
    for k in [
        0,
        s.len() / 50,
        s.len() / 10,
        s.len() / 4,
        s.len() / 2,
        s.len() * 3 / 4,
        s.len() - 2,
    ] {
        if k + 1 < s.len() {
            out.push(0.5 * (s[k] + s[k + 1]));
        }
    }
    out.push(s[s.len() - 1] * 2.0);
    out
}

/// b0 and b1 counted another way: b0 by a search over the complex, b1 as the number of
/// bounded components of the complement (Alexander duality in the plane).
fn betti_by_duality(family: &AlphaShape, alpha: Alpha, mode: Mode) -> [usize; 2] {
    let t = family.triangulation();
    let c = family.classify(alpha, mode);
    let edge_in = |e: usize| match mode {
        Mode::General => c.edges[e] != Class::Exterior,
        Mode::Regularized => matches!(c.edges[e], Class::Regular | Class::Interior),
    };
    let vertex_in = |v: usize| mode == Mode::General || c.vertices[v] != Class::Exterior;
    // b0: flood fill over vertices.
    let mut adjacency = vec![Vec::new(); t.unique_points()];
    for (e, &[a, b]) in t.edges().iter().enumerate() {
        if edge_in(e) {
            adjacency[a as usize].push(b);
            adjacency[b as usize].push(a);
        }
    }
    let mut seen = vec![false; t.unique_points()];
    let mut b0 = 0;
    for v in 0..t.unique_points() {
        if !vertex_in(v) || seen[v] {
            continue;
        }
        b0 += 1;
        let mut stack = vec![v as u32];
        seen[v] = true;
        while let Some(x) = stack.pop() {
            for &y in &adjacency[x as usize] {
                if !seen[y as usize] {
                    seen[y as usize] = true;
                    stack.push(y);
                }
            }
        }
    }
    // Complement faces: non-interior triangles plus the outer face (id T), adjacent across
    // edges not in the complex.
    let outer = t.triangles().len();
    let mut parent: Vec<usize> = (0..=outer).collect();
    fn find(p: &mut [usize], mut x: usize) -> usize {
        while p[x] != x {
            p[x] = p[p[x]];
            x = p[x];
        }
        x
    }
    for (e, sides) in t.edge_triangles().iter().enumerate() {
        if edge_in(e) {
            continue;
        }
        let [a, b] = sides.map(|s| if s == NONE { outer } else { s as usize });
        let (ra, rb) = (find(&mut parent, a), find(&mut parent, b));
        parent[ra] = rb;
    }
    let mut roots = BTreeSet::new();
    for f in 0..=outer {
        if f == outer || c.triangles[f] != Class::Interior {
            roots.insert(find(&mut parent, f));
        }
    }
    [b0, roots.len() - 1]
}

fn check_rings(shape: &Shape, points: &[[f64; 2]]) {
    let fake_golden = serde_json::json!({"regions": shape.regions, "counts": {}});
    let d = support::polygon_diffs(shape, points, &fake_golden);
    assert!(d.is_empty(), "{d:?}");
}

#[test]
fn invariants_hold_over_the_spectrum() {
    for (name, points) in point_sets() {
        let family = AlphaShape::new(&points).unwrap();
        for mode in [Mode::General, Mode::Regularized] {
            let mut previous: Option<Shape> = None;
            for r in radii(&family) {
                let alpha = Alpha::radius(r).unwrap();
                let shape = family.at(alpha, mode);
                assert_eq!(
                    shape.betti,
                    betti_by_duality(&family, alpha, mode),
                    "{name} {mode:?} r={r}"
                );
                check_rings(&shape, &points);
                let c = family.classify(alpha, mode);
                // Euler characteristic of the complex.
                let v = c
                    .vertices
                    .iter()
                    .filter(|&&k| mode == Mode::General || k != Class::Exterior)
                    .count() as i64;
                let e = c.edges.iter().filter(|&&k| k != Class::Exterior).count() as i64;
                let t = shape.triangles.len() as i64;
                assert_eq!(v - e + t, shape.betti[0] as i64 - shape.betti[1] as i64);
                if let Some(prev) = &previous {
                    // Nesting: everything in at a smaller α stays in at a larger one.
                    let now: BTreeSet<[u32; 3]> = shape.triangles.iter().copied().collect();
                    assert!(
                        prev.triangles.iter().all(|t| now.contains(t)),
                        "{name}: triangles not nested"
                    );
                    assert!(prev.area <= shape.area * (1.0 + 1e-12));
                }
                if mode == Mode::Regularized {
                    assert!(shape.singular_edges.is_empty() && shape.singular_vertices.is_empty());
                }
                previous = Some(shape);
            }
            // At α = ∞ the regularized shape is the convex hull: one region, no holes.
            let hull = family.at(Alpha::radius(f64::INFINITY).unwrap(), mode);
            assert_eq!(hull.regions, 1);
            assert_eq!(hull.betti, [1, 0]);
            assert_eq!(
                hull.triangles.len(),
                family.triangulation().triangles().len()
            );
        }
    }
}

#[test]
fn invariant_under_exact_translation_and_scaling() {
    // Coordinates on a 2^-30 lattice: adding 1e6 is exact, so the triangulation is the same.
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let points: Vec<[f64; 2]> = (0..2000)
        .map(|_| {
            [
                rng.random_range(0..1u64 << 30) as f64 / (1u64 << 30) as f64,
                rng.random_range(0..1u64 << 30) as f64 / (1u64 << 30) as f64,
            ]
        })
        .collect();
    let shifted: Vec<[f64; 2]> = points.iter().map(|p| [p[0] + 1e6, p[1] + 1e6]).collect();
    let scaled: Vec<[f64; 2]> = points.iter().map(|p| [p[0] * 1e-6, p[1] * 1e-6]).collect();
    let base = AlphaShape::new(&points).unwrap();
    let moved = AlphaShape::new(&shifted).unwrap();
    let small = AlphaShape::new(&scaled).unwrap();
    for r in radii(&base) {
        for mode in [Mode::General, Mode::Regularized] {
            let a = base.at(Alpha::radius(r).unwrap(), mode);
            let b = moved.at(Alpha::radius(r).unwrap(), mode);
            let c = small.at(Alpha::radius(r * 1e-6).unwrap(), mode);
            // List order follows the triangulation's ids, which may differ; the sets may not.
            fn sorted<T: Ord + Clone>(v: &[T]) -> Vec<T> {
                let mut v = v.to_vec();
                v.sort();
                v
            }
            for other in [&b, &c] {
                assert_eq!(sorted(&a.triangles), sorted(&other.triangles), "r={r}");
                assert_eq!(sorted(&a.regular_edges), sorted(&other.regular_edges));
                assert_eq!(sorted(&a.singular_edges), sorted(&other.singular_edges));
                assert_eq!(a.polygons, other.polygons);
                assert_eq!(a.betti, other.betti);
            }
            assert!((a.area - b.area).abs() <= 1e-9 * a.area.max(1e-300));
            assert!((a.area - c.area * 1e12).abs() <= 1e-9 * a.area.max(1e-300));
            assert!((a.perimeter - c.perimeter * 1e6).abs() <= 1e-9 * a.perimeter.max(1e-300));
        }
    }
    // The values themselves, simplex by simplex.
    let fa = base.filtration().triangle_squared();
    let fb = moved.filtration().triangle_squared();
    let mut x: Vec<f64> = fa.to_vec();
    let mut y: Vec<f64> = fb.to_vec();
    x.sort_by(f64::total_cmp);
    y.sort_by(f64::total_cmp);
    for (p, q) in x.iter().zip(&y) {
        assert!((p - q).abs() <= 1e-12 * p, "{p} vs {q}");
    }
}

#[test]
fn degenerate_inputs() {
    // One point: the point itself, singular in general mode.
    let one = AlphaShape::new(&[[3.0, 4.0]]).unwrap();
    let s = one.at(Alpha::radius(1.0).unwrap(), Mode::General);
    assert_eq!((s.singular_vertices.clone(), s.betti), (vec![0], [1, 0]));
    assert!(one
        .at(Alpha::radius(1.0).unwrap(), Mode::Regularized)
        .singular_vertices
        .is_empty());
    assert!(one.spectrum(Mode::General).is_empty());

    // The same point many times: one unique point, the group reported.
    let same = AlphaShape::new(&[[1.0, 1.0]; 5]).unwrap();
    assert_eq!(
        same.triangulation().duplicate_groups(),
        &[vec![0, 1, 2, 3, 4]]
    );

    // Collinear: a 1-D complex with (|ab|/2)² edges, no triangles, nothing regularized.
    let line: Vec<[f64; 2]> = [3.0, 0.0, 1.0, 7.0, 2.0]
        .iter()
        .map(|&k| [k, 2.0 * k + 1.0])
        .collect();
    let family = AlphaShape::new(&line).unwrap();
    let half = (5.0f64).sqrt() / 2.0; // unit steps along (1, 2)
    let s = family.at(Alpha::radius(half * 1.01).unwrap(), Mode::General);
    assert_eq!(s.singular_edges.len(), 3); // the 4-unit gap 3–7 stays open
    assert_eq!(s.betti, [2, 0]);
    assert!(family
        .at(Alpha::radius(100.0).unwrap(), Mode::Regularized)
        .triangles
        .is_empty());
    assert_eq!(family.spectrum(Mode::General).len(), 2);
    assert!(family.optimal_alpha().one_region.is_none());

    // Two triangles touching at one vertex (a bow-tie): two regions, two simple rings.
    let bow = [[0.0, 0.0], [1.0, 0.5], [0.0, 1.0], [2.0, 0.0], [2.0, 1.0]];
    let family = AlphaShape::new(&bow).unwrap();
    let r = family
        .filtration()
        .triangle_squared()
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min)
        .sqrt();
    let s = family.at(Alpha::radius(r * 1.000001).unwrap(), Mode::Regularized);
    assert_eq!(s.triangles.len(), 2);
    assert_eq!(s.regions, 2);
    assert_eq!(s.polygons.len(), 2);
    assert_eq!(s.betti, [1, 0]);
    check_rings(&s, &bow);
    // Errors, not panics.
    assert!(AlphaShape::new(&[]).is_err());
    assert!(AlphaShape::new(&[[0.0, f64::INFINITY]]).is_err());
    assert!(Alpha::radius(-1.0).is_err());
}

#[test]
fn lattice_holes_and_pinches() {
    // A 6×6 lattice at r = 0.75: every unit cell (circumradius √½) is in, nothing bigger.
    let lattice = |missing: &[[i32; 2]]| -> Vec<[f64; 2]> {
        (0..36)
            .map(|i| [i % 6, i / 6])
            .filter(|p| !missing.contains(p))
            .map(|p| [p[0] as f64, p[1] as f64])
            .collect()
    };
    let at = |pts: &[[f64; 2]]| {
        AlphaShape::new(pts)
            .unwrap()
            .at(Alpha::radius(0.75).unwrap(), Mode::Regularized)
    };

    // The centre 2×2 block missing: an octagonal hole (its corner triangles are cells' halves).
    let pts = lattice(&[[2, 2], [3, 2], [2, 3], [3, 3]]);
    let s = at(&pts);
    check_rings(&s, &pts);
    assert_eq!((s.regions, s.holes, s.betti), (1, 1, [1, 1]));
    assert!((s.area - 18.0).abs() < 1e-12);
    assert_eq!(s.polygons[0].holes[0].len(), 8);

    // (2,1) missing: a diamond hole touching the exterior at the hull vertex (2,0). The
    // exterior ring and the hole ring each pass (2,0) once: both simple, as OGC wants.
    let pts = lattice(&[[2, 1]]);
    let s = at(&pts);
    check_rings(&s, &pts);
    assert_eq!((s.regions, s.holes, s.betti), (1, 1, [1, 1]));
    let pinch = 2; // input index of (2,0)
    assert!(s.polygons[0].exterior.contains(&pinch) && s.polygons[0].holes[0].contains(&pinch));
    assert_eq!(s.polygons[0].holes[0].len(), 4);

    // (1,1) missing: the corner cell (0,0) is cut off (it touches the rest only at the
    // vertices (1,0) and (0,1)): two regions, one component, and the diamond is no hole of
    // either polygon although b1 = 1 — the number of holes is not b1.
    let pts = lattice(&[[1, 1]]);
    let s = at(&pts);
    check_rings(&s, &pts);
    assert_eq!((s.regions, s.holes, s.betti), (2, 0, [1, 1]));
}

#[test]
fn betti_curve_matches_the_shapes_along_the_spectrum() {
    for (name, points) in point_sets() {
        let family = AlphaShape::new(&points).unwrap();
        let curve = alphashade::internals::topology::betti_curve(
            family.triangulation(),
            family.filtration(),
        );
        assert_eq!(
            curve.len(),
            family.spectrum(Mode::General).len() + 1,
            "{name}"
        );
        for &(r, b0, b1) in curve.iter().step_by(curve.len() / 40 + 1) {
            let shape = family.at(Alpha::radius(r).unwrap(), Mode::General);
            assert_eq!(shape.betti, [b0, b1], "{name} at r={r}");
        }
        // b0 never grows once the vertices are in.
        assert!(curve.windows(2).all(|w| w[1].1 <= w[0].1), "{name}");
        assert_eq!(
            (curve.last().unwrap().1, curve.last().unwrap().2),
            (1, 0),
            "{name}"
        );
    }
}

#[test]
fn hole_and_region_control() {
    use alphashade::AreaFilter;
    let points = alphashade::generate::letter_a(3000, 1);
    let family = AlphaShape::new(&points).unwrap();
    let alpha = Alpha::radius(0.02).unwrap();
    let plain = family.at(alpha, Mode::Regularized);
    assert!(plain.holes >= 1);
    // No filter: identical.
    assert_eq!(
        family
            .at_filtered(alpha, Mode::Regularized, &AreaFilter::default())
            .unwrap(),
        plain
    );
    // The count-based reclassification equals CGAL's interval rules on an unfiltered shape.
    let mut c = family.classify(alpha, Mode::Regularized);
    let cgal = c.clone();
    c.filter_areas(
        family.triangulation(),
        Mode::Regularized,
        &AreaFilter {
            fill_holes_below: 1e-300,
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(c, cgal);
    // Fill all holes: none left, area grows by exactly the holes' area, b1 = 0.
    let filled = family
        .at_filtered(
            alpha,
            Mode::Regularized,
            &AreaFilter {
                fill_holes_below: f64::INFINITY,
                ..Default::default()
            },
        )
        .unwrap();
    assert_eq!((filled.holes, filled.betti[1]), (0, 0));
    check_rings(&filled, &points);
    let hole_area: f64 = plain
        .polygons
        .iter()
        .flat_map(|p| &p.holes)
        .map(|h| -ring_area(h, &points))
        .sum();
    assert!(
        (filled.area - (plain.area + hole_area)).abs() < 1e-9 * filled.area,
        "{} vs {}",
        filled.area,
        plain.area + hole_area
    );
    // Fill only the small ones: the big triangular hole of the "A" (area ≈ 0.025) stays.
    let small = family
        .at_filtered(
            alpha,
            Mode::Regularized,
            &AreaFilter {
                fill_holes_below: 0.01,
                ..Default::default()
            },
        )
        .unwrap();
    assert_eq!(small.holes, 1);
    // Drop regions below an area: only the big ones remain.
    let fin = support::load_points("cgal_fin");
    let family = AlphaShape::new(&fin).unwrap();
    let alpha = Alpha::radius(30.0).unwrap();
    let all = family.at(alpha, Mode::Regularized);
    let big = family
        .at_filtered(
            alpha,
            Mode::Regularized,
            &AreaFilter {
                drop_regions_below: 1000.0,
                ..Default::default()
            },
        )
        .unwrap();
    assert!(big.regions < all.regions && big.regions >= 1);
    for p in &big.polygons {
        assert!(ring_area(&p.exterior, &fin) >= 1000.0);
    }
    check_rings(&big, &fin);
    // General mode refuses.
    assert!(family
        .at_filtered(
            alpha,
            Mode::General,
            &AreaFilter {
                drop_regions_below: 1.0,
                ..Default::default()
            }
        )
        .is_err());
}

fn ring_area(ring: &[u32], points: &[[f64; 2]]) -> f64 {
    let mut s = 0.0;
    for k in 0..ring.len() {
        let (p, q) = (
            points[ring[k] as usize],
            points[ring[(k + 1) % ring.len()] as usize],
        );
        s += p[0] * q[1] - q[0] * p[1];
    }
    s / 2.0
}

#[test]
fn point_queries_match_brute_force() {
    use alphashade::internals::geometry::orientation;
    let mut rng = ChaCha8Rng::seed_from_u64(77);
    for (name, points) in point_sets() {
        let family = AlphaShape::new(&points).unwrap();
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for p in &points {
            for k in 0..2 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        let queries: Vec<[f64; 2]> = (0..400)
            .map(|_| [0; 2].map(|_| 0.0))
            .enumerate()
            .map(|(i, _)| {
                let mut f = |k: usize| {
                    lo[k] - 0.1 * (hi[k] - lo[k]) + 1.2 * (hi[k] - lo[k]) * rng.random::<f64>()
                };
                if i % 10 == 0 {
                    points[i % points.len()]
                } else {
                    [f(0), f(1)]
                } // some on input points
            })
            .collect();
        for r in radii(&family).into_iter().step_by(2) {
            let alpha = Alpha::radius(r).unwrap();
            let shape = family.at(alpha, Mode::Regularized);
            let q = family.query(alpha, Mode::Regularized);
            let hits = q.contains_many(&queries);
            let distances = q.distances_to_boundary(&queries);
            for (k, &p) in queries.iter().enumerate() {
                // Brute force: an interior triangle with p on its closure.
                let inside = shape.triangles.iter().find(|t| {
                    let c = t.map(|i| points[i as usize]);
                    (0..3).all(|j| orientation(c[j], c[(j + 1) % 3], p) >= 0.0)
                });
                assert_eq!(hits[k].is_some(), inside.is_some(), "{name} r={r} p={p:?}");
                if k % 10 == 0 {
                    // On an input point: any of the interior triangles around it will do.
                    assert_eq!(q.contains(p).is_some(), hits[k].is_some());
                } else {
                    assert_eq!(q.contains(p), hits[k]);
                }
                if let (Some(hit), true) = (hits[k], k % 10 != 0) {
                    // The reported polygon holds p: inside its exterior ring, in none of its
                    // holes (even-odd; query points are off the rings almost surely).
                    let poly = &shape.polygons[hit.polygon];
                    assert!(in_ring(&poly.exterior, &points, p), "{name} r={r} p={p:?}");
                    assert!(
                        poly.holes.iter().all(|h| !in_ring(h, &points, p)),
                        "{name} r={r}"
                    );
                }
                let brute = shape
                    .regular_edges
                    .iter()
                    .map(|e| {
                        let (a, b) = (points[e[0] as usize], points[e[1] as usize]);
                        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
                        let s = (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / (dx * dx + dy * dy))
                            .clamp(0.0, 1.0);
                        ((a[0] + s * dx - p[0]).powi(2) + (a[1] + s * dy - p[1]).powi(2)).sqrt()
                    })
                    .fold(f64::INFINITY, f64::min);
                // The same segment, maybe walked the other way: equal to rounding.
                assert!(
                    (distances[k] - brute).abs() <= 1e-12 * brute.max(1e-300)
                        || distances[k] == brute,
                    "{name} r={r} p={p:?}: {} vs {brute}",
                    distances[k]
                );
            }
        }
    }
}

fn in_ring(ring: &[u32], points: &[[f64; 2]], p: [f64; 2]) -> bool {
    let mut inside = false;
    for k in 0..ring.len() {
        let (a, b) = (
            points[ring[k] as usize],
            points[ring[(k + 1) % ring.len()] as usize],
        );
        if (a[1] > p[1]) != (b[1] > p[1])
            && p[0] < a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0])
        {
            inside = !inside;
        }
    }
    inside
}

#[test]
fn persistence_agrees_with_the_betti_curve() {
    for (name, points) in point_sets() {
        let family = AlphaShape::new(&points).unwrap();
        let pairs = family.persistence();
        assert!(
            pairs.iter().all(|p| p.death.is_none_or(|d| p.birth <= d)),
            "{name}: birth after death"
        );
        let curve = alphashade::internals::topology::betti_curve(
            family.triangulation(),
            family.filtration(),
        );
        for &(r, b0, b1) in curve.iter().step_by(curve.len() / 60 + 1) {
            // The classes alive at r: born at or before r, dying after r.
            let alive = |dim: usize| {
                pairs
                    .iter()
                    .filter(|p| p.dimension == dim && p.birth <= r && p.death.is_none_or(|d| d > r))
                    .count()
            };
            assert_eq!((alive(0), alive(1)), (b0, b1), "{name} at r={r}");
        }
    }
}
