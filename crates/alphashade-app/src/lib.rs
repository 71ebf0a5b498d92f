//! The alphashade native app (eframe) as a library: the binary `alphashade-app` runs it, and
//! tests drive it headless.
//!
//! - [`app`]: the window (canvas, side panel, commands);
//! - [`dataset`]: a loaded point set, built off the UI thread;
//! - [`gpu_canvas`]: the shape drawn straight from the GPU buffers;
//! - [`script`]: `--screenshot` and `--bench-frames`;
//! - [`view`]: pan and zoom.

pub mod app;
pub mod dataset;
pub mod gpu_canvas;
pub mod script;
pub mod view;
