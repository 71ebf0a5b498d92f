//! Weighted points: the regular triangulation against CGAL's on the weighted golden sets
//! (`tests/golden/weighted/*__triangulation.json.gz`: hidden points, negative weights,
//! mixed radii, lattices, duplicates, an offset of 10⁶), and against the Delaunay
//! triangulation it must reduce to when every weight is the same, on every golden point set.

mod support;

use std::collections::BTreeSet;

use alphashade::internals::power_radius::WeightedValues;
use alphashade::Triangulation;

fn triangles(t: &Triangulation) -> BTreeSet<[u32; 3]> {
    t.input_triangles().iter().copied().collect()
}

/// Ascending distinct values, merged within the golden's tolerance.
fn distinct(mut values: Vec<f64>, abs_tol: f64) -> Vec<f64> {
    values.sort_by(f64::total_cmp);
    let mut out: Vec<f64> = Vec::new();
    for v in values {
        match out.last() {
            Some(&last) if v - last <= (1e-12 * v.abs().max(last.abs())).max(abs_tol) => {}
            _ => out.push(v),
        }
    }
    out
}

/// Every value of the weighted filtration — triangles, edges, vertices, negative ones
/// included — against the GUDHI/CGAL spectrum goldens (GENERAL: all of them; REGULARIZED:
/// the triangles').
#[test]
fn the_values_are_the_goldens_spectrum() {
    let mut cases = 0;
    for (dataset, golden) in support::weighted_goldens("__spectrum.json.gz") {
        let dataset = dataset.as_str();
        let abs_tol = golden["abs_tol"].as_f64().unwrap_or(0.0);
        let (points, weights) = support::load_weighted(dataset);
        let t = Triangulation::weighted(&points, &weights).unwrap();
        assert_eq!(
            t.hidden_vertices().len() as u64,
            golden["hidden_points"].as_u64().unwrap()
        );
        let v = WeightedValues::new(&t);
        let gold = |mode: &str| -> Vec<f64> {
            golden[mode]["values"]
                .as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect()
        };
        let all: Vec<f64> = [&v.triangle_squared, &v.edge_squared, &v.vertex_squared]
            .into_iter()
            .flatten()
            .copied()
            .collect();
        for (mode, ours) in [
            ("general", distinct(all, abs_tol)),
            ("regularized", distinct(v.triangle_squared.clone(), abs_tol)),
        ] {
            let want = gold(mode);
            assert_eq!(
                ours.len(),
                want.len(),
                "{dataset} {mode}: {} values vs {}",
                ours.len(),
                want.len()
            );
            for (a, b) in ours.iter().zip(&want) {
                let close = support::weighted_close(*a, *b, abs_tol);
                assert!(close, "{dataset} {mode}: {a} vs {b}");
            }
        }
        cases += 1;
    }
    assert!(cases >= 4, "weighted spectrum goldens missing: {cases}");
}

/// Each dimension's values, sorted, against GUDHI's weighted AlphaComplex on the weighted
/// sets (`*__values.json.gz`): attached edges and vertices, hidden points left out.
#[test]
fn the_values_are_gudhis_dimension_by_dimension() {
    let mut cases = 0;
    for (dataset, golden) in support::weighted_goldens("__values.json.gz") {
        let dataset = dataset.as_str();
        let (points, weights) = support::load_weighted(dataset);
        let v = WeightedValues::new(&Triangulation::weighted(&points, &weights).unwrap());
        let mut scale: Vec<f64> = v.triangle_squared.iter().map(|x| x.abs()).collect();
        scale.sort_by(f64::total_cmp);
        let abs_tol = 1e-12 * scale[scale.len() / 2];
        for (dim, ours) in [
            ("0", &v.vertex_squared),
            ("1", &v.edge_squared),
            ("2", &v.triangle_squared),
        ] {
            let mut ours = ours.clone();
            ours.sort_by(f64::total_cmp);
            let want: Vec<f64> = golden["values_squared"][dim]
                .as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect();
            assert_eq!(ours.len(), want.len(), "{dataset} dimension {dim}");
            let far = ours
                .iter()
                .zip(&want)
                .filter(|(a, b)| !support::weighted_close(**a, **b, abs_tol))
                .count();
            assert_eq!(far, 0, "{dataset} dimension {dim}: {far} values differ");
        }
        cases += 1;
    }
    assert!(cases >= 9, "weighted value goldens missing: {cases}");
}

/// Equal weights `w`: every value is the unweighted one minus `w` (to the rounding of each).
#[test]
fn equal_weights_shift_every_value() {
    let points = support::load_points("uniform_1e4");
    let delaunay = Triangulation::new(&points).unwrap();
    let unweighted = alphashade::AlphaShape::from_triangulation(delaunay.clone()).unwrap();
    let f = unweighted.filtration();
    let w = 1e-4;
    let t = Triangulation::weighted(&points, &vec![w; points.len()]).unwrap();
    assert_eq!(t.triangles(), delaunay.triangles());
    assert_eq!(t.edges(), delaunay.edges());
    let v = WeightedValues::new(&t);
    let shifted = |ours: &[f64], theirs: &[f64]| {
        ours.iter()
            .zip(theirs)
            .all(|(a, b)| (a - (b - w)).abs() <= 1e-15 * b.abs().max(w))
    };
    assert!(shifted(&v.triangle_squared, f.triangle_squared()));
    assert!(shifted(&v.edge_squared, f.edge_squared()));
    assert!(v.vertex_squared.iter().all(|&x| x == -w));
}

#[test]
fn the_regular_triangulation_is_cgals_on_every_weighted_golden() {
    let mut cases = 0;
    for (dataset, golden) in support::weighted_goldens("__triangulation.json.gz") {
        let dataset = dataset.as_str();
        let (points, weights) = support::load_weighted(dataset);
        let t = Triangulation::weighted(&points, &weights).unwrap();
        let list = |k: &str| -> Vec<u32> {
            golden[k]
                .as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_u64().unwrap() as u32)
                .collect()
        };
        assert_eq!(
            t.hidden_vertices(),
            &list("hidden")[..],
            "{dataset}: hidden"
        );
        let mut vertices = t.vertex_input().to_vec();
        vertices.sort_unstable();
        assert_eq!(vertices, list("vertices"), "{dataset}: vertices");
        let faces: BTreeSet<[u32; 3]> = golden["faces"]
            .as_array()
            .unwrap()
            .iter()
            .map(|f| {
                let f: Vec<u32> = f
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|v| v.as_u64().unwrap() as u32)
                    .collect();
                [f[0], f[1], f[2]]
            })
            .collect();
        let ours: BTreeSet<[u32; 3]> = t
            .input_triangles()
            .iter()
            .map(|t| {
                let mut s = *t;
                s.sort_unstable();
                s
            })
            .collect();
        assert_eq!(ours.len(), t.triangles().len());
        assert_eq!(ours, faces, "{dataset}: triangles");
        cases += 1;
    }
    assert!(
        cases >= 9,
        "weighted triangulation goldens missing: {cases}"
    );
}

#[test]
fn equal_weights_give_the_delaunay_triangulation_of_every_golden_set() {
    let datasets: BTreeSet<String> = support::shape_cases()
        .into_iter()
        .map(|c| c.dataset)
        .collect();
    assert!(datasets.len() >= 10);
    for dataset in &datasets {
        let points = support::load_points(dataset);
        let delaunay = Triangulation::new(&points).unwrap();
        for weight in [0.0, -3.5, 1e-4] {
            let regular = Triangulation::weighted(&points, &vec![weight; points.len()]).unwrap();
            assert!(regular.hidden_vertices().is_empty(), "{dataset} w={weight}");
            assert_eq!(
                triangles(&regular),
                triangles(&delaunay),
                "{dataset} w={weight}"
            );
            assert_eq!(regular.edges().len(), delaunay.edges().len(), "{dataset}");
            assert_eq!(
                regular.duplicate_groups(),
                delaunay.duplicate_groups(),
                "{dataset}"
            );
            assert_eq!(regular.dimension(), delaunay.dimension(), "{dataset}");
            assert_eq!(
                regular.weights().map(|w| w.len()),
                Some(delaunay.unique_points())
            );
        }
    }
}

/// A lattice with two weights in a checkerboard: light points hidden where the heavy
/// disks cover them (and the triangulation still tiles the hull), none where they don't.
#[test]
fn a_checkerboard_of_two_weights() {
    let mut points = Vec::new();
    let mut heavy = Vec::new();
    for i in 0..20 {
        for j in 0..20 {
            points.push([f64::from(i), f64::from(j)]);
            heavy.push((i + j) % 2 == 0);
        }
    }
    for (light, want_hidden) in [(0.0, false), (-1.5, true)] {
        let weights: Vec<f64> = heavy.iter().map(|&h| if h { 0.5 } else { light }).collect();
        let t = Triangulation::weighted(&points, &weights).unwrap();
        let area: f64 = t.triangle_areas().iter().sum();
        assert_eq!(area, 19.0 * 19.0, "light {light}");
        let hidden = t.hidden_vertices();
        assert_eq!(!hidden.is_empty(), want_hidden, "light {light}");
        assert!(hidden.iter().all(|&i| !heavy[i as usize]));
    }
}

/// The weighted shapes at every golden A, both modes — one α at a time, and all of a set's
/// α in one batch — against CGAL's and GUDHI's (hidden points, duplicates with different
/// weights, negative A, values exactly −1 and −2 included).
#[test]
fn weighted_shapes_are_the_goldens_one_alpha_and_many() {
    use alphashade::{Alpha, AlphaShape};
    use std::collections::BTreeMap;
    let cases = support::weighted_shape_cases();
    let mut by_set: BTreeMap<String, Vec<_>> = BTreeMap::new();
    for case in &cases {
        by_set
            .entry(case.3["data_file"].as_str().unwrap().to_string())
            .or_default()
            .push(case);
    }
    for set in by_set.values() {
        let (points, weights) = support::golden_data(&set[0].3);
        let family = AlphaShape::weighted(&points, &weights).unwrap();
        let alphas: Vec<Alpha> = set.iter().map(|c| Alpha::squared(c.1).unwrap()).collect();
        let batch = family.batch(&alphas);
        let curve = family.betti_curve_squared();
        for (name, a, mode, g) in set.iter().copied() {
            let alpha = Alpha::squared(*a).unwrap();
            let shape = family.at(alpha, *mode);
            let d = support::shape_diffs(&shape, family.triangulation(), &points, g);
            assert!(d.is_empty(), "{name}: {}", d.join("; "));
            assert_eq!(batch.at(alpha, *mode), shape, "{name}: batch");
            if *mode == alphashade::Mode::General {
                // The Betti curve in A: its row at the last value up to A (none: empty).
                let row = curve.iter().rev().find(|row| row.0 <= *a);
                let betti = row.map_or([0, 0], |row| [row.1, row.2]);
                let want: Vec<usize> = serde_json::from_value(g["betti"].clone()).unwrap();
                assert_eq!(betti[..], want[..], "{name}: Betti curve");
            }
        }
    }
    let sentinels = cases
        .iter()
        .filter(|c| c.0.starts_with("square_sentinels_w"))
        .count();
    assert!(
        cases.len() >= 90 && sentinels >= 8,
        "weighted shape goldens missing: {}",
        cases.len()
    );
}

/// Spectrum (every value, negative ones included), persistence and optimal α in A units
/// against the weighted spectrum goldens.
#[test]
fn weighted_spectrum_persistence_and_optimal_are_the_goldens() {
    use alphashade::{AlphaShape, Mode};
    let mut cases = 0;
    for (dataset, golden) in support::weighted_goldens("__spectrum.json.gz") {
        let abs_tol = golden["abs_tol"].as_f64().unwrap_or(0.0);
        let close = |a: f64, b: f64| support::weighted_close(a, b, abs_tol);
        let (points, weights) = support::golden_data(&golden);
        let family = AlphaShape::weighted(&points, &weights).unwrap();
        for (mode, key) in [
            (Mode::General, "general"),
            (Mode::Regularized, "regularized"),
        ] {
            let ours = distinct(family.spectrum_squared(mode), abs_tol);
            let want = distinct(
                golden[key]["values"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|x| x.as_f64().unwrap())
                    .collect(),
                abs_tol,
            );
            assert_eq!(ours.len(), want.len(), "{dataset} {key}");
            assert!(
                ours.iter().zip(&want).all(|(a, b)| close(*a, *b)),
                "{dataset} {key}"
            );
        }
        for dim in [0usize, 1] {
            let ours: Vec<(f64, f64)> = family
                .persistence_squared()
                .iter()
                .filter(|p| p.dimension == dim)
                .map(|p| (p.birth, p.death.unwrap_or(f64::INFINITY)))
                .collect();
            let want = support::golden_pairs(&golden, dim);
            assert!(
                support::weighted_pairs_equal(ours.clone(), want.clone(), abs_tol),
                "{dataset} H{dim}: {ours:?} vs {want:?}"
            );
        }
        let optimal = family.optimal_alpha();
        for (ours, key) in [
            (optimal.all_points, "all_points"),
            (optimal.one_region, "one_region"),
        ] {
            let want = golden["optimal"][key].as_f64();
            match (ours, want) {
                (Some(a), Some(b)) => assert!(close(a.as_squared(), b), "{dataset} {key}"),
                (None, None) => {}
                other => panic!("{dataset} {key}: {other:?}"),
            }
        }
        cases += 1;
    }
    assert!(cases >= 4, "weighted spectrum goldens missing: {cases}");
}

/// Equal weights `w` reproduce every unweighted golden shape at A = r² − w, in both
/// modes: w = 0 (the weighted path itself) at every golden radius, and w = −r² at one
/// radius a set (A = 2r² is exact, so every comparison with the exact values is the
/// unweighted one).
#[test]
fn equal_weights_reproduce_the_unweighted_goldens() {
    use alphashade::{Alpha, AlphaShape};
    use std::collections::BTreeMap;
    let mut by_set: BTreeMap<String, Vec<support::ShapeCase>> = BTreeMap::new();
    for case in support::shape_cases() {
        by_set.entry(case.dataset.clone()).or_default().push(case);
    }
    for (dataset, cases) in &by_set {
        let points = support::load_points(dataset);
        let check = |family: &AlphaShape, case: &support::ShapeCase, w: f64| {
            let r2 = Alpha::radius(case.radius).unwrap().as_squared();
            let shape = family.at(Alpha::squared(r2 - w).unwrap(), case.mode);
            let d = support::shape_diffs(&shape, family.triangulation(), &points, &case.golden);
            assert!(d.is_empty(), "{} w={w}: {}", case.name, d.join("; "));
        };
        let zero = AlphaShape::weighted(&points, &vec![0.0; points.len()]).unwrap();
        cases.iter().for_each(|case| check(&zero, case, 0.0));
        let finite = cases
            .iter()
            .find(|c| c.radius > 0.0 && c.radius.is_finite());
        if let Some(case) = finite {
            let w = -Alpha::radius(case.radius).unwrap().as_squared();
            let shifted = AlphaShape::weighted(&points, &vec![w; points.len()]).unwrap();
            check(&shifted, case, w);
        }
    }
}

/// Several α at once (the batch's radius steps) give the shapes of one α at a time, negative
/// A included: no unweighted vertex is in below 0, weighted ones from their own values on.
#[test]
fn a_batch_at_negative_a_is_one_alpha_at_a_time() {
    use alphashade::{Alpha, AlphaShape, Mode};
    let points = alphashade::generate::uniform(400, 8);
    let weights: Vec<f64> = (0..400).map(|i| (i % 5) as f64 * 1e-3 - 2e-3).collect();
    let alphas: Vec<Alpha> = [-3e-3, -1e-3, -1e-12, 0.0, 5e-4, 2e-3]
        .iter()
        .map(|&a| Alpha::squared(a).unwrap())
        .collect();
    for family in [
        AlphaShape::new(&points).unwrap(),
        AlphaShape::weighted(&points, &weights).unwrap(),
    ] {
        let batch = family.batch(&alphas);
        for &alpha in &alphas {
            for mode in [Mode::General, Mode::Regularized] {
                let one = family.at(alpha, mode);
                assert_eq!(
                    batch.at(alpha, mode),
                    one,
                    "{} {mode:?}",
                    alpha.as_squared()
                );
                if !family.is_weighted() && alpha.as_squared() < 0.0 {
                    assert!(one.singular_vertices.is_empty() && one.betti == [0, 0]);
                }
            }
        }
    }
}

/// Weights far apart enough to overflow an edge's value are refused, not left out of every
/// shape.
#[test]
fn values_beyond_the_doubles_are_refused() {
    let e = alphashade::AlphaShape::weighted(&[[0.0, 0.0], [1.0, 0.0]], &[0.0, 1e200]).unwrap_err();
    assert!(e.to_string().contains("scale the weights"), "{e}");
}
