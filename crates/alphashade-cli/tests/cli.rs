//! The `alphashade` binary end to end: docs/CLI.md, every output format, exit codes,
//! and bad input (exit 2, a message naming the file and line, nothing written).

#[path = "../../../tests/support/mod.rs"]
mod support;

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

use serde_json::Value;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_alphashade"))
}

fn run(args: &[&str]) -> Output {
    bin().args(args).output().expect("alphashade runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn data(name: &str) -> String {
    support::data_path(name).display().to_string()
}

fn tmp() -> tempfile::TempDir {
    tempfile::tempdir().unwrap()
}

fn json_of(o: &Output) -> Value {
    assert!(
        o.status.success(),
        "exit {:?}: {}",
        o.status.code(),
        stderr(o)
    );
    serde_json::from_slice(&o.stdout).expect("stdout is json")
}

#[test]
fn the_four_alpha_conventions_agree() {
    // The same shape, field for field — lists, polygons, measures, Betti numbers — whatever
    // the convention α is given in (a golden radius, between critical values).
    let f = data("cgal_fin");
    let shape = |flag: &str, v: &str| {
        let mut doc = json_of(&run(&["shape", &f, flag, v, "--mode", "general"]));
        let alpha = doc.as_object_mut().unwrap().remove("alpha").unwrap();
        (doc, alpha)
    };
    let (a, alpha) = shape("--alpha", "30");
    assert!(a["triangles"].as_array().unwrap().len() > 100 && a["singular_edges"].is_array());
    for (flag, v) in [
        ("--alpha-squared", "900"),
        ("--alpha-inverse", "0.0333333333333333333"),
        ("--alpha-inverse-squared", "0.00111111111111111111"),
    ] {
        let (b, b_alpha) = shape(flag, v);
        assert_eq!(a, b, "{flag}");
        let close = |k: &str| {
            (alpha[k].as_f64().unwrap() / b_alpha[k].as_f64().unwrap() - 1.0).abs() < 1e-15
        };
        assert!(
            close("radius") && close("squared"),
            "{flag}: {b_alpha} vs {alpha}"
        );
    }
}

#[test]
fn png_is_a_picture_of_the_shape() {
    let dir = tmp();
    let input = dir.path().join("annulus.txt");
    let o = run(&[
        "generate",
        "annulus",
        "--points",
        "3000",
        "-o",
        input.to_str().unwrap(),
    ]);
    assert!(o.status.success());
    let png = dir.path().join("annulus.png");
    let o = run(&[
        "shape",
        input.to_str().unwrap(),
        "--alpha",
        "0.08",
        "-o",
        png.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let pixmap = tiny_skia::Pixmap::load_png(&png).expect("a PNG file");
    let (w, h) = (pixmap.width(), pixmap.height());
    assert!(
        (1000..1100).contains(&w) && (1000..1100).contains(&h),
        "{w}×{h}"
    );
    let at = |fx: f64, fy: f64| {
        let p = pixmap
            .pixel((fx * w as f64) as u32, (fy * h as f64) as u32)
            .unwrap()
            .demultiply();
        [p.red(), p.green(), p.blue()]
    };
    // The hole in the middle is background; the ring (away from the dots) is filled.
    assert_eq!(at(0.5, 0.5), [255, 255, 255]);
    let ring = [at(0.5, 0.14), at(0.86, 0.5), at(0.5, 0.86), at(0.14, 0.5)];
    assert!(
        ring.iter().filter(|c| c[2] > c[0] + 40).count() >= 3,
        "{ring:?}"
    );
}

#[test]
fn every_output_format_writes_a_file() {
    let dir = tmp();
    let f = data("cgal_fin");
    for (name, check) in [
        ("s.json", "\"triangles\""),
        ("s.geojson", "\"FeatureCollection\""),
        ("s.wkt", "MULTIPOLYGON"),
        ("s.svg", "<svg"),
        ("s.obj", "\nf "),
        ("s.ply", "element face"),
    ] {
        let out = dir.path().join(name);
        let o = run(&[
            "shape",
            &f,
            "--alpha",
            "30",
            "--mode",
            "general",
            "-o",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{name}: {}", stderr(&o));
        let text = std::fs::read_to_string(&out).unwrap();
        assert!(text.contains(check), "{name}");
    }
    // GeoJSON parses and its polygon count is the regions count.
    let gj: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("s.geojson")).unwrap())
            .unwrap();
    assert_eq!(gj["features"][0]["geometry"]["type"], "MultiPolygon");
    assert_eq!(
        gj["features"][0]["geometry"]["coordinates"]
            .as_array()
            .unwrap()
            .len(),
        14
    );
    // --format wins over the extension.
    let o = run(&["shape", &f, "--alpha", "30", "--format", "wkt"]);
    assert!(String::from_utf8_lossy(&o.stdout).starts_with("MULTIPOLYGON"));
}

#[test]
fn stdin_input_and_auto_alpha() {
    let mut child = bin()
        .args(["shape", "-", "--alpha", "1"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    use std::io::Write;
    child
        .stdin
        .take()
        .unwrap()
        .write_all(b"x,y\n0,0\n1,0\n0,1\n")
        .unwrap();
    let o = child.wait_with_output().unwrap();
    let v = json_of(&o);
    assert_eq!(v["triangles"].as_array().unwrap().len(), 1);

    let s = json_of(&run(&["spectrum", &data("cgal_fin")]));
    let one_region = s["optimal"]["one_region"].as_f64().unwrap();
    let a = json_of(&run(&["shape", &data("cgal_fin"), "--auto", "one-region"]));
    assert_eq!(a["regions"], 1);
    assert_eq!(a["alpha"]["radius"].as_f64().unwrap(), one_region);
    let k = json_of(&run(&[
        "shape",
        &data("cgal_fin"),
        "--auto",
        "components=3",
    ]));
    assert!(k["regions"].as_u64().unwrap() <= 3);
    assert!(k["alpha"]["radius"].as_f64().unwrap() <= one_region);
}

#[test]
fn spectrum_document() {
    let s = json_of(&run(&["spectrum", &data("three_points")]));
    assert_eq!(s["mode"], "general");
    assert_eq!(s["values"].as_array().unwrap().len(), 4);
    assert_eq!(s["persistence"].as_array().unwrap().len(), 4);
    let r = json_of(&run(&[
        "spectrum",
        &data("three_points"),
        "--mode",
        "regularized",
    ]));
    assert_eq!(r["values"].as_array().unwrap().len(), 1);
    let o = run(&["spectrum", &data("three_points"), "--betti-curve"]);
    assert!(o.status.success());
    let text = String::from_utf8_lossy(&o.stdout);
    let rows: Vec<&str> = text.lines().collect();
    assert_eq!(rows[0], "radius,b0,b1");
    assert_eq!(rows[1], "0.0,3,0");
    assert_eq!(rows.len(), 6); // radius 0 and the 4 critical radii
    assert!(rows[5].ends_with(",1,0"));
    // A curve longer than one formatting block: a row per general critical radius, each
    // radius the same text as the spectrum's value.
    let input = data("uniform_1e4");
    let o = run(&["spectrum", &input, "--betti-curve", "--backend", "cpu"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8(o.stdout).unwrap();
    let o = run(&["spectrum", &input, "--backend", "cpu"]);
    let document = String::from_utf8(o.stdout).unwrap();
    // The numbers' text as written (serde_json's own parsing does not round exactly).
    let start = document.find("\"values\":[").unwrap() + "\"values\":[".len();
    let end = start + document[start..].find(']').unwrap();
    let values: Vec<&str> = document[start..end].split(',').collect();
    let radii: Vec<&str> = text
        .lines()
        .skip(2)
        .map(|row| row.split(',').next().unwrap())
        .collect();
    assert!(values.len() > 20_000);
    assert_eq!(radii, values);
    assert!(radii
        .iter()
        .all(|r| r.parse::<f64>().is_ok_and(|r| r > 0.0)));
}

#[test]
fn mesh_options_through_the_binary() {
    let dir = tmp();
    let input = dir.path().join("points.txt");
    let out = run(&[
        "generate",
        "uniform",
        "--points",
        "3000",
        "--seed",
        "17",
        "-o",
        input.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let input = input.display().to_string();
    let shape = |extra: &[&str]| {
        let mut args = vec!["shape", &input, "--alpha", "0.0135", "--backend", "cpu"];
        args.extend_from_slice(extra);
        json_of(&run(&args))
    };
    let used = |s: &Value| {
        s["triangles"]
            .as_array()
            .unwrap()
            .iter()
            .flat_map(|t| t.as_array().unwrap().iter().map(|i| i.as_u64().unwrap()))
            .collect::<std::collections::BTreeSet<_>>()
            .len()
    };
    let plain = shape(&[]);
    assert!(used(&plain) < 3000 && plain["regions"].as_u64().unwrap() > 1);
    assert_eq!(used(&shape(&["--protect-points"])), 3000);
    let one = shape(&["--largest-region", "--prevent-windmills"]);
    assert_eq!(one["regions"], 1);
    // OBJ: the same triangles as a mesh.
    let obj = run(&[
        "shape",
        &input,
        "--alpha",
        "0.0135",
        "--largest-region",
        "--prevent-windmills",
        "--format",
        "obj",
    ]);
    let text = String::from_utf8(obj.stdout).unwrap();
    assert_eq!(
        text.lines().filter(|l| l.starts_with("f ")).count(),
        one["triangles"].as_array().unwrap().len()
    );
    let general = run(&[
        "shape",
        &input,
        "--alpha",
        "0.0135",
        "--mode",
        "general",
        "--protect-points",
    ]);
    assert_eq!(general.status.code(), Some(2), "{}", stderr(&general));
    assert!(stderr(&general).contains("regularized"));
}

#[test]
fn disks_prints_the_union_s_area_and_perimeter() {
    let dir = tmp();
    let input = dir.path().join("two.txt");
    std::fs::write(&input, "0 0\n1 0\n1 0\n").unwrap();
    let input = input.display().to_string();
    let lens = 2.0 * std::f64::consts::PI / 3.0 - 3f64.sqrt() / 2.0;
    for args in [["--radius", "1"], ["--radius-squared", "1"]] {
        let d = json_of(&run(&["disks", &input, args[0], args[1]]));
        assert_eq!(d["radius"], 1.0);
        assert_eq!(
            (d["input_points"].as_u64(), d["unique_points"].as_u64()),
            (Some(3), Some(2))
        );
        assert_eq!(
            (d["edges"].as_u64(), d["triangles"].as_u64()),
            (Some(1), Some(0))
        );
        let area = d["area"].as_f64().unwrap();
        assert!(
            (area - (2.0 * std::f64::consts::PI - lens)).abs() < 1e-14,
            "{area}"
        );
        let perimeter = d["perimeter"].as_f64().unwrap();
        assert!((perimeter - 8.0 * std::f64::consts::PI / 3.0).abs() < 1e-14);
    }
    for bad in ["-1", "nan", "inf", "x"] {
        let o = run(&["disks", &input, "--radius", bad]);
        assert_eq!(o.status.code(), Some(2), "--radius {bad}: {}", stderr(&o));
    }
    assert_eq!(run(&["disks", &input]).status.code(), Some(2));
}

fn assert_bad_input(args: &[&str], expect_in_message: &[&str], out: &Path) {
    let o = run(args);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
    let msg = stderr(&o);
    for e in expect_in_message {
        assert!(msg.contains(e), "{args:?}: message {msg:?} lacks {e:?}");
    }
    assert!(!msg.contains("panicked"), "{msg}");
    assert!(!out.exists(), "{args:?} left an output file");
    let leftovers: Vec<PathBuf> = std::fs::read_dir(out.parent().unwrap())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| {
            p.file_name()
                .is_some_and(|n| n.to_string_lossy().ends_with(".tmp"))
        })
        .collect();
    assert!(leftovers.is_empty(), "temporary files left: {leftovers:?}");
}

#[test]
fn bad_input_exits_2_names_the_line_and_writes_nothing() {
    let dir = tmp();
    let out = dir.path().join("out.json");
    let o = out.to_str().unwrap();
    let write = |name: &str, bytes: &[u8]| -> String {
        let p = dir.path().join(name);
        std::fs::write(&p, bytes).unwrap();
        p.display().to_string()
    };
    let cases: Vec<(String, Vec<&str>)> = vec![
        (write("malformed.txt", b"0 0\n1 0\n1 zero\n"), vec!["malformed.txt:3:"]),
        (write("nan.txt", b"0 0\nnan 1\n"), vec!["nan.txt:2:", "not a finite"]),
        (write("inf.csv", b"x,y\n0,0\n1,inf\n"), vec!["inf.csv:3:"]),
        (write("short.txt", b"0 0\n5\n"), vec!["short.txt:2:"]),
        (write("empty.txt", b""), vec!["empty.txt", "no points"]),
        (write("comments.txt", b"# nothing\n\n"), vec!["no points"]),
        (write("binary.txt", &[0u8, 159, 146, 150, 10, 255, 1, 2]), vec!["binary.txt:1:"]),
        (write("huge.txt", b"0 0\n1e300 1\n"), vec!["huge.txt:2:", "out of range"]),
        (write("line.geojson", br#"{"type":"Feature","geometry":{"type":"LineString","coordinates":[[0,0],[1,1]]},"properties":{}}"#), vec!["line.geojson", "LineString"]),
        (write("broken.geojson", b"{\"type\":"), vec!["broken.geojson"]),
        (dir.path().join("missing.txt").display().to_string(), vec!["missing.txt"]),
        (dir.path().display().to_string(), vec!["directory"]),
    ];
    for (input, expect) in &cases {
        assert_bad_input(&["shape", input, "--alpha", "1", "-o", o], expect, &out);
    }
    let good = data("three_points");
    assert_bad_input(
        &["shape", &good, "--alpha", "-1", "-o", o],
        &["alpha"],
        &out,
    );
    assert_bad_input(&["shape", &good, "-o", o], &["alpha"], &out);
    assert_bad_input(
        &[
            "shape",
            &good,
            "--alpha",
            "1",
            "--alpha-squared",
            "1",
            "-o",
            o,
        ],
        &[],
        &out,
    );
    assert_bad_input(
        &["shape", &good, "--alpha", "1", "--mode", "weird", "-o", o],
        &["weird"],
        &out,
    );
    assert_bad_input(
        &["shape", &good, "--alpha", "1", "--format", "bmp", "-o", o],
        &["bmp"],
        &out,
    );
    assert_bad_input(
        &["shape", &good, "--auto", "components=0", "-o", o],
        &["components"],
        &out,
    );
    assert_bad_input(
        &[
            "shape",
            &data("two_points"),
            "--auto",
            "one-region",
            "-o",
            o,
        ],
        &["no α"],
        &out,
    );
}

#[test]
fn never_overwrites_the_input_and_demanded_gpu_is_exit_3() {
    let dir = tmp();
    let input = dir.path().join("points.txt");
    std::fs::write(&input, "0 0\n1 0\n0 1\n").unwrap();
    let o = run(&[
        "shape",
        input.to_str().unwrap(),
        "--alpha",
        "1",
        "-o",
        input.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("are one file"), "{}", stderr(&o));
    assert_eq!(std::fs::read_to_string(&input).unwrap(), "0 0\n1 0\n0 1\n");

    // A demanded GPU that is not there: exit 3, nothing written.
    let out = dir.path().join("s.json");
    let o = bin()
        .args([
            "shape",
            input.to_str().unwrap(),
            "--alpha",
            "1",
            "--backend",
            "gpu",
            "-o",
            out.to_str().unwrap(),
        ])
        .env("ALPHASHADE_ADAPTER", "no adapter has this name")
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    assert!(stderr(&o).contains("no GPU adapter"), "{}", stderr(&o));
    assert!(!out.exists());
    // With auto, a small input goes to the CPU without looking for a GPU: only the
    // output's own line.
    let o = bin()
        .args(["shape", input.to_str().unwrap(), "--alpha", "1"])
        .env("ALPHASHADE_ADAPTER", "no adapter has this name")
        .output()
        .unwrap();
    assert_eq!(json_of(&o)["backend"], "cpu");
    let said: Vec<String> = stderr(&o).lines().map(String::from).collect();
    assert!(
        said.len() == 1 && said[0].contains("<stdout>: radius 1"),
        "{said:?}"
    );
    // A large one looks, and the CPU answers and says so in one line first.
    let large = dir.path().join("large.txt");
    let o = run(&[
        "generate",
        "uniform",
        "--points",
        "100000",
        "-o",
        large.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = bin()
        .args(["shape", large.to_str().unwrap(), "--alpha", "0.01"])
        .env("ALPHASHADE_ADAPTER", "no adapter has this name")
        .output()
        .unwrap();
    assert_eq!(json_of(&o)["backend"], "cpu");
    let said: Vec<String> = stderr(&o).lines().map(String::from).collect();
    assert_eq!(said.len(), 2, "{said:?}");
    assert!(
        said[0].contains("using the CPU") && said[1].contains("<stdout>: radius 0.01"),
        "{said:?}"
    );
}

/// `-q` is quiet: nothing on standard error from a run that succeeds, not even what the
/// Vulkan loader or a driver says while the GPU is probed (Mesa complains without
/// XDG_RUNTIME_DIR).
#[test]
fn quiet_is_quiet_on_the_gpu_too() {
    let input = data("annulus_2e4");
    let o = bin()
        .args(["shape", &input, "--alpha", "0.2", "--backend", "gpu", "-q"])
        .env_remove("XDG_RUNTIME_DIR")
        .output()
        .unwrap();
    if o.status.code() == Some(3) {
        assert_ne!(
            std::env::var("ALPHASHADE_REQUIRE_GPU").as_deref(),
            Ok("1"),
            "ALPHASHADE_REQUIRE_GPU=1 but no adapter: {}",
            stderr(&o)
        );
        return;
    }
    assert_eq!(json_of(&o)["backend"], "gpu");
    assert_eq!(stderr(&o), "");
}

#[test]
fn bench_prints_the_stage_table() {
    let o = run(&["bench", "--points", "2000,3000", "--queries", "1"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout);
    for col in [
        "read", "triang", "filtr", "classify", "shape", "write", "new-α",
    ] {
        assert!(text.contains(col), "{col}");
    }
    assert!(text.lines().any(|l| l.trim_start().starts_with("3000 ")));
    // Weighted points: the regular triangulation and the weighted filtration, as JSON too.
    let o = run(&[
        "bench",
        "--points",
        "2000",
        "--queries",
        "1",
        "--weighted",
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout);
    let row: serde_json::Value = text
        .lines()
        .find_map(|l| serde_json::from_str(l).ok())
        .expect("a JSON row");
    assert_eq!(row["points"], 2000);
    assert!(row["triangles"].as_u64().unwrap() > 0);
    let refused = run(&["bench", "--points", "2000", "--weighted", "--strips", "2"]);
    assert_eq!(refused.status.code(), Some(2));
}

/// With bindings too small for every array (200 000 bytes: the 20 000 points' coordinates
/// and triangle values, 320 KB each in f64, take two; their corner ids, 480 KB, three
/// windows), the GPU still answers byte for byte as the CPU.
#[test]
fn gpu_arrays_over_one_binding_give_the_cpu_answer() {
    let required = std::env::var("ALPHASHADE_REQUIRE_GPU").is_ok_and(|v| v == "1");
    let f = data("annulus_2e4");
    let args = |command: &str, backend: &str, extra: &[&str]| {
        let mut c = bin();
        c.args([command, f.as_str(), "--backend", backend])
            .args(extra);
        c.env("ALPHASHADE_MAX_BINDING_BYTES", "200000");
        c.output().unwrap()
    };
    for (alpha, mode) in [("0.02", "general"), ("0.05", "regularized")] {
        let extra = ["--alpha", alpha, "--mode", mode];
        let gpu = args("shape", "gpu", &extra);
        if gpu.status.code() == Some(3) && !required {
            eprintln!("GPU CLI test NOT RUN: {}", stderr(&gpu));
            return;
        }
        assert!(gpu.status.success(), "{}", stderr(&gpu));
        let (g, c) = (json_of(&gpu), json_of(&args("shape", "cpu", &extra)));
        assert_eq!(g["backend"], "gpu");
        for field in [
            "triangles",
            "regular_edges",
            "singular_edges",
            "polygons",
            "betti",
        ] {
            assert_eq!(
                serde_json::to_string(&g[field]).unwrap(),
                serde_json::to_string(&c[field]).unwrap(),
                "{mode}: {field}"
            );
        }
        assert!(
            g["regular_edges"].as_array().is_some_and(|e| e.len() > 100),
            "{g}"
        );
    }
    let (g, c) = (args("spectrum", "gpu", &[]), args("spectrum", "cpu", &[]));
    assert!(g.status.success(), "{}", stderr(&g));
    assert_eq!(json_of(&g)["values"], json_of(&c)["values"]);
}

#[test]
fn hole_and_region_flags() {
    let f = data("annulus_2e4");
    let plain = json_of(&run(&["shape", &f, "--alpha", "0.02"]));
    assert!(plain["holes"].as_u64().unwrap() >= 1);
    let filled = json_of(&run(&["shape", &f, "--alpha", "0.02", "--no-holes"]));
    assert_eq!(
        (filled["holes"].as_u64(), filled["betti"][1].as_u64()),
        (Some(0), Some(0))
    );
    assert!(filled["area"].as_f64().unwrap() > plain["area"].as_f64().unwrap() + 0.7); // the hole: π·0.5² ≈ 0.785
    let kept = json_of(&run(&[
        "shape",
        &f,
        "--alpha",
        "0.02",
        "--fill-holes-below",
        "0.1",
    ]));
    assert_eq!(kept["holes"], 1);
    let fin = json_of(&run(&[
        "shape",
        &data("cgal_fin"),
        "--alpha",
        "30",
        "--drop-regions-below",
        "1000",
    ]));
    assert!(fin["regions"].as_u64().unwrap() < 14);
    let o = run(&[
        "shape",
        &f,
        "--alpha",
        "0.02",
        "--mode",
        "general",
        "--no-holes",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let o = run(&["shape", &f, "--alpha", "0.02", "--drop-regions-below", "-1"]);
    assert_eq!(o.status.code(), Some(2));
}
