//! # alphashade
//!
//! 2D **α-shapes** and the whole **α-filtration** of a point set: exact like CGAL (spade's
//! exact predicates, slivers refined exactly), complete (polygons with holes, singular
//! parts, Betti numbers, spectrum, persistence, optimal α), with a WGSL compute pipeline
//! (feature `gpu`) beside the CPU reference.
//!
//! This facade re-exports [`alphashade_core`]: see [`AlphaShape`] to start.
//!
//! ```
//! use alphashade::{Alpha, AlphaShape, Mode};
//! let points = alphashade::generate::uniform(500, 3);
//! let family = AlphaShape::new(&points).unwrap();
//! let shape = family.at(Alpha::radius(0.1).unwrap(), Mode::Regularized);
//! assert!(shape.area > 0.5 && shape.area <= 1.0);
//! let radii = family.spectrum(Mode::General);
//! assert!(radii.windows(2).all(|w| w[0] < w[1]));
//! ```

pub use alphashade_core::*;

/// The README's code examples, compiled and run as doctests so that they stay true.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;

/// The WGSL compute pipeline (feature `gpu`): see [`gpu::GpuAlphaShape`].
#[cfg(feature = "gpu")]
pub use alphashade_gpu as gpu;
