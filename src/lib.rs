//! # alphashade
//!
//! 2D **α-shapes** and the whole **α-filtration** of a point set: exact like CGAL (spade's
//! exact predicates, slivers refined exactly), complete (polygons with holes, singular
//! parts, Betti numbers, spectrum, persistence, optimal α, union of disks, meshes), with a
//! WGSL compute pipeline (feature `gpu`) beside the CPU reference.
//!
//! This facade re-exports [`alphashade_core`] and, with the default feature `gpu`,
//! `alphashade_gpu` as `gpu`. Features, all on by default: `gpu`; `io` (files in and out),
//! `png`, `las` (LAS/LAZ input), `gpkg` and `fgb` (GeoPackage and FlatGeobuf output); `geo`
//! (geo-types in and out); `generate` (seeded point sets); `parallel` (both cores where a
//! stage parallelises). Without the GPU (no wgpu in the build, everything on the
//! CPU reference): `alphashade = { version = "0.1", default-features = false, features =
//! ["io", "generate", "parallel"] }`; `default-features = false` alone is the engine with
//! no files, generators or threads.
//!
//! Read a file, make the shape, write it:
//!
//! ```
//! use alphashade::{io, Alpha, AlphaShape, Mode};
//! # let dir = tempfile::tempdir().unwrap();
//! # let (input, output) = (dir.path().join("points.csv"), dir.path().join("shape.geojson"));
//! # std::fs::write(&input, "x,y\n0,0\n1,0\n1,1\n0,1\n").unwrap();
//! let points = io::read_points_file(&input)?; // text/CSV, GeoJSON, PLY, LAS/LAZ
//! let family = AlphaShape::new(&points)?; // triangulation and filtration, once
//! let shape = family.at(Alpha::radius(1.0)?, Mode::Regularized); // any α: a cheap query
//! io::ShapeDocument::cpu(&shape, &points, &family).write_file(&output)?; // format by extension
//! assert_eq!((shape.regions, shape.holes, shape.area), (1, 0, 1.0));
//! # Ok::<(), alphashade::Error>(())
//! ```
//!
//! ## A guide
//!
//! **Build once, ask often.** [`AlphaShape::new`] triangulates (spade, duplicates merged to
//! the smallest input index) and computes the value of every simplex; every question after
//! that — a shape at some α, the spectrum, persistence, a mesh, point queries — reuses it.
//!
//! **Which α convention.** The parameter is the *radius* `r` of the empty disk:
//! [`Alpha::radius`]. If your numbers come from elsewhere, say so instead of converting by
//! hand:
//!
//! | you have | from | use |
//! | --- | --- | --- |
//! | `r` | Edelsbrunner's papers, MATLAB `alphaShape` | [`Alpha::radius`] |
//! | `r²` | CGAL, GUDHI, PostGIS `CG_AlphaShape` | [`Alpha::squared`] |
//! | `1/r` | Python `alphashape`, the 1983 paper | [`Alpha::inverse`] |
//! | `1/r²` | BurstTriangulator | [`Alpha::inverse_squared`] |
//!
//! A simplex belongs to the complex at α iff its value ≤ `r²` (closed, as CGAL).
//!
//! **Which mode.** [`Mode::Regularized`] (the default of the command line) keeps only the
//! interior triangles and their faces: what MATLAB, BurstTriangulator and most GIS tools
//! call the α-shape, always a set of polygons with holes. [`Mode::General`] is the
//! α-complex of CGAL and GUDHI: it adds the singular edges and vertices (dangling edges,
//! isolated points) and is the one persistence is computed on.
//!
//! **Which answer.**
//! - A shape: [`AlphaShape::at`] → [`Shape`] (triangles, regular and singular edges,
//!   [`Polygon`]s with holes, area, perimeter, regions, Betti numbers). Hole and region
//!   control: [`AlphaShape::at_filtered`]; point queries: [`AlphaShape::query`].
//! - Several α known up front: [`AlphaShape::batch`] → [`Batch`] (cheaper together); many
//!   α not known up front (a slider): [`AlphaShape::with_region_forest`].
//! - All α at once: [`AlphaShape::spectrum`], [`AlphaShape::persistence`],
//!   [`AlphaShape::optimal_alpha`], [`AlphaShape::betti_curve`].
//! - A mesh for a renderer: [`AlphaShape::mesh`] → [`Mesh`], with [`MeshOptions`]
//!   (BurstTriangulator's `ProtectPoints`, `PreventWindmills`, and the largest region).
//! - The union of disks of radius `r`: [`AlphaShape::union_of_disks`].
//! - Files: [`io::read_points_file`] (text/CSV, GeoJSON, PLY, LAS/LAZ; [`io::read`] for options and
//!   streams), [`io::ShapeDocument::write_file`] (JSON, GeoJSON, WKT, GeoPackage,
//!   FlatGeobuf, SVG, PNG, OBJ, PLY, by extension, whole or not at all),
//!   [`io::write_shape`] into any `Write`.
//! - Your own classifier (a GPU of yours): implement [`Classifier`], then
//!   [`AlphaShape::shape_with`] — the same pipeline every shape goes through.
//!
//! **CPU or GPU.** The CPU path is the reference and is fast (both cores where a stage
//! parallelises). The GPU path (`gpu::GpuAlphaShape`, feature `gpu`) uploads the
//! triangulation once, computes the filtration values and sorts them on the GPU, and
//! answers each α with one classification dispatch, leaving the classes in GPU buffers a
//! renderer can bind (`gpu::Resident`); its results are identical to the CPU's, bit for
//! bit. It pays when the shape is drawn from the GPU (the app, a game) or the device is
//! a real GPU; on a software Vulkan driver such as Mesa lavapipe it is correct but not
//! faster. Bring your own device with `gpu::GpuContext::from_device`.
//!
//! **Determinism.** The same points give the same output on every run, thread count and
//! backend; the seeded generators in [`generate`] use ChaCha8.

pub use alphashade_core::*;

/// The README's code examples, compiled and run as doctests so that they stay true.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;

/// The WGSL compute pipeline (feature `gpu`): see [`gpu::GpuAlphaShape`].
#[cfg(feature = "gpu")]
pub use alphashade_gpu as gpu;
