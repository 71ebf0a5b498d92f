//! `alphashade shape` as a batch: several inputs and α in one run, globs, `--alphas-from`,
//! output names, the summary, `--jobs`, and a bad input among good ones (reported, the
//! others written, nothing half-written).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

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

fn ok(o: &Output) {
    assert!(
        o.status.success(),
        "exit {:?}: {}",
        o.status.code(),
        stderr(o)
    );
}

/// Three seeded point files in `dir/in`.
fn inputs(dir: &Path) -> Vec<PathBuf> {
    let d = dir.join("in");
    std::fs::create_dir_all(&d).unwrap();
    ["uniform", "annulus", "clusters"]
        .iter()
        .enumerate()
        .map(|(k, kind)| {
            let p = d.join(format!("{kind}.txt"));
            let seed = (k + 1).to_string();
            ok(&run(&[
                "generate",
                kind,
                "--points",
                "1500",
                "--seed",
                &seed,
                "-o",
                p.to_str().unwrap(),
            ]));
            p
        })
        .collect()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn several_inputs_and_alphas_give_one_output_each_identical_to_single_runs() {
    let dir = tempfile::tempdir().unwrap();
    let files = inputs(dir.path());
    let out = dir.path().join("out");
    let mut args = vec![
        "shape",
        "--backend",
        "cpu",
        "--alpha",
        "0.02,0.05",
        "--alpha",
        "0.1",
        "-o",
        s(&out),
    ];
    args.extend(files.iter().map(|p| s(p)));
    let o = run(&args);
    ok(&o);
    // No progress bar off a terminal: only the outputs' lines.
    assert!(
        stderr(&o)
            .lines()
            .all(|l| l.contains("_r0.") && l.contains(" region")),
        "no progress bar off a terminal: {}",
        stderr(&o)
    );
    let mut names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names.len(), 9);
    assert!(
        names.contains(&"annulus_r0.05.json".to_string()),
        "{names:?}"
    );
    for file in &files {
        for r in ["0.02", "0.05", "0.1"] {
            let single = run(&["shape", s(file), "--backend", "cpu", "--alpha", r]);
            ok(&single);
            let stem = file.file_stem().unwrap().to_str().unwrap();
            let batch = std::fs::read(out.join(format!("{stem}_r{r}.json"))).unwrap();
            assert_eq!(batch, single.stdout, "{stem} r={r}");
        }
    }
}

/// More α than the region forest's break-even: the run builds it first, and every shape is
/// still byte for byte the one a single run (regions labelled) writes.
#[test]
fn many_alphas_through_the_region_forest_equal_single_runs() {
    let dir = tempfile::tempdir().unwrap();
    let files = inputs(dir.path());
    let out = dir.path().join("out");
    let radii: Vec<String> = (0..12)
        .map(|k| format!("{}", 0.01 + 0.01 * k as f64))
        .collect();
    let list = radii.join(",");
    let o = run(&[
        "shape",
        "--backend",
        "cpu",
        "--alpha",
        &list,
        "-o",
        s(&out),
        s(&files[0]),
    ]);
    ok(&o);
    let stem = files[0].file_stem().unwrap().to_str().unwrap();
    for r in &radii {
        let single = run(&["shape", s(&files[0]), "--backend", "cpu", "--alpha", r]);
        ok(&single);
        let batch = std::fs::read(out.join(format!("{stem}_r{r}.json"))).unwrap();
        assert_eq!(batch, single.stdout, "{stem} r={r}");
    }
}

#[test]
fn globs_alphas_from_a_file_templates_and_the_summary() {
    let dir = tempfile::tempdir().unwrap();
    inputs(dir.path());
    let radii = dir.path().join("radii.txt");
    std::fs::write(&radii, "# radii\n0.03, 0.06\n0.12 # the last\n").unwrap();
    let out = dir.path().join("svg/");
    let summary = dir.path().join("summary.json");
    let pattern = format!("{}/in/*.txt", dir.path().display());
    let o = run(&[
        "shape",
        &pattern,
        "--alphas-from",
        s(&radii),
        "--format",
        "svg",
        "--name-template",
        "{stem}-{index}.{ext}",
        "-o",
        s(&out),
        "--summary",
        s(&summary),
        "--backend",
        "cpu",
    ]);
    ok(&o);
    for stem in ["annulus", "clusters", "uniform"] {
        for k in 0..3 {
            let svg = std::fs::read_to_string(out.join(format!("{stem}-{k}.svg"))).unwrap();
            assert!(svg.starts_with("<svg"));
        }
    }
    let doc: Value = serde_json::from_str(&std::fs::read_to_string(&summary).unwrap()).unwrap();
    assert_eq!(
        (doc["inputs"].as_u64(), doc["failed"].as_u64()),
        (Some(3), Some(0))
    );
    let runs = doc["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 9);
    // Sorted glob order, then α order; nested shapes: the area grows with α.
    assert!(runs[0]["input"].as_str().unwrap().ends_with("annulus.txt"));
    for r in runs.chunks(3) {
        let area: Vec<f64> = r.iter().map(|x| x["area"].as_f64().unwrap()).collect();
        assert!(area[0] <= area[1] && area[1] <= area[2], "{area:?}");
        for x in r {
            assert!(x["b0"].as_u64().unwrap() >= 1 && x["regions"].is_u64());
            for t in ["read_ms", "build_ms", "shape_ms", "write_ms"] {
                assert!(x[t].as_f64().unwrap() >= 0.0, "{t}");
            }
            assert!(x["error"].is_null());
        }
    }
    // A pattern matching nothing, a bad radius file: exit 2, named.
    let o = run(&[
        "shape",
        &format!("{}/none/*.txt", dir.path().display()),
        "--alpha",
        "1",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("matches no file"));
    std::fs::write(&radii, "0.1\n0.2 x\n").unwrap();
    let o = run(&["shape", &pattern, "--alphas-from", s(&radii), "-o", s(&out)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("radii.txt:2"), "{}", stderr(&o));
}

#[test]
fn a_bad_input_is_reported_and_the_others_are_written() {
    let dir = tempfile::tempdir().unwrap();
    let files = inputs(dir.path());
    let bad = dir.path().join("in/broken.txt");
    std::fs::write(&bad, "0 0\n1 1\nnot a number\n").unwrap();
    let out = dir.path().join("out");
    let summary = dir.path().join("summary.csv");
    let o = run(&[
        "shape",
        s(&files[0]),
        s(&bad),
        s(&files[1]),
        "--alpha",
        "0.05",
        "-o",
        s(&out),
        "--summary",
        s(&summary),
        "--backend",
        "cpu",
        "--jobs",
        "2",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("broken.txt:3"), "{}", stderr(&o));
    assert!(stderr(&o).contains("1 of 3 runs failed"), "{}", stderr(&o));
    assert!(out.join("uniform_r0.05.json").exists() && out.join("annulus_r0.05.json").exists());
    assert!(!out.join("broken_r0.05.json").exists());
    let csv = std::fs::read_to_string(&summary).unwrap();
    let rows: Vec<&str> = csv.lines().collect();
    assert!(rows[0].starts_with("input,alpha,radius,squared,mode,backend,output,triangles,area"));
    assert_eq!(rows.len(), 4);
    // Input order, whatever the thread that finished first.
    assert!(rows[1].starts_with(s(&files[0])));
    assert!(
        rows[2].contains("broken.txt") && rows[2].contains("not a number"),
        "{}",
        rows[2]
    );
    assert!(rows[3].starts_with(s(&files[1])));
}

#[test]
fn jobs_do_not_change_the_outputs() {
    let dir = tempfile::tempdir().unwrap();
    let files = inputs(dir.path());
    let outputs = |jobs: &str| {
        let out = dir.path().join(format!("jobs{jobs}"));
        let mut args = vec![
            "shape",
            "--auto",
            "one-region",
            "--backend",
            "cpu",
            "--jobs",
            jobs,
            "-o",
            s(&out),
        ];
        args.extend(files.iter().map(|p| s(p)));
        let o = run(&args);
        ok(&o);
        let mut all = Vec::new();
        for f in &files {
            let stem = f.file_stem().unwrap().to_str().unwrap();
            let found: Vec<PathBuf> = std::fs::read_dir(&out)
                .unwrap()
                .map(|e| e.unwrap().path())
                .filter(|p| p.file_name().unwrap().to_str().unwrap().starts_with(stem))
                .collect();
            assert_eq!(found.len(), 1);
            all.push(std::fs::read(&found[0]).unwrap());
        }
        all
    };
    assert_eq!(outputs("1"), outputs("3"));
}

#[test]
fn batch_usage_errors() {
    let dir = tempfile::tempdir().unwrap();
    let files = inputs(dir.path());
    // Several outputs need a directory.
    let o = run(&["shape", s(&files[0]), "--alpha", "0.1,0.2"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("-o DIR"), "{}", stderr(&o));
    // A template that would make two outputs one file.
    let out = dir.path().join("o");
    let o = run(&[
        "shape",
        s(&files[0]),
        s(&files[1]),
        "--alpha",
        "0.1",
        "--name-template",
        "x.{ext}",
        "-o",
        s(&out),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("{stem}"), "{}", stderr(&o));
    // Two inputs with one stem: refused before anything is written, pointing to a
    // placeholder that tells them apart.
    let other = dir.path().join("other");
    std::fs::create_dir_all(&other).unwrap();
    let twin = other.join("uniform.txt");
    std::fs::copy(&files[2], &twin).unwrap();
    let o = run(&[
        "shape",
        s(&files[0]),
        s(&twin),
        "--alpha",
        "0.1",
        "-o",
        s(&out),
        "--backend",
        "cpu",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("{parent}"), "{}", stderr(&o));
    assert!(!out.join("uniform_r0.1.json").exists());
    // --jobs 0, --summary - with the shape on standard output.
    assert_eq!(
        run(&["shape", s(&files[0]), "--alpha", "0.1", "--jobs", "0"])
            .status
            .code(),
        Some(2)
    );
    let o = run(&["shape", s(&files[0]), "--alpha", "0.1", "--summary", "-"]);
    assert_eq!(o.status.code(), Some(2));
}
