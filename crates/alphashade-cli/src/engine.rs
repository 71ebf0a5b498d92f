//! Which engine computes: the backend resolved once per run ([`Engine`]), and the
//! filtration of one point set on it ([`Family`]), with the CPU as the fallback of
//! `--backend auto` when the GPU fails.

use std::sync::OnceLock;

use alphashade::gpu::{ContextOptions, GpuAlphaShape, GpuContext, GpuError};
use alphashade::AreaFilter;
use alphashade::{
    Alpha, AlphaShape, Batch, Classification, Classifier, Mesh, MeshOptions, Mode, Shape,
    Triangulation,
};
use clap::ValueEnum;

use crate::Failure;

/// Below this many points `--backend auto` computes on the CPU without looking for a GPU:
/// the triangulation and the filtration values are the CPU's on either backend, and the
/// rest takes less time than making a GPU device does.
pub const AUTO_GPU_MIN_POINTS: usize = 100_000;

/// Which engine computes the shape.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Backend {
    /// A hardware GPU when there is one and the input has at least 100 000 points, else
    /// the CPU.
    Auto,
    /// The exact CPU reference.
    Cpu,
    /// The WGSL compute pipeline; exit 3 when no adapter is available.
    Gpu,
}

/// The backend of a run: the GPU context is made once, when first needed, and shared by
/// every input.
#[derive(Debug, Clone)]
pub struct Engine {
    backend: Backend,
    gpu: OnceLock<Option<GpuContext>>,
    /// The smallest input `auto` takes to the GPU.
    auto_gpu_min_points: usize,
    quiet: bool,
}

impl Engine {
    /// Resolves `backend`: `gpu` looks for an adapter now (exit 3 without one), `auto` when
    /// an input of [`AUTO_GPU_MIN_POINTS`] or more first needs it.
    pub fn new(backend: Backend, quiet: bool) -> Result<Engine, Failure> {
        let engine = Engine {
            backend,
            gpu: OnceLock::new(),
            auto_gpu_min_points: AUTO_GPU_MIN_POINTS,
            quiet,
        };
        if backend == Backend::Gpu {
            let _ = engine.gpu.set(engine.probe()?);
        }
        Ok(engine)
    }

    /// The GPU for an input of `points` points, if it goes to one.
    fn gpu_for(&self, points: usize) -> Option<&GpuContext> {
        let wanted = match self.backend {
            Backend::Cpu => false,
            Backend::Auto => points >= self.auto_gpu_min_points,
            Backend::Gpu => true,
        };
        if !wanted {
            return None;
        }
        self.gpu
            .get_or_init(|| self.probe().ok().flatten())
            .as_ref()
    }

    /// Looks for an adapter. `auto` takes a hardware GPU and otherwise the CPU (a software
    /// rasterizer such as lavapipe is correct but no faster than the CPU path: ask for it
    /// with `--backend gpu`), saying so in one line unless `quiet`. Quiet also means that
    /// what the Vulkan loader and the drivers write to standard error while probing is
    /// dropped.
    fn probe(&self) -> Result<Option<GpuContext>, Failure> {
        let (backend, quiet) = (self.backend, self.quiet);
        let note = |m: String| {
            if !quiet {
                eprintln!("alphashade: {m}");
            }
        };
        let found = if quiet {
            with_stderr_dropped(|| GpuContext::new(&ContextOptions::default()))
        } else {
            GpuContext::new(&ContextOptions::default())
        };
        Ok(match backend {
            Backend::Cpu => None,
            _ => match (found, backend) {
                (Ok(ctx), Backend::Gpu) => {
                    if ctx.is_software() {
                        note(format!(
                            "note: {} is a software rasterizer: correct, but no faster than --backend cpu",
                            ctx.adapter_name()
                        ));
                    }
                    Some(ctx)
                }
                (Ok(ctx), _) if !ctx.is_software() => Some(ctx),
                (Ok(ctx), _) => {
                    note(format!(
                        "only a software GPU adapter ({}): using the CPU (--backend gpu uses it anyway)",
                        ctx.adapter_name()
                    ));
                    None
                }
                (Err(e), Backend::Gpu) => return Err(Failure::Backend(e.to_string())),
                (Err(e), _) => {
                    note(format!("{e}: using the CPU"));
                    None
                }
            },
        })
    }

    fn fall_back(&self, what: &str, e: GpuError) -> Result<(), Failure> {
        if self.backend == Backend::Gpu {
            return Err(gpu_failure(e));
        }
        if !self.quiet {
            eprintln!("alphashade: warning: the GPU failed {what} ({e}): using the CPU");
        }
        Ok(())
    }

    /// Builds the filtration of `points`.
    pub fn build(&self, points: &[[f64; 2]]) -> Result<Family<'_>, Failure> {
        let triangulation = Triangulation::new(points)?;
        let Some(ctx) = self.gpu_for(points.len()) else {
            return Ok(Family::Cpu(AlphaShape::from_triangulation(triangulation)?));
        };
        match GpuAlphaShape::new(ctx, triangulation.clone()) {
            Ok(gpu) => Ok(Family::Gpu(gpu, self)),
            // The points themselves are refused: no backend would take them.
            Err(GpuError::Shape(e)) => Err(e.into()),
            Err(e) => {
                self.fall_back("to build the filtration", e)?;
                Ok(Family::Cpu(AlphaShape::from_triangulation(triangulation)?))
            }
        }
    }
}

/// The filtration of one point set on the engine that computed it.
#[allow(clippy::large_enum_variant)]
pub enum Family<'e> {
    /// On the CPU.
    Cpu(AlphaShape),
    /// On the GPU, with the engine that decides about fallbacks.
    Gpu(GpuAlphaShape, &'e Engine),
}

/// The GPU as the run classifies with it: a failure hands over to the CPU (`auto`, with a
/// warning) or ends the run (`gpu`).
struct WithFallback<'a> {
    gpu: &'a GpuAlphaShape,
    engine: &'a Engine,
}

impl Classifier for WithFallback<'_> {
    type Error = Failure;

    fn classify(
        &self,
        family: &AlphaShape,
        alpha: Alpha,
        mode: Mode,
    ) -> Result<Classification, Failure> {
        match self.gpu.classify(alpha, mode) {
            Ok(c) => Ok(c),
            Err(e) => {
                self.engine.fall_back("to classify", e)?;
                Ok(family.classify(alpha, mode))
            }
        }
    }

    fn mirrors_the_values(&self) -> bool {
        self.gpu.mirrors_the_values()
    }
}

impl Family<'_> {
    /// The core's family: the triangulation and the filtration values.
    pub fn family(&self) -> &AlphaShape {
        match self {
            Family::Cpu(f) => f,
            Family::Gpu(f, _) => f.family(),
        }
    }

    pub fn triangulation(&self) -> &Triangulation {
        self.family().triangulation()
    }

    pub fn filtration(&self) -> &alphashade::internals::filtration::Filtration {
        self.family().filtration()
    }

    /// The shape at `alpha` after the area filter and the mesh options: classified on the
    /// GPU when there is one (the CPU's classes after a GPU failure under `auto`), from
    /// `batch`'s steps and forest where it has them.
    pub fn at(
        &self,
        batch: Option<&Batch<'_>>,
        alpha: Alpha,
        mode: Mode,
        filter: &AreaFilter,
        mesh: &MeshOptions,
    ) -> Result<Shape, Failure> {
        match (self, batch) {
            (Family::Cpu(_), Some(batch)) => Ok(batch.at_with(alpha, mode, filter, mesh)?),
            (Family::Cpu(f), None) => Ok(f.at_with(alpha, mode, filter, mesh)?),
            (Family::Gpu(gpu, engine), batch) => {
                let classifier = WithFallback { gpu, engine };
                match batch {
                    Some(batch) => batch.shape_with(&classifier, alpha, mode, filter, mesh),
                    None => gpu
                        .family()
                        .shape_with(&classifier, alpha, mode, filter, mesh),
                }
            }
        }
    }

    /// The mesh of the shape at `alpha` after the area filter and the mesh options (what
    /// the OBJ and PLY outputs hold).
    pub fn mesh(
        &self,
        alpha: Alpha,
        mode: Mode,
        filter: &AreaFilter,
        mesh: &MeshOptions,
    ) -> Result<Mesh, Failure> {
        let classes = match self {
            Family::Cpu(f) => f.classes_with(&alphashade::Cpu, alpha, mode, filter, mesh)?,
            Family::Gpu(gpu, engine) => {
                let classifier = WithFallback { gpu, engine };
                gpu.family()
                    .classes_with(&classifier, alpha, mode, filter, mesh)?
            }
        };
        Ok(Mesh::from_classification(self.triangulation(), &classes))
    }

    /// Sorts the filtration on the GPU when there is one (the spectrum and persistence use
    /// the order), else on the CPU when first needed.
    pub fn sort(&self) -> Result<(), Failure> {
        if let Family::Gpu(f, engine) = self {
            if let Err(e) = f.sort_on_gpu() {
                engine.fall_back("to sort the filtration", e)?;
            }
        }
        Ok(())
    }

    pub fn backend(&self) -> &'static str {
        match self {
            Family::Cpu(_) => "cpu",
            Family::Gpu(..) => "gpu",
        }
    }

    pub fn adapter(&self) -> Option<String> {
        match self {
            Family::Cpu(_) => None,
            Family::Gpu(f, _) => Some(f.context().adapter_name()),
        }
    }
}

/// Runs `f` with file descriptor 2 pointed at /dev/null: C libraries write there directly.
fn with_stderr_dropped<T>(f: impl FnOnce() -> T) -> T {
    #[cfg(unix)]
    {
        // SAFETY: plain descriptor calls; fd 2 is restored before returning, and a failed
        // dup or open leaves it as it was.
        unsafe {
            let saved = libc::dup(2);
            let null = libc::open(c"/dev/null".as_ptr(), libc::O_WRONLY | libc::O_CLOEXEC);
            if saved < 0 || null < 0 {
                for fd in [saved, null] {
                    if fd >= 0 {
                        libc::close(fd);
                    }
                }
                return f();
            }
            libc::dup2(null, 2);
            libc::close(null);
            let out = f();
            libc::dup2(saved, 2);
            libc::close(saved);
            out
        }
    }
    #[cfg(not(unix))]
    {
        f()
    }
}

/// A GPU that is missing, too small or lost is "backend unavailable" (exit 3); anything
/// else it reports is a bug of ours (exit 1).
pub fn gpu_failure(e: GpuError) -> Failure {
    match e {
        GpuError::NoAdapter(_)
        | GpuError::RequestDevice(_)
        | GpuError::OutOfMemory(_)
        | GpuError::TooLarge(_)
        | GpuError::Lost(_) => Failure::Backend(e.to_string()),
        GpuError::Shape(e) => Failure::from(e),
        GpuError::Validation(_) | GpuError::Wait(_) => Failure::Internal(e.to_string()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A GPU that is lost in the middle of a run: `auto` answers from the CPU (the same
    /// shape), `gpu` reports the backend as unavailable. Never a panic, never a hang.
    #[test]
    fn a_lost_device_falls_back_or_fails_cleanly() {
        let Ok(ctx) = GpuContext::new(&ContextOptions::default()) else {
            assert_ne!(
                std::env::var("ALPHASHADE_REQUIRE_GPU").as_deref(),
                Ok("1"),
                "ALPHASHADE_REQUIRE_GPU=1 but no adapter"
            );
            return;
        };
        let points = alphashade::generate::annulus(2000, 0.5, 1.0, 3);
        let alpha = Alpha::radius(0.06).unwrap();
        let cpu = AlphaShape::new(&points)
            .unwrap()
            .at(alpha, Mode::Regularized);
        let (filter, mesh) = (AreaFilter::default(), MeshOptions::default());
        for backend in [Backend::Auto, Backend::Gpu] {
            let ctx = GpuContext::new(&ContextOptions::default()).unwrap();
            let engine = Engine {
                backend,
                gpu: OnceLock::from(Some(ctx.clone())),
                auto_gpu_min_points: 0,
                quiet: true,
            };
            let family = engine.build(&points).unwrap();
            assert_eq!(family.backend(), "gpu");
            ctx.device().destroy();
            match (
                backend,
                family.at(None, alpha, Mode::Regularized, &filter, &mesh),
            ) {
                (Backend::Auto, Ok(shape)) => assert_eq!(shape, cpu),
                (Backend::Gpu, Err(Failure::Backend(m))) => assert!(!m.is_empty()),
                (b, other) => panic!("{b:?}: {:?}", other.map(|s| s.area)),
            }
        }
        drop(ctx);
    }
}
