//! The choice every front end offers as `auto`, `cpu` and `gpu` (the command line's
//! `--backend`, the Python package's `backend=`): which inputs go to a GPU, which adapters
//! `auto` takes, and what a GPU failure in the middle of the work does.

use std::fmt;
use std::str::FromStr;

use alphashade_core::{Alpha, AlphaShape, Classification, Classifier, Mode};

use crate::{GpuAlphaShape, GpuContext, GpuError};

/// Below this many points [`Backend::Auto`] computes on the CPU without looking for a GPU:
/// the triangulation and the filtration values are the CPU's on either backend, and the
/// rest takes less time than making a GPU device does.
pub const AUTO_GPU_MIN_POINTS: usize = 100_000;

/// Which engine computes the shapes.
///
/// ```
/// use alphashade_gpu::{Backend, AUTO_GPU_MIN_POINTS};
/// let auto: Backend = "auto".parse().unwrap();
/// assert!(!auto.wants_gpu(AUTO_GPU_MIN_POINTS - 1) && auto.wants_gpu(AUTO_GPU_MIN_POINTS));
/// assert!(Backend::Gpu.wants_gpu(3) && !Backend::Cpu.wants_gpu(10_000_000));
/// assert!(Backend::Auto.falls_back() && !Backend::Gpu.falls_back());
/// assert_eq!("GPU".parse::<Backend>().unwrap_err(), r#"the backend is "auto", "cpu" or "gpu", not "GPU""#);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Backend {
    /// A hardware GPU for inputs of [`AUTO_GPU_MIN_POINTS`] or more when there is one, else
    /// the CPU; a GPU that fails later hands the work to the CPU.
    #[default]
    Auto,
    /// The exact CPU reference.
    Cpu,
    /// The WGSL pipeline on any adapter, software rasterizers included; its failures are
    /// errors.
    Gpu,
}

/// A probe's adapter as a [`Backend`] takes it ([`Backend::accept`]).
#[derive(Debug)]
pub struct Accepted {
    /// The GPU to compute on, or `None` for the CPU.
    pub context: Option<GpuContext>,
    /// A line for the user where the choice may surprise: `auto` passing over a software
    /// rasterizer or a failed probe, `gpu` running on a software rasterizer.
    pub note: Option<String>,
}

impl Backend {
    /// True when an input of `points` points is computed on a GPU (if one is accepted).
    pub fn wants_gpu(self, points: usize) -> bool {
        match self {
            Backend::Auto => points >= AUTO_GPU_MIN_POINTS,
            Backend::Cpu => false,
            Backend::Gpu => true,
        }
    }

    /// True when a GPU failure after the start ([`GpuAlphaShape::new`], a classification,
    /// the sort) is answered by the CPU rather than reported.
    pub fn falls_back(self) -> bool {
        self == Backend::Auto
    }

    /// What this backend makes of a probe (`GpuContext::new`'s result): `gpu` takes any
    /// adapter and fails without one; `auto` takes a hardware GPU and otherwise the CPU (a
    /// software rasterizer such as lavapipe is correct but no faster than the CPU path).
    ///
    /// ```
    /// use alphashade_gpu::{Backend, ContextOptions, GpuContext, GpuError};
    /// let none = || GpuContext::new(&ContextOptions { adapter_name: Some("no such adapter".into()), ..Default::default() });
    /// let auto = Backend::Auto.accept(none()).unwrap();
    /// assert!(auto.context.is_none());
    /// assert_eq!(auto.note.unwrap(), "no GPU adapter available whose name contains 'no such adapter': using the CPU");
    /// assert!(matches!(Backend::Gpu.accept(none()), Err(GpuError::NoAdapter(_))));
    /// assert!(Backend::Cpu.accept(none()).unwrap().context.is_none());
    /// ```
    pub fn accept(self, found: Result<GpuContext, GpuError>) -> Result<Accepted, GpuError> {
        let cpu = |note: Option<String>| Accepted {
            context: None,
            note,
        };
        Ok(match (self, found) {
            (Backend::Cpu, _) => cpu(None),
            (Backend::Gpu, Err(e)) => return Err(e),
            (Backend::Auto, Err(e)) => cpu(Some(format!("{e}: using the CPU"))),
            (Backend::Gpu, Ok(ctx)) => Accepted {
                note: ctx.is_software().then(|| {
                    format!(
                        "note: {} is a software rasterizer: correct, but no faster than the CPU backend",
                        ctx.adapter_name()
                    )
                }),
                context: Some(ctx),
            },
            (Backend::Auto, Ok(ctx)) if ctx.is_software() => cpu(Some(format!(
                "only a software GPU adapter ({}): using the CPU (the gpu backend uses it anyway)",
                ctx.adapter_name()
            ))),
            (Backend::Auto, Ok(ctx)) => Accepted {
                context: Some(ctx),
                note: None,
            },
        })
    }
}

impl FromStr for Backend {
    type Err = String;

    fn from_str(name: &str) -> Result<Backend, String> {
        match name {
            "auto" => Ok(Backend::Auto),
            "cpu" => Ok(Backend::Cpu),
            "gpu" => Ok(Backend::Gpu),
            _ => Err(format!(
                "the backend is \"auto\", \"cpu\" or \"gpu\", not {name:?}"
            )),
        }
    }
}

impl fmt::Display for Backend {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Backend::Auto => "auto",
            Backend::Cpu => "cpu",
            Backend::Gpu => "gpu",
        })
    }
}

/// The GPU as a [`Backend`] classifies with it: where the backend [falls
/// back](Backend::falls_back), a failed classification is told to `on_fallback` (what
/// failed, the error) and answered by the CPU; otherwise it is the error.
///
/// ```
/// use alphashade_core::{Alpha, AlphaShape, AreaFilter, MeshOptions, Mode, Triangulation};
/// use alphashade_gpu::{Backend, GpuAlphaShape, GpuContext, GpuError, WithFallback};
/// let Some(ctx) = GpuContext::for_examples() else { return };
/// let points = alphashade_core::generate::uniform(2000, 4);
/// let gpu = GpuAlphaShape::new(&ctx, Triangulation::new(&points).unwrap()).unwrap();
/// let alpha = Alpha::radius(0.04).unwrap();
/// let cpu = AlphaShape::new(&points).unwrap().at(alpha, Mode::Regularized);
/// let lost = std::cell::Cell::new(false);
/// let classifier = WithFallback { gpu: &gpu, backend: Backend::Auto, on_fallback: |_: &str, _: &GpuError| lost.set(true) };
/// let shape = |c: &WithFallback<_>| gpu.family().shape_with(c, alpha, Mode::Regularized, &AreaFilter::default(), &MeshOptions::default());
/// assert_eq!(shape(&classifier).unwrap(), cpu);
/// ctx.device().destroy(); // the device is lost: auto answers from the CPU, gpu fails
/// assert_eq!(shape(&classifier).unwrap(), cpu);
/// assert!(lost.get());
/// let strict = WithFallback { backend: Backend::Gpu, ..classifier };
/// assert!(shape(&strict).is_err());
/// ```
pub struct WithFallback<'a, F: Fn(&str, &GpuError)> {
    /// The GPU family.
    pub gpu: &'a GpuAlphaShape,
    /// Whether a failure falls back.
    pub backend: Backend,
    /// Told of each failure that falls back (a warning for the user).
    pub on_fallback: F,
}

impl<F: Fn(&str, &GpuError)> Classifier for WithFallback<'_, F> {
    type Error = GpuError;

    fn classify(
        &self,
        family: &AlphaShape,
        alpha: Alpha,
        mode: Mode,
    ) -> Result<Classification, GpuError> {
        match self.gpu.classify(alpha, mode) {
            Ok(classes) => Ok(classes),
            Err(e) if self.backend.falls_back() => {
                (self.on_fallback)("to classify", &e);
                Ok(family.classify(alpha, mode))
            }
            Err(e) => Err(e),
        }
    }

    fn mirrors_the_values(&self) -> bool {
        self.gpu.mirrors_the_values()
    }
}
