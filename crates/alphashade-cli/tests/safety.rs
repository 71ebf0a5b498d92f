//! A run never destroys what it does not own, and never reads an input wrong in silence:
//! outputs through links, devices and FIFOs, planted temporary names and permissions; every
//! path checked against every other before anything is written; names from α; signals;
//! `--jobs`; a failing summary; contradicting options; exact ties and values beyond the
//! doubles; pictures of degenerate input; and the everyday files read right or refused. The commands are the ones a careless user or
//! an attacker would type.

use std::collections::BTreeMap;
use std::os::unix::fs::{symlink, FileTypeExt, PermissionsExt};
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn bin() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_alphashade"));
    c.env("XDG_RUNTIME_DIR", std::env::temp_dir());
    c
}

fn run_in(dir: &Path, args: &[&str]) -> Output {
    bin()
        .current_dir(dir)
        .args(args)
        .output()
        .expect("alphashade runs")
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

/// A unit square with its centre, in `dir/sq.txt`.
fn square(dir: &Path) -> PathBuf {
    let p = dir.join("sq.txt");
    std::fs::write(&p, "0 0\n1 0\n1 1\n0 1\n0.5 0.5\n").unwrap();
    p
}

fn json(bytes: &[u8]) -> serde_json::Value {
    serde_json::from_slice(bytes).expect("JSON")
}

/// Every entry of `dir` (recursively): its kind and its bytes or link target.
fn snapshot(dir: &Path) -> BTreeMap<PathBuf, String> {
    let mut out = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in std::fs::read_dir(&d).unwrap().flatten() {
            let path = entry.path();
            let m = std::fs::symlink_metadata(&path).unwrap();
            let t = m.file_type();
            let what = if t.is_symlink() {
                format!("link {}", std::fs::read_link(&path).unwrap().display())
            } else if t.is_dir() {
                stack.push(path.clone());
                "dir".into()
            } else if t.is_fifo() {
                "fifo".into()
            } else {
                format!(
                    "file {:o} {}",
                    m.permissions().mode() & 0o777,
                    String::from_utf8_lossy(&std::fs::read(&path).unwrap())
                )
            };
            out.insert(path.strip_prefix(dir).unwrap().to_path_buf(), what);
        }
    }
    out
}

fn is_char_device(p: &str) -> bool {
    std::fs::metadata(p).is_ok_and(|m| m.file_type().is_char_device())
}

#[test]
fn outputs_through_devices_links_and_planted_names() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    square(d);
    // A device is written into, never replaced.
    ok(&run_in(
        d,
        &["shape", "sq.txt", "--alpha", "1", "-o", "/dev/null"],
    ));
    assert!(is_char_device("/dev/null"), "/dev/null is still a device");
    // A link to the process' standard output: written through, the link kept.
    symlink("/proc/self/fd/1", d.join("out.json")).unwrap();
    let o = run_in(d, &["shape", "sq.txt", "--alpha", "1", "-o", "out.json"]);
    ok(&o);
    assert_eq!(json(&o.stdout)["area"], 1.0);
    assert!(std::fs::symlink_metadata(d.join("out.json"))
        .unwrap()
        .file_type()
        .is_symlink());
    // A link to a file: the target replaced, the link kept, the mode kept.
    std::fs::write(d.join("target.json"), "old").unwrap();
    std::fs::set_permissions(
        d.join("target.json"),
        std::fs::Permissions::from_mode(0o640),
    )
    .unwrap();
    symlink("target.json", d.join("link.json")).unwrap();
    ok(&run_in(
        d,
        &["shape", "sq.txt", "--alpha", "1", "-o", "link.json"],
    ));
    assert_eq!(
        json(&std::fs::read(d.join("target.json")).unwrap())["area"],
        1.0
    );
    assert!(std::fs::symlink_metadata(d.join("link.json"))
        .unwrap()
        .file_type()
        .is_symlink());
    let mode = std::fs::metadata(d.join("target.json"))
        .unwrap()
        .permissions()
        .mode()
        & 0o777;
    assert_eq!(mode, 0o640);
    // A FIFO is written into.
    let fifo = d.join("pipe.json");
    assert!(Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap()
        .success());
    let reader = std::thread::spawn({
        let fifo = fifo.clone();
        move || std::fs::read(fifo).unwrap()
    });
    ok(&run_in(
        d,
        &["shape", "sq.txt", "--alpha", "1", "-o", "pipe.json"],
    ));
    assert_eq!(json(&reader.join().unwrap())["area"], 1.0);
    assert!(std::fs::symlink_metadata(&fifo)
        .unwrap()
        .file_type()
        .is_fifo());
    // A link planted under the temporary name of old is never written through.
    std::fs::write(d.join("victim.txt"), "precious").unwrap();
    let planted = format!(
        "ln -s victim.txt .o.json.$$.tmp; exec {} shape sq.txt --alpha 1 -o o.json",
        env!("CARGO_BIN_EXE_alphashade")
    );
    let o = Command::new("sh")
        .arg("-c")
        .arg(planted)
        .current_dir(d)
        .output()
        .unwrap();
    ok(&o);
    assert_eq!(
        std::fs::read_to_string(d.join("victim.txt")).unwrap(),
        "precious"
    );
    assert_eq!(json(&std::fs::read(d.join("o.json")).unwrap())["area"], 1.0);
}

/// Inputs, outputs, the summary and the α file are compared by identity before anything is
/// written; each conflict is exit 2 naming both, and nothing changes.
#[test]
fn every_path_is_checked_before_anything_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    square(d);
    std::fs::create_dir(d.join("so")).unwrap();
    std::fs::write(d.join("al.txt"), "0.5 1\n").unwrap();
    std::fs::write(d.join("one.txt"), "1\n").unwrap();
    symlink("sq.txt", d.join("alias.txt")).unwrap();
    let before = snapshot(d);
    for (args, both) in [
        (
            &[
                "shape",
                "sq.txt",
                "--alpha",
                "1",
                "-o",
                "so/x.json",
                "--summary",
                "so/x.json",
            ][..],
            ["the summary", "an output"],
        ),
        (
            &[
                "shape",
                "sq.txt",
                "--alphas-from",
                "one.txt",
                "-o",
                "one.txt",
            ][..],
            ["an output", "the α file"],
        ),
        (
            &["shape", "sq.txt", "--alpha", "1", "-o", "./alias.txt"][..],
            ["an output", "the input"],
        ),
        (
            &[
                "shape",
                "sq.txt",
                "--alpha",
                "1",
                "-o",
                "x.json",
                "--summary",
                "sq.txt",
            ][..],
            ["the summary", "the input"],
        ),
        (
            &["shape", "sq.txt", "alias.txt", "--alpha", "1", "-o", "out/"][..],
            ["the input", "the input"],
        ),
        (
            &[
                "shape",
                "sq.txt",
                "--alpha",
                "1,2",
                "--name-template",
                "x{index}.{ext}",
                "-o",
                "so/",
                "--summary",
                "so/x1.json",
            ][..],
            ["the summary", "an output"],
        ),
    ] {
        let o = run_in(d, args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        let e = stderr(&o);
        assert!(
            e.contains(both[0]) && e.contains(both[1]) && e.contains("one file"),
            "{args:?}: {e}"
        );
        assert_eq!(snapshot(d), before, "{args:?} changed the directory");
    }
    // Several outputs and a file for a directory: the α file is not lost.
    let o = run_in(
        d,
        &["shape", "sq.txt", "--alphas-from", "al.txt", "-o", "al.txt"],
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert_eq!(snapshot(d), before);
}

/// Distinct α give distinct names; a repeated α is refused; same-stem inputs from two
/// folders are told apart by a placeholder the message names.
#[test]
fn names_from_alpha_and_from_inputs() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    square(d);
    ok(&run_in(
        d,
        &[
            "shape",
            "sq.txt",
            "--alpha",
            "1e-200,2e-200,1e200",
            "-o",
            "names/",
            "-q",
        ],
    ));
    let mut names: Vec<String> = std::fs::read_dir(d.join("names"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(
        names,
        ["sq_r1e-200.json", "sq_r1e200.json", "sq_r2e-200.json"]
    );
    let big = json(&std::fs::read(d.join("names/sq_r1e200.json")).unwrap());
    assert_eq!(
        big["alpha"]["radius"], 1e200,
        "the radius as given, never null"
    );
    assert_eq!(big["triangles"].as_array().unwrap().len(), 4);
    for repeated in ["1,1", "0.5,0.50"] {
        let o = run_in(d, &["shape", "sq.txt", "--alpha", repeated, "-o", "rep/"]);
        assert_eq!(o.status.code(), Some(2));
        assert!(
            stderr(&o).contains("each α is asked once"),
            "{}",
            stderr(&o)
        );
    }
    std::fs::write(d.join("al.txt"), "0.5\n0.5 # again\n").unwrap();
    let o = run_in(
        d,
        &["shape", "sq.txt", "--alphas-from", "al.txt", "-o", "rep/"],
    );
    assert!(
        stderr(&o).contains("al.txt:1") && stderr(&o).contains("al.txt:2"),
        "{}",
        stderr(&o)
    );
    assert!(!d.join("rep").exists());
    for sub in ["a", "b"] {
        std::fs::create_dir(d.join(sub)).unwrap();
        std::fs::copy(d.join("sq.txt"), d.join(sub).join("p.txt")).unwrap();
    }
    let o = run_in(
        d,
        &["shape", "a/p.txt", "b/p.txt", "--alpha", "1", "-o", "st/"],
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("{parent}") && stderr(&o).contains("{input}"),
        "{}",
        stderr(&o)
    );
    for template in ["{parent}_{stem}.{ext}", "{input}.{ext}"] {
        let out = format!("st-{}/", template.len());
        ok(&run_in(
            d,
            &[
                "shape",
                "a/p.txt",
                "b/p.txt",
                "--alpha",
                "1",
                "-o",
                &out,
                "--name-template",
                template,
            ],
        ));
        assert_eq!(
            std::fs::read_dir(d.join(&out)).unwrap().count(),
            2,
            "{template}"
        );
    }
}

/// A run stopped by SIGTERM removes its temporary files: every output is whole or absent.
#[test]
fn a_signal_leaves_no_temporary_file() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    ok(&run_in(
        d,
        &["generate", "uniform", "--points", "300000", "-o", "big.txt"],
    ));
    let radii: Vec<String> = (1..=40).map(|k| format!("{}", 0.0004 * k as f64)).collect();
    let mut child = bin()
        .current_dir(d)
        .args([
            "shape",
            "big.txt",
            "--backend",
            "cpu",
            "-q",
            "-o",
            "out/",
            "--alpha",
            &radii.join(","),
        ])
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Wait for a temporary file, then stop the run.
    let start = Instant::now();
    let has_temporary = || {
        std::fs::read_dir(d.join("out"))
            .map(|r| {
                r.flatten()
                    .any(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
            })
            .unwrap_or(false)
    };
    while !has_temporary() {
        assert!(
            start.elapsed() < Duration::from_secs(120),
            "no temporary file appeared"
        );
        assert!(
            child.try_wait().unwrap().is_none(),
            "the run ended before it could be stopped"
        );
        std::thread::sleep(Duration::from_millis(1));
    }
    // SAFETY: kill only sends a signal to the child we started.
    unsafe { libc::kill(child.id() as i32, libc::SIGTERM) };
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(130), "stopped by the signal");
    for entry in std::fs::read_dir(d.join("out")).unwrap().flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        assert!(!name.ends_with(".tmp"), "{name} left behind");
        json(&std::fs::read(entry.path()).unwrap()); // whole
    }
}

/// `--jobs` beyond the inputs runs as many as there are; a failing summary still reports
/// every failed output; contradicting options are refused, the others satisfied together.
#[test]
fn jobs_summary_and_options() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::create_dir(d.join("many")).unwrap();
    for i in 0..3 {
        std::fs::copy(square(d), d.join(format!("many/{i}.txt"))).unwrap();
    }
    std::fs::write(d.join("many/bad.txt"), "0 0\n1 oops\n").unwrap();
    let start = Instant::now();
    let o = run_in(
        d,
        &[
            "shape",
            "many/*.txt",
            "--alpha",
            "1",
            "--jobs",
            "100000",
            "-o",
            "out/",
            "-q",
        ],
    );
    assert!(start.elapsed() < Duration::from_secs(60));
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(std::fs::read_dir(d.join("out")).unwrap().count(), 3);
    let o = run_in(
        d,
        &[
            "shape",
            "many/*.txt",
            "--alpha",
            "1",
            "-o",
            "out2/",
            "-q",
            "--summary",
            "no/such/dir/s.json",
        ],
    );
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(e.contains("bad.txt:2") && e.contains("s.json"), "{e}");
    // Windmill gaps filled, then every hole: the result has neither.
    ok(&run_in(
        d,
        &[
            "generate", "uniform", "--points", "50", "--seed", "3", "-o", "p50.txt",
        ],
    ));
    let o = run_in(
        d,
        &[
            "shape",
            "p50.txt",
            "--alpha",
            "0.113",
            "--no-holes",
            "--prevent-windmills",
            "-q",
        ],
    );
    ok(&o);
    assert_eq!(json(&o.stdout)["holes"], 0);
    let o = run_in(
        d,
        &[
            "shape",
            "p50.txt",
            "--alpha",
            "0.113",
            "--no-holes",
            "--prevent-windmills",
            "-q",
            "--format",
            "obj",
        ],
    );
    ok(&o);
    for conflict in ["--drop-regions-below", "--largest-region"] {
        let mut args = vec![
            "shape",
            "p50.txt",
            "--alpha",
            "0.113",
            "--protect-points",
            conflict,
        ];
        if conflict == "--drop-regions-below" {
            args.push("0.01");
        }
        let o = run_in(d, &args);
        assert_eq!(o.status.code(), Some(2));
        assert!(
            stderr(&o).contains("--protect-points with"),
            "{}",
            stderr(&o)
        );
    }
}

/// One point, copies of one point, collinear points: valid pictures.
#[test]
fn exact_at_ties_and_refused_beyond_the_doubles() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // The circumcircle of (0, 0), (7, 0), (5, 2) has r² = 29/2 exactly.
    std::fs::write(d.join("t.txt"), "0 0\n7 0\n5 2\n").unwrap();
    for backend in ["cpu", "gpu"] {
        let shape = |flag: &str, value: &str| {
            let o = run_in(
                d,
                &["shape", "t.txt", flag, value, "--backend", backend, "-q"],
            );
            ok(&o);
            json(&o.stdout)["triangles"].as_array().unwrap().len()
        };
        assert_eq!(
            shape("--alpha-squared", "14.5"),
            1,
            "{backend}: at the value it is in"
        );
        assert_eq!(
            shape("--alpha-squared", "14.499999999999998"),
            0,
            "{backend}: one double below it is out"
        );
        // The spectrum's radius, given back, selects that step; the double below does not.
        let o = run_in(
            d,
            &[
                "spectrum",
                "t.txt",
                "--mode",
                "regularized",
                "--backend",
                backend,
            ],
        );
        ok(&o);
        let r = json(&o.stdout)["values"][0].as_f64().unwrap();
        assert_eq!(
            shape("--alpha", &format!("{r:?}")),
            1,
            "{backend}: the spectrum's radius {r}"
        );
        assert_eq!(
            shape("--alpha", &format!("{:?}", r.next_down())),
            0,
            "{backend}: below {r}"
        );
    }
    // A sliver across 2e60, 1e-40 high: its squared circumradius is beyond the doubles.
    std::fs::write(d.join("far.txt"), "-1e60 0\n1e60 0\n0 1e-40\n").unwrap();
    for command in [
        vec!["shape", "far.txt", "--alpha", "inf", "--mode", "general"],
        vec!["spectrum", "far.txt"],
    ] {
        for backend in ["cpu", "gpu"] {
            let mut args = command.clone();
            args.extend(["--backend", backend]);
            let o = run_in(d, &args);
            assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
            assert!(
                stderr(&o).contains("exceeds the largest double"),
                "{}",
                stderr(&o)
            );
            assert!(o.stdout.is_empty());
        }
    }
}

#[test]
fn a_glob_takes_names_that_are_not_utf8() {
    use std::os::unix::ffi::OsStrExt;
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::create_dir(d.join("in")).unwrap();
    let latin1 = std::ffi::OsStr::from_bytes(b"caf\xe9.txt");
    for name in [std::ffi::OsStr::new("plain.txt"), latin1] {
        std::fs::write(d.join("in").join(name), "0 0\n1 0\n0 1\n").unwrap();
    }
    let o = run_in(
        d,
        &["shape", "in/*.txt", "--alpha", "1", "-o", "out/", "-q"],
    );
    ok(&o);
    let written: Vec<_> = std::fs::read_dir(d.join("out"))
        .unwrap()
        .flatten()
        .collect();
    assert_eq!(written.len(), 2, "{written:?}");
    // Named from the file's name as text (the byte that is not UTF-8 replaced).
    assert!(written
        .iter()
        .any(|e| e.file_name().to_string_lossy().starts_with("caf\u{fffd}")));
}

#[test]
fn pictures_of_degenerate_input() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    for (name, text) in [
        ("one", "3 4\n"),
        ("copies", "1 1\n1 1\n1 1\n"),
        ("line", "0 0\n1 0\n2 0\n"),
        ("tall", "5 0\n5 1e6\n"),
    ] {
        std::fs::write(d.join(format!("{name}.txt")), text).unwrap();
        let o = run_in(
            d,
            &[
                "shape",
                &format!("{name}.txt"),
                "--alpha",
                "1",
                "--format",
                "svg",
                "-q",
            ],
        );
        ok(&o);
        let svg = String::from_utf8(o.stdout).unwrap();
        let view_box = svg
            .split("viewBox=\"")
            .nth(1)
            .unwrap()
            .split('"')
            .next()
            .unwrap();
        let numbers: Vec<f64> = view_box.split(' ').map(|v| v.parse().unwrap()).collect();
        assert!(
            numbers.iter().all(|v| v.is_finite()) && numbers[2] > 0.0 && numbers[3] > 0.0,
            "{name}: {view_box}"
        );
        assert!(!svg.contains("NaN") && !svg.contains("inf"), "{name}");
        let png = d.join(format!("{name}.png"));
        ok(&run_in(
            d,
            &[
                "shape",
                &format!("{name}.txt"),
                "--alpha",
                "1",
                "-o",
                png.to_str().unwrap(),
                "-q",
            ],
        ));
        let pixmap = tiny_skia::Pixmap::decode_png(&std::fs::read(&png).unwrap()).expect("a PNG");
        assert!(pixmap.width() > 0 && pixmap.height() > 0, "{name}");
    }
}

/// Everyday files: pandas' index column, `id,lon,lat`, decimal commas, CR line ends, tiny
/// coordinates, UTF-16, endless input — read right, or exit 2 saying why.
#[test]
fn everyday_files_are_read_right_or_refused() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let wkt = |file: &str, extra: &[&str]| {
        let mut args = vec!["shape", file, "--alpha", "10", "--format", "wkt", "-q"];
        args.extend_from_slice(extra);
        run_in(d, &args)
    };
    std::fs::write(
        d.join("pandas.csv"),
        ",x,y\n0,0.5,0.5\n1,0.1,0.9\n2,0.4,0.1\n3,0.9,0.3\n",
    )
    .unwrap();
    let o = wkt("pandas.csv", &[]);
    ok(&o);
    assert_eq!(
        String::from_utf8_lossy(&o.stdout).trim(),
        "MULTIPOLYGON(((0.1 0.9,0.4 0.1,0.9 0.3,0.1 0.9)))"
    );
    std::fs::write(
        d.join("lonlat.csv"),
        "id,lon,lat\n7,10.5,50.1\n8,10.7,50.3\n9,10.9,50.0\n",
    )
    .unwrap();
    let o = wkt("lonlat.csv", &[]);
    ok(&o);
    assert_eq!(
        String::from_utf8_lossy(&o.stdout).trim(),
        "MULTIPOLYGON(((10.5 50.1,10.9 50,10.7 50.3,10.5 50.1)))"
    );
    std::fs::write(d.join("de.csv"), "x;y\n0,5;0,7\n0,1;0,2\n0,9;0,3\n").unwrap();
    let o = wkt("de.csv", &[]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("de.csv:2") && stderr(&o).contains("--decimal-comma"),
        "{}",
        stderr(&o)
    );
    let o = wkt("de.csv", &["--decimal-comma"]);
    ok(&o);
    assert_eq!(
        String::from_utf8_lossy(&o.stdout).trim(),
        "MULTIPOLYGON(((0.5 0.7,0.1 0.2,0.9 0.3,0.5 0.7)))"
    );
    let o = wkt("lonlat.csv", &["--x", "lat", "--y", "lon"]);
    ok(&o);
    assert!(String::from_utf8_lossy(&o.stdout).contains("50.1 10.5"));
    std::fs::write(d.join("mac.txt"), "0 0\r1 0\r0 1\r1 1\r").unwrap();
    let o = run_in(d, &["shape", "mac.txt", "--alpha", "1", "-q"]);
    ok(&o);
    assert_eq!(json(&o.stdout)["input_points"], 4);
    for tiny in ["1e-300", "1e-400"] {
        std::fs::write(d.join("tiny.txt"), format!("0 0\n1 0\n0 {tiny}\n")).unwrap();
        let o = run_in(d, &["shape", "tiny.txt", "--alpha", "1"]);
        assert_eq!(o.status.code(), Some(2), "{tiny}");
        assert!(
            stderr(&o).contains("tiny.txt:3: coordinate") && stderr(&o).contains("out of range"),
            "{tiny}: {}",
            stderr(&o)
        );
    }
    std::fs::write(d.join("wide.txt"), b"\xff\xfe0\x00 \x000\x00\n\x00").unwrap();
    let o = run_in(d, &["shape", "wide.txt", "--alpha", "1"]);
    assert!(stderr(&o).contains("UTF-16"), "{}", stderr(&o));
    let start = Instant::now();
    let o = run_in(d, &["shape", "/dev/zero", "--alpha", "1"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("longer than") && start.elapsed() < Duration::from_secs(60));
    let o = run_in(d, &["shape", "sq.txt", "--alpha", "1e-400"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("below the smallest"), "{}", stderr(&o));
}

mod paths_property {
    use super::*;
    use proptest::prelude::*;
    use proptest::test_runner::{Config, RngAlgorithm, RngSeed};

    /// The names a case draws from: files, links to them and to each other, a dangling
    /// link, a directory, a device, and names yet to be made.
    const POOL: [&str; 11] = [
        "a.txt",
        "b.txt",
        "al.txt",
        "la.txt",
        "lla.txt",
        "lout.json",
        "dangling.json",
        "d",
        "/dev/null",
        "new.json",
        "new.csv",
    ];

    fn setup(d: &Path) {
        std::fs::write(d.join("a.txt"), "0 0\n1 0\n1 1\n0 1\n").unwrap();
        std::fs::write(d.join("b.txt"), "0 0\n2 0\n0 2\n").unwrap();
        std::fs::write(d.join("al.txt"), "0.8\n").unwrap();
        std::fs::write(d.join("out.json"), "old").unwrap();
        symlink("a.txt", d.join("la.txt")).unwrap();
        symlink("la.txt", d.join("lla.txt")).unwrap();
        symlink("out.json", d.join("lout.json")).unwrap();
        symlink("made.json", d.join("dangling.json")).unwrap();
        std::fs::create_dir(d.join("d")).unwrap();
    }

    fn config() -> Config {
        Config {
            cases: 64,
            failure_persistence: None,
            rng_algorithm: RngAlgorithm::ChaCha,
            rng_seed: RngSeed::Fixed(27),
            ..Config::default()
        }
    }

    proptest! {
        #![proptest_config(config())]

        /// A run refuses before writing, or writes its outputs (through links, into
        /// devices) and nothing else changes.
        #[test]
        fn a_run_writes_its_outputs_or_nothing(
            inputs in proptest::sample::subsequence(&POOL[..5], 1..3),
            output in proptest::sample::select(&POOL[..]),
            summary in proptest::option::of(proptest::sample::select(&POOL[..])),
            alphas_from in proptest::option::of(proptest::sample::select(&POOL[..5])),
        ) {
            let dir = tempfile::tempdir().unwrap();
            let d = dir.path();
            setup(d);
            let mut args: Vec<String> = vec!["shape".into(), "-q".into(), "--backend".into(), "cpu".into()];
            args.extend(inputs.iter().map(|s| s.to_string()));
            match alphas_from {
                Some(f) => args.extend(["--alphas-from".into(), f.to_string()]),
                None => args.extend(["--alpha".into(), "0.8".into()]),
            }
            args.extend(["-o".into(), output.to_string()]);
            if let Some(s) = summary {
                args.extend(["--summary".into(), s.to_string()]);
            }
            let before = snapshot(d);
            let o = bin().current_dir(d).args(&args).output().unwrap();
            let after = snapshot(d);
            prop_assert!(is_char_device("/dev/null"));
            let code = o.status.code();
            prop_assert!(matches!(code, Some(0) | Some(2)), "{args:?}: {code:?} {}", stderr(&o));
            if code == Some(2) && !stderr(&o).contains("runs failed") {
                prop_assert_eq!(&before, &after, "{:?} refused ({}) but changed the directory", args, stderr(&o));
                return Ok(());
            }
            // What may change: the files the output and the summary resolve to (the output
            // a directory, with its files in it, when there are several).
            let resolve = |name: &str| -> Option<PathBuf> {
                if name.starts_with('/') { return None; }
                match name {
                    "la.txt" | "lla.txt" => Some("a.txt".into()),
                    "lout.json" => Some("out.json".into()),
                    "dangling.json" => Some("made.json".into()),
                    _ => Some(name.into()),
                }
            };
            let allowed: Vec<PathBuf> = [Some(output), summary].into_iter().flatten().filter_map(resolve).collect();
            for (path, what) in &after {
                if before.get(path) == Some(what) {
                    continue;
                }
                let in_output_dir = resolve(output).is_some_and(|o| path.parent() == Some(o.as_path()));
                let is_output_dir = resolve(output).as_deref() == Some(path.as_path()) && what == "dir";
                prop_assert!(
                    in_output_dir || is_output_dir || allowed.contains(path),
                    "{args:?} changed {path:?}: {what}"
                );
                prop_assert!(what.starts_with("file") || is_output_dir, "{path:?} is now {what}");
            }
            for (path, what) in &before {
                prop_assert!(after.contains_key(path), "{args:?} removed {path:?} ({what})");
            }
        }
    }
}
