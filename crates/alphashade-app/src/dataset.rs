//! A point set loaded for the app: its filtration, built once (off the UI thread), with the
//! spectra and the automatic α the panel offers.

use std::path::PathBuf;
use std::sync::mpsc::{channel, Receiver};
use std::sync::Arc;

use alphashade::gpu::{GpuAlphaShape, GpuContext};
use alphashade::io::read::{read_file, ReadOptions};
use alphashade::io::Crs;
use alphashade::{AlphaShape, Mode, OptimalAlpha, PersistencePair};

/// Where points come from.
#[derive(Debug, Clone, PartialEq)]
pub enum Source {
    /// A file (text/CSV, GeoJSON, PLY, LAS/LAZ).
    File(PathBuf),
    /// A built-in, seeded example.
    Example(Example),
}

/// The built-in examples.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Example {
    /// 3000 points sampled in a letter "A".
    LetterA,
    /// 4000 points in an annulus.
    Annulus,
    /// 5000 points in eight clusters.
    Clusters,
}

impl Example {
    /// Every example, for the menu.
    pub const ALL: [Example; 3] = [Example::LetterA, Example::Annulus, Example::Clusters];

    /// The menu label.
    pub fn label(self) -> &'static str {
        match self {
            Example::LetterA => "Letter A (3000 points)",
            Example::Annulus => "Annulus (4000 points)",
            Example::Clusters => "Clusters (5000 points)",
        }
    }

    fn points(self) -> Vec<[f64; 2]> {
        match self {
            Example::LetterA => alphashade::generate::letter_a(3000, 1),
            Example::Annulus => alphashade::generate::annulus(4000, 0.5, 1.0, 1),
            Example::Clusters => alphashade::generate::clusters(5000, 8, 0.12, 1),
        }
    }
}

impl Source {
    /// A short name for titles and exported files.
    pub fn name(&self) -> String {
        match self {
            Source::File(p) => p
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| "points".into()),
            Source::Example(e) => match e {
                Example::LetterA => "letter_a".into(),
                Example::Annulus => "annulus".into(),
                Example::Clusters => "clusters".into(),
            },
        }
    }
}

/// A loaded point set.
pub struct Dataset {
    /// Where it came from.
    pub source: Source,
    /// The input points, by input index.
    pub points: Vec<[f64; 2]>,
    /// The file's CRS, carried to the exports that hold one.
    pub crs: Option<Crs>,
    /// The triangulation and filtration (shared with the workers that compute shapes, which
    /// so never hold — and never drop — the GPU resources).
    pub family: Arc<AlphaShape>,
    /// Critical radii of each mode, ascending.
    pub spectrum_general: Vec<f64>,
    /// See `spectrum_general`.
    pub spectrum_regularized: Vec<f64>,
    /// The automatic α values.
    pub optimal: OptimalAlpha,
    /// The Betti curves as plot lines `[log₁₀ radius, b]` for b0 and b1, at most
    /// [`PLOT_STEPS`] steps each (a plot a few hundred pixels wide shows no more).
    pub betti_plot: [Vec<[f64; 2]>; 2],
    /// The persistence diagram's points `[birth, death]` (radii) for H0 and H1: the
    /// [`DIAGRAM_POINTS`] most persistent finite pairs.
    pub diagram: [Vec<[f64; 2]>; 2],
    /// The same filtration resident on the GPU (eframe's device), for drawing; `None`
    /// without a device.
    pub gpu: Option<Arc<GpuAlphaShape>>,
    /// Why the GPU is not drawing, when it was asked to and failed.
    pub gpu_error: Option<String>,
}

impl Dataset {
    /// Reads (or generates) and builds everything on the calling thread, and uploads it to
    /// `gpu` when given (a GPU failure is reported in `gpu_error`; the CPU still draws).
    pub fn load(source: Source, gpu: Option<&GpuContext>) -> Result<Dataset, String> {
        let (points, crs) = match &source {
            Source::File(path) => {
                let file =
                    read_file(path, None, &ReadOptions::default()).map_err(|e| e.to_string())?;
                (file.points, file.crs)
            }
            Source::Example(e) => (e.points(), None),
        };
        let family = AlphaShape::new(&points).map_err(|e| e.to_string())?;
        let (resident, gpu_error) = match gpu {
            None => (None, None),
            Some(ctx) => match GpuAlphaShape::new(ctx, family.triangulation().clone()) {
                // The draw shaders bind the buffers whole (the kernels walk windows).
                Ok(g) if !g.resident().fits_one_binding(ctx) => (
                    None,
                    Some(format!(
                        "the data is too large to draw from the GPU (a buffer exceeds one \
                         {}-byte binding)",
                        ctx.max_binding_bytes()
                    )),
                ),
                Ok(g) => (Some(Arc::new(g)), None),
                Err(e) => (None, Some(e.to_string())),
            },
        };
        let betti_curve = family.betti_curve();
        // The slider asks for many α: the whole filtration's region forest makes each one
        // cheaper.
        let family = family.with_region_forest();
        Ok(Dataset {
            crs,
            spectrum_general: family.spectrum(Mode::General),
            spectrum_regularized: family.spectrum(Mode::Regularized),
            betti_plot: betti_lines(&betti_curve),
            diagram: diagram(&family.persistence()),
            optimal: family.optimal_alpha(),
            gpu: resident,
            gpu_error,
            family: Arc::new(family),
            points,
            source,
        })
    }

    /// Loads on a worker thread; the receiver gets the result once.
    pub fn load_in_background(
        source: Source,
        gpu: Option<GpuContext>,
        wake: impl Fn() + Send + 'static,
    ) -> Receiver<Result<Dataset, String>> {
        let (send, receive) = channel();
        std::thread::spawn(move || {
            // A panic in the worker is a bug; report it instead of losing the answer.
            // (Nothing outlives a failed load: the unwind leaves no state half-changed.)
            let load = std::panic::AssertUnwindSafe(|| Dataset::load(source, gpu.as_ref()));
            let result = std::panic::catch_unwind(load).unwrap_or_else(|_| {
                Err("internal error while loading (a bug, please report it)".into())
            });
            let _ = send.send(result);
            wake();
        });
        receive
    }

    /// The spectrum of `mode`.
    pub fn spectrum(&self, mode: Mode) -> &[f64] {
        match mode {
            Mode::General => &self.spectrum_general,
            Mode::Regularized => &self.spectrum_regularized,
        }
    }

    /// A radius range for the slider: from below the first critical radius to above the last.
    pub fn radius_range(&self) -> (f64, f64) {
        let s = &self.spectrum_general;
        match (s.first(), s.last()) {
            (Some(&lo), Some(&hi)) if hi > lo => (lo * 0.5, hi * 2.0),
            (Some(&lo), _) => (lo * 0.5, lo * 2.0),
            _ => (1e-3, 1.0),
        }
    }
}

/// Steps per Betti plot line at most.
pub const PLOT_STEPS: usize = 2000;
/// Points in the persistence diagram at most: markers are tessellated every frame.
pub const DIAGRAM_POINTS: usize = 2000;

/// b0 and b1 as step lines over log₁₀ radius, sampled at no more than [`PLOT_STEPS`]
/// critical radii (evenly spaced in the list, the last one always kept).
fn betti_lines(curve: &[(f64, usize, usize)]) -> [Vec<[f64; 2]>; 2] {
    let positive: Vec<&(f64, usize, usize)> = curve.iter().filter(|c| c.0 > 0.0).collect();
    let every = positive.len().div_ceil(PLOT_STEPS).max(1);
    let mut kept: Vec<&(f64, usize, usize)> = positive.iter().step_by(every).copied().collect();
    if let Some(&last) = positive.last() {
        if kept.last() != Some(&last) {
            kept.push(last);
        }
    }
    let line = |pick: fn(&(f64, usize, usize)) -> usize| -> Vec<[f64; 2]> {
        let mut line = Vec::with_capacity(2 * kept.len());
        for w in kept.windows(2) {
            let b = pick(w[0]) as f64;
            line.push([w[0].0.log10(), b]);
            line.push([w[1].0.log10(), b]);
        }
        line
    };
    [line(|c| c.1), line(|c| c.2)]
}

/// The most persistent finite pairs, `[birth, death]`, split by dimension.
fn diagram(pairs: &[PersistencePair]) -> [Vec<[f64; 2]>; 2] {
    let mut finite: Vec<(usize, [f64; 2])> = pairs
        .iter()
        .filter_map(|p| p.death.map(|d| (p.dimension, [p.birth, d])))
        .collect();
    if finite.len() > DIAGRAM_POINTS {
        let life = |p: &(usize, [f64; 2])| p.1[1] - p.1[0];
        finite.select_nth_unstable_by(DIAGRAM_POINTS, |a, b| life(b).total_cmp(&life(a)));
        finite.truncate(DIAGRAM_POINTS);
    }
    let of = |dim: usize| finite.iter().filter(|p| p.0 == dim).map(|p| p.1).collect();
    [of(0), of(1)]
}

/// The critical radius just below or above `radius` in `spectrum` (keyboard steps).
pub fn step(spectrum: &[f64], radius: f64, up: bool) -> Option<f64> {
    if up {
        spectrum.iter().copied().find(|&r| r > radius)
    } else {
        spectrum.iter().copied().rev().find(|&r| r < radius)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn examples_load_and_steps_walk_the_spectrum() {
        let d = Dataset::load(Source::Example(Example::Annulus), None).unwrap();
        assert_eq!(d.points.len(), 4000);
        let s = d.spectrum(Mode::Regularized);
        assert!(s.len() > 100);
        let (lo, hi) = d.radius_range();
        assert!(lo < s[0] && hi > *s.last().unwrap());
        let mid = s[s.len() / 2];
        assert_eq!(step(s, mid, true), Some(s[s.len() / 2 + 1]));
        assert_eq!(step(s, mid, false), Some(s[s.len() / 2 - 1]));
        assert_eq!(step(s, f64::INFINITY, true), None);
        assert!(d.optimal.one_region.is_some());
        // The plots: bounded, and the diagram keeps the longest-lived pairs.
        assert!(d.betti_plot.iter().all(|l| l.len() <= 2 * PLOT_STEPS));
        let (h0, h1) = (&d.diagram[0], &d.diagram[1]);
        assert!(h0.len() + h1.len() <= DIAGRAM_POINTS);
        assert!(!h1.is_empty(), "the annulus' hole is a persistent H1 class");
        let longest = d
            .family
            .persistence()
            .iter()
            .filter_map(|p| p.death.map(|x| x - p.birth))
            .fold(0.0, f64::max);
        assert!(h0.iter().chain(h1).any(|p| p[1] - p[0] == longest));
    }

    #[test]
    fn a_bad_file_is_an_error_naming_it() {
        let dir = std::env::temp_dir().join(format!("alphashade-app-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let bad = dir.join("bad.txt");
        std::fs::write(&bad, "0 0\n1 nope\n").unwrap();
        let err = Dataset::load(Source::File(bad), None).err().unwrap();
        assert!(err.contains("bad.txt:2"), "{err}");
        let rx = Dataset::load_in_background(Source::File(dir.join("missing.txt")), None, || {});
        assert!(rx.recv().unwrap().is_err());
        let _ = std::fs::remove_dir_all(&dir);
    }
}
