//! # alphashade-gpu — the WGSL compute pipeline
//!
//! The triangulation (built on the CPU by `alphashade-core`) is uploaded once; WGSL compute
//! kernels evaluate the α value of every simplex (`thresholds`), sort the simplices into the
//! filtration order (`radix_sort`), classify every simplex at an α (`classify`) and compact
//! the marked ones for a small read-back (`compact`). One Rust
//! module per kernel, named like its `.wgsl`; each kernel's CPU mirror lives in
//! `alphashade-core` and the tests hold them equal.
//!
//! - Adapter: Vulkan first; `ALPHASHADE_ADAPTER` (a substring of the name) overrides.
//! - Precision: f64 kernels where the adapter has `SHADER_F64`, else f32 on normalised
//!   coordinates; ill-conditioned values are flagged and refined on the CPU.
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
pub mod classify;
pub mod compact;
mod context;
mod error;
pub mod kernel;
pub mod radix_sort;
mod resident;
pub mod thresholds;

pub use alpha_shape::GpuAlphaShape;
pub use context::{ContextOptions, GpuContext, Precision};
pub use error::GpuError;
pub use resident::Resident;

/// Every kernel's WGSL source by file name, for validation and for hosts.
///
/// ```
/// use alphashade_gpu::{kernel::shader_source, Precision, SHADERS};
/// use naga::valid::{Capabilities, ValidationFlags, Validator};
/// for (name, source) in SHADERS {
///     assert!(name.ends_with(".wgsl") && source.contains("@compute"));
///     // Both tiers parse and validate, the f64 one with only the FLOAT64 capability.
///     for (precision, caps) in [(Precision::F64, Capabilities::FLOAT64), (Precision::F32, Capabilities::empty())] {
///         let module = naga::front::wgsl::parse_str(&shader_source(source, precision)).unwrap();
///         assert!(Validator::new(ValidationFlags::all(), caps).validate(&module).is_ok());
///     }
/// }
/// ```
pub const SHADERS: [(&str, &str); 4] = [
    ("thresholds.wgsl", thresholds::SOURCE),
    ("radix_sort.wgsl", radix_sort::SOURCE),
    ("classify.wgsl", classify::SOURCE),
    ("compact.wgsl", compact::SOURCE),
];
