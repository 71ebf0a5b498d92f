//! Every way the binary makes a shape, against every golden case: one α a run; 2, 5, 11 and
//! 20 α in one run (unsorted, 0 and ∞ among the longest), into a directory; a batch of every
//! golden input with `--jobs 2`; both modes; `--backend cpu` and `--backend gpu`. Every
//! output is byte for byte the JSON of the library's reference shape at its α (the shape of
//! that α's classification alone, itself checked against the oracle at the golden α), less
//! the `backend` and `adapter` fields. A failure names the path and the case.

#[path = "../../../tests/support/mod.rs"]
mod support;

use std::collections::{BTreeMap, HashMap};
use std::path::Path;
use std::process::{Command, Output};

use alphashade::io::{write_shape, OutputFormat, ShapeDocument};
use alphashade::{Alpha, AlphaShape, Classification, Mode, Shape};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_alphashade"))
}

/// A golden data set: its points, its family, and its golden radii by mode.
struct Input {
    dataset: String,
    points: Vec<[f64; 2]>,
    family: AlphaShape,
    goldens: BTreeMap<(u64, &'static str), serde_json::Value>,
}

impl Input {
    fn golden_radii(&self) -> Vec<f64> {
        let mut r: Vec<f64> = self.goldens.keys().map(|k| f64::from_bits(k.0)).collect();
        r.sort_by(f64::total_cmp);
        r.dedup();
        r
    }

    /// The reference's JSON at `radius` (and its differences from the golden case there).
    fn reference(&self, radius: f64, mode: Mode) -> (Vec<u8>, Vec<String>) {
        let alpha = Alpha::radius(radius).unwrap();
        let t = self.family.triangulation();
        let c = Classification::new(t, self.family.filtration(), alpha, mode);
        let shape = Shape::from_classification(t, &c, alpha, mode);
        let diffs = match self.goldens.get(&(radius.to_bits(), mode.name())) {
            Some(g) => support::shape_diffs(&shape, t, &self.points, g),
            None => Vec::new(),
        };
        let mut out = Vec::new();
        let doc = ShapeDocument::cpu(&shape, &self.points, &self.family);
        write_shape(&doc, OutputFormat::Json, &mut out).unwrap();
        (out, diffs)
    }
}

fn inputs() -> Vec<Input> {
    let mut goldens: BTreeMap<String, BTreeMap<(u64, &'static str), serde_json::Value>> =
        BTreeMap::new();
    for case in support::shape_cases() {
        goldens
            .entry(case.dataset.clone())
            .or_default()
            .insert((case.radius.to_bits(), case.mode.name()), case.golden);
    }
    goldens
        .into_iter()
        .map(|(dataset, goldens)| {
            let points = support::load_points(&dataset);
            Input {
                family: AlphaShape::new(&points).unwrap(),
                dataset,
                points,
                goldens,
            }
        })
        .collect()
}

/// A radius as the command line takes it back to the same double.
fn arg(radius: f64) -> String {
    if radius.is_infinite() {
        "inf".into()
    } else {
        format!("{radius}")
    }
}

fn failed(o: &Output) -> Option<String> {
    (!o.status.success()).then(|| {
        format!(
            "exit {:?}: {}",
            o.status.code(),
            String::from_utf8_lossy(&o.stderr)
        )
    })
}

/// One check: the output at `radius` against the reference.
struct Check<'a> {
    input: &'a Input,
    radius: f64,
    output: Vec<u8>,
}

/// A path: its name and the outputs it makes for `inputs` at `radii` in `mode` on `backend`
/// (in `dir`), or why it failed.
type PathFn = for<'a> fn(&'a [Input], &[f64], &str, &str, &Path) -> Result<Vec<Check<'a>>, String>;

fn shape_command(mode: &str, backend: &str) -> Command {
    let mut c = bin();
    c.args(["shape", "--mode", mode, "--backend", backend, "-q"]);
    c
}

fn paths() -> Vec<(&'static str, PathFn)> {
    vec![
        (
            "shape, one α a run, to stdout",
            |inputs, radii, mode, backend, _| {
                let mut checks = Vec::new();
                for &radius in radii {
                    let o = shape_command(mode, backend)
                        .arg(support::data_path(&inputs[0].dataset))
                        .args(["--alpha", &arg(radius)])
                        .output()
                        .unwrap();
                    if let Some(e) = failed(&o) {
                        return Err(e);
                    }
                    checks.push(Check {
                        input: &inputs[0],
                        radius,
                        output: o.stdout,
                    });
                }
                Ok(checks)
            },
        ),
        (
            "shape, several α in one run, into a directory",
            |inputs, radii, mode, backend, dir| {
                let list: Vec<String> = radii.iter().map(|&r| arg(r)).collect();
                let o = shape_command(mode, backend)
                    .arg(support::data_path(&inputs[0].dataset))
                    .args(["--alpha", &list.join(",")])
                    .args(["--name-template", "{index}.{ext}", "-o"])
                    .arg(format!("{}/", dir.display()))
                    .output()
                    .unwrap();
                if let Some(e) = failed(&o) {
                    return Err(e);
                }
                Ok(radii
                    .iter()
                    .enumerate()
                    .map(|(k, &radius)| Check {
                        input: &inputs[0],
                        radius,
                        output: std::fs::read(dir.join(format!("{k}.json"))).unwrap_or_default(),
                    })
                    .collect())
            },
        ),
        (
            "a batch of every input, --jobs 2",
            |inputs, radii, mode, backend, dir| {
                let list: Vec<String> = radii.iter().map(|&r| arg(r)).collect();
                let mut c = shape_command(mode, backend);
                for input in inputs {
                    c.arg(support::data_path(&input.dataset));
                }
                let o = c
                    .args(["--alpha", &list.join(",")])
                    .args([
                        "--jobs",
                        "2",
                        "--name-template",
                        "{stem}_{index}.{ext}",
                        "-o",
                    ])
                    .arg(format!("{}/", dir.display()))
                    .output()
                    .unwrap();
                if let Some(e) = failed(&o) {
                    return Err(e);
                }
                let mut checks = Vec::new();
                for input in inputs {
                    for (k, &radius) in radii.iter().enumerate() {
                        let name = format!("{}_{k}.json", input.dataset);
                        checks.push(Check {
                            input,
                            radius,
                            output: std::fs::read(dir.join(name)).unwrap_or_default(),
                        });
                    }
                }
                Ok(checks)
            },
        ),
    ]
}

#[test]
fn every_cli_path_matches_every_golden() {
    let inputs = inputs();
    let backends = support::cli_backends(env!("CARGO_BIN_EXE_alphashade"));
    // By (data set, radius bits, mode): the JSON, and how it differs from the golden case.
    type Reference = (Vec<u8>, Vec<String>);
    let mut references: HashMap<(String, u64, &str), Reference> = HashMap::new();
    let mut failures = Vec::new();
    let mut checked = 0;
    // The batch asks every input at one golden radius of each (the radii scale apart).
    let mut batch_radii: Vec<f64> = inputs.iter().map(|i| i.golden_radii()[0]).collect();
    batch_radii.sort_by(f64::total_cmp);
    batch_radii.dedup();
    let tmp = tempfile::tempdir().unwrap();
    let mut run = 0;
    for (name, path) in paths() {
        for &backend in backends {
            for mode in [Mode::General, Mode::Regularized] {
                let mut cases: Vec<(&[Input], Vec<f64>)> = Vec::new();
                if name.starts_with("a batch") {
                    cases.push((&inputs[..], batch_radii.clone()));
                } else {
                    for (k, input) in inputs.iter().enumerate() {
                        let golden = input.golden_radii();
                        if name.contains("one α") {
                            cases.push((&inputs[k..=k], golden));
                            continue;
                        }
                        let spectrum = input.family.spectrum(Mode::General);
                        for n in support::SEVERAL {
                            cases.push((
                                &inputs[k..=k],
                                support::several_radii(&golden, &spectrum, n),
                            ));
                        }
                    }
                }
                for (these, radii) in cases {
                    run += 1;
                    let dir = tmp.path().join(run.to_string());
                    std::fs::create_dir_all(&dir).unwrap();
                    let what = |dataset: &str| {
                        format!(
                            "{name} × {dataset}, {backend}, {} ({} α)",
                            mode.name(),
                            radii.len()
                        )
                    };
                    let checks = match path(these, &radii, mode.name(), backend, &dir) {
                        Ok(c) => c,
                        Err(e) => {
                            failures.push(format!("{}: {e}", what(&these[0].dataset)));
                            continue;
                        }
                    };
                    for check in checks {
                        checked += 1;
                        let key = (
                            check.input.dataset.clone(),
                            check.radius.to_bits(),
                            mode.name(),
                        );
                        let (reference, golden_diffs) = references
                            .entry(key)
                            .or_insert_with(|| check.input.reference(check.radius, mode));
                        let at =
                            format!("{} at radius {}", what(&check.input.dataset), check.radius);
                        if !golden_diffs.is_empty() {
                            failures.push(format!("{at}: the reference differs from the golden case: {golden_diffs:?}"));
                        }
                        if check.output.is_empty() {
                            failures.push(format!("{at}: no output"));
                        } else if support::as_cpu(&check.output) != *reference {
                            failures.push(format!("{at}: not the reference's bytes"));
                        }
                    }
                }
            }
        }
    }
    eprintln!("{checked} outputs checked on {backends:?}");
    assert!(
        failures.is_empty(),
        "{} failures:\n{}",
        failures.len(),
        failures.join("\n")
    );
}
