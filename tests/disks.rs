//! The union of disks (inclusion–exclusion over the α-complex) against closed forms for two
//! and three disks, an independent exact computation from the union's boundary arcs
//! (brute force over all pairs, no complex), and a seeded Monte-Carlo count within its
//! stated error — of equal disks, and of weighted points' disks of squared radii w + A
//! (over the weighted α-complex).

use std::f64::consts::PI;

use alphashade::{Alpha, AlphaShape, DiskUnion};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn union(points: &[[f64; 2]], r: f64) -> DiskUnion {
    AlphaShape::new(points)
        .unwrap()
        .union_of_disks(Alpha::radius(r).unwrap())
}

fn close(a: f64, b: f64, tolerance: f64) -> bool {
    (a - b).abs() <= tolerance * b.abs().max(1.0)
}

/// Area and perimeter of the union from its boundary: on every circle, the arcs outside
/// every other disk (all pairs, O(n²)), integrated with Green's theorem. Independent of the
/// triangulation and of inclusion–exclusion.
fn boundary_arcs_oracle(points: &[[f64; 2]], r: f64) -> (f64, f64) {
    discs_boundary_oracle(&points.iter().map(|&p| (p, r)).collect::<Vec<_>>())
}

/// [`boundary_arcs_oracle`] for discs of any radii (`(centre, radius)`; of identical
/// centres the largest counts).
fn discs_boundary_oracle(discs: &[([f64; 2], f64)]) -> (f64, f64) {
    let mut unique: Vec<([f64; 2], f64)> = discs.to_vec();
    unique.sort_by(|a, b| (a.0, -a.1).partial_cmp(&(b.0, -b.1)).unwrap());
    unique.dedup_by(|later, first| later.0 == first.0);
    // Green's theorem is origin-free; a nearby origin keeps its terms from cancelling.
    let origin = unique[0].0;
    for (p, _) in &mut unique {
        *p = [p[0] - origin[0], p[1] - origin[1]];
    }
    let (mut area, mut perimeter) = (0.0, 0.0);
    for (i, &(c, r)) in unique.iter().enumerate() {
        // Covered angular intervals on circle i, in [0, 2π).
        let mut covered: Vec<(f64, f64)> = Vec::new();
        let mut swallowed = false;
        for (j, &(o, other)) in unique.iter().enumerate() {
            if i == j {
                continue;
            }
            let d = (o[0] - c[0]).hypot(o[1] - c[1]);
            if d >= r + other || d <= r - other {
                continue; // apart, or disc j inside disc i: none of circle i covered
            }
            if d <= other - r {
                swallowed = true; // circle i inside disc j
                break;
            }
            let phi = (o[1] - c[1]).atan2(o[0] - c[0]).rem_euclid(2.0 * PI);
            // (d² + r² − other²) / 2dr, exactly d / 2r for equal radii (tangent discs are
            // ill-conditioned: acos near 1).
            let h = (d / (2.0 * r) + (r - other) * (r + other) / (2.0 * d * r)).acos();
            let (lo, hi) = (phi - h, phi + h);
            if lo < 0.0 {
                covered.push((lo + 2.0 * PI, 2.0 * PI));
                covered.push((0.0, hi));
            } else if hi > 2.0 * PI {
                covered.push((lo, 2.0 * PI));
                covered.push((0.0, hi - 2.0 * PI));
            } else {
                covered.push((lo, hi));
            }
        }
        if swallowed {
            continue;
        }
        covered.sort_by(|a, b| a.partial_cmp(b).unwrap());
        let mut free = Vec::new();
        let mut at = 0.0;
        for (lo, hi) in covered {
            if lo > at {
                free.push((at, lo));
            }
            at = f64::max(at, hi);
        }
        if at < 2.0 * PI {
            free.push((at, 2.0 * PI));
        }
        for (t1, t2) in free {
            area += 0.5
                * (r * r * (t2 - t1) + r * c[0] * (t2.sin() - t1.sin())
                    - r * c[1] * (t2.cos() - t1.cos()));
            perimeter += r * (t2 - t1);
        }
    }
    (area, perimeter)
}

#[test]
fn two_disks_match_the_lens_formula_at_every_distance() {
    let r = 1.0;
    for d in [0.0, 1e-9, 0.3, 1.0, 1.7, 1.999_999, 2.0, 2.5] {
        let u = union(&[[0.0, 0.0], [d, 0.0]], r);
        let (area, perimeter) = if d == 0.0 {
            (PI, 2.0 * PI)
        } else if d >= 2.0 * r {
            (2.0 * PI, 4.0 * PI)
        } else {
            let h = (d / 2.0).acos();
            let lens = 2.0 * h - 2.0 * h.sin() * h.cos();
            (2.0 * PI - lens, 2.0 * (2.0 * PI - 2.0 * h))
        };
        assert!(close(u.area, area, 1e-14), "d={d}: {} vs {area}", u.area);
        assert!(close(u.perimeter, perimeter, 1e-14), "d={d}");
    }
}

#[test]
fn three_disks_through_each_others_centres() {
    // Each disk passes through the two other centres: the union's area is (3π/2 + √3)s²
    // and its boundary is three half circles.
    for s in [1.0, 0.001, 1234.5] {
        let points = [[0.0, 0.0], [s, 0.0], [s / 2.0, s * 3f64.sqrt() / 2.0]];
        let u = union(&points, s);
        assert_eq!((u.vertices, u.edges, u.triangles), (3, 3, 1));
        assert!(
            close(u.area, (1.5 * PI + 3f64.sqrt()) * s * s, 1e-13),
            "{s}"
        );
        assert!(close(u.perimeter, 3.0 * PI * s, 1e-13), "{s}");
    }
}

#[test]
fn three_disks_of_an_obtuse_triangle_before_and_after_its_circumradius() {
    // The triangle enters the complex at its circumradius; on both sides of it the formula
    // must agree with the boundary arcs (the pair terms alone are exact below it).
    let points = [[0.0, 0.0], [4.0, 0.0], [2.0, 0.6]];
    let circumradius = AlphaShape::new(&points)
        .unwrap()
        .filtration()
        .triangle_squared()[0]
        .sqrt();
    for r in [
        1.5,
        2.0,
        circumradius * (1.0 - 1e-9),
        circumradius,
        circumradius * 1.01,
        5.0,
    ] {
        let u = union(&points, r);
        let (area, perimeter) = boundary_arcs_oracle(&points, r);
        assert!(close(u.area, area, 1e-12), "r={r}: {} vs {area}", u.area);
        assert!(close(u.perimeter, perimeter, 1e-12), "r={r}");
    }
}

#[test]
fn seeded_sets_match_the_boundary_arcs_at_every_scale() {
    let exact_grid: Vec<[f64; 2]> = (0..144)
        .map(|i| [(i % 12) as f64 / 11.0, (i / 12) as f64 / 11.0])
        .collect();
    let collinear: Vec<[f64; 2]> = (0..50).map(|i| [i as f64 * 0.02, 0.5]).collect();
    let mut with_duplicates = alphashade::generate::uniform(150, 9);
    with_duplicates.extend_from_slice(&with_duplicates.clone()[..40]);
    let far = alphashade::generate::uniform(200, 4)
        .into_iter()
        .map(|[x, y]| [x + 1e6, y - 3e6])
        .collect::<Vec<_>>();
    let sets = [
        ("uniform", alphashade::generate::uniform(300, 1)),
        ("clusters", alphashade::generate::clusters(300, 4, 0.08, 2)),
        ("annulus", alphashade::generate::annulus(300, 0.5, 1.0, 3)),
        ("exact_grid", exact_grid),
        ("collinear", collinear),
        ("duplicates", with_duplicates),
        ("far_from_origin", far),
    ];
    for (name, points) in &sets {
        for r in [
            0.004,
            0.02,
            0.0455,
            1.0 / 22.0,
            2f64.sqrt() / 22.0,
            0.08,
            0.2,
            0.7,
            3.0,
        ] {
            let u = union(points, r);
            let (area, perimeter) = boundary_arcs_oracle(points, r);
            // Relative to the disks' total size: inclusion–exclusion cancels large sums.
            let scale_area = u.vertices as f64 * PI * r * r;
            let scale_length = u.vertices as f64 * 2.0 * PI * r;
            assert!(
                (u.area - area).abs() <= 1e-9 * scale_area,
                "{name} r={r}: {} vs {area}",
                u.area
            );
            assert!(
                (u.perimeter - perimeter).abs() <= 1e-9 * scale_length,
                "{name} r={r}: {} vs {perimeter}",
                u.perimeter
            );
        }
    }
}

#[test]
fn monte_carlo_count_agrees_within_its_error() {
    let points = alphashade::generate::clusters(60, 3, 0.1, 7);
    let r = 0.05;
    let u = union(&points, r);
    let (mut lo, mut hi) = ([f64::MAX; 2], [f64::MIN; 2]);
    for p in &points {
        for k in 0..2 {
            lo[k] = lo[k].min(p[k] - r);
            hi[k] = hi[k].max(p[k] + r);
        }
    }
    let box_area = (hi[0] - lo[0]) * (hi[1] - lo[1]);
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let samples = 200_000;
    let inside = (0..samples)
        .filter(|_| {
            let q = [
                rng.random_range(lo[0]..hi[0]),
                rng.random_range(lo[1]..hi[1]),
            ];
            points
                .iter()
                .any(|p| (p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) <= r * r)
        })
        .count();
    let p = inside as f64 / samples as f64;
    let estimate = p * box_area;
    let standard_error = box_area * (p * (1.0 - p) / samples as f64).sqrt();
    // Five standard errors: a seeded draw, so this is a fixed check, not a flaky one.
    assert!(
        (u.area - estimate).abs() <= 5.0 * standard_error,
        "{} vs {estimate} ± {standard_error}",
        u.area
    );
}

/// The discs of weighted points at A (squared radii w + A; none where that is negative).
fn weighted_discs(points: &[[f64; 2]], weights: &[f64], a: f64) -> Vec<([f64; 2], f64)> {
    points
        .iter()
        .zip(weights)
        .filter(|(_, &w)| w + a > 0.0)
        .map(|(&p, &w)| (p, (w + a).sqrt()))
        .collect()
}

/// Weighted discs against their boundary arcs: random weights (many points hidden), mixed
/// radii, tiny points in big discs, negative weights, at A from below 0 to past the hull.
#[test]
fn weighted_discs_match_the_boundary_arcs() {
    let mut rng = ChaCha8Rng::seed_from_u64(29);
    let points = alphashade::generate::uniform(300, 5);
    let spacing2 = 1.0 / 300.0;
    let random: Vec<f64> = (0..300)
        .map(|_| spacing2 * rng.random_range(-1.0..3.0))
        .collect();
    let mixed: Vec<f64> = (0..300)
        .map(|_| match rng.random_bool(0.1) {
            true => rng.random_range(0.03f64..0.1).powi(2),
            false => 0.0,
        })
        .collect();
    let negative: Vec<f64> = random.iter().map(|w| w - 3.0 * spacing2).collect();
    for (name, weights) in [
        ("random", &random),
        ("mixed", &mixed),
        ("negative", &negative),
    ] {
        let family = AlphaShape::weighted(&points, weights).unwrap();
        assert!(!family.triangulation().hidden_vertices().is_empty() || name == "mixed");
        for a in [
            -0.5 * spacing2,
            0.0,
            0.3 * spacing2,
            spacing2,
            4.0 * spacing2,
            0.05,
            0.5,
        ] {
            let u = family.union_of_disks(Alpha::squared(a).unwrap());
            let discs = weighted_discs(&points, weights, a);
            if discs.is_empty() {
                assert_eq!(
                    (u.area, u.perimeter, u.vertices),
                    (0.0, 0.0, 0),
                    "{name} A={a}"
                );
                continue;
            }
            let (area, perimeter) = discs_boundary_oracle(&discs);
            let scale_area: f64 = discs.iter().map(|d| PI * d.1 * d.1).sum();
            let scale_length: f64 = discs.iter().map(|d| 2.0 * PI * d.1).sum();
            assert!(
                (u.area - area).abs() <= 1e-9 * scale_area,
                "{name} A={a}: {} vs {area}",
                u.area
            );
            assert!(
                (u.perimeter - perimeter).abs() <= 1e-9 * scale_length,
                "{name} A={a}: {} vs {perimeter}",
                u.perimeter
            );
        }
    }
}

/// Three discs in a row, each meeting its neighbours only: three discs less two lenses;
/// and equal weights give the equal discs' union.
#[test]
fn weighted_discs_in_closed_form_and_under_equal_weights() {
    let points = [[0.0, 0.0], [3.0, 0.0], [6.5, 0.0]];
    let weights = [3.0, 4.0, 2.0];
    let a = 1.0; // radii 2, √5, √3
    let u = AlphaShape::weighted(&points, &weights)
        .unwrap()
        .union_of_disks(Alpha::squared(a).unwrap());
    let r = [2.0f64, 5f64.sqrt(), 3f64.sqrt()];
    let lens = |d: f64, p: f64, q: f64| {
        let h = |r: f64, o: f64| ((d * d + r * r - o * o) / (2.0 * d * r)).acos();
        let segment = |r: f64, h: f64| 0.5 * r * r * (2.0 * h - (2.0 * h).sin());
        let (hp, hq) = (h(p, q), h(q, p));
        (segment(p, hp) + segment(q, hq), 2.0 * (hp * p + hq * q))
    };
    let (l1, a1) = lens(3.0, r[0], r[1]);
    let (l2, a2) = lens(3.5, r[1], r[2]);
    let discs: f64 = r.iter().map(|r| PI * r * r).sum();
    let circles: f64 = r.iter().map(|r| 2.0 * PI * r).sum();
    assert!((u.area - (discs - l1 - l2)).abs() < 1e-13, "{u:?}");
    assert!((u.perimeter - (circles - a1 - a2)).abs() < 1e-13, "{u:?}");
    assert_eq!((u.vertices, u.edges, u.triangles), (3, 2, 0));
    // Equal weights w at A: the equal discs of radius √(w + A).
    let points = alphashade::generate::clusters(400, 4, 0.08, 3);
    let family = AlphaShape::weighted(&points, &vec![0.0004; 400]).unwrap();
    for a in [0.0, 0.0005, 0.002] {
        let weighted = family.union_of_disks(Alpha::squared(a).unwrap());
        let equal = union(&points, (0.0004f64 + a).sqrt());
        assert_eq!(
            (weighted.edges, weighted.triangles),
            (equal.edges, equal.triangles),
            "A={a}"
        );
        assert!(
            close(weighted.area, equal.area, 1e-12)
                && close(weighted.perimeter, equal.perimeter, 1e-12)
        );
    }
}

/// A disc shrunk to its centre (A = −w) beside a disc it touches: no lens, no NaN.
#[test]
fn a_disc_of_radius_zero() {
    let family = AlphaShape::weighted(&[[0.0, 0.0], [1.0, 0.0]], &[0.0, 1.0]).unwrap();
    let u = family.union_of_disks(Alpha::squared(0.0).unwrap());
    assert_eq!(u.edges, 1);
    assert!(
        (u.area - PI).abs() < 1e-15 && (u.perimeter - 2.0 * PI).abs() < 1e-15,
        "{u:?}"
    );
}

#[test]
fn tiny_and_huge_radii() {
    let points = alphashade::generate::uniform(500, 3);
    let u = union(&points, 1e-6);
    assert_eq!(u.edges, 0);
    assert!(close(u.area, 500.0 * PI * 1e-12, 1e-12));
    // One enormous disk-union: nearly one disk of radius R, centred in the square.
    let big = union(&points, 1e4);
    assert_eq!(
        big.triangles,
        AlphaShape::new(&points)
            .unwrap()
            .triangulation()
            .triangles()
            .len()
    );
    assert!(big.area > PI * 1e8 && big.area < PI * (1e4 + 1.0f64).powi(2));
    let plane = union(&points, f64::INFINITY);
    assert_eq!((plane.area, plane.perimeter), (f64::INFINITY, 0.0));
}
