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

/// The `x y w` lines of `tests/data/weighted/<name>.txt` (a header line skipped).
fn load_weighted(name: &str) -> (Vec<[f64; 2]>, Vec<f64>) {
    let text = std::fs::read_to_string(support::data_path(&format!("weighted/{name}"))).unwrap();
    let (mut points, mut weights) = (Vec::new(), Vec::new());
    for line in text.lines() {
        let Ok(v) = line
            .split_whitespace()
            .map(str::parse)
            .collect::<Result<Vec<f64>, _>>()
        else {
            assert!(points.is_empty(), "{name}: {line}");
            continue;
        };
        points.push([v[0], v[1]]);
        weights.push(v[2]);
    }
    (points, weights)
}

/// The weighted goldens named `<dataset><suffix>`, as (dataset, document).
fn weighted_goldens(suffix: &str) -> Vec<(String, serde_json::Value)> {
    let dir = support::root().join("golden/weighted");
    let mut out: Vec<(String, serde_json::Value)> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|entry| {
            let path = entry.ok()?.path();
            let dataset = path
                .file_name()?
                .to_str()?
                .strip_suffix(suffix)?
                .to_string();
            Some((dataset, support::read_gz_json(&path)))
        })
        .collect();
    out.sort_by(|a, b| a.0.cmp(&b.0));
    out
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
    for (dataset, golden) in weighted_goldens("__spectrum.json.gz") {
        let dataset = dataset.as_str();
        let abs_tol = golden["abs_tol"].as_f64().unwrap_or(0.0);
        let (points, weights) = load_weighted(dataset);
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
                let close = (a - b).abs() <= (1e-9 * a.abs().max(b.abs())).max(abs_tol);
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
    for (dataset, golden) in weighted_goldens("__values.json.gz") {
        let dataset = dataset.as_str();
        let (points, weights) = load_weighted(dataset);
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
                .filter(|(a, b)| (*a - *b).abs() > (1e-9 * a.abs().max(b.abs())).max(abs_tol))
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
    for (dataset, golden) in weighted_goldens("__triangulation.json.gz") {
        let dataset = dataset.as_str();
        let (points, weights) = load_weighted(dataset);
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
