//! # alphashade-core — the exact CPU reference
//!
//! 2D α-shapes and the whole α-filtration of a point set, without a GPU. Every GPU kernel of
//! `alphashade-gpu` is tested against the functions here.
//!
//! Data flows one way: points → [`Triangulation`] (spade, exact predicates, duplicates
//! merged) → the filtration (the α value of every simplex, in [`AlphaShape`]) → a
//! [`Classification`] at one α, from a [`Classifier`] (the CPU, or a GPU) → [`Shape`]
//! (triangles, boundary and singular edges, polygons with holes, measures, Betti numbers),
//! or a [`Mesh`]. Several α known up front: a [`Batch`].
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

#![forbid(unsafe_code)]
#![warn(missing_docs)]

mod alpha;
mod alpha_shape;
mod area_filter;
mod batch;
mod classification;
mod disks;
mod double_double;
mod error;
mod exact;
mod filtration;
#[cfg(feature = "generate")]
pub mod generate;
#[cfg(feature = "geo")]
pub mod geo;
mod geometry;
#[cfg(feature = "io")]
pub mod io;
mod measure;
mod mesh;
mod mesh_options;
mod parallel;
mod plateau;
mod polygons;
mod power_radius;
mod query;
mod radius_steps;
mod region_forest;
mod shape;
mod squared_radius;
pub mod tiles;
mod topology;
mod triangulation;
mod union_find;

pub use alpha::Alpha;
pub use alpha_shape::AlphaShape;
pub use area_filter::AreaFilter;
pub use batch::Batch;
pub use classification::{Class, Classification, Classifier, Cpu, Mode};
pub use disks::DiskUnion;
pub use error::{Error, Result};
pub use mesh::Mesh;
pub use mesh_options::MeshOptions;
pub use plateau::Plateau;
pub use polygons::Polygon;
pub use query::{Hit, ShapeQuery};
pub use shape::Shape;
pub use topology::{OptimalAlpha, PersistencePair};
pub use triangulation::Triangulation;

/// What the sibling crates (`alphashade-gpu`, the command line, the app) and the tests use
/// of the engine's parts: the CPU mirrors of the GPU kernels, the filtration and its
/// values, the region forest and the steps, the exact geometry. Not a stable interface.
#[doc(hidden)]
pub mod internals {
    /// The α conventions' conversions.
    pub mod alpha {
        pub use crate::alpha::*;
    }
    /// The classification of one simplex (the `classify` kernel's mirror).
    pub mod classification {
        pub use crate::classification::*;
    }
    /// The union of disks.
    pub mod disks {
        pub use crate::disks::*;
    }
    /// The filtration and the values of every simplex.
    pub mod filtration {
        pub use crate::filtration::*;
    }
    /// The values rounded up exactly.
    pub mod squared_radius {
        pub use crate::squared_radius::*;
    }
    /// The values of a weighted filtration, rounded up exactly.
    pub mod power_radius {
        pub use crate::power_radius::*;
    }
    /// Orientation, circumradius, the Gabriel test.
    pub mod geometry {
        pub use crate::geometry::*;
    }
    /// Compensated sums.
    pub mod measure {
        pub use crate::measure::*;
    }
    /// The regions and rings of a classification.
    pub mod polygons {
        pub use crate::polygons::*;
    }
    /// The steps of the simplices at a few radii.
    pub mod radius_steps {
        pub use crate::radius_steps::*;
    }
    /// The merge forest of the triangles.
    pub mod region_forest {
        pub use crate::region_forest::*;
    }
    /// Betti numbers, persistence, the optimal α.
    pub mod topology {
        pub use crate::topology::*;
    }
    /// The triangulation's input checks and its `NONE` index.
    pub mod triangulation {
        pub use crate::triangulation::*;
    }
    /// Disjoint sets.
    pub mod union_find {
        pub use crate::union_find::*;
    }
}
