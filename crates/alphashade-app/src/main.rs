//! `alphashade-app`: α-shapes under an α slider.
//!
//! ```text
//! alphashade-app [INPUT] [--alpha R] [--mode regularized|general]
//! ```
//! With no INPUT it opens a built-in example (the Examples menu has more). Open a file by
//! path in the side panel or drop it on the window; loading runs off the UI thread and a bad
//! file shows its error without touching the data on screen.

mod app;
mod dataset;
mod view;

use std::path::PathBuf;
use std::process::ExitCode;

use alphashade::Mode;

use crate::dataset::{Example, Source};

struct Args {
    source: Source,
    alpha: Option<f64>,
    mode: Mode,
}

fn parse_args(args: impl Iterator<Item = String>) -> Result<Args, String> {
    let mut parsed = Args {
        source: Source::Example(Example::LetterA),
        alpha: None,
        mode: Mode::Regularized,
    };
    let mut args = args.peekable();
    while let Some(a) = args.next() {
        match a.as_str() {
            "--alpha" => {
                let v = args.next().ok_or("--alpha needs a radius")?;
                let r: f64 = v
                    .parse()
                    .map_err(|_| format!("--alpha {v}: not a number"))?;
                alphashade::Alpha::radius(r).map_err(|e| format!("--alpha {v}: {e}"))?;
                parsed.alpha = Some(r);
            }
            "--mode" => {
                let v = args.next().ok_or("--mode needs regularized or general")?;
                parsed.mode = v.parse().map_err(|e: String| format!("--mode {v}: {e}"))?;
            }
            "-h" | "--help" => return Err(String::new()),
            flag if flag.starts_with("--") => return Err(format!("unknown option {flag}")),
            path => parsed.source = Source::File(PathBuf::from(path)),
        }
    }
    Ok(parsed)
}

fn main() -> ExitCode {
    let args = match parse_args(std::env::args().skip(1)) {
        Ok(a) => a,
        Err(m) => {
            if !m.is_empty() {
                eprintln!("alphashade-app: {m}");
            }
            eprintln!("usage: alphashade-app [INPUT] [--alpha R] [--mode regularized|general]");
            return ExitCode::from(2);
        }
    };
    let options = eframe::NativeOptions {
        viewport: eframe::egui::ViewportBuilder::default()
            .with_inner_size([1280.0, 800.0])
            .with_drag_and_drop(true),
        ..Default::default()
    };
    let result = eframe::run_native(
        "alphashade",
        options,
        Box::new(move |cc| {
            let adapter = cc
                .wgpu_render_state
                .as_ref()
                .map(|s| {
                    let info = s.adapter.get_info();
                    format!("{} / {:?}", info.name, info.backend)
                })
                .unwrap_or_else(|| "no wgpu adapter".into());
            Ok(Box::new(app::AlphaShapeApp::new(
                &cc.egui_ctx,
                args.source,
                args.alpha,
                args.mode,
                adapter,
            )))
        }),
    );
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("alphashade-app: cannot open a window: {e}");
            ExitCode::from(3)
        }
    }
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
        assert_eq!((a.alpha, a.mode), (Some(0.5), Mode::General));
        assert!(parse_args(["--alpha", "-1"].map(String::from).into_iter()).is_err());
        assert!(parse_args(["--alpha"].map(String::from).into_iter()).is_err());
        assert!(parse_args(["--bogus"].map(String::from).into_iter()).is_err());
        let d = parse_args(std::iter::empty()).unwrap();
        assert_eq!(d.source, Source::Example(Example::LetterA));
    }
}
