//! GPU failures as values: no adapter, a refused device, a validation or out-of-memory error
//! caught by an error scope, a wait that timed out, a lost device. Never a panic.

/// What went wrong on the GPU path.
///
/// ```
/// use alphashade_gpu::{ContextOptions, GpuContext, GpuError};
/// let options = ContextOptions { adapter_name: Some("no such adapter".into()), ..Default::default() };
/// let err = GpuContext::new(&options).unwrap_err();
/// assert!(matches!(err, GpuError::NoAdapter(_)));
/// assert_eq!(err.to_string(), "no GPU adapter available whose name contains 'no such adapter'");
/// ```
#[derive(Debug, thiserror::Error)]
pub enum GpuError {
    /// No adapter matched (none at all, or none whose name contains the requested substring).
    #[error("no GPU adapter available{0}")]
    NoAdapter(String),
    /// The adapter refused the device.
    #[error("the GPU adapter refused the device: {0}")]
    RequestDevice(String),
    /// wgpu reported a validation error (a bug of ours, or limits exceeded).
    #[error("GPU validation error: {0}")]
    Validation(String),
    /// The device ran out of memory.
    #[error("GPU out of memory: {0}")]
    OutOfMemory(String),
    /// A wait for the GPU (or a buffer mapping) failed or timed out.
    #[error("waiting for the GPU failed: {0}")]
    Wait(String),
    /// The device was lost (driver reset, device removed or destroyed).
    #[error("{0}")]
    Lost(String),
    /// The input does not fit this adapter's limits.
    #[error("too large for this GPU: {0}")]
    TooLarge(String),
    /// The shape's options were refused (mesh options in GENERAL mode, a negative area…).
    #[error("{0}")]
    Shape(#[from] alphashade_core::Error),
}
