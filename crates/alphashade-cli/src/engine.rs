//! Which engine computes: the backend resolved once per run ([`Engine`]), and the
//! filtration of one point set on it ([`Family`]), with the CPU as the fallback of
//! `--backend auto` when the GPU fails.

use std::sync::OnceLock;

use alphashade::gpu::{self, ContextOptions, GpuAlphaShape, GpuContext, GpuError, WithFallback};
use alphashade::AreaFilter;
use alphashade::{Alpha, AlphaShape, Batch, Mesh, MeshOptions, Mode, Shape, Triangulation};
use clap::ValueEnum;

use crate::Failure;

/// Which engine computes the shape (the rules are [`gpu::Backend`]'s).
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

impl From<Backend> for gpu::Backend {
    fn from(backend: Backend) -> gpu::Backend {
        match backend {
            Backend::Auto => gpu::Backend::Auto,
            Backend::Cpu => gpu::Backend::Cpu,
            Backend::Gpu => gpu::Backend::Gpu,
        }
    }
}

/// The backend of a run: the GPU context is made once, when first needed, and shared by
/// every input.
#[derive(Debug, Clone)]
pub struct Engine {
    backend: gpu::Backend,
    gpu: OnceLock<Option<GpuContext>>,
    quiet: bool,
}

impl Engine {
    /// Resolves `backend`: `gpu` looks for an adapter now (exit 3 without one), `auto` when
    /// an input of [`gpu::AUTO_GPU_MIN_POINTS`] or more first needs it.
    pub fn new(backend: Backend, quiet: bool) -> Result<Engine, Failure> {
        let engine = Engine {
            backend: backend.into(),
            gpu: OnceLock::new(),
            quiet,
        };
        if engine.backend == gpu::Backend::Gpu {
            let _ = engine.gpu.set(engine.probe()?);
        }
        Ok(engine)
    }

    /// The GPU for an input of `points` points, if it goes to one.
    fn gpu_for(&self, points: usize) -> Option<&GpuContext> {
        if !self.backend.wants_gpu(points) {
            return None;
        }
        self.gpu
            .get_or_init(|| self.probe().ok().flatten())
            .as_ref()
    }

    /// Looks for an adapter and takes it as the backend does ([`gpu::Backend::accept`]),
    /// with its note in one line unless `quiet`. Quiet also means that what the Vulkan
    /// loader and the drivers write to standard error while probing is dropped.
    fn probe(&self) -> Result<Option<GpuContext>, Failure> {
        let found = if self.quiet {
            with_stderr_dropped(|| GpuContext::new(&ContextOptions::default()))
        } else {
            GpuContext::new(&ContextOptions::default())
        };
        let accepted = self
            .backend
            .accept(found)
            .map_err(|e| Failure::Backend(e.to_string()))?;
        if let (Some(note), false) = (accepted.note, self.quiet) {
            eprintln!("alphashade: {note}");
        }
        Ok(accepted.context)
    }

    fn fall_back(&self, what: &str, e: GpuError) -> Result<(), Failure> {
        if !self.backend.falls_back() {
            return Err(gpu_failure(e));
        }
        self.warn(what, &e);
        Ok(())
    }

    fn warn(&self, what: &str, e: &GpuError) {
        if !self.quiet {
            eprintln!("alphashade: warning: the GPU failed {what} ({e}): using the CPU");
        }
    }

    /// The GPU family as this run classifies with it.
    fn classifier<'a>(
        &'a self,
        gpu: &'a GpuAlphaShape,
    ) -> WithFallback<'a, impl Fn(&str, &GpuError) + 'a> {
        WithFallback {
            gpu,
            backend: self.backend,
            on_fallback: move |what: &str, e: &GpuError| self.warn(what, e),
        }
    }

    /// Builds the filtration of `points` (with `weights`: the weighted one).
    pub fn build(
        &self,
        points: &[[f64; 2]],
        weights: Option<&[f64]>,
    ) -> Result<Family<'_>, Failure> {
        let triangulation = match weights {
            Some(w) => Triangulation::weighted(points, w)?,
            None => Triangulation::new(points)?,
        };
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
                let classifier = engine.classifier(gpu);
                match batch {
                    Some(batch) => batch.shape_with(&classifier, alpha, mode, filter, mesh),
                    None => gpu
                        .family()
                        .shape_with(&classifier, alpha, mode, filter, mesh),
                }
                .map_err(gpu_failure)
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
            Family::Gpu(gpu, engine) => gpu
                .family()
                .classes_with(&engine.classifier(gpu), alpha, mode, filter, mesh)
                .map_err(gpu_failure)?,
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
        // Auto takes inputs of this size to the GPU.
        let points = alphashade::generate::annulus(gpu::AUTO_GPU_MIN_POINTS, 0.5, 1.0, 3);
        let alpha = Alpha::radius(0.006).unwrap();
        let cpu = AlphaShape::new(&points)
            .unwrap()
            .at(alpha, Mode::Regularized);
        let (filter, mesh) = (AreaFilter::default(), MeshOptions::default());
        for backend in [Backend::Auto, Backend::Gpu] {
            let ctx = GpuContext::new(&ContextOptions::default()).unwrap();
            let engine = Engine {
                backend: backend.into(),
                gpu: OnceLock::from(Some(ctx.clone())),
                quiet: true,
            };
            let family = engine.build(&points, None).unwrap();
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
