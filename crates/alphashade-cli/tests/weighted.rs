//! Weighted points through the binary: `shape`, `spectrum` and `disks` with `--weights` (and
//! `--radii`) against the weighted goldens — one α a run on the CPU and the GPU, and every
//! golden A of a set in one run — each shape byte for byte the JSON of the library's shape,
//! itself checked against the golden; and what a weight column can hold that is refused
//! (exit 2, the line named).

#[path = "../../../tests/support/mod.rs"]
mod support;

use std::collections::BTreeMap;
use std::process::{Command, Output};

use alphashade::io::{write_shape, OutputFormat, ShapeDocument};
use alphashade::{Alpha, AlphaShape, Mode};
use serde_json::Value;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_alphashade"))
}

fn ok(o: &Output) -> &[u8] {
    assert!(
        o.status.success(),
        "exit {:?}: {}",
        o.status.code(),
        String::from_utf8_lossy(&o.stderr)
    );
    &o.stdout
}

/// The library's JSON of the weighted shape at A, checked against the golden first.
fn reference(family: &AlphaShape, points: &[[f64; 2]], a: f64, mode: Mode, g: &Value) -> Vec<u8> {
    let shape = family.at(Alpha::squared(a).unwrap(), mode);
    let d = support::shape_diffs(&shape, family.triangulation(), points, g);
    assert!(d.is_empty(), "{}: {}", g["case"], d.join("; "));
    let mut out = Vec::new();
    let doc = ShapeDocument::cpu(&shape, points, family);
    write_shape(&doc, OutputFormat::Json, &mut out).unwrap();
    out
}

#[test]
fn shape_with_weights_is_every_golden_one_alpha_and_many() {
    let mut by_set: BTreeMap<String, Vec<(String, f64, Mode, Value)>> = BTreeMap::new();
    for case in support::weighted_shape_cases() {
        let file = case.3["data_file"].as_str().unwrap().to_string();
        by_set.entry(file).or_default().push(case);
    }
    let tmp = tempfile::tempdir().unwrap();
    let backends = support::cli_backends(env!("CARGO_BIN_EXE_alphashade"));
    let mut checked = 0;
    for (file, cases) in &by_set {
        let (points, weights) = support::golden_data(&cases[0].3);
        let family = AlphaShape::weighted(&points, &weights).unwrap();
        let data = support::root().join("data").join(file);
        for mode in [Mode::General, Mode::Regularized] {
            let these: Vec<_> = cases.iter().filter(|c| c.2 == mode).collect();
            // One α a run, to standard output, on each backend.
            for (name, a, _, g) in &these {
                let want = reference(&family, &points, *a, mode, g);
                for &backend in backends {
                    let o = bin()
                        .args(["shape", "--weights", "-q", "--mode", mode.name()])
                        .args(["--backend", backend])
                        .arg(format!("--alpha-squared={a:?}"))
                        .arg(&data)
                        .output()
                        .unwrap();
                    let json: Value = serde_json::from_slice(ok(&o)).unwrap();
                    assert_eq!(json["backend"], backend, "{name}");
                    let same = support::as_cpu(&o.stdout) == want;
                    assert!(same, "{name} on the {backend}: not the library's JSON");
                    assert_eq!(json["weighted"], true);
                    assert_eq!(json["hidden_vertices"], g["hidden_vertices"], "{name}");
                    assert!(json["alpha"].get("radius").is_none(), "{name}");
                    checked += 1;
                }
            }
            // Every A of the set in one run, into a directory (named by A).
            let list: Vec<String> = these.iter().map(|c| format!("{:?}", c.1)).collect();
            let dir = tmp.path().join(format!("{}-{}", checked, mode.name()));
            let o = bin()
                .args(["shape", "--weights", "-q", "--mode", mode.name(), "-o"])
                .arg(format!("{}/", dir.display()))
                .arg(format!("--alpha-squared={}", list.join(",")))
                .arg(&data)
                .output()
                .unwrap();
            ok(&o);
            let stem = data.file_stem().unwrap().to_string_lossy().into_owned();
            for (name, a, _, g) in &these {
                // As names write numbers: plainly for everyday magnitudes, else with an exponent.
                let a_name = match a.abs() {
                    m if m == 0.0 || (1e-5..1e16).contains(&m) => format!("{a}"),
                    _ => format!("{a:e}"),
                };
                let path = dir.join(format!("{stem}_A{a_name}.json"));
                let written = std::fs::read(&path)
                    .unwrap_or_else(|e| panic!("{name}: {}: {e}", path.display()));
                let want = reference(&family, &points, *a, mode, g);
                assert!(written == want, "{name}: one run of {} α", these.len());
                checked += 1;
            }
        }
    }
    assert!(checked >= 180, "weighted CLI checks: {checked}");
}

#[test]
fn spectrum_with_weights_is_every_golden() {
    let mut cases = 0;
    for (dataset, golden) in support::weighted_goldens("__spectrum.json.gz") {
        let abs_tol = golden["abs_tol"].as_f64().unwrap_or(0.0);
        let close = |a: f64, b: f64| support::weighted_close(a, b, abs_tol);
        let data = support::root()
            .join("data")
            .join(golden["data_file"].as_str().unwrap());
        for mode in ["general", "regularized"] {
            let o = bin()
                .args(["spectrum", "--weights", "--mode", mode])
                .arg(&data)
                .output()
                .unwrap();
            let json: Value = serde_json::from_slice(ok(&o)).unwrap();
            assert_eq!(json["weighted"], true);
            let numbers = |v: &Value| -> Vec<f64> {
                v.as_array()
                    .unwrap()
                    .iter()
                    .map(|x| x.as_f64().unwrap())
                    .collect()
            };
            let ours = numbers(&json["values_squared"]);
            let want = numbers(&golden[mode]["values"]);
            assert_eq!(
                ours.len(),
                want.len(),
                "{dataset} {mode}: {ours:?} vs {want:?}"
            );
            assert!(
                ours.iter().zip(&want).all(|(a, b)| close(*a, *b)),
                "{dataset} {mode}"
            );
            for key in ["one_region", "all_points"] {
                let (a, b) = (&json["optimal"][key], &golden["optimal"][key]);
                match (a.as_f64(), b.as_f64()) {
                    (Some(a), Some(b)) => assert!(close(a, b), "{dataset} {key}: {a} vs {b}"),
                    _ => assert_eq!(a, b, "{dataset} {key}"),
                }
            }
            // Births and deaths in A units: the golden's pairs, dimension by dimension.
            for dim in [0usize, 1] {
                let ours: Vec<(f64, f64)> = json["persistence"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .filter(|p| p["dim"] == dim as u64)
                    .map(|p| {
                        let death = p["death"].as_f64().unwrap_or(f64::INFINITY);
                        (p["birth"].as_f64().unwrap(), death)
                    })
                    .collect();
                let want = support::golden_pairs(&golden, dim);
                assert!(
                    support::weighted_pairs_equal(ours.clone(), want.clone(), abs_tol),
                    "{dataset} H{dim}: {ours:?} vs {want:?}"
                );
            }
        }
        cases += 1;
    }
    assert!(cases >= 4);
}

/// `spectrum --weights --betti-curve`: `A,b0,b1` rows whose Betti numbers at each golden
/// GENERAL case's A are the golden's.
#[test]
fn betti_curve_with_weights_is_in_a() {
    let mut by_set: BTreeMap<String, Vec<(String, f64, Mode, Value)>> = BTreeMap::new();
    for case in support::weighted_shape_cases() {
        let file = case.3["data_file"].as_str().unwrap().to_string();
        by_set.entry(file).or_default().push(case);
    }
    let mut checked = 0;
    for (file, cases) in &by_set {
        let data = support::root().join("data").join(file);
        let o = bin()
            .args(["spectrum", "--weights", "--betti-curve"])
            .arg(&data)
            .output()
            .unwrap();
        let text = String::from_utf8(ok(&o).to_vec()).unwrap();
        let mut lines = text.lines();
        assert_eq!(lines.next(), Some("A,b0,b1"), "{file}");
        let rows: Vec<(f64, usize, usize)> = lines
            .map(|l| {
                let f: Vec<&str> = l.split(',').collect();
                (
                    f[0].parse().unwrap(),
                    f[1].parse().unwrap(),
                    f[2].parse().unwrap(),
                )
            })
            .collect();
        assert!(rows.windows(2).all(|w| w[0].0 < w[1].0), "{file}");
        for (name, a, _, g) in cases.iter().filter(|c| c.2 == Mode::General) {
            let row = rows.iter().rev().find(|r| r.0 <= *a);
            let betti = row.map_or([0, 0], |r| [r.1, r.2]);
            let want: Vec<usize> = serde_json::from_value(g["betti"].clone()).unwrap();
            assert_eq!(betti[..], want[..], "{name}");
            checked += 1;
        }
    }
    assert!(checked >= 40, "{checked}");
}

/// `disks --weights --alpha-squared A`: the union of discs of squared radii w + A; two
/// discs in closed form, and `--radii` (w = r²) the same as the weights it squares.
#[test]
fn disks_with_weights_and_radii() {
    let tmp = tempfile::tempdir().unwrap();
    // Centres 3 apart, radii 2 and √5 at A = 1 (weights 3 and 4): the circles cross where
    // x = (9 + 4 − 5)/6 = 4/3 from the first centre.
    let weights = tmp.path().join("two.txt");
    std::fs::write(&weights, "x y w\n0 0 3\n3 0 4\n").unwrap();
    let o = bin()
        .args(["disks", "--weights", "--alpha-squared", "1"])
        .arg(&weights)
        .output()
        .unwrap();
    let json: Value = serde_json::from_slice(ok(&o)).unwrap();
    let (r1, r2, d) = (2.0f64, 5f64.sqrt(), 3.0f64);
    let h1 = ((d * d + r1 * r1 - r2 * r2) / (2.0 * d * r1)).acos();
    let h2 = ((d * d + r2 * r2 - r1 * r1) / (2.0 * d * r2)).acos();
    let segment = |r: f64, h: f64| 0.5 * r * r * (2.0 * h - (2.0 * h).sin());
    let pi = std::f64::consts::PI;
    let area = pi * (r1 * r1 + r2 * r2) - segment(r1, h1) - segment(r2, h2);
    let perimeter = 2.0 * (pi - h1) * r1 + 2.0 * (pi - h2) * r2;
    assert!(
        (json["area"].as_f64().unwrap() - area).abs() < 1e-13,
        "{json}"
    );
    assert!(
        (json["perimeter"].as_f64().unwrap() - perimeter).abs() < 1e-13,
        "{json}"
    );
    assert_eq!(
        (json["edges"].as_u64(), json["weighted"].as_bool()),
        (Some(1), Some(true))
    );
    assert!(json.get("radius").is_none());
    // The same discs by radius: w = r² (1.5² and 2² are exact).
    let radii = tmp.path().join("radii.txt");
    std::fs::write(&radii, "x,y,radius\n0,0,1.5\n3,0,2\n").unwrap();
    let weights = tmp.path().join("squares.txt");
    std::fs::write(&weights, "0 0 2.25\n3 0 4\n").unwrap();
    let run = |flag: &str, path: &std::path::Path| {
        let o = bin()
            .args(["disks", flag, "--alpha-squared=-0.5"])
            .arg(path)
            .output()
            .unwrap();
        ok(&o).to_vec()
    };
    assert_eq!(run("--radii", &radii), run("--weights", &weights));
}

/// What a weight column can hold that is refused, with the line named; and what the
/// weighted path refuses outright.
#[test]
fn weights_that_are_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let refused = |text: &str, args: &[&str], says: &str| {
        let path = tmp.path().join("w.txt");
        std::fs::write(&path, text).unwrap();
        let o = bin().args(args).arg(&path).output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{text:?} {args:?}: {err}");
        assert!(err.contains(says), "{text:?} {args:?}: {err}");
        assert!(o.stdout.is_empty());
    };
    let shape = ["shape", "--weights", "--alpha-squared", "1"];
    refused(
        "0 0 1\n1 0 nan\n",
        &shape,
        "w.txt:2: weight NaN is not a finite number",
    );
    refused(
        "0 0 1\n1 0 1\n0 1 inf\n",
        &shape,
        "w.txt:3: weight inf is not a finite number",
    );
    refused(
        "0 0 1\n1 0 one\n",
        &shape,
        "w.txt:2: weight 'one' is not a number",
    );
    refused("0 0\n1 0\n", &shape, "the weight is the third field");
    refused("id,x,y,z\n1,0,0,1\n", &shape, "name no w or weight column");
    refused(
        "0 0 1\n1 0 -2\n",
        &["shape", "--radii", "--alpha-squared", "1"],
        "radius -2 is negative",
    );
    refused("0 0 1\n", &["suggest", "--weights"], "spectrum --weights");
    let three = "0 0 1\n1 0 1\n0 1 1\n";
    refused(
        three,
        &["shape", "--weights", "--auto", "outline"],
        "--auto outline",
    );
    refused(
        "0 0\n1 0\n0 1\n",
        &["shape", "--alpha-squared=-1"],
        "a negative A is for weighted",
    );
    refused(
        "w,y,z\n0,0,1\n1,0,1\n",
        &["shape", "--weights", "--x", "w", "--alpha-squared", "1"],
        "the column 'w' is the x or y column",
    );
    refused(
        "0 0\n1 0\n",
        &["shape", "--weight-column", "w", "--alpha", "1"],
        "--weight-column names the column of --weights or --radii",
    );
    let geojson = tmp.path().join("p.geojson");
    std::fs::write(
        &geojson,
        r#"{"type": "MultiPoint", "coordinates": [[0, 0], [1, 0]]}"#,
    )
    .unwrap();
    let o = bin()
        .args(["shape", "--weights", "--alpha-squared", "1"])
        .arg(&geojson)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("a column of delimited text"));
    // Negative weights are legal, and a column is found by name.
    let path = tmp.path().join("named.csv");
    std::fs::write(&path, "weight,lat,lon\n-1,0,0\n-2,0,1\n0.5,1,0\n").unwrap();
    let o = bin()
        .args([
            "shape",
            "--weights",
            "--alpha-squared",
            "3",
            "--mode",
            "general",
        ])
        .arg(&path)
        .output()
        .unwrap();
    let json: Value = serde_json::from_slice(ok(&o)).unwrap();
    assert_eq!(
        json["triangles"].as_array().map(Vec::len),
        Some(1),
        "{json}"
    );
}
