//! # alphashade-gpu — the WGSL compute pipeline
//!
//! The triangulation and its filtration values (built on the CPU by `alphashade-core`, the
//! values rounded up exactly, which takes double-double arithmetic and big integers no
//! shader can be trusted with) are uploaded once; WGSL compute kernels sort the simplices
//! into the filtration order (`radix_sort`), classify every simplex at an α (`classify`) and
//! compact the marked ones for a small read-back (`compact`). One Rust
//! module per kernel, named like its `.wgsl`; each kernel's CPU mirror lives in
//! `alphashade-core` and the tests hold them equal.
//!
//! - Adapter: Vulkan first; `ALPHASHADE_ADAPTER` (a substring of the name) overrides.
//! - Precision: f64 kernels where the adapter has `SHADER_F64` (they compare the very values
//!   the CPU does: exact at ties), else f32 on normalised coordinates and values (exact away
//!   from ties).
//! - Bring your own device: [`GpuContext::from_device`] takes the host's device and queue
//!   (eframe's, a game engine's) and [`GpuAlphaShape::resident`] exposes the buffers.
//! - Size: arrays larger than one storage binding (128 MiB on lavapipe) are walked in
//!   windows of one binding each (elementwise kernels once a window; the sort's scatter once
//!   a pair of windows). The two arrays read at random — coordinates and triangle values —
//!   are bound whole in up to two bindings (the shader picks the half): in the f64 tier up
//!   to about 16.7M points with 128 MiB bindings; beyond, [`GpuError::TooLarge`] (the CLI's
//!   `auto` then takes the CPU). [`ContextOptions::max_binding_bytes`] lowers the binding
//!   to test all of it on small inputs.
//! - Errors: validation and out-of-memory errors are caught in error scopes and waits time
//!   out; every failure is a [`GpuError`], never a panic.

#![forbid(unsafe_code)]
#![warn(missing_docs)]

mod alpha_shape;
mod backend;
pub mod classify;
pub mod compact;
mod context;
mod error;
pub mod kernel;
pub mod radix_sort;
mod resident;
pub mod wgsl;

pub use alpha_shape::GpuAlphaShape;
pub use backend::{Accepted, Backend, WithFallback, AUTO_GPU_MIN_POINTS};
pub use context::{ContextOptions, GpuContext, Precision};
pub use error::GpuError;
pub use resident::Resident;

/// A compute kernel: its WGSL file, its source (before [`wgsl::compose`]), the CPU function
/// it mirrors and the test (in the workspace's `tests/gpu.rs`) that holds them equal.
#[derive(Debug, Clone, Copy)]
pub struct Kernel {
    /// The file, in this crate's `shaders/`.
    pub file: &'static str,
    /// Its text, with its `#import` lines.
    pub source: &'static str,
    /// The CPU mirror.
    pub mirror: &'static str,
    /// The test comparing the two.
    pub test: &'static str,
}

/// Every kernel of the pipeline with its CPU mirror and the test that holds them equal.
///
/// ```
/// use alphashade_gpu::{wgsl::compose, Precision, KERNELS};
/// use naga::valid::{Capabilities, ValidationFlags, Validator};
/// for kernel in KERNELS {
///     assert!(kernel.file.ends_with(".wgsl") && kernel.source.contains("@compute"));
///     // Both tiers parse and validate, the f64 one with only the FLOAT64 capability.
///     for (precision, caps) in [(Precision::F64, Capabilities::FLOAT64), (Precision::F32, Capabilities::empty())] {
///         let module = naga::front::wgsl::parse_str(&compose(kernel.source, precision, &[])).unwrap();
///         assert!(Validator::new(ValidationFlags::all(), caps).validate(&module).is_ok());
///     }
/// }
/// ```
pub const KERNELS: [Kernel; 3] = [
    Kernel {
        file: "radix_sort.wgsl",
        source: radix_sort::SOURCE,
        mirror: "alphashade_gpu::radix_sort::sort_cpu (the filtration's order: Filtration::order)",
        test: "radix_sort_is_a_stable_sort_on_odd_sizes",
    },
    Kernel {
        file: "classify.wgsl",
        source: classify::SOURCE,
        mirror: "alphashade_core::Classification::new",
        test: "classify_and_compact_equal_the_cpu",
    },
    Kernel {
        file: "compact.wgsl",
        source: compact::SOURCE,
        mirror: "alphashade_gpu::compact::compact_cpu",
        test: "classify_and_compact_equal_the_cpu",
    },
];
