//! CGAL `Alpha_shape_2` classification of every simplex at one α.
//!
//! - triangle: INTERIOR iff its value ≤ r², else EXTERIOR;
//! - edge: INTERIOR with two interior triangles, REGULAR with exactly one (a boundary
//!   edge), SINGULAR (GENERAL mode only) with none and its own value ≤ r², else EXTERIOR;
//! - vertex: REGULAR when it has an interior triangle and is on the hull or not all its
//!   triangles are interior, INTERIOR when off the hull with all its triangles interior,
//!   otherwise SINGULAR (GENERAL) or EXTERIOR (REGULARIZED).
//!
//! This is the CPU mirror of the GPU `classify` kernel: a few comparisons per simplex
//! against the values of the [`Filtration`].

use crate::alpha::Alpha;
use crate::filtration::Filtration;
use crate::triangulation::{Triangulation, NONE};

/// Which α-shape: the full α-complex, or only the interior triangles and their faces.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Mode {
    /// The α-complex: singular edges and vertices included (CGAL `GENERAL`).
    General,
    /// Only interior triangles and their faces (CGAL `REGULARIZED`, MATLAB, BurstTriangulator).
    #[default]
    Regularized,
}

impl Mode {
    /// `"general"` or `"regularized"`.
    pub fn name(self) -> &'static str {
        match self {
            Mode::General => "general",
            Mode::Regularized => "regularized",
        }
    }
}

impl std::str::FromStr for Mode {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "general" => Ok(Mode::General),
            "regularized" | "regularised" => Ok(Mode::Regularized),
            _ => Err(format!(
                "unknown mode '{s}' (expected general or regularized)"
            )),
        }
    }
}

/// Where a simplex stands at one α (CGAL's `Classification_type`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[repr(u8)]
pub enum Class {
    /// Not in the shape.
    Exterior = 0,
    /// In the complex, not on any interior triangle.
    Singular = 1,
    /// On the boundary of the interior triangles.
    Regular = 2,
    /// Inside the union of the interior triangles.
    Interior = 3,
}

impl Class {
    /// From the `u8` the GPU kernel writes (anything unknown is EXTERIOR).
    pub fn from_u8(v: u8) -> Class {
        match v {
            1 => Class::Singular,
            2 => Class::Regular,
            3 => Class::Interior,
            _ => Class::Exterior,
        }
    }
}

/// The class of every triangle, edge and vertex at one α and mode.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Classification {
    /// By triangle id: INTERIOR or EXTERIOR.
    pub triangles: Vec<Class>,
    /// By edge id.
    pub edges: Vec<Class>,
    /// By vertex id.
    pub vertices: Vec<Class>,
}

impl Classification {
    /// Classifies every simplex of `t` at `alpha` in `mode`.
    pub fn new(t: &Triangulation, f: &Filtration, alpha: Alpha, mode: Mode) -> Self {
        let r2 = alpha.squared_radius();
        let triangles: Vec<Class> = f
            .triangle_squared()
            .iter()
            .map(|&v| classify_triangle(v, r2))
            .collect();
        let edges = t
            .edge_triangles()
            .iter()
            .zip(f.edge_squared())
            .map(|(sides, &v)| {
                let interior = sides
                    .iter()
                    .filter(|&&s| s != NONE && triangles[s as usize] == Class::Interior)
                    .count();
                classify_edge(interior, v, r2, mode)
            })
            .collect();
        let vertices = f
            .vertex_first_triangle_squared()
            .iter()
            .zip(f.vertex_last_triangle_squared())
            .map(|(&first, &last)| classify_vertex(first, last, r2, mode))
            .collect();
        Classification {
            triangles,
            edges,
            vertices,
        }
    }
}

/// A triangle of value `value` at squared radius `r2`.
#[inline]
pub fn classify_triangle(value: f64, r2: f64) -> Class {
    if value <= r2 {
        Class::Interior
    } else {
        Class::Exterior
    }
}

/// An edge with `interior_triangles` interior neighbours and value `value`.
#[inline]
pub fn classify_edge(interior_triangles: usize, value: f64, r2: f64, mode: Mode) -> Class {
    match interior_triangles {
        2 => Class::Interior,
        1 => Class::Regular,
        _ if mode == Mode::General && value <= r2 => Class::Singular,
        _ => Class::Exterior,
    }
}

/// A vertex with CGAL interval (`first`, `last`) triangle values.
#[inline]
pub fn classify_vertex(first: f64, last: f64, r2: f64, mode: Mode) -> Class {
    if first > r2 {
        match mode {
            Mode::General => Class::Singular,
            Mode::Regularized => Class::Exterior,
        }
    } else if last > r2 {
        Class::Regular
    } else {
        Class::Interior
    }
}
