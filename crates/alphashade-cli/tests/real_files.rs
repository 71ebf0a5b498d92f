//! Files people have: LAS/LAZ made by another tool (laspy, `tests/data/lidar/make.py`) give
//! the golden shapes on both backends; `--class` and `--every`; the CRS of a LAS header, a
//! GeoJSON `crs` member or `--crs` carried to JSON, GeoJSON and a `.prj` beside WKT, in a
//! batch too; GeoPackage and FlatGeobuf as GDAL's `ogrinfo` reads them, on every golden;
//! what cannot be read is exit 2.

#[path = "../../../tests/support/mod.rs"]
mod support;

use std::io::Write;
use std::path::PathBuf;
use std::process::{Command, Output, Stdio};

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

fn lidar(name: &str) -> String {
    support::root()
        .join("data/lidar")
        .join(name)
        .display()
        .to_string()
}

/// Whether the GPU backend is there to test (it must be under ALPHASHADE_REQUIRE_GPU=1).
fn gpu_here() -> bool {
    let o = run(&[
        "shape",
        &support::data_path("three_points").display().to_string(),
        "--alpha",
        "1",
        "--backend",
        "gpu",
        "-q",
    ]);
    let here = o.status.success();
    assert!(
        here || !support::gpu_required(),
        "ALPHASHADE_REQUIRE_GPU=1 but no adapter"
    );
    here
}

/// The document of a golden case's shape, the shape checked against the golden first.
fn golden_document(case: &support::ShapeCase) -> Vec<u8> {
    use alphashade::io::{write_shape, OutputFormat, ShapeDocument};
    let (points, family, shape) = support::golden_shape(case);
    let mut out = Vec::new();
    write_shape(
        &ShapeDocument::cpu(&shape, &points, &family),
        OutputFormat::Json,
        &mut out,
    )
    .unwrap();
    out
}

/// The LAZ of cgal_fin gives, on each backend, the document the text gives; on the CPU
/// that is the golden shape's.
#[test]
fn laz_gives_the_golden_shapes_on_both_backends() {
    let laz = lidar("cgal_fin.laz");
    let text = support::data_path("cgal_fin").display().to_string();
    let mut backends = vec!["cpu"];
    if gpu_here() {
        backends.push("gpu");
    }
    let cases: Vec<_> = support::shape_cases()
        .into_iter()
        .filter(|c| c.dataset == "cgal_fin")
        .collect();
    assert!(cases.len() >= 6);
    for backend in backends {
        for case in &cases {
            let args = |input: &str| {
                ok(&[
                    "shape",
                    input,
                    "--alpha",
                    &case.radius.to_string(),
                    "--mode",
                    case.mode.name(),
                    "--backend",
                    backend,
                    "-q",
                ])
                .stdout
            };
            let from_laz = args(&laz);
            assert!(
                from_laz == args(&text),
                "{} on {backend}: LAZ ≠ text",
                case.name
            );
            if backend == "cpu" {
                assert!(
                    from_laz == golden_document(case),
                    "{}: not the golden shape",
                    case.name
                );
            }
        }
    }
    // Several α in one run, into a folder: the same files as from the text.
    let dir = tempfile::tempdir().unwrap();
    for (input, sub) in [(&laz, "laz"), (&text, "text")] {
        let out = dir.path().join(sub);
        ok(&[
            "shape",
            input,
            "--alpha",
            "15.6,30,48",
            "-o",
            &format!("{}/", out.display()),
            "-q",
        ]);
    }
    let names = |sub: &str| {
        let mut v: Vec<String> = std::fs::read_dir(dir.path().join(sub))
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    };
    let (a, b) = (names("laz"), names("text"));
    assert_eq!(a.len(), 3);
    for (x, y) in a.iter().zip(&b) {
        assert_eq!(x.replace("cgal_fin", ""), y.replace("cgal_fin", ""));
        assert!(
            std::fs::read(dir.path().join("laz").join(x)).unwrap()
                == std::fs::read(dir.path().join("text").join(y)).unwrap(),
            "{x}"
        );
    }
}

/// The header's CRS goes to every output that holds one.
#[test]
fn the_crs_is_carried() {
    let dir = tempfile::tempdir().unwrap();
    let path = |name: &str| dir.path().join(name).display().to_string();
    let laz = lidar("letter_a_utm.laz");
    // JSON names it, GeoJSON has the crs member, WKT a .prj beside it.
    let doc = json(&ok(&["shape", &laz, "--alpha", "30", "-q"]));
    assert_eq!(doc["crs"], "EPSG:25832");
    ok(&[
        "shape",
        &laz,
        "--alpha",
        "30",
        "-o",
        &path("a.geojson"),
        "-q",
    ]);
    let gj: Value =
        serde_json::from_str(&std::fs::read_to_string(path("a.geojson")).unwrap()).unwrap();
    assert_eq!(
        gj["crs"]["properties"]["name"],
        "urn:ogc:def:crs:EPSG::25832"
    );
    let las = lidar("letter_a_utm.las");
    ok(&["shape", &las, "--alpha", "30", "-o", &path("a.wkt"), "-q"]);
    let prj = std::fs::read_to_string(path("a.prj")).unwrap();
    assert!(
        prj.starts_with(r#"PROJCS["ETRS89 / UTM zone 32N""#),
        "{prj}"
    );
    // --crs states it for a text file (and replaces a file's).
    let text = lidar("letter_a_utm.txt");
    ok(&[
        "shape",
        &text,
        "--alpha",
        "30",
        "--crs",
        "EPSG:25832",
        "-o",
        &path("t.geojson"),
        "-q",
    ]);
    let gj2: Value =
        serde_json::from_str(&std::fs::read_to_string(path("t.geojson")).unwrap()).unwrap();
    assert_eq!(gj2, gj);
    let doc = json(&ok(&[
        "shape",
        &laz,
        "--alpha",
        "30",
        "--crs",
        "EPSG:3857",
        "-q",
    ]));
    assert_eq!(doc["crs"], "EPSG:3857");
    // A GeoJSON input's crs member comes through; WGS 84 is GeoJSON's own and not written.
    let positions: Vec<String> = std::fs::read_to_string(&text)
        .unwrap()
        .lines()
        .map(|l| {
            let f: Vec<&str> = l.split(' ').collect();
            format!("[{},{}]", f[0], f[1])
        })
        .collect();
    let named = format!(
        r#"{{"type":"Feature","crs":{{"type":"name","properties":{{"name":"urn:ogc:def:crs:EPSG::25832"}}}},"properties":{{}},"geometry":{{"type":"MultiPoint","coordinates":[{}]}}}}"#,
        positions.join(",")
    );
    std::fs::write(path("points.geojson"), named).unwrap();
    ok(&[
        "shape",
        &path("points.geojson"),
        "--alpha",
        "30",
        "-o",
        &path("g.geojson"),
        "-q",
    ]);
    let g: Value =
        serde_json::from_str(&std::fs::read_to_string(path("g.geojson")).unwrap()).unwrap();
    assert_eq!(g, gj);
    ok(&[
        "shape",
        &text,
        "--alpha",
        "30",
        "--crs",
        "EPSG:4326",
        "-o",
        &path("w.geojson"),
        "-q",
    ]);
    let w: Value =
        serde_json::from_str(&std::fs::read_to_string(path("w.geojson")).unwrap()).unwrap();
    assert!(w.get("crs").is_none());
    // Without a CRS there is no crs field and no .prj.
    let plain = json(&ok(&["shape", &text, "--alpha", "30", "-q"]));
    assert!(plain.get("crs").is_none());
    ok(&["shape", &text, "--alpha", "30", "-o", &path("n.wkt"), "-q"]);
    assert!(!dir.path().join("n.prj").exists());
    // A batch: each WKT with its .prj.
    let out = format!("{}/", path("batch"));
    std::fs::copy(&las, path("b.las")).unwrap();
    ok(&[
        "shape",
        &laz,
        &path("b.las"),
        "--alpha",
        "30,40",
        "--format",
        "wkt",
        "-o",
        &out,
        "-q",
    ]);
    let mut files: Vec<String> = std::fs::read_dir(path("batch"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    files.sort();
    assert_eq!(files.len(), 8, "{files:?}");
    assert_eq!(
        files.iter().filter(|f| f.ends_with(".prj")).count(),
        4,
        "{files:?}"
    );
}

/// `--class` and `--every` pick what the text twin's rows say; a LAZ on standard input is
/// read; what cannot be read is exit 2 with the file's name.
#[test]
fn classes_thinning_streams_and_refusals() {
    let dir = tempfile::tempdir().unwrap();
    let laz = lidar("letter_a_utm.laz");
    let rows = std::fs::read_to_string(lidar("letter_a_utm.txt")).unwrap();
    let kept: String = rows
        .lines()
        .filter(|l| l.ends_with(" 2") || l.ends_with(" 6"))
        .step_by(2)
        .map(|l| format!("{l}\n"))
        .collect();
    let twin = dir.path().join("kept.txt");
    std::fs::write(&twin, kept).unwrap();
    let a = ok(&[
        "shape",
        &laz,
        "--alpha",
        "30",
        "--class",
        "2,6",
        "--every",
        "2",
        "--crs",
        "EPSG:25832",
        "-q",
    ]);
    let b = ok(&[
        "shape",
        twin.to_str().unwrap(),
        "--alpha",
        "30",
        "--crs",
        "EPSG:25832",
        "-q",
    ]);
    assert!(a.stdout == b.stdout);
    // Standard input, known by its first bytes.
    let mut child = bin()
        .args(["shape", "-", "--alpha", "30", "-q"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    child
        .stdin
        .take()
        .unwrap()
        .write_all(&std::fs::read(&laz).unwrap())
        .unwrap();
    let piped = child.wait_with_output().unwrap();
    assert!(piped.status.success());
    assert_eq!(json(&piped)["regions"], 1);
    // Refused, exit 2.
    let cut: PathBuf = dir.path().join("cut.laz");
    std::fs::write(&cut, &std::fs::read(&laz).unwrap()[..5000]).unwrap();
    let text = lidar("letter_a_utm.txt");
    for (args, says) in [
        (
            vec!["shape", cut.to_str().unwrap(), "--alpha", "30"],
            "cut.laz",
        ),
        (
            vec!["shape", &text, "--alpha", "30", "--class", "2"],
            "--class",
        ),
        (
            vec!["shape", &text, "--alpha", "30", "--crs", "Lambert"],
            "EPSG:N or a WKT",
        ),
        (
            vec!["shape", &text, "--alpha", "30", "--every", "0"],
            "every",
        ),
    ] {
        let o = run(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(says), "{args:?}: {err}");
    }
}

/// `--explode`: one GeoJSON feature per region, their areas and holes adding up to the
/// shape's, on the goldens; for other formats, exit 2.
#[test]
fn explode_writes_a_feature_per_region() {
    let dir = tempfile::tempdir().unwrap();
    let mut cases = 0;
    for case in support::shape_cases() {
        let input = support::data_path(&case.dataset).display().to_string();
        let r = case.radius.to_string();
        let whole = json(&ok(&[
            "shape",
            &input,
            "--alpha",
            &r,
            "--mode",
            case.mode.name(),
            "-q",
        ]));
        let out = dir.path().join(format!("{}.geojson", case.name));
        ok(&[
            "shape",
            &input,
            "--alpha",
            &r,
            "--mode",
            case.mode.name(),
            "--explode",
            "-o",
            out.to_str().unwrap(),
            "-q",
        ]);
        let doc: Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
        let regions: Vec<&Value> = doc["features"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|f| f["properties"]["part"] == "region")
            .collect();
        assert_eq!(
            regions.len() as u64,
            whole["regions"].as_u64().unwrap(),
            "{}",
            case.name
        );
        let holes: u64 = regions
            .iter()
            .map(|f| f["properties"]["holes"].as_u64().unwrap())
            .sum();
        assert_eq!(holes, whole["holes"].as_u64().unwrap(), "{}", case.name);
        let area: f64 = regions
            .iter()
            .map(|f| f["properties"]["area"].as_f64().unwrap())
            .sum();
        let expected = whole["area"].as_f64().unwrap();
        assert!(
            (area - expected).abs() <= 1e-9 * expected.max(1e-300),
            "{}: {area} vs {expected}",
            case.name
        );
        for (i, f) in regions.iter().enumerate() {
            assert_eq!(f["geometry"]["type"], "Polygon");
            assert_eq!(f["properties"]["region"], i);
            assert_eq!(f["properties"]["alpha_radius"].as_f64(), Some(case.radius));
        }
        cases += 1;
    }
    assert!(cases >= 10);
    let text = support::data_path("cgal_fin").display().to_string();
    let o = run(&[
        "shape",
        &text,
        "--alpha",
        "30",
        "--explode",
        "--format",
        "wkt",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--explode"));
}

/// A `.prj` is never written over another CRS's, nor beside what is not WKT; a crs member
/// that names nothing known is exit 2 pointing to --crs; --crs is refused where no output
/// holds it; no point of the classes asked for says so.
#[test]
fn the_crs_is_never_guessed_nor_clobbered() {
    let dir = tempfile::tempdir().unwrap();
    let path = |name: &str| dir.path().join(name).display().to_string();
    let laz = lidar("letter_a_utm.laz");
    std::fs::write(path("roads.prj"), "GEOGCS[\"the shapefile's\"]").unwrap();
    let o = run(&["shape", &laz, "--alpha", "30", "-o", &path("roads.wkt")]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("roads.prj"));
    assert!(!dir.path().join("roads.wkt").exists());
    assert_eq!(
        std::fs::read_to_string(path("roads.prj")).unwrap(),
        "GEOGCS[\"the shapefile's\"]"
    );
    // The same text again (a second run) is fine.
    for _ in 0..2 {
        ok(&[
            "shape",
            &laz,
            "--alpha",
            "30",
            "-o",
            &path("twice.wkt"),
            "-q",
        ]);
    }
    // JSON under a .wkt name: no .prj.
    ok(&[
        "shape",
        &laz,
        "--alpha",
        "30",
        "--format",
        "json",
        "-o",
        &path("j.wkt"),
        "-q",
    ]);
    assert!(!dir.path().join("j.prj").exists());
    // A crs member alphashade cannot name.
    let linked = r#"{"type":"MultiPoint","crs":{"type":"link","properties":{"href":"x.prj"}},"coordinates":[[0,0],[1,0],[0,1]]}"#;
    std::fs::write(path("linked.geojson"), linked).unwrap();
    let o = run(&["shape", &path("linked.geojson"), "--alpha", "1"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("--crs"),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let doc = json(&ok(&[
        "shape",
        &path("linked.geojson"),
        "--alpha",
        "1",
        "--crs",
        "EPSG:2056",
        "-q",
    ]));
    assert_eq!(doc["crs"], "EPSG:2056");
    // --crs where nothing carries it; classes no point has.
    let o = run(&["spectrum", &laz, "--crs", "EPSG:2056"]);
    assert_eq!(o.status.code(), Some(2));
    let o = run(&["shape", &laz, "--alpha", "30", "--class", "9"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("--class [9]"),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
}

/// GDAL's `ogrinfo` on a file (scripts/test installs it: the GIS outputs are tested by the
/// tool people open them with, so a machine without it fails here rather than skipping).
fn ogrinfo(args: &[&str]) -> String {
    let o = Command::new("ogrinfo")
        .arg("-ro")
        .args(args)
        .output()
        .unwrap_or_else(|e| {
            panic!("ogrinfo (GDAL, Debian's gdal-bin, which scripts/test installs): {e}")
        });
    assert!(
        o.status.success(),
        "ogrinfo {args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8(o.stdout).unwrap()
}

/// The count, the sum of the `area` and `holes` attributes and of GDAL's own area of the
/// geometries of a GIS output's region features (summed here: GDAL 3.6's SUM over
/// OGR_GEOM_AREA is not the sum of the features' areas).
fn region_sums(path: &str) -> (f64, f64, f64, f64) {
    let filter = if path.ends_with(".fgb") {
        " WHERE part = 'region'"
    } else {
        ""
    };
    let listing = ogrinfo(&[
        "-q",
        "-geom=NO",
        "-dialect",
        "OGRSQL",
        "-sql",
        &format!("SELECT area, holes, OGR_GEOM_AREA AS geometry_area FROM regions{filter}"),
        path,
    ]);
    let values = |name: &str| -> Vec<f64> {
        let prefix = format!("  {name} (");
        listing
            .lines()
            .filter(|l| l.starts_with(&prefix))
            .map(|l| l.rsplit(" = ").next().unwrap().parse().unwrap())
            .collect()
    };
    let (area, holes, geometry_area) = (values("area"), values("holes"), values("geometry_area"));
    assert!(
        area.len() == holes.len() && area.len() == geometry_area.len(),
        "{listing}"
    );
    let n = listing
        .lines()
        .filter(|l| l.starts_with("OGRFeature("))
        .count();
    assert_eq!(n, area.len(), "{listing}");
    (
        n as f64,
        area.iter().sum(),
        holes.iter().sum(),
        geometry_area.iter().sum(),
    )
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * b.abs().max(1e-300)
}

/// GDAL reads the GeoPackage and FlatGeobuf outputs of every golden case: a layer
/// `regions` with a feature per region, their areas (as attributes and as GDAL measures
/// the geometries) and holes adding up to the golden shape's.
#[test]
fn gdal_reads_every_golden_shape() {
    let dir = tempfile::tempdir().unwrap();
    let mut cases = 0;
    for case in support::shape_cases() {
        let golden: Value = serde_json::from_slice(&golden_document(&case)).unwrap();
        let input = support::data_path(&case.dataset).display().to_string();
        for ext in ["gpkg", "fgb"] {
            let out = dir.path().join(format!("{}.{ext}", case.name));
            let out = out.to_str().unwrap();
            ok(&[
                "shape",
                &input,
                "--alpha",
                &case.radius.to_string(),
                "--mode",
                case.mode.name(),
                "-o",
                out,
                "-q",
            ]);
            let (n, area, holes, geometry_area) = region_sums(out);
            let what = format!("{} ({ext})", case.name);
            assert_eq!(n, golden["regions"].as_f64().unwrap(), "{what}");
            assert_eq!(holes, golden["holes"].as_f64().unwrap(), "{what}");
            let expected = golden["area"].as_f64().unwrap();
            assert!(close(area, expected), "{what}: {area} vs {expected}");
            assert!(
                close(geometry_area, expected),
                "{what}: {geometry_area} vs {expected}"
            );
        }
        cases += 1;
    }
    assert!(cases >= 68);
}

/// The layers GDAL sees: the LAZ header's CRS (or --crs, an EPSG code or a WKT of its
/// own), GENERAL mode's singular layers, an empty layer, a batch of several α, and the
/// same content from both backends.
#[test]
fn gdal_reads_the_layers_and_their_crs() {
    let dir = tempfile::tempdir().unwrap();
    let path = |name: &str| dir.path().join(name).display().to_string();
    let laz = lidar("letter_a_utm.laz");
    let doc = json(&ok(&["shape", &laz, "--alpha", "30", "-q"]));
    let regions = doc["regions"].as_f64().unwrap();
    assert!(regions >= 1.0);
    for ext in ["gpkg", "fgb"] {
        let out = path(&format!("a.{ext}"));
        ok(&["shape", &laz, "--alpha", "30", "-o", &out, "-q"]);
        let info = ogrinfo(&["-so", "-al", &out]);
        assert!(info.contains("Layer name: regions"), "{info}");
        assert!(info.contains("Geometry: Polygon"), "{ext}: {info}");
        assert!(
            info.contains(&format!("Feature Count: {regions}")),
            "{info}"
        );
        // The CRS's own identifier closes its WKT.
        assert!(info.contains("ID[\"EPSG\",25832]]"), "{ext}: {info}");
        assert!(info.contains("alpha_radius: Real"), "{info}");
        let (n, area, ..) = region_sums(&out);
        assert_eq!(n, regions);
        assert!(close(area, doc["area"].as_f64().unwrap()));
        // A CRS known by its WKT alone.
        let own = path(&format!("own.{ext}"));
        ok(&[
            "shape",
            &laz,
            "--alpha",
            "30",
            "--crs",
            r#"LOCAL_CS["site grid",UNIT["metre",1]]"#,
            "-o",
            &own,
            "-q",
        ]);
        let info = ogrinfo(&["-so", "-al", &own]);
        assert!(info.contains("site grid"), "{ext}: {info}");
        assert!(!info.contains("25832"), "{ext}: {info}");
        // Nothing at a radius below every edge's.
        let empty = path(&format!("empty.{ext}"));
        ok(&["shape", &laz, "--alpha", "1e-9", "-o", &empty, "-q"]);
        let info = ogrinfo(&["-so", "-al", &empty]);
        assert!(info.contains("Feature Count: 0"), "{ext}: {info}");
    }
    // GENERAL mode: the singular edges and vertices too.
    let cgal = support::data_path("cgal_fin").display().to_string();
    let general = json(&ok(&[
        "shape", &cgal, "--alpha", "30", "--mode", "general", "-q",
    ]));
    let edges = general["singular_edges"].as_array().unwrap().len();
    let vertices = general["singular_vertices"].as_array().unwrap().len();
    assert!(edges > 0);
    let gpkg = path("general.gpkg");
    ok(&[
        "shape", &cgal, "--alpha", "30", "--mode", "general", "-o", &gpkg, "-q",
    ]);
    for (layer, count, geometry) in [
        (
            "regions",
            general["regions"].as_u64().unwrap() as usize,
            "Polygon",
        ),
        ("singular_edges", edges, "Line String"),
        ("singular_vertices", vertices, "Point"),
    ] {
        let info = ogrinfo(&["-so", &gpkg, layer]);
        assert!(
            info.contains(&format!("Feature Count: {count}")),
            "{layer}: {info}"
        );
        assert!(
            info.contains(&format!("Geometry: {geometry}")),
            "{layer}: {info}"
        );
    }
    let fgb = path("general.fgb");
    ok(&[
        "shape", &cgal, "--alpha", "30", "--mode", "general", "-o", &fgb, "-q",
    ]);
    let parts = ogrinfo(&[
        "-q",
        "-dialect",
        "OGRSQL",
        "-sql",
        "SELECT DISTINCT part FROM regions",
        &fgb,
    ]);
    for part in ["region", "singular_edges", "singular_vertices"] {
        assert!(
            parts.contains(&format!("part (String) = {part}")),
            "{parts}"
        );
    }
    // Several α into a folder: a GeoPackage each, with its own count.
    let out = format!("{}/", path("batch"));
    ok(&[
        "shape",
        &cgal,
        "--alpha",
        "15.6,30,48",
        "--format",
        "gpkg",
        "-o",
        &out,
        "-q",
    ]);
    for r in ["15.6", "30", "48"] {
        let one = json(&ok(&["shape", &cgal, "--alpha", r, "-q"]));
        let file = path(&format!("batch/cgal_fin_r{r}.gpkg"));
        let (n, area, ..) = region_sums(&file);
        assert_eq!(n, one["regions"].as_f64().unwrap(), "{file}");
        assert!(close(area, one["area"].as_f64().unwrap()), "{file}");
    }
    // The LAZ and its text twin (the CRS stated): the same features, both in EPSG:25832
    // (the LAZ's WKT is its own text); both backends too (FlatGeobuf has no timestamp:
    // the same bytes).
    let features = |f: &str| {
        let all = ogrinfo(&["-al", f]);
        all.split_once("OGRFeature")
            .map(|(_, rest)| rest.to_string())
            .unwrap()
    };
    let text = lidar("letter_a_utm.txt");
    for ext in ["gpkg", "fgb"] {
        let twin = path(&format!("twin.{ext}"));
        ok(&[
            "shape",
            &text,
            "--alpha",
            "30",
            "--crs",
            "EPSG:25832",
            "-o",
            &twin,
            "-q",
        ]);
        let laz_file = path(&format!("a.{ext}"));
        assert!(features(&twin) == features(&laz_file), "{ext}");
        assert!(ogrinfo(&["-so", "-al", &twin]).contains("ID[\"EPSG\",25832]]"));
    }
    if gpu_here() {
        let mut files = Vec::new();
        for backend in ["cpu", "gpu"] {
            for ext in ["gpkg", "fgb"] {
                let out = path(&format!("{backend}.{ext}"));
                ok(&[
                    "shape",
                    &cgal,
                    "--alpha",
                    "30",
                    "--mode",
                    "general",
                    "--backend",
                    backend,
                    "-o",
                    &out,
                    "-q",
                ]);
                files.push(out);
            }
        }
        assert!(std::fs::read(&files[1]).unwrap() == std::fs::read(&files[3]).unwrap());
        assert_eq!(features(&files[0]), features(&files[2]));
    }
}
