//! # alphashade-core — the exact CPU reference
//!
//! 2D α-shapes and the whole α-filtration of a point set, without a GPU. Every GPU kernel of
//! `alphashade-gpu` is tested against the functions here.
//!
//! Data flows one way: points → [`Triangulation`] (spade, exact predicates, duplicates
//! merged) → [`Filtration`] (the α value of every simplex) → [`Classification`] at one α →
//! [`Shape`] (triangles, boundary and singular edges, polygons with holes, measures, Betti
//! numbers).
//!
//! **The α convention.** The public parameter is the *radius* `r` of the empty disk
//! ([`Alpha::radius`]); values inside are *squared radii* `r²` (CGAL, GUDHI). Converters
//! exist for `r²`, `1/r` and `1/r²`. A simplex is in the complex at α iff its value ≤ `r²`.
//!
//! ```
//! use alphashade_core::{Alpha, AlphaShape, Mode};
//! let points = alphashade_core::generate::annulus(2000, 0.5, 1.0, 1);
//! let family = AlphaShape::new(&points).unwrap();
//! let shape = family.at(Alpha::radius(0.08).unwrap(), Mode::Regularized);
//! assert_eq!(shape.regions, 1);
//! assert_eq!(shape.polygons[0].holes.len(), 1); // the annulus' hole
//! assert_eq!(shape.betti, [1, 1]);
//! ```

#![warn(missing_docs)]

pub mod alpha;
pub mod alpha_shape;
pub mod area_filter;
pub mod batch;
pub mod classification;
pub mod disks;
pub mod error;
mod exact;
pub mod filtration;
pub mod generate;
pub mod geometry;
pub mod io;
pub mod measure;
pub mod mesh;
pub mod mesh_options;
mod parallel;
pub mod polygons;
pub mod query;
pub mod radius_steps;
pub mod region_forest;
pub mod shape;
pub mod topology;
pub mod triangulation;
pub mod union_find;

pub use alpha::Alpha;
pub use alpha_shape::AlphaShape;
pub use batch::Batch;
pub use classification::{Class, Classification, Classifier, Cpu, Mode};
pub use disks::DiskUnion;
pub use error::{Error, Result};
pub use filtration::{Filtration, Simplex};
pub use mesh::Mesh;
pub use mesh_options::MeshOptions;
pub use polygons::Polygon;
pub use shape::Shape;
pub use topology::{OptimalAlpha, PersistencePair};
pub use triangulation::Triangulation;
