//! The app driven by a script: `--screenshot PATH` renders the first frame of the loaded
//! data and writes it as a PNG; `--bench-frames N` sweeps α over N frames (across the whole
//! spectrum: logarithmically in the radius, through the values in order for weighted data) and prints the frame times. Both close the window when done
//! and leave their outcome for `main`'s exit code.

use std::path::PathBuf;
use std::sync::mpsc::{channel, Receiver};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use alphashade::io::output::write_file_atomically;
use eframe::egui;

/// Frames drawn after the data arrives before measuring or capturing: the first ones
/// compile the draw pipelines' shaders and classify for the first time.
const WARM_UP_FRAMES: usize = 3;
/// A script that has not finished by then (no frame rendered, no screenshot delivered) gives
/// up with an error instead of running forever.
const DEADLINE: Duration = Duration::from_secs(600);

/// The outcome of a script: `Ok(report)` or `Err(message)`; `None` while running.
pub type Outcome = Arc<Mutex<Option<Result<String, String>>>>;

/// What the command line asked the app to do by itself.
#[derive(Default)]
pub struct Script {
    /// Write the first frame with the data as a PNG here.
    pub screenshot: Option<PathBuf>,
    /// Sweep α over this many frames and print their times.
    pub bench_frames: Option<usize>,
    /// Where the outcome goes.
    pub outcome: Outcome,
    started: Option<Instant>,
    frames_with_data: usize,
    frame_times: Vec<Duration>,
    last_frame: Option<Instant>,
    shot: Option<Receiver<Result<String, String>>>,
}

/// What the app should do this frame.
pub enum Step {
    /// Nothing asked, or nothing to do yet.
    Idle,
    /// Set the slider to this value (a bench-frames sweep).
    Value(f64),
}

impl Script {
    /// A script that writes `screenshot` and/or runs `bench_frames` frames.
    pub fn new(screenshot: Option<PathBuf>, bench_frames: Option<usize>) -> Self {
        Script {
            screenshot,
            bench_frames,
            ..Default::default()
        }
    }

    /// Whether a script is running (the app then repaints continuously).
    pub fn active(&self) -> bool {
        self.screenshot.is_some() || self.bench_frames.is_some()
    }

    /// Called once per frame. `loaded` tells whether the data is there (or `Err` with the
    /// load error); `sweep` gives the slider's value a fraction of the way across the data's
    /// values, and `label` names the data and the drawing path for the report.
    pub fn frame(
        &mut self,
        ctx: &egui::Context,
        loaded: Result<bool, &str>,
        sweep: &dyn Fn(f64) -> f64,
        label: &str,
    ) -> Step {
        if !self.active() || self.finished() {
            return Step::Idle;
        }
        let now = Instant::now();
        let started = *self.started.get_or_insert(now);
        ctx.request_repaint();
        match loaded {
            Err(e) => return self.finish(ctx, Err(e.to_string())),
            Ok(false) => {
                if now - started > DEADLINE {
                    return self.finish(ctx, Err("the data did not load in time".into()));
                }
                return Step::Idle;
            }
            Ok(true) => {}
        }
        self.frames_with_data += 1;
        if now - started > DEADLINE {
            return self.finish(ctx, Err("the script did not finish in time".into()));
        }
        if let Some(path) = self.screenshot.clone() {
            if let Some(rx) = &self.shot {
                if let Ok(result) = rx.try_recv() {
                    return self.finish(ctx, result);
                }
            } else if self.frames_with_data > WARM_UP_FRAMES {
                let (send, receive) = channel();
                self.shot = Some(receive);
                let wake = ctx.clone();
                ctx.request_screenshot(move |image| {
                    let _ = send.send(write_png(&path, &image));
                    wake.request_repaint();
                });
            }
            return Step::Idle;
        }
        let Some(frames) = self.bench_frames else {
            return Step::Idle;
        };
        // The time from one frame's start to the next: the whole frame, classification,
        // drawing and presenting included.
        if let Some(last) = self.last_frame {
            if self.frames_with_data > WARM_UP_FRAMES + 1 {
                self.frame_times.push(now - last);
            }
        }
        self.last_frame = Some(now);
        if self.frame_times.len() >= frames {
            let report = frame_report(&self.frame_times, label);
            return self.finish(ctx, Ok(report));
        }
        let k = self.frame_times.len() as f64 / (frames.max(2) - 1) as f64;
        Step::Value(sweep(k.min(1.0)))
    }

    fn finished(&self) -> bool {
        self.outcome.lock().map(|o| o.is_some()).unwrap_or(true)
    }

    fn finish(&mut self, ctx: &egui::Context, result: Result<String, String>) -> Step {
        if let Ok(mut o) = self.outcome.lock() {
            *o = Some(result);
        }
        ctx.send_viewport_cmd(egui::ViewportCommand::Close);
        Step::Idle
    }
}

/// Median, 90th percentile and largest frame time.
pub fn frame_report(times: &[Duration], label: &str) -> String {
    let mut ms: Vec<f64> = times.iter().map(|t| t.as_secs_f64() * 1e3).collect();
    ms.sort_by(f64::total_cmp);
    let at = |q: f64| {
        ms.get(((ms.len() as f64 - 1.0) * q).round() as usize)
            .copied()
    };
    let f = |v: Option<f64>| v.map_or("-".into(), |v| format!("{v:.1}"));
    format!(
        "bench-frames: {} frames sweeping α, {label}: median {} ms, p90 {} ms, max {} ms",
        ms.len(),
        f(at(0.5)),
        f(at(0.9)),
        f(ms.last().copied()),
    )
}

/// The screenshot as a PNG at `path` (written to a temporary file and renamed).
fn write_png(path: &std::path::Path, image: &egui::ColorImage) -> Result<String, String> {
    let [w, h] = image.size;
    let size = tiny_skia::IntSize::from_wh(w as u32, h as u32)
        .ok_or_else(|| format!("an empty screenshot ({w}×{h})"))?;
    // The window is opaque: premultiplied and straight alpha are the same here.
    let bytes: Vec<u8> = image.pixels.iter().flat_map(|c| c.to_array()).collect();
    let pixmap = tiny_skia::Pixmap::from_vec(bytes, size).ok_or("a malformed screenshot")?;
    let png = pixmap.encode_png().map_err(|e| e.to_string())?;
    write_file_atomically(path, &[], |out| out.write_all(&png)).map_err(|e| e.to_string())?;
    Ok(format!("wrote {} ({w}×{h})", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_report_gives_median_p90_and_max() {
        let times: Vec<Duration> = (1..=10).map(Duration::from_millis).collect();
        let r = frame_report(&times, "x");
        assert!(r.contains("10 frames"), "{r}");
        assert!(
            r.contains("median 6.0 ms") || r.contains("median 5.0 ms"),
            "{r}"
        );
        assert!(r.contains("max 10.0 ms"), "{r}");
        assert!(frame_report(&[], "x").contains("median - ms"));
    }

    #[test]
    fn a_screenshot_is_written_as_png() {
        let dir = std::env::temp_dir().join(format!("alphashade-shot-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("shot.png");
        let image = egui::ColorImage::filled([4, 3], egui::Color32::from_rgb(10, 20, 30));
        write_png(&path, &image).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        assert_eq!(&bytes[1..4], b"PNG");
        let back = tiny_skia::Pixmap::decode_png(&bytes).unwrap();
        assert_eq!((back.width(), back.height()), (4, 3));
        assert_eq!(back.pixel(1, 1).unwrap().red(), 10);
        assert!(write_png(&path, &egui::ColorImage::filled([0, 0], egui::Color32::RED)).is_err());
        let _ = std::fs::remove_dir_all(&dir);
    }
}
