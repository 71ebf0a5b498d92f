//! `alphashade-app`: α-shapes under an α slider.
//!
//! ```text
//! alphashade-app [INPUT | --input INPUT] [--weights | --radii] [--weight-column NAME]
//!                [--alpha R | --alpha-squared A] [--mode regularized|general]
//!                [--screenshot PATH] [--bench-frames N]
//! ```
//! With no INPUT it opens a built-in example (the Examples menu has more). `--weights`
//! reads a weight for each point of a text file (`--radii`: a radius, w = r²), as
//! `alphashade shape` does; the slider is then A (disc i has squared radius wᵢ + A). Open a file by
//! path in the side panel or drop it on the window; loading runs off the UI thread and a bad
//! file shows its error without touching the data on screen.
//!
//! `--screenshot PATH` renders the data (at `--alpha`) and writes the window as a PNG;
//! `--bench-frames N` sweeps α over N frames and prints the frame times; both then exit
//! (0 done, 2 with the error on stderr).

use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;

use alphashade::io::read::WeightColumn;
use alphashade::{Alpha, Mode};
use alphashade_app::app::{AlphaShapeApp, Gpu};
use alphashade_app::dataset::{Example, Source};
use alphashade_app::script::Script;
use eframe::egui_wgpu::{self, wgpu};

struct Args {
    source: Source,
    alpha: Option<Alpha>,
    mode: Mode,
    screenshot: Option<PathBuf>,
    bench_frames: Option<usize>,
}

const USAGE: &str = "usage: alphashade-app [INPUT | --input INPUT] [--weights | --radii] \
[--weight-column NAME] [--alpha R | --alpha-squared A] [--mode regularized|general] \
[--screenshot PATH] [--bench-frames N]";

fn parse_args(args: impl Iterator<Item = String>) -> Result<Args, String> {
    let mut parsed = Args {
        source: Source::Example(Example::LetterA),
        alpha: None,
        mode: Mode::Regularized,
        screenshot: None,
        bench_frames: None,
    };
    let (mut path, mut column, mut squared): (Option<PathBuf>, Option<WeightColumn>, bool) =
        (None, None, false);
    let mut column_name = None;
    let mut args = args.peekable();
    while let Some(a) = args.next() {
        match a.as_str() {
            "--alpha" | "--alpha-squared" => {
                let (flag, what) = match a.as_str() {
                    "--alpha" => ("--alpha", "a radius"),
                    _ => ("--alpha-squared", "a number A"),
                };
                let v = args.next().ok_or(format!("{flag} needs {what}"))?;
                let x: f64 = v.parse().map_err(|_| format!("{flag} {v}: not a number"))?;
                let alpha = match flag {
                    "--alpha" => Alpha::radius(x),
                    _ => Alpha::squared(x),
                };
                if parsed.alpha.is_some() {
                    return Err("give --alpha or --alpha-squared once".into());
                }
                parsed.alpha = Some(alpha.map_err(|e| format!("{flag} {v}: {e}"))?);
                squared = flag == "--alpha-squared";
            }
            "--weights" | "--radii" => {
                if column.is_some() {
                    return Err("give --weights or --radii once".into());
                }
                column = Some(WeightColumn {
                    name: None,
                    radius: a == "--radii",
                });
            }
            "--weight-column" => {
                let v = args.next().ok_or("--weight-column needs a column name")?;
                column_name = Some(v);
            }
            "--mode" => {
                let v = args.next().ok_or("--mode needs regularized or general")?;
                parsed.mode = v.parse().map_err(|e: String| format!("--mode {v}: {e}"))?;
            }
            "--input" => {
                let v = args.next().ok_or("--input needs a file")?;
                path = Some(PathBuf::from(v));
            }
            "--screenshot" => {
                let v = args.next().ok_or("--screenshot needs a PNG path")?;
                parsed.screenshot = Some(PathBuf::from(v));
            }
            "--bench-frames" => {
                let v = args.next().ok_or("--bench-frames needs a frame count")?;
                let n: usize = v
                    .parse()
                    .ok()
                    .filter(|&n| n > 0)
                    .ok_or_else(|| format!("--bench-frames {v}: not a positive count"))?;
                parsed.bench_frames = Some(n);
            }
            flag if flag.starts_with("--") => return Err(format!("unknown option {flag}")),
            file => path = Some(PathBuf::from(file)),
        }
    }
    if let Some(name) = column_name {
        let Some(c) = column.as_mut() else {
            return Err("--weight-column names the column of --weights or --radii".into());
        };
        c.name = Some(name);
    }
    match (path, column) {
        (Some(path), None) => parsed.source = Source::File(path),
        (Some(path), Some(column)) => parsed.source = Source::Weighted(path, column),
        (None, Some(_)) => return Err("--weights and --radii need an INPUT file".into()),
        (None, None) => {}
    }
    // A negative A is an amount added to weights: plain points have none.
    let weighted = matches!(parsed.source, Source::Weighted(..));
    if squared && !weighted && parsed.alpha.is_some_and(|a| a.as_squared() < 0.0) {
        return Err("--alpha-squared: a negative A is for weighted points (--weights)".into());
    }
    Ok(parsed)
}

/// `--help`: what the app is, its options, and where the batch tool is.
const HELP: &str =
    "alphashade-app: the α-shape of a point set under a slider, drawn from the GPU's buffers.

Opens the built-in letter A, or INPUT (text/CSV, GeoJSON, PLY, LAS/LAZ). The slider steps through the
critical radii; the picture shows the triangles, boundary and singular edges of the shape, and
with the discs on, the discs whose union the shape is the nerve of.

Options:
  INPUT, --input INPUT   the point file to open
  --weights              read a weight for each point (text: the w/weight column, else the third)
  --radii                read a radius r for each point instead (w = r²)
  --weight-column NAME   the header's name of that column
  --alpha R              start at radius R (weighted: A = R²)
  --alpha-squared A      start at A (weighted points: disc i has squared radius wᵢ + A)
  --mode MODE            regularized (default) or general
  --screenshot PATH      draw one frame, save it as PNG and quit
  --bench-frames N       draw N frames and print their timings
  -h, --help             this text
  -V, --version          the version

The same shapes in batch, as files: `alphashade shape`; which α: `alphashade suggest`.";

fn main() -> ExitCode {
    let given: Vec<String> = std::env::args().skip(1).collect();
    if given.iter().any(|a| a == "-h" || a == "--help") {
        println!("{HELP}\n\n{USAGE}");
        return ExitCode::SUCCESS;
    }
    if given.iter().any(|a| a == "-V" || a == "--version") {
        println!("alphashade-app {}", env!("CARGO_PKG_VERSION"));
        return ExitCode::SUCCESS;
    }
    let args = match parse_args(given.into_iter()) {
        Ok(a) => a,
        Err(m) => {
            if !m.is_empty() {
                eprintln!("alphashade-app: {m}");
            }
            eprintln!("{USAGE}");
            return ExitCode::from(2);
        }
    };
    let script = Script::new(args.screenshot, args.bench_frames);
    let outcome = Arc::clone(&script.outcome);
    let mut options = eframe::NativeOptions {
        viewport: eframe::egui::ViewportBuilder::default()
            .with_inner_size([1280.0, 800.0])
            .with_drag_and_drop(true),
        ..Default::default()
    };
    options.wgpu_options.wgpu_setup = wgpu_setup();
    if args.bench_frames.is_some() {
        // A benchmark measures frames, not the display's refresh.
        options.wgpu_options.surface.present_mode = wgpu::PresentMode::AutoNoVsync;
    }
    let result = eframe::run_native(
        "alphashade",
        options,
        Box::new(move |cc| {
            let (adapter, gpu) = match cc.wgpu_render_state.as_ref().map(Gpu::from_render_state) {
                Some(Ok(gpu)) => (gpu.adapter.clone(), Some(gpu)),
                Some(Err(e)) => {
                    eprintln!("alphashade-app: the GPU cannot draw ({e}): drawing on the CPU");
                    ("wgpu adapter without drawing".into(), None)
                }
                None => ("no wgpu adapter".into(), None),
            };
            Ok(Box::new(AlphaShapeApp::new(
                &cc.egui_ctx,
                args.source,
                args.alpha,
                args.mode,
                adapter,
                gpu,
                script,
            )))
        }),
    );
    if let Err(e) = result {
        eprintln!("alphashade-app: cannot open a window: {e}");
        return ExitCode::from(3);
    }
    match outcome.lock().ok().and_then(|mut o| o.take()) {
        Some(Ok(report)) => {
            println!("{report}");
            ExitCode::SUCCESS
        }
        Some(Err(e)) => {
            eprintln!("alphashade-app: {e}");
            ExitCode::from(2)
        }
        None => ExitCode::SUCCESS,
    }
}

/// eframe's device with the adapter's full limits (the triangulation's buffers are large)
/// and f64 shaders where the adapter has them (the classes are then decided on the CPU's exact
/// values, as on the CPU).
fn wgpu_setup() -> egui_wgpu::WgpuSetup {
    let mut setup = egui_wgpu::WgpuSetupCreateNew::without_display_handle();
    setup.device_descriptor = Arc::new(|adapter: &wgpu::Adapter| wgpu::DeviceDescriptor {
        label: Some("alphashade-app device"),
        required_features: adapter.features() & wgpu::Features::SHADER_F64,
        required_limits: adapter.limits(),
        ..Default::default()
    });
    egui_wgpu::WgpuSetup::CreateNew(setup)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arguments() {
        let a = parse_args(
            ["pts.csv", "--alpha", "0.5", "--mode", "general"]
                .map(String::from)
                .into_iter(),
        )
        .unwrap();
        assert_eq!(a.source, Source::File(PathBuf::from("pts.csv")));
        assert_eq!(
            (a.alpha, a.mode),
            (Some(Alpha::radius(0.5).unwrap()), Mode::General)
        );
        assert!(parse_args(["--alpha", "-1"].map(String::from).into_iter()).is_err());
        assert!(parse_args(["--alpha"].map(String::from).into_iter()).is_err());
        assert!(parse_args(["--bogus"].map(String::from).into_iter()).is_err());
        let s = parse_args(
            [
                "--input",
                "a.txt",
                "--screenshot",
                "a.png",
                "--bench-frames",
                "7",
            ]
            .map(String::from)
            .into_iter(),
        )
        .unwrap();
        assert_eq!(s.source, Source::File(PathBuf::from("a.txt")));
        assert_eq!(s.screenshot, Some(PathBuf::from("a.png")));
        assert_eq!(s.bench_frames, Some(7));
        for bad in [["--bench-frames", "0"], ["--bench-frames", "x"]] {
            assert!(parse_args(bad.map(String::from).into_iter()).is_err());
        }
        let d = parse_args(std::iter::empty()).unwrap();
        assert_eq!(d.source, Source::Example(Example::LetterA));
        // Weighted files: the column, by name or as radii; A of any sign with weights.
        let w = parse_args(
            [
                "--radii",
                "t.csv",
                "--weight-column",
                "range",
                "--alpha-squared",
                "-0.5",
            ]
            .map(String::from)
            .into_iter(),
        )
        .unwrap();
        let column = WeightColumn {
            name: Some("range".into()),
            radius: true,
        };
        assert_eq!(w.source, Source::Weighted(PathBuf::from("t.csv"), column));
        assert_eq!(w.alpha, Some(Alpha::squared(-0.5).unwrap()));
        for (bad, why) in [
            (&["--weights"][..], "need an INPUT file"),
            (
                &["a.txt", "--weight-column", "w"],
                "names the column of --weights",
            ),
            (
                &["a.txt", "--alpha-squared", "-1"],
                "a negative A is for weighted",
            ),
            (&["a.txt", "--alpha", "1", "--alpha-squared", "1"], "once"),
            (&["a.txt", "--weights", "--radii"], "once"),
        ] {
            let e = parse_args(bad.iter().map(|s| s.to_string())).err().unwrap();
            assert!(e.contains(why), "{bad:?}: {e}");
        }
    }
}
