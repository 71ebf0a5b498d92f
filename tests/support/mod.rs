//! Shared by the cross-crate tests: the golden cases copied from the CGAL/GUDHI oracle
//! (see `golden/PROVENANCE.md`) and exact comparisons against them.
#![allow(dead_code)]

use std::collections::BTreeSet;
use std::io::Read;
use std::path::{Path, PathBuf};

use alphashade::{Alpha, AlphaShape, Mode, Shape, Triangulation};
use serde_json::Value;

/// The workspace's `tests/` folder (these helpers are shared by crates at several depths).
pub fn root() -> PathBuf {
    let mut dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    while !dir.join("tests/golden").is_dir() {
        assert!(
            dir.pop(),
            "tests/golden not found above {}",
            env!("CARGO_MANIFEST_DIR")
        );
    }
    dir.join("tests")
}

/// Whether a missing GPU adapter is a failure (`ALPHASHADE_REQUIRE_GPU=1`, as in CI).
pub fn gpu_required() -> bool {
    std::env::var("ALPHASHADE_REQUIRE_GPU").is_ok_and(|v| v == "1")
}

pub fn data_path(dataset: &str) -> PathBuf {
    root().join("data").join(format!("{dataset}.txt"))
}

pub fn load_points(dataset: &str) -> Vec<[f64; 2]> {
    alphashade::io::read::read_points_file(data_path(dataset)).expect("golden data set reads")
}

pub fn read_gz_json(path: &Path) -> Value {
    let mut s = String::new();
    flate2::read::GzDecoder::new(std::fs::File::open(path).expect("golden exists"))
        .read_to_string(&mut s)
        .expect("golden is gzip");
    serde_json::from_str(&s).expect("golden is json")
}

/// One golden shape case.
pub struct ShapeCase {
    pub name: String,
    pub dataset: String,
    pub radius: f64,
    pub mode: Mode,
    pub golden: Value,
}

/// Every `<dataset>__R<R>__<mode>.json.gz`, sorted by name.
pub fn shape_cases() -> Vec<ShapeCase> {
    let mut out: Vec<ShapeCase> = std::fs::read_dir(root().join("golden"))
        .expect("tests/golden")
        .filter_map(|e| {
            let p = e.ok()?.path();
            let name = p
                .file_name()?
                .to_str()?
                .strip_suffix(".json.gz")?
                .to_string();
            if name.ends_with("__spectrum") {
                return None;
            }
            let golden = read_gz_json(&p);
            Some(ShapeCase {
                dataset: golden["dataset"].as_str()?.to_string(),
                radius: golden["R"].as_f64()?,
                mode: golden["mode"].as_str()?.parse().ok()?,
                name,
                golden,
            })
        })
        .collect();
    out.sort_by(|a, b| a.name.cmp(&b.name));
    assert!(out.len() >= 68, "golden cases missing: {}", out.len());
    out
}

/// A golden case's points, their family and the shape at the case's α, the shape checked
/// against the golden first.
pub fn golden_shape(case: &ShapeCase) -> (Vec<[f64; 2]>, AlphaShape, Shape) {
    let points = load_points(&case.dataset);
    let family = AlphaShape::new(&points).unwrap();
    let shape = family.at(Alpha::radius(case.radius).unwrap(), case.mode);
    let d = shape_diffs(&shape, family.triangulation(), &points, &case.golden);
    assert!(d.is_empty(), "{}: {}", case.name, d.join("; "));
    (points, family, shape)
}

/// The sizes of the α lists a run is tested with: where its strategy changes (one α; from
/// five the command line makes them as one batch; past sixteen a batch's steps are found by
/// bisection).
pub const SEVERAL: [usize; 4] = [2, 5, 11, 20];

/// `n` distinct radii for one run: every golden radius the size allows, the rest geometric
/// means of neighbouring values of `spectrum` (away from every tie), with 0 and ∞ from 16
/// on; unsorted (from the middle outwards).
pub fn several_radii(golden: &[f64], spectrum: &[f64], n: usize) -> Vec<f64> {
    let mut radii: Vec<f64> = golden.iter().copied().take(n).collect();
    if n >= 16 {
        radii.extend([0.0, f64::INFINITY]);
    }
    let between = (1..=24).filter_map(|k| {
        let i = k * spectrum.len() / 25;
        (i >= 1 && i < spectrum.len()).then(|| (spectrum[i - 1] * spectrum[i]).sqrt())
    });
    let mut fill = between.chain((1..).map(|k| k as f64 * 1e3));
    while radii.len() < n {
        let r = fill.next().unwrap();
        if !radii.contains(&r) {
            radii.push(r);
        }
    }
    radii.truncate(n);
    radii.sort_by(f64::total_cmp);
    let mid = radii.len() / 2;
    (0..radii.len())
        .map(|k| {
            if k % 2 == 0 {
                radii[mid + k / 2]
            } else {
                radii[mid - k.div_ceil(2)]
            }
        })
        .collect()
}

/// Every `<dataset>__spectrum.json.gz`.
pub fn spectrum_cases() -> Vec<(String, Value)> {
    let mut out: Vec<(String, Value)> = std::fs::read_dir(root().join("golden"))
        .expect("tests/golden")
        .filter_map(|e| {
            let p = e.ok()?.path();
            let name = p
                .file_name()?
                .to_str()?
                .strip_suffix("__spectrum.json.gz")?
                .to_string();
            Some((name, read_gz_json(&p)))
        })
        .collect();
    out.sort_by(|a, b| a.0.cmp(&b.0));
    assert!(out.len() >= 12);
    out
}

fn index_set(v: &Value, arity: usize) -> BTreeSet<Vec<u64>> {
    v.as_array()
        .map(|a| {
            a.iter()
                .map(|x| {
                    let mut t: Vec<u64> = match x {
                        Value::Array(items) => items.iter().filter_map(Value::as_u64).collect(),
                        other => other.as_u64().into_iter().collect(),
                    };
                    assert_eq!(t.len(), arity);
                    t.sort_unstable();
                    t
                })
                .collect()
        })
        .unwrap_or_default()
}

fn ours_set<const N: usize>(items: &[[u32; N]]) -> (BTreeSet<Vec<u64>>, usize) {
    let set: BTreeSet<Vec<u64>> = items
        .iter()
        .map(|t| {
            let mut v: Vec<u64> = t.iter().map(|&i| i as u64).collect();
            v.sort_unstable();
            v
        })
        .collect();
    (set, items.len())
}

fn rel_close(a: f64, b: f64, rel: f64) -> bool {
    a == b || (a - b).abs() <= rel * a.abs().max(b.abs())
}

fn twice_signed_area(ring: &[u32], points: &[[f64; 2]]) -> f64 {
    // Relative to the first vertex, so offsets such as 1e6 do not cancel the sum away.
    let o = points[ring[0] as usize];
    let mut sum = alphashade::internals::measure::CompensatedSum::default();
    for k in 0..ring.len() {
        let p = points[ring[k] as usize];
        let q = points[ring[(k + 1) % ring.len()] as usize];
        sum.add((p[0] - o[0]) * (q[1] - o[1]) - (q[0] - o[0]) * (p[1] - o[1]));
    }
    sum.value()
}

/// Every difference between `shape` and the golden case (empty: identical).
pub fn shape_diffs(
    shape: &Shape,
    triangulation: &Triangulation,
    points: &[[f64; 2]],
    g: &Value,
) -> Vec<String> {
    // Distinct positions: a weighted triangulation's hidden points are not vertices.
    let hidden = triangulation.hidden_vertices();
    let (unique, duplicates) = (
        triangulation.unique_points() + hidden.len(),
        triangulation.duplicate_groups(),
    );
    let mut d = Vec::new();
    let golden_usize = |k: &str| g[k].as_u64().map(|v| v as usize);
    if Some(points.len()) != golden_usize("input_points") {
        d.push(format!(
            "input_points {} vs {}",
            points.len(),
            g["input_points"]
        ));
    }
    if Some(unique) != golden_usize("unique_points") {
        d.push(format!("unique_points {unique} vs {}", g["unique_points"]));
    }
    let dup_golden: BTreeSet<Vec<u64>> = g["duplicates"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| {
            x.as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_u64().unwrap())
                .collect()
        })
        .collect();
    let dup_ours: BTreeSet<Vec<u64>> = duplicates
        .iter()
        .map(|x| x.iter().map(|&v| v as u64).collect())
        .collect();
    if dup_golden != dup_ours || dup_ours.len() != duplicates.len() {
        d.push(format!(
            "duplicates: {} groups vs {}",
            duplicates.len(),
            dup_golden.len()
        ));
    }
    let mut list = |name: &str, ours: (BTreeSet<Vec<u64>>, usize), arity: usize| {
        let gold = index_set(&g[name], arity);
        if ours.0 != gold || ours.1 != ours.0.len() {
            let missing = gold.difference(&ours.0).count();
            let extra = ours.0.difference(&gold).count();
            d.push(format!(
                "{name}: ours {} (distinct {}) golden {}: missing {missing} extra {extra}, e.g. missing {:?} extra {:?}",
                ours.1,
                ours.0.len(),
                gold.len(),
                gold.difference(&ours.0).next(),
                ours.0.difference(&gold).next()
            ));
        }
    };
    list("triangles", ours_set(&shape.triangles), 3);
    list("regular_edges", ours_set(&shape.regular_edges), 2);
    list("singular_edges", ours_set(&shape.singular_edges), 2);
    let sv: Vec<[u32; 1]> = shape.singular_vertices.iter().map(|&v| [v]).collect();
    list("singular_vertices", ours_set(&sv), 1);
    if g["weighted"].as_bool() == Some(true) {
        let hv: Vec<[u32; 1]> = hidden.iter().map(|&v| [v]).collect();
        list("hidden_vertices", ours_set(&hv), 1);
    }
    for (name, ours) in [("area", shape.area), ("perimeter", shape.perimeter)] {
        let gold = g[name].as_f64().unwrap();
        if !rel_close(ours, gold, 1e-9) {
            d.push(format!("{name} {ours} vs {gold}"));
        }
    }
    if Some(shape.regions) != golden_usize("regions") {
        d.push(format!("regions {} vs {}", shape.regions, g["regions"]));
    }
    let betti: Vec<u64> = g["betti"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_u64().unwrap())
        .collect();
    if betti != [shape.betti[0] as u64, shape.betti[1] as u64] {
        d.push(format!("betti {:?} vs {betti:?}", shape.betti));
    }
    d.extend(polygon_diffs(shape, points, g));
    d
}

/// Rings are closed simple cycles of regular edges, every regular edge used once, exterior
/// counter-clockwise, holes clockwise, one polygon per region, the golden number of holes,
/// and the polygon areas add up to the shape's area.
pub fn polygon_diffs(shape: &Shape, points: &[[f64; 2]], g: &Value) -> Vec<String> {
    let mut d = Vec::new();
    let mut edges: std::collections::HashMap<(u32, u32), usize> = std::collections::HashMap::new();
    for e in &shape.regular_edges {
        *edges.entry((e[0], e[1])).or_default() += 1;
    }
    let mut area = 0.0;
    for p in &shape.polygons {
        for (k, ring) in std::iter::once(&p.exterior).chain(&p.holes).enumerate() {
            let distinct: BTreeSet<u32> = ring.iter().copied().collect();
            if ring.len() < 3 || distinct.len() != ring.len() {
                d.push(format!("ring of {} vertices is not simple", ring.len()));
            }
            for i in 0..ring.len() {
                let e = (ring[i], ring[(i + 1) % ring.len()]);
                match edges.get_mut(&e) {
                    Some(n) if *n > 0 => *n -= 1,
                    _ => d.push(format!(
                        "ring step {e:?} is not an unused regular edge (interior on the left)"
                    )),
                }
            }
            let a2 = twice_signed_area(ring, points);
            if (k == 0) != (a2 > 0.0) {
                d.push(format!("ring {k} has signed area {a2}: wrong orientation"));
            }
            area += a2 / 2.0;
        }
    }
    if edges.values().any(|&n| n != 0) {
        d.push("some regular edges are in no ring".into());
    }
    if Some(shape.polygons.len() as u64) != g["regions"].as_u64() {
        d.push(format!(
            "{} polygons vs {} regions",
            shape.polygons.len(),
            g["regions"]
        ));
    }
    if let Some(h) = g["counts"]["holes"].as_u64() {
        if shape.holes as u64 != h {
            d.push(format!("{} holes vs {h}", shape.holes));
        }
    }
    if !rel_close(area, shape.area, 1e-9)
        && (area - shape.area).abs() > 1e-12 * shape.area.abs().max(1e-300)
    {
        d.push(format!(
            "polygon area {area} vs triangle area {}",
            shape.area
        ));
    }
    d
}

/// Chain-merges values within 1e-12 relative (exactly equal values come out of a formula as
/// neighbouring doubles).
pub fn merge_close(v: &[f64]) -> Vec<f64> {
    let mut out: Vec<f64> = Vec::new();
    let mut prev: Option<f64> = None;
    for &x in v {
        match prev {
            Some(p) if x - p <= 1e-12 * x.abs().max(p.abs()) => {}
            _ => out.push(x),
        }
        prev = Some(x);
    }
    out
}

pub fn values_diff(ours: &[f64], gold: &[f64]) -> Option<String> {
    if ours.windows(2).any(|w| w[1] < w[0]) {
        return Some("values not ascending".into());
    }
    let (a, b) = (merge_close(ours), merge_close(gold));
    if a.len() != b.len() {
        return Some(format!(
            "values: {} merged vs {} merged golden",
            a.len(),
            b.len()
        ));
    }
    let bad = a
        .iter()
        .zip(&b)
        .filter(|(x, y)| !rel_close(**x, **y, 1e-9))
        .count();
    (bad > 0).then(|| format!("values: {bad} differ beyond 1e-9"))
}

/// Multiset comparison of persistence pairs `(birth, death)` (death ∞ = essential); zero-
/// length pairs dropped, pairs within 1e-9 of the diagonal tolerated when unmatched.
pub fn pairs_diff(ours: &[(f64, f64)], gold: &[(f64, f64)]) -> Option<String> {
    let keep = |p: &&(f64, f64)| p.1.is_infinite() || p.1 - p.0 > 1e-12 * p.0.abs().max(p.1.abs());
    let near_diag =
        |p: &(f64, f64)| p.1.is_finite() && p.1 - p.0 <= 1e-9 * p.0.abs().max(p.1.abs());
    let mut a: Vec<(f64, f64)> = ours.iter().filter(keep).copied().collect();
    let mut b: Vec<(f64, f64)> = gold.iter().filter(keep).copied().collect();
    let cmp = |x: &(f64, f64), y: &(f64, f64)| x.1.total_cmp(&y.1).then(x.0.total_cmp(&y.0));
    a.sort_by(cmp);
    b.sort_by(cmp);
    let close = |x: &(f64, f64), y: &(f64, f64)| {
        rel_close(x.0, y.0, 1e-9) && (x.1 == y.1 || rel_close(x.1, y.1, 1e-9))
    };
    let (mut i, mut j) = (0, 0);
    let mut unmatched = Vec::new();
    while i < a.len() && j < b.len() {
        if close(&a[i], &b[j]) {
            i += 1;
            j += 1;
        } else if cmp(&a[i], &b[j]).is_lt() {
            unmatched.push(a[i]);
            i += 1;
        } else {
            unmatched.push(b[j]);
            j += 1;
        }
    }
    unmatched.extend_from_slice(&a[i..]);
    unmatched.extend_from_slice(&b[j..]);
    unmatched.retain(|p| !near_diag(p));
    (!unmatched.is_empty()).then(|| {
        format!(
            "{} unmatched pairs (ours {}, golden {}), e.g. {:?}",
            unmatched.len(),
            a.len(),
            b.len(),
            &unmatched[..unmatched.len().min(3)]
        )
    })
}

/// The `x y w` lines of `tests/data/weighted/<name>.txt` (a header line skipped).
pub fn load_weighted(name: &str) -> (Vec<[f64; 2]>, Vec<f64>) {
    let text = std::fs::read_to_string(data_path(&format!("weighted/{name}"))).unwrap();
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
pub fn weighted_goldens(suffix: &str) -> Vec<(String, Value)> {
    let dir = root().join("golden/weighted");
    let mut out: Vec<(String, Value)> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|entry| {
            let path = entry.ok()?.path();
            let dataset = path
                .file_name()?
                .to_str()?
                .strip_suffix(suffix)?
                .to_string();
            Some((dataset, read_gz_json(&path)))
        })
        .collect();
    out.sort_by(|a, b| a.0.cmp(&b.0));
    out
}

/// Every weighted shape golden (`<set>__A<A>__<mode>.json.gz`): the case's A, mode, data
/// and golden.
pub fn weighted_shape_cases() -> Vec<(String, f64, Mode, Value)> {
    let mut cases: Vec<_> = weighted_goldens(".json.gz")
        .into_iter()
        .filter(|(_, g)| g["kind"] == "shape")
        .map(|(name, g)| {
            let a = g["A"].as_f64().unwrap();
            let mode = g["mode"].as_str().unwrap().parse().unwrap();
            (name, a, mode, g)
        })
        .collect();
    cases.sort_by(|a, b| a.0.cmp(&b.0));
    cases
}

/// The points and weights of a golden's `data_file` (relative to tests/data).
pub fn golden_data(g: &Value) -> (Vec<[f64; 2]>, Vec<f64>) {
    let file = g["data_file"].as_str().unwrap();
    let name = file.strip_prefix("weighted/").unwrap();
    load_weighted(name.strip_suffix(".txt").unwrap())
}

/// A golden's persistence pairs of dimension `dim` as (birth, death), a `null` death as ∞.
pub fn golden_pairs(g: &Value, dim: usize) -> Vec<(f64, f64)> {
    g["persistence"][dim.to_string()]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| {
            (
                p[0].as_f64().unwrap(),
                p[1].as_f64().unwrap_or(f64::INFINITY),
            )
        })
        .collect()
}

/// Two values of a weighted golden agree: within 1e-9 relative, or its absolute floor
/// `abs_tol` (values may be 0 or negative); infinities only with themselves.
pub fn weighted_close(a: f64, b: f64, abs_tol: f64) -> bool {
    a == b || (a - b).abs() <= (1e-9 * a.abs().max(b.abs())).max(abs_tol)
}

/// Pairs sorted, the same number, each close (see [`weighted_close`]).
pub fn weighted_pairs_equal(
    mut ours: Vec<(f64, f64)>,
    mut gold: Vec<(f64, f64)>,
    abs_tol: f64,
) -> bool {
    ours.sort_by(|a, b| a.partial_cmp(b).unwrap());
    gold.sort_by(|a, b| a.partial_cmp(b).unwrap());
    ours.len() == gold.len()
        && ours
            .iter()
            .zip(&gold)
            .all(|(a, b)| weighted_close(a.0, b.0, abs_tol) && weighted_close(a.1, b.1, abs_tol))
}

/// The backends the binary's paths are tested on: `cpu`, and `gpu` where an adapter answers
/// (always where a GPU is required, as in CI: a missing one then fails the paths).
pub fn cli_backends(binary: &str) -> &'static [&'static str] {
    let probe = std::process::Command::new(binary)
        .args(["shape", "--backend", "gpu", "--alpha", "1", "-q"])
        .arg(data_path("three_points"))
        .output()
        .unwrap();
    if probe.status.code() == Some(3) && !gpu_required() {
        eprintln!(
            "GPU CLI paths NOT RUN: {}",
            String::from_utf8_lossy(&probe.stderr)
        );
        &["cpu"]
    } else {
        &["cpu", "gpu"]
    }
}

/// `json` with the GPU's `backend` and `adapter` fields made the CPU's.
pub fn as_cpu(json: &[u8]) -> Vec<u8> {
    let text = String::from_utf8(json.to_vec()).expect("JSON is UTF-8");
    let value: Value = serde_json::from_str(&text).expect("the output is JSON");
    if value["backend"] != "gpu" {
        return json.to_vec();
    }
    let adapter = serde_json::to_string(&value["adapter"]).unwrap();
    let gpu = format!(r#""backend":"gpu","adapter":{adapter}"#);
    assert!(text.contains(&gpu), "the GPU fields as written");
    text.replacen(&gpu, r#""backend":"cpu","adapter":null"#, 1)
        .into_bytes()
}
