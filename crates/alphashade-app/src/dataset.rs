//! A point set loaded for the app: its filtration, built once (off the UI thread), with the
//! spectra and the automatic α the panel offers.
//!
//! The slider's unit follows the data: a radius for plain points, the amount A added to
//! every weight for weighted points (A may be negative; disc i has squared radius wᵢ + A).

use std::path::PathBuf;
use std::sync::mpsc::{channel, Receiver};
use std::sync::Arc;

use alphashade::gpu::{GpuAlphaShape, GpuContext};
use alphashade::io::read::{read_file, ReadOptions, WeightColumn};
use alphashade::io::Crs;
use alphashade::{Alpha, AlphaShape, Mode, OptimalAlpha, PersistencePair};

/// Where points come from.
#[derive(Debug, Clone, PartialEq)]
pub enum Source {
    /// A file (text/CSV, GeoJSON, PLY, LAS/LAZ).
    File(PathBuf),
    /// A delimited text file whose points carry a weight (or a radius) in a column.
    Weighted(PathBuf, WeightColumn),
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
    /// 400 antennas of ranges 0.02 to 0.08 (weighted: w = range²).
    Antennas,
}

impl Example {
    /// Every example, for the menu.
    pub const ALL: [Example; 4] = [
        Example::LetterA,
        Example::Annulus,
        Example::Clusters,
        Example::Antennas,
    ];

    /// The menu label.
    pub fn label(self) -> &'static str {
        match self {
            Example::LetterA => "Letter A (3000 points)",
            Example::Annulus => "Annulus (4000 points)",
            Example::Clusters => "Clusters (5000 points)",
            Example::Antennas => "Antennas of different ranges (400, weighted)",
        }
    }

    /// The points and, for a weighted example, their weights.
    fn points(self) -> (Vec<[f64; 2]>, Option<Vec<f64>>) {
        match self {
            Example::LetterA => (alphashade::generate::letter_a(3000, 1), None),
            Example::Annulus => (alphashade::generate::annulus(4000, 0.5, 1.0, 1), None),
            Example::Clusters => (alphashade::generate::clusters(5000, 8, 0.12, 1), None),
            Example::Antennas => {
                let points = alphashade::generate::uniform(400, 5);
                // Ranges spread over [0.02, 0.08] by a fixed scramble of the index.
                let range = |i: u64| 0.02 + 0.06 * ((i * 2_654_435_761) % 1000) as f64 / 999.0;
                let weights = (0..400).map(|i| range(i).powi(2)).collect();
                (points, Some(weights))
            }
        }
    }
}

impl Source {
    /// A short name for titles and exported files.
    pub fn name(&self) -> String {
        match self {
            Source::File(p) | Source::Weighted(p, _) => p
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| "points".into()),
            Source::Example(e) => match e {
                Example::LetterA => "letter_a".into(),
                Example::Annulus => "annulus".into(),
                Example::Clusters => "clusters".into(),
                Example::Antennas => "antennas".into(),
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
    /// Each input point's weight, for weighted data (disc i has squared radius wᵢ + A).
    pub weights: Option<Vec<f64>>,
    /// The file's CRS, carried to the exports that hold one.
    pub crs: Option<Crs>,
    /// The triangulation and filtration (shared with the workers that compute shapes, which
    /// so never hold — and never drop — the GPU resources).
    pub family: Arc<AlphaShape>,
    /// Critical values of each mode, ascending, in the slider's unit (radii, or A for
    /// weighted data).
    pub spectrum_general: Vec<f64>,
    /// See `spectrum_general`.
    pub spectrum_regularized: Vec<f64>,
    /// The automatic α values.
    pub optimal: OptimalAlpha,
    /// The Betti curves as plot lines `[x, b]` for b0 and b1 (x: [`Dataset::plot_x`] of the
    /// value), at most [`PLOT_STEPS`] steps each (a plot a few hundred pixels wide shows no
    /// more).
    pub betti_plot: [Vec<[f64; 2]>; 2],
    /// The persistence diagram's points `[birth, death]` for H0 and H1: the
    /// [`DIAGRAM_POINTS`] most persistent finite pairs (radii; for weighted data A, through
    /// [`Dataset::plot_x`]).
    pub diagram: [Vec<[f64; 2]>; 2],
    /// The same filtration resident on the GPU (eframe's device), for drawing; `None`
    /// without a device.
    pub gpu: Option<Arc<GpuAlphaShape>>,
    /// Why the GPU is not drawing, when it was asked to and failed.
    pub gpu_error: Option<String>,
    /// How the plots place a value on their x axis.
    plot_scale: PlotScale,
}

/// Where a value lies on the plots' x axis: log₁₀ of a radius; for weighted data, whose A
/// may be negative and span many decades, a symmetric logarithm (linear within `scale` of 0).
#[derive(Debug, Clone, Copy)]
pub struct PlotScale {
    weighted: bool,
    scale: f64,
}

impl PlotScale {
    fn of(weighted: bool, values: &[f64]) -> Self {
        let least = values
            .iter()
            .map(|v| v.abs())
            .filter(|&v| v > 0.0)
            .fold(f64::INFINITY, f64::min);
        PlotScale {
            weighted,
            scale: if least.is_finite() { least } else { 1.0 },
        }
    }

    /// The axis coordinate of a value.
    pub fn x(self, value: f64) -> f64 {
        match self.weighted {
            false => value.log10(),
            true => value.signum() * (value.abs() / self.scale).ln_1p() / std::f64::consts::LN_10,
        }
    }

    /// The value at an axis coordinate.
    pub fn value(self, x: f64) -> f64 {
        match self.weighted {
            false => 10f64.powf(x),
            true => x.signum() * self.scale * (x.abs() * std::f64::consts::LN_10).exp_m1(),
        }
    }
}

impl Dataset {
    /// Reads (or generates) and builds everything on the calling thread, and uploads it to
    /// `gpu` when given (a GPU failure is reported in `gpu_error`; the CPU still draws).
    pub fn load(source: Source, gpu: Option<&GpuContext>) -> Result<Dataset, String> {
        let read = |path: &PathBuf, weights: Option<WeightColumn>| {
            let options = ReadOptions {
                weights,
                ..ReadOptions::default()
            };
            read_file(path, None, &options).map_err(|e| e.to_string())
        };
        let (points, weights, crs) = match &source {
            Source::File(path) => {
                let file = read(path, None)?;
                (file.points, None, file.crs)
            }
            Source::Weighted(path, column) => {
                let file = read(path, Some(column.clone()))?;
                (file.points, file.weights, file.crs)
            }
            Source::Example(e) => {
                let (points, weights) = e.points();
                (points, weights, None)
            }
        };
        let family = match &weights {
            Some(w) => AlphaShape::weighted(&points, w),
            None => AlphaShape::new(&points),
        }
        .map_err(|e| e.to_string())?;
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
        let weighted = weights.is_some();
        let (spectrum_general, spectrum_regularized) = match weighted {
            true => (
                family.spectrum_squared(Mode::General),
                family.spectrum_squared(Mode::Regularized),
            ),
            false => (
                family.spectrum(Mode::General),
                family.spectrum(Mode::Regularized),
            ),
        };
        let scale = PlotScale::of(weighted, &spectrum_general);
        let (betti_plot, diagram) = if weighted {
            let curve = family.betti_curve_squared();
            let [h0, h1] = diagram(&family.persistence_squared());
            let on_axes = |d: Vec<[f64; 2]>| d.into_iter().map(|p| p.map(|v| scale.x(v))).collect();
            (
                betti_lines(&curve, |a| scale.x(a)),
                [on_axes(h0), on_axes(h1)],
            )
        } else {
            // Radii above 0 (radius 0 has no place on a log axis).
            let curve: Vec<_> = family
                .betti_curve()
                .into_iter()
                .filter(|c| c.0 > 0.0)
                .collect();
            (
                betti_lines(&curve, |r| scale.x(r)),
                diagram(&family.persistence()),
            )
        };
        // The slider asks for many α: the whole filtration's region forest makes each one
        // cheaper.
        let family = family.with_region_forest();
        Ok(Dataset {
            crs,
            spectrum_general,
            spectrum_regularized,
            betti_plot,
            diagram,
            plot_scale: scale,
            optimal: family.optimal_alpha(),
            weights,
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

    /// The plots' x coordinate of a slider value: log₁₀ of a radius, or a symmetric
    /// logarithm of A (the persistence diagram of weighted data uses it on both axes).
    pub fn plot_x(&self, value: f64) -> f64 {
        self.plot_scale.x(value)
    }

    /// The slider value at a plot x coordinate (the inverse of [`Dataset::plot_x`]).
    pub fn plot_value(&self, x: f64) -> f64 {
        self.plot_scale.value(x)
    }

    /// The plots' scale, for axis marks.
    pub fn plot_scale(&self) -> PlotScale {
        self.plot_scale
    }

    /// Whether the points carry weights (the slider is then A, not a radius).
    pub fn is_weighted(&self) -> bool {
        self.weights.is_some()
    }

    /// The α of a slider value (`None` for a value no α has: NaN, a negative radius).
    pub fn alpha(&self, value: f64) -> Option<Alpha> {
        match self.is_weighted() {
            true => Alpha::squared(value).ok(),
            false => Alpha::radius(value).ok(),
        }
    }

    /// The slider value of an α.
    pub fn value(&self, alpha: Alpha) -> f64 {
        match self.is_weighted() {
            true => alpha.as_squared(),
            false => alpha.as_radius(),
        }
    }

    /// The slider's range: from below the first critical value to above the last (for
    /// weighted data, on both sides of 0 where the values are).
    pub fn slider_range(&self) -> (f64, f64) {
        let s = &self.spectrum_general;
        let (Some(&lo), Some(&hi)) = (s.first(), s.last()) else {
            return (1e-3, 1.0);
        };
        let hi = if hi > lo { hi } else { lo };
        // Away from the values by a factor of 2, toward 0 or past it.
        let below = |v: f64| {
            if v > 0.0 {
                v * 0.5
            } else if v < 0.0 {
                v * 2.0
            } else {
                -self.smallest_positive()
            }
        };
        let above = |v: f64| {
            if v > 0.0 {
                v * 2.0
            } else if v < 0.0 {
                v * 0.5
            } else {
                self.smallest_positive()
            }
        };
        (below(lo), above(hi))
    }

    /// The smallest positive magnitude of a critical value, halved: where a logarithmic
    /// slider across 0 stops toward it.
    pub fn smallest_positive(&self) -> f64 {
        let least = self
            .spectrum_general
            .iter()
            .map(|v| v.abs())
            .filter(|&v| v > 0.0)
            .fold(f64::INFINITY, f64::min);
        if least.is_finite() {
            least * 0.5
        } else {
            1e-6
        }
    }

    /// The slider value a fraction `k` (0 to 1) of the way across the values, for sweeps:
    /// logarithmic in the radius, or through the weighted spectrum's values in order.
    pub fn sweep(&self, k: f64) -> f64 {
        let k = k.clamp(0.0, 1.0);
        let (lo, hi) = self.slider_range();
        match self.is_weighted() {
            false => lo * (hi / lo).powf(k),
            true => match self.spectrum_general.len() {
                0 => lo + (hi - lo) * k,
                n => self.spectrum_general[(k * (n - 1) as f64).round() as usize],
            },
        }
    }
}

/// Steps per Betti plot line at most.
pub const PLOT_STEPS: usize = 2000;
/// Points in the persistence diagram at most: markers are tessellated every frame.
pub const DIAGRAM_POINTS: usize = 2000;

/// b0 and b1 as step lines over `x` of the curve's values, sampled at no more than
/// [`PLOT_STEPS`] rows (evenly spaced in the list, the last one always kept).
fn betti_lines(curve: &[(f64, usize, usize)], x: impl Fn(f64) -> f64) -> [Vec<[f64; 2]>; 2] {
    let every = curve.len().div_ceil(PLOT_STEPS).max(1);
    let mut kept: Vec<&(f64, usize, usize)> = curve.iter().step_by(every).collect();
    if let Some(last) = curve.last() {
        if kept.last() != Some(&last) {
            kept.push(last);
        }
    }
    let line = |pick: fn(&(f64, usize, usize)) -> usize| -> Vec<[f64; 2]> {
        let mut line = Vec::with_capacity(2 * kept.len());
        for w in kept.windows(2) {
            let b = pick(w[0]) as f64;
            line.push([x(w[0].0), b]);
            line.push([x(w[1].0), b]);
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
        let (lo, hi) = d.slider_range();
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

    /// The weighted example: the slider is A across 0, its steps are the weighted
    /// spectrum's values, the plots' axis is a symmetric logarithm that round-trips.
    #[test]
    fn the_weighted_example_slides_in_a() {
        let d = Dataset::load(Source::Example(Example::Antennas), None).unwrap();
        assert!(d.is_weighted());
        let s = d.spectrum(Mode::General);
        assert_eq!(s, d.family.spectrum_squared(Mode::General));
        assert!(
            s[0] < 0.0 && *s.last().unwrap() > 0.0,
            "values on both sides of 0"
        );
        let (lo, hi) = d.slider_range();
        assert!(lo < s[0] && hi > *s.last().unwrap());
        assert_eq!((d.sweep(0.0), d.sweep(1.0)), (s[0], *s.last().unwrap()));
        let a = s[s.len() / 3];
        assert_eq!(d.alpha(a), Some(Alpha::squared(a).unwrap()));
        assert_eq!(d.value(Alpha::squared(a).unwrap()), a);
        assert_eq!(d.alpha(f64::NAN), None);
        for v in [s[0], -1e-9, 0.0, 1e-9, a, *s.last().unwrap()] {
            let back = d.plot_value(d.plot_x(v));
            assert!(
                (back - v).abs() <= 1e-12 * v.abs().max(1e-300),
                "{v} → {back}"
            );
        }
        let xs: Vec<f64> = s.iter().map(|&v| d.plot_x(v)).collect();
        assert!(
            xs.windows(2).all(|w| w[0] < w[1]),
            "the axis keeps the order"
        );
        assert!(!d.diagram[0].is_empty());
        // A plain data set: radii, log₁₀ on the axis.
        let plain = Dataset::load(Source::Example(Example::LetterA), None).unwrap();
        assert_eq!(plain.alpha(0.5), Some(Alpha::radius(0.5).unwrap()));
        assert_eq!(plain.alpha(-0.5), None);
        assert!((plain.plot_x(100.0) - 2.0).abs() < 1e-15);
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
