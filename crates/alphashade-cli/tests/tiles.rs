//! `shape --tiles`: the file computed tile by tile, out of core, against the library's
//! one-machine shape (itself checked against the golden) — every golden set at all its
//! radii in one run, with a few tiles and with tiles smaller than the radius: the same
//! polygons byte for byte in the JSON, the same regions, holes, Betti numbers, counts,
//! duplicates and lists (sorted); GeoJSON, WKT and FlatGeobuf byte for byte the one-machine
//! files; LAS/LAZ with its CRS; thinning; and what is refused, writing nothing and leaving
//! no spill behind.

#[path = "../../../tests/support/mod.rs"]
mod support;

use std::collections::BTreeMap;
use std::path::Path;
use std::process::{Command, Output};

use alphashade::io::{write_shape, OutputFormat, ShapeDocument};
use serde_json::Value;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_alphashade"))
}

fn ok(o: &Output) {
    assert!(
        o.status.success(),
        "exit {:?}: {}",
        o.status.code(),
        String::from_utf8_lossy(&o.stderr)
    );
}

fn json(path: &Path) -> Value {
    serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap()
}

fn sorted(v: &Value) -> Vec<String> {
    let mut items: Vec<String> = v
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.to_string())
        .collect();
    items.sort();
    items
}

fn close(a: &Value, b: &Value) -> bool {
    let (a, b) = (a.as_f64().unwrap(), b.as_f64().unwrap());
    (a - b).abs() <= 1e-12 * a.abs().max(b.abs()).max(1e-300)
}

/// The tiled document against one machine's: every field, the lists as sets (the tiled
/// ones sorted), area and perimeter to rounding (summed tile by tile), polygons byte for byte.
fn assert_same_document(what: &str, tiled: &Value, whole: &Value) {
    let text = |v: &Value| serde_json::to_string(v).unwrap();
    assert_eq!(
        text(&tiled["polygons"]),
        text(&whole["polygons"]),
        "{what}: polygons"
    );
    for key in [
        "triangles",
        "regular_edges",
        "singular_edges",
        "singular_vertices",
    ] {
        assert_eq!(sorted(&tiled[key]), sorted(&whole[key]), "{what}: {key}");
        assert_eq!(
            tiled[key],
            Value::Array(sorted_values(&tiled[key])),
            "{what}: {key} sorted"
        );
    }
    for key in ["area", "perimeter"] {
        assert!(
            close(&tiled[key], &whole[key]),
            "{what}: {key} {} vs {}",
            tiled[key],
            whole[key]
        );
    }
    let object = whole.as_object().unwrap();
    assert_eq!(
        tiled.as_object().unwrap().keys().collect::<Vec<_>>(),
        object.keys().collect::<Vec<_>>(),
        "{what}: fields"
    );
    for (key, value) in object {
        if ![
            "polygons",
            "triangles",
            "regular_edges",
            "singular_edges",
            "singular_vertices",
            "area",
            "perimeter",
        ]
        .contains(&key.as_str())
        {
            assert_eq!(&tiled[key], value, "{what}: {key}");
        }
    }
}

/// A list's items in index order (what the merge writes).
fn sorted_values(v: &Value) -> Vec<Value> {
    let mut items = v.as_array().unwrap().clone();
    let key = |x: &Value| -> Vec<u64> {
        match x {
            Value::Array(a) => a.iter().map(|i| i.as_u64().unwrap()).collect(),
            other => vec![other.as_u64().unwrap()],
        }
    };
    items.sort_by_key(key);
    items
}

#[test]
fn tiled_runs_are_one_machine_on_every_golden_set() {
    let mut by_set: BTreeMap<(String, &'static str), Vec<support::ShapeCase>> = BTreeMap::new();
    for case in support::shape_cases() {
        by_set
            .entry((case.dataset.clone(), case.mode.name()))
            .or_default()
            .push(case);
    }
    let tmp = tempfile::tempdir().unwrap();
    let mut checked = 0;
    for ((dataset, mode), cases) in &by_set {
        let input = support::data_path(dataset);
        let radii: Vec<String> = cases.iter().map(|c| format!("{:?}", c.radius)).collect();
        let largest = cases.iter().map(|c| c.radius).fold(0.0, f64::max);
        let (points, family, _) = support::golden_shape(&cases[0]);
        let extent = |k: usize| {
            let values = points.iter().map(|p| p[k]);
            values.clone().fold(f64::NEG_INFINITY, f64::max) - values.fold(f64::INFINITY, f64::min)
        };
        // (One position: any side is one tile.)
        let span = match extent(0).max(extent(1)) {
            0.0 => 1.0,
            span => span,
        };
        // A few tiles, and many (smaller than the radius where the set allows).
        let sizes = [span / 2.5, (span / 20.0).max(largest * 0.5)];
        for (k, size) in sizes.iter().enumerate() {
            let out = tmp.path().join(format!("{dataset}-{mode}-{k}"));
            let o = bin()
                .args(["shape", "-q", "--mode", mode, "--tiles"])
                .arg(format!("{size:?}"))
                .arg(format!("--alpha={}", radii.join(",")))
                .arg("--name-template={index}.{ext}")
                .arg("-o")
                .arg(format!("{}/", out.display())) // a directory, for one radius too
                .arg(&input)
                .output()
                .unwrap();
            ok(&o);
            for (index, case) in cases.iter().enumerate() {
                // The library's shape, checked against the golden.
                let (_, _, shape) = support::golden_shape(case);
                let mut whole = Vec::new();
                let doc = ShapeDocument::cpu(&shape, &points, &family);
                write_shape(&doc, OutputFormat::Json, &mut whole).unwrap();
                let whole: Value = serde_json::from_slice(&whole).unwrap();
                let tiled = json(&out.join(format!("{index}.json")));
                assert_same_document(&format!("{} in tiles of {size}", case.name), &tiled, &whole);
                checked += 1;
            }
        }
    }
    assert!(checked >= 2 * 68, "{checked} tiled cases");
}

/// The polygon formats byte for byte the one-machine files (regularized: GENERAL mode's
/// singular parts come in index order from the tiles), several α in one run.
#[test]
fn polygon_formats_are_the_one_machine_files() {
    let tmp = tempfile::tempdir().unwrap();
    for dataset in ["annulus_2e4", "duplicates_1e3x", "uniform_1e4"] {
        let input = support::data_path(dataset);
        let run = |dir: &str, format: &str, tiles: Option<&str>| {
            let mut cmd = bin();
            cmd.args([
                "shape",
                "-q",
                "--alpha",
                "0.01,0.03,0.08",
                "--format",
                format,
            ]);
            if let Some(t) = tiles {
                cmd.args(["--tiles", t]);
            }
            ok(&cmd
                .arg("-o")
                .arg(tmp.path().join(dir))
                .arg(&input)
                .output()
                .unwrap());
        };
        // GENERAL mode: the polygons byte for byte, the singular parts (in index order from
        // the tiles) as sets of coordinates.
        let general = |dir: &str, tiles: &[&str]| {
            let out = tmp.path().join(dir);
            ok(&bin()
                .args(["shape", "-q", "--mode", "general", "--alpha", "0.02"])
                .args(tiles)
                .arg("-o")
                .arg(&out)
                .arg(&input)
                .output()
                .unwrap());
            let v: Value =
                serde_json::from_slice(&without_measures(&std::fs::read(&out).unwrap(), "geojson"))
                    .unwrap();
            v["features"]
                .as_array()
                .unwrap()
                .iter()
                .map(|f| match f["properties"]["part"].as_str().unwrap() {
                    "polygons" => f["geometry"].to_string(),
                    _ => format!("{:?}", sorted(&f["geometry"]["coordinates"])),
                })
                .collect::<Vec<_>>()
        };
        let whole = general(&format!("{dataset}-general.geojson"), &[]);
        let tiled = general(
            &format!("{dataset}-general-t.geojson"),
            &["--tiles", "0.15"],
        );
        assert_eq!(
            whole.len(),
            3,
            "{dataset}: polygons, singular edges and vertices"
        );
        assert_eq!(whole, tiled, "{dataset}: GENERAL mode GeoJSON");
        for format in ["geojson", "wkt", "fgb"] {
            let (whole, tiled) = (
                format!("{dataset}-{format}"),
                format!("{dataset}-{format}-t"),
            );
            run(&whole, format, None);
            run(&tiled, format, Some("0.15"));
            for entry in std::fs::read_dir(tmp.path().join(&whole)).unwrap() {
                let name = entry.unwrap().file_name();
                let a = std::fs::read(tmp.path().join(&whole).join(&name)).unwrap();
                let b = std::fs::read(tmp.path().join(&tiled).join(&name)).unwrap();
                let (a, b) = (without_measures(&a, format), without_measures(&b, format));
                assert!(
                    a == b,
                    "{dataset} {format} {name:?}: not the one-machine file"
                );
            }
        }
    }
}

/// A document's bytes, GeoJSON's area and perimeter (summed tile by tile: equal to
/// rounding) set to 0.
fn without_measures(bytes: &[u8], format: &str) -> Vec<u8> {
    if format != "geojson" {
        return bytes.to_vec();
    }
    let mut v: Value = serde_json::from_slice(bytes).unwrap();
    for f in v["features"].as_array_mut().unwrap() {
        for key in ["area", "perimeter"] {
            if let Some(p) = f["properties"].get_mut(key) {
                *p = Value::from(0.0);
            }
        }
    }
    serde_json::to_vec(&v).unwrap()
}

/// LAS and LAZ are streamed: the same polygons and the header's CRS; and --every thins the
/// same points with tiles as without.
#[test]
fn lidar_and_thinning_through_tiles() {
    let tmp = tempfile::tempdir().unwrap();
    let lidar = support::root().join("data").join("lidar");
    // A text file of many blocks (the reader's are 1 MiB): thinning counts across them.
    let many = tmp.path().join("many.txt");
    ok(&bin()
        .args(["generate", "uniform", "--points", "200000", "-o"])
        .arg(&many)
        .output()
        .unwrap());
    assert!(std::fs::metadata(&many).unwrap().len() > 4 << 20);
    for (input, alpha, size, extra) in [
        (many.clone(), "0.006", "0.15", vec!["--every", "7"]),
        (lidar.join("letter_a_utm.laz"), "30", "250", vec![]),
        (
            lidar.join("letter_a_utm.las"),
            "30",
            "auto",
            vec!["--every", "3"],
        ),
        (
            support::data_path("uniform_1e4"),
            "0.02",
            "0.2",
            vec!["--every", "7"],
        ),
    ] {
        let run = |name: &str, tiles: &[&str]| {
            let out = tmp.path().join(name);
            ok(&bin()
                .args(["shape", "-q", "--alpha", alpha])
                .args(&extra)
                .args(tiles)
                .arg("-o")
                .arg(&out)
                .arg(&input)
                .output()
                .unwrap());
            json(&out)
        };
        let stem = input.file_name().unwrap().to_string_lossy().to_string();
        let whole = run(&format!("{stem}.json"), &[]);
        let tiled = run(&format!("{stem}-t.json"), &["--tiles", size]);
        assert_same_document(&stem, &tiled, &whole);
        if stem.starts_with("letter") {
            assert!(whole["crs"].is_string(), "{stem}: the header's CRS");
        }
    }
}

/// What --tiles cannot do is refused before anything is read or written; a bad line late
/// in the file fails the run naming it, with no output and no spill left behind.
#[test]
fn tiles_refuse_what_they_cannot_do_and_leave_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let spill = tmp.path().join("spill");
    std::fs::create_dir(&spill).unwrap();
    let input = support::data_path("uniform_1e3");
    let out = tmp.path().join("out.json");
    let refused = |args: &[&str], expect: &str| {
        let o = bin()
            .args(["shape", "--alpha", "0.05", "--tiles", "0.3"])
            .args(args)
            .arg("-o")
            .arg(&out)
            .arg(&input)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(expect), "{args:?}: {stderr}");
        assert!(!out.exists(), "{args:?}: something written");
    };
    // The summary counts the triangles whose list a GeoJSON output does not keep.
    let summary = tmp.path().join("runs.json");
    let whole = tmp.path().join("whole.json");
    ok(&bin()
        .args(["shape", "-q", "--alpha", "0.05", "-o"])
        .arg(&whole)
        .arg(&input)
        .output()
        .unwrap());
    ok(&bin()
        .args([
            "shape",
            "-q",
            "--alpha",
            "0.05",
            "--tiles",
            "0.3",
            "--summary",
        ])
        .arg(&summary)
        .arg("-o")
        .arg(tmp.path().join("tiled.geojson"))
        .arg(&input)
        .output()
        .unwrap());
    let runs = json(&summary);
    let triangles = json(&whole)["triangles"].as_array().unwrap().len();
    assert_eq!(runs["runs"][0]["triangles"], triangles, "{runs}");
    refused(&["--weights"], "weights");
    refused(&["--backend", "gpu"], "CPU");
    refused(&["--no-holes"], "--no-holes");
    refused(&["--format", "svg"], "SVG");
    refused(&["--format", "obj"], "OBJ");
    let o = bin()
        .args(["shape", "--alpha", "0.05", "--tiles", "0"])
        .arg(&input)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let o = bin()
        .args(["shape", "--alpha", "0.05", "--tiles", "1e-4", "-o"])
        .arg(&out)
        .arg(&input)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("choose larger tiles"));
    // A bad line after many good ones.
    let bad = tmp.path().join("bad.txt");
    let mut text = std::fs::read_to_string(&input).unwrap();
    text.push_str("0.5 zero\n");
    std::fs::write(&bad, text).unwrap();
    let o = bin()
        .args(["shape", "--alpha", "0.05", "--tiles", "0.3", "--spill-dir"])
        .arg(&spill)
        .arg("-o")
        .arg(&out)
        .arg(&bad)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("bad.txt:1001"));
    assert!(!out.exists());
    // A run that succeeds leaves its spill directory empty too.
    ok(&bin()
        .args([
            "shape",
            "-q",
            "--alpha",
            "0.05",
            "--tiles",
            "0.3",
            "--spill-dir",
        ])
        .arg(&spill)
        .arg("-o")
        .arg(&out)
        .arg(&input)
        .output()
        .unwrap());
    assert!(out.exists());
    assert_eq!(
        std::fs::read_dir(&spill).unwrap().count(),
        0,
        "spill left behind"
    );
}
