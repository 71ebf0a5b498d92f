//! Which engine computes: the backend resolved once per run ([`Engine`]), and the
//! filtration of one point set on it ([`Family`]), with the CPU as the fallback of
//! `--backend auto` when the GPU fails.

use alphashade::area_filter::AreaFilter;
use alphashade::gpu::{ContextOptions, GpuAlphaShape, GpuContext, GpuError};
use alphashade::{Alpha, AlphaShape, Classification, MeshOptions, Mode, Shape, Triangulation};
use clap::ValueEnum;

use crate::Failure;

/// Which engine computes the shape.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Backend {
    /// The GPU when an adapter is available, else the CPU.
    Auto,
    /// The exact CPU reference.
    Cpu,
    /// The WGSL compute pipeline; exit 3 when no adapter is available.
    Gpu,
}

/// The backend of a run: the GPU context is made once and shared by every input.
#[derive(Debug, Clone)]
pub struct Engine {
    backend: Backend,
    gpu: Option<GpuContext>,
    quiet: bool,
}

impl Engine {
    /// Resolves `backend`. `auto` takes a hardware GPU when there is one and otherwise the
    /// CPU (a software rasterizer such as lavapipe is correct but no faster than the CPU
    /// path: ask for it with `--backend gpu`), saying so in one line unless `quiet`.
    pub fn new(backend: Backend, quiet: bool) -> Result<Engine, Failure> {
        let note = |m: String| {
            if !quiet {
                eprintln!("alphashade: {m}");
            }
        };
        let gpu = match backend {
            Backend::Cpu => None,
            _ => match (GpuContext::new(&ContextOptions::default()), backend) {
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
        };
        Ok(Engine {
            backend,
            gpu,
            quiet,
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
        self.family(Triangulation::new(points)?)
    }

    /// Whether there is no GPU: the filtrations are built on the CPU from the start.
    pub fn is_cpu(&self) -> bool {
        self.gpu.is_none()
    }

    /// [`Engine::build`] for shapes: with `beside` run on the triangles while the
    /// triangulation finds their edges, and the triangles' input form and areas made there
    /// (see [`Triangulation::new_beside`]).
    pub fn build_beside<R: Send>(
        &self,
        points: &[[f64; 2]],
        beside: impl Fn(&[[u32; 3]]) -> R + Sync,
    ) -> Result<(Family<'_>, R), Failure> {
        let (triangulation, beside_done) = Triangulation::new_beside(points, beside)?;
        Ok((self.family(triangulation)?, beside_done))
    }

    /// The filtration of `triangulation` on this engine.
    fn family(&self, triangulation: Triangulation) -> Result<Family<'_>, Failure> {
        let Some(ctx) = &self.gpu else {
            return Ok(Family::Cpu(AlphaShape::from_triangulation(triangulation)));
        };
        match GpuAlphaShape::new(ctx, triangulation.clone()) {
            Ok(gpu) => Ok(Family::Gpu(gpu, self)),
            Err(e) => {
                self.fall_back("to build the filtration", e)?;
                Ok(Family::Cpu(AlphaShape::from_triangulation(triangulation)))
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
    pub fn triangulation(&self) -> &Triangulation {
        match self {
            Family::Cpu(f) => f.triangulation(),
            Family::Gpu(f, _) => f.triangulation(),
        }
    }

    pub fn filtration(&self) -> &alphashade::Filtration {
        match self {
            Family::Cpu(f) => f.filtration(),
            Family::Gpu(f, _) => f.filtration(),
        }
    }

    /// The classes at `alpha`: on the GPU, or (auto, after a GPU failure) from the same
    /// filtration on the CPU — the same classes either way.
    pub fn classify(&self, alpha: Alpha, mode: Mode) -> Result<Classification, Failure> {
        match self {
            Family::Cpu(f) => Ok(f.classify(alpha, mode)),
            Family::Gpu(f, engine) => match f.classify(alpha, mode) {
                Ok(c) => Ok(c),
                Err(e) => {
                    engine.fall_back("to classify", e)?;
                    Ok(Classification::new(
                        f.triangulation(),
                        f.filtration(),
                        alpha,
                        mode,
                    ))
                }
            },
        }
    }

    /// The shape at `alpha` after the area filter and the mesh options.
    pub fn at(
        &self,
        alpha: Alpha,
        mode: Mode,
        filter: &AreaFilter,
        mesh: &MeshOptions,
    ) -> Result<Shape, Failure> {
        if let Family::Cpu(f) = self {
            // The CPU family keeps a region forest once many α have been asked.
            return Ok(f.at_with(alpha, mode, filter, mesh)?);
        }
        let mut c = self.classify(alpha, mode)?;
        c.apply_options(self.triangulation(), self.filtration(), mode, filter, mesh)?;
        Ok(Shape::from_classification(
            self.triangulation(),
            &c,
            alpha,
            mode,
        ))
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

/// A GPU that is missing, too small or lost is "backend unavailable" (exit 3); anything
/// else it reports is a bug of ours (exit 1).
pub fn gpu_failure(e: GpuError) -> Failure {
    match e {
        GpuError::NoAdapter(_)
        | GpuError::RequestDevice(_)
        | GpuError::OutOfMemory(_)
        | GpuError::TooLarge(_)
        | GpuError::Lost(_) => Failure::Backend(e.to_string()),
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
                gpu: Some(ctx.clone()),
                quiet: true,
            };
            let family = engine.build(&points).unwrap();
            assert_eq!(family.backend(), "gpu");
            ctx.device().destroy();
            match (backend, family.at(alpha, Mode::Regularized, &filter, &mesh)) {
                (Backend::Auto, Ok(shape)) => assert_eq!(shape, cpu),
                (Backend::Gpu, Err(Failure::Backend(m))) => assert!(!m.is_empty()),
                (b, other) => panic!("{b:?}: {:?}", other.map(|s| s.area)),
            }
        }
        drop(ctx);
    }
}
