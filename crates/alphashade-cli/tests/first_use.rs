//! The first hour: `suggest` and every `--auto` mode against the spectrum and `shape` runs on
//! the golden inputs; a line on standard error for each output (none with `-q`); unknown
//! output extensions refused; summaries with α as given; `--help` and `--version`.

#[path = "../../../tests/support/mod.rs"]
mod support;

use std::path::Path;
use std::process::{Command, Output};

use serde_json::Value;

fn bin() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_alphashade"));
    c.env("XDG_RUNTIME_DIR", std::env::temp_dir());
    c
}

fn run(args: &[&str]) -> Output {
    bin().args(args).output().expect("alphashade runs")
}

fn ok(args: &[&str]) -> Output {
    let o = run(args);
    assert!(
        o.status.success(),
        "{args:?}: exit {:?}: {}",
        o.status.code(),
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

fn json(o: &Output) -> Value {
    serde_json::from_slice(&o.stdout).expect("JSON")
}

/// The golden inputs with at least a triangle.
fn inputs() -> Vec<(String, String)> {
    let mut names: Vec<String> = support::shape_cases()
        .into_iter()
        .map(|c| c.dataset)
        .collect();
    names.sort();
    names.dedup();
    names
        .into_iter()
        .map(|d| (d.clone(), support::data_path(&d).display().to_string()))
        .collect()
}

/// The regularized shape's (regions, holes, area) at radius `r`.
fn shape_at(path: &str, r: f64) -> (u64, u64, f64) {
    let doc = json(&ok(&[
        "shape",
        path,
        "--alpha",
        &format!("{r:?}"),
        "--backend",
        "cpu",
        "-q",
    ]));
    (
        doc["regions"].as_u64().unwrap(),
        doc["holes"].as_u64().unwrap(),
        doc["area"].as_f64().unwrap(),
    )
}

#[test]
fn suggest_rows_are_shapes_inside_their_plateaus() {
    for (name, path) in inputs() {
        let spectrum = json(&ok(&[
            "spectrum",
            &path,
            "--mode",
            "regularized",
            "--backend",
            "cpu",
        ]));
        let values: Vec<f64> = spectrum["values"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect();
        let doc = json(&ok(&["suggest", &path, "--format", "json", "--limit", "4"]));
        let rows = doc["plateaus"].as_array().unwrap();
        let Some(recommended) = doc["recommended"].as_object() else {
            assert!(
                values.is_empty(),
                "{name}: a spectrum but no recommendation"
            );
            continue;
        };
        let mut lifetimes = Vec::new();
        for row in rows.iter().chain([&recommended["plateau"]]) {
            let (from, r) = (
                row["from_radius"].as_f64().unwrap(),
                row["radius"].as_f64().unwrap(),
            );
            let to = row["to_radius"].as_f64().unwrap_or(f64::INFINITY);
            // A plateau starts and ends at critical radii, and its radius lies inside.
            assert!(
                values.binary_search_by(|v| v.total_cmp(&from)).is_ok(),
                "{name}: {from}"
            );
            assert!(
                to.is_infinite() || values.binary_search_by(|v| v.total_cmp(&to)).is_ok(),
                "{name}: {to}"
            );
            assert!(from <= r && r < to, "{name}: {r} outside [{from}, {to})");
            // The row's figures are a shape run's, at its radius and at its start.
            let expected = (
                row["regions"].as_u64().unwrap(),
                row["holes"].as_u64().unwrap(),
                row["area"].as_f64().unwrap(),
            );
            assert_eq!(shape_at(&path, r), expected, "{name}: at {r}");
            // From its start, the same regions and b1.
            let start = json(&ok(&[
                "shape",
                &path,
                "--alpha",
                &format!("{from:?}"),
                "--backend",
                "cpu",
                "-q",
            ]));
            assert_eq!(
                start["regions"].as_u64().unwrap(),
                expected.0,
                "{name}: at the start {from}"
            );
            assert_eq!(start["betti"][1], row["b1"], "{name}: at the start {from}");
            lifetimes.push((to / from).ln());
        }
        lifetimes.pop(); // the recommendation's own
        assert!(
            lifetimes.windows(2).all(|w| w[0] >= w[1]),
            "{name}: not longest first"
        );
        let plateau = &recommended["plateau"];
        if plateau["to_radius"].is_number() {
            assert_eq!(plateau["regions"], 1, "{name}: the outline has one region");
        }
        // `--auto outline` takes the recommendation, and says so.
        let o = ok(&["shape", &path, "--auto", "outline", "--backend", "cpu"]);
        let r = json(&o)["alpha"]["radius"].as_f64().unwrap();
        assert_eq!(r, recommended["radius"].as_f64().unwrap(), "{name}");
        let said = String::from_utf8_lossy(&o.stderr).into_owned();
        assert!(
            said.contains(&format!("--auto outline chose --alpha {r}")),
            "{said}"
        );
        assert!(
            said.contains("--alpha-squared") && said.contains("--alpha-inverse-squared"),
            "{said}"
        );
    }
}

#[test]
fn every_auto_mode_against_the_spectrum() {
    for (name, path) in inputs() {
        let spectrum = json(&ok(&[
            "spectrum",
            &path,
            "--mode",
            "regularized",
            "--backend",
            "cpu",
        ]));
        let values: Vec<f64> = spectrum["values"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect();
        if values.is_empty() {
            let o = run(&["shape", &path, "--auto", "one-region", "-q"]);
            assert_eq!(o.status.code(), Some(2), "{name}");
            continue;
        }
        let points = std::fs::read_to_string(&path).unwrap().lines().count();
        for (spec, regions) in [
            ("one-region", Some(1)),
            ("all-points", None),
            ("components=2", Some(2)),
        ] {
            let o = ok(&["shape", &path, "--auto", spec, "--backend", "cpu", "-q"]);
            assert!(
                o.stderr.is_empty(),
                "-q: {}",
                String::from_utf8_lossy(&o.stderr)
            );
            let doc = json(&o);
            let r = doc["alpha"]["radius"].as_f64().unwrap();
            // The smallest such α is a critical radius, and just below it the shape fails.
            assert!(
                values.binary_search_by(|v| v.total_cmp(&r)).is_ok(),
                "{name} {spec}: {r}"
            );
            let covers = |d: &Value| {
                let mut seen: Vec<u64> = d["triangles"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .flat_map(|t| t.as_array().unwrap().iter().map(|v| v.as_u64().unwrap()))
                    .collect();
                seen.sort_unstable();
                seen.dedup();
                seen.len() == doc["unique_points"].as_u64().unwrap() as usize
            };
            assert!(covers(&doc), "{name} {spec}: not every point covered");
            if let Some(k) = regions {
                assert!(doc["regions"].as_u64().unwrap() <= k, "{name} {spec}");
            }
            let below = json(&ok(&[
                "shape",
                &path,
                "--alpha",
                &format!("{:?}", r.next_down()),
                "--backend",
                "cpu",
                "-q",
            ]));
            let fails =
                !covers(&below) || regions.is_some_and(|k| below["regions"].as_u64().unwrap() > k);
            assert!(fails, "{name} {spec}: {r} is not the smallest");
        }
        let too_many = format!("components={}", points + 1);
        let o = run(&["shape", &path, "--auto", &too_many, "-q"]);
        assert_eq!(o.status.code(), Some(2), "{name}: {too_many}");
        assert!(String::from_utf8_lossy(&o.stderr).contains("cannot be asked"));
    }
}

#[test]
fn each_output_is_said_in_a_line_and_unknown_extensions_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let input = d.join("sq.txt");
    std::fs::write(&input, "0 0\n1 0\n1 1\n0 1\n0.5 0.5\n").unwrap();
    let s = |p: &Path| p.display().to_string();
    let out = d.join("out");
    let o = ok(&[
        "shape",
        &s(&input),
        "--alpha",
        "1,0.1",
        "-o",
        &format!("{}/", s(&out)),
        "--summary",
        &s(&d.join("runs.json")),
    ]);
    let said = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(
        said.contains("sq_r1.json: radius 1, 1 region, 0 holes, area 1"),
        "{said}"
    );
    assert!(
        said.contains("sq_r0.1.json: radius 0.1, 0 regions, 0 holes, area 0"),
        "{said}"
    );
    // The summary keeps α as given, beside the numbers.
    let summary: Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("runs.json")).unwrap()).unwrap();
    let alphas: Vec<&str> = summary["runs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["alpha"].as_str().unwrap())
        .collect();
    assert_eq!(alphas, ["1", "0.1"]);
    let o = ok(&[
        "shape",
        &s(&input),
        "--alpha",
        "1",
        "-q",
        "-o",
        &s(&d.join("q.json")),
    ]);
    assert!(o.stderr.is_empty());
    // `-o x.shp`: no format has that extension.
    let o = run(&[
        "shape",
        &s(&input),
        "--alpha",
        "1",
        "-o",
        &s(&d.join("x.shp")),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let said = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(
        said.contains("unknown output format 'shp'") && said.contains("geojson"),
        "{said}"
    );
    assert!(!d.join("x.shp").exists());
}

#[test]
fn geojson_on_standard_input_and_the_formats_named() {
    use std::io::Write;
    use std::process::Stdio;
    let geojson = br#"{"type":"MultiPoint","coordinates":[[0,0],[1,0],[0,1]]}"#;
    let mut child = bin()
        .args(["shape", "-", "--alpha", "1", "-q"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child.stdin.take().unwrap().write_all(geojson).unwrap();
    let o = child.wait_with_output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(json(&o)["triangles"].as_array().unwrap().len(), 1);
    let help = String::from_utf8_lossy(&ok(&["shape", "--help"]).stdout).into_owned();
    assert!(
        help.contains("text (or csv), geojson, ply or las"),
        "{help}"
    );
    let o = run(&["disks", "x.txt", "--radius", "1", "--format", "svg"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("json only"));
}

#[test]
fn help_and_version() {
    let o = ok(&["--version"]);
    assert!(String::from_utf8_lossy(&o.stdout).starts_with("alphashade "));
    let o = ok(&["shape", "--help"]);
    let help = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(
        help.contains("alphashade suggest") && help.contains("--auto outline"),
        "{help}"
    );
    assert!(
        help.contains("edge-connected") && help.contains("b0 and b1"),
        "{help}"
    );
}
