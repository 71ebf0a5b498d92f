//! The GPU context the facade's tests share (`tests/gpu.rs`, `tests/paths.rs`): declared
//! beside `support` by the tests that have the `gpu` feature.
#![allow(dead_code)]

/// The shared GPU context of a test binary (`force_f32`: the f32 tier), or `None` without an
/// adapter — said on stderr, and a failure where `ALPHASHADE_REQUIRE_GPU=1` (CI).
pub fn gpu_context_of(force_f32: bool) -> Option<alphashade::gpu::GpuContext> {
    use alphashade::gpu::{ContextOptions, GpuContext};
    use std::sync::OnceLock;
    static F64: OnceLock<Option<GpuContext>> = OnceLock::new();
    static F32: OnceLock<Option<GpuContext>> = OnceLock::new();
    let cell = if force_f32 { &F32 } else { &F64 };
    cell.get_or_init(|| {
        match GpuContext::new(&ContextOptions {
            force_f32,
            ..Default::default()
        }) {
            Ok(ctx) => {
                eprintln!(
                    "GPU tests on: {} ({:?} tier)",
                    ctx.adapter_name(),
                    ctx.precision()
                );
                Some(ctx)
            }
            Err(e) if super::support::gpu_required() => panic!("ALPHASHADE_REQUIRE_GPU=1 but {e}"),
            Err(e) => {
                eprintln!(
                    "GPU tests NOT RUN: {e} (set ALPHASHADE_REQUIRE_GPU=1 to make this a failure)"
                );
                None
            }
        }
    })
    .clone()
}

/// The f64 tier's context: see [`gpu_context_of`].
pub fn gpu_context() -> Option<alphashade::gpu::GpuContext> {
    gpu_context_of(false)
}
