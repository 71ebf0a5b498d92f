//! CGAL `Alpha_shape_2` classification of every simplex at one α.
//!
//! - triangle: INTERIOR iff its value ≤ r², else EXTERIOR;
//! - edge: INTERIOR with two interior triangles, REGULAR with exactly one (a boundary
//!   edge), SINGULAR (GENERAL mode only) with none and its own value ≤ r², else EXTERIOR;
//! - vertex: REGULAR when it has an interior triangle and is on the hull or not all its
//!   triangles are interior, INTERIOR when off the hull with all its triangles interior,
//!   otherwise SINGULAR (GENERAL, once its own value ≤ r²: always for unweighted points,
//!   which enter at 0) or EXTERIOR.
//!
//! This is the CPU mirror of the GPU `classify` kernel: a few comparisons per simplex
//! against the values of the [`Filtration`].

use crate::alpha::Alpha;
use crate::error::{Error, Result};
use crate::filtration::Filtration;
use crate::triangulation::{Triangulation, NONE};

/// Which α-shape: the full α-complex, or only the interior triangles and their faces.
///
/// ```
/// use alphashade_core::Mode;
/// assert_eq!(Mode::default(), Mode::Regularized);
/// assert_eq!("general".parse::<Mode>(), Ok(Mode::General));
/// assert_eq!("regularised".parse::<Mode>(), Ok(Mode::Regularized));
/// assert!("convex".parse::<Mode>().is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum Mode {
    /// The α-complex: singular edges and vertices included (CGAL `GENERAL`).
    General,
    /// Only interior triangles and their faces (CGAL `REGULARIZED`, MATLAB, BurstTriangulator).
    #[default]
    Regularized,
}

impl Mode {
    /// `"general"` or `"regularized"`.
    ///
    /// ```
    /// use alphashade_core::Mode;
    /// assert_eq!(Mode::General.name(), "general");
    /// assert_eq!(Mode::Regularized.name().parse::<Mode>(), Ok(Mode::Regularized));
    /// ```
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
///
/// ```
/// use alphashade_core::Class;
/// assert!(Class::Exterior < Class::Singular && Class::Regular < Class::Interior);
/// assert_eq!(Class::Regular as u8, 2);
/// ```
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
    ///
    /// ```
    /// use alphashade_core::Class;
    /// for c in [Class::Exterior, Class::Singular, Class::Regular, Class::Interior] {
    ///     assert_eq!(Class::from_u8(c as u8), c);
    /// }
    /// assert_eq!(Class::from_u8(200), Class::Exterior);
    /// ```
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
///
/// ```
/// use alphashade_core::{Alpha, AlphaShape, Class, Mode};
/// // One triangle of squared circumradius 0.3125 (radius ≈ 0.559).
/// let family = AlphaShape::new(&[[0.0, 0.0], [1.0, 0.0], [0.25, 0.75]]).unwrap();
/// let c = family.classify(Alpha::radius(0.6).unwrap(), Mode::Regularized);
/// assert_eq!(c.triangles, vec![Class::Interior]);
/// assert_eq!(c.edges, vec![Class::Regular; 3]); // all on the boundary
/// assert_eq!(c.vertices, vec![Class::Regular; 3]);
/// ```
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
    ///
    /// ```
    /// use alphashade_core::{Alpha, Class, Classification, internals::filtration::Filtration, Mode, Triangulation};
    /// // Edge values 0.15625, 0.25 and 0.28125; the triangle's 0.3125.
    /// let t = Triangulation::new(&[[0.0, 0.0], [1.0, 0.0], [0.25, 0.75]]).unwrap();
    /// let f = Filtration::new(&t);
    /// let c = Classification::new(&t, &f, Alpha::squared(0.27).unwrap(), Mode::General);
    /// assert_eq!(c.triangles, vec![Class::Exterior]);
    /// assert_eq!(c.edges.iter().filter(|&&k| k == Class::Singular).count(), 2);
    /// assert_eq!(c.vertices, vec![Class::Singular; 3]);
    /// ```
    pub fn new(t: &Triangulation, f: &Filtration, alpha: Alpha, mode: Mode) -> Self {
        let r2 = finite_squared_radius(alpha);
        // Three passes, each split over the cores: every item reads only its own values.
        let triangle_squared = f.triangle_squared();
        let triangles: Vec<Class> = crate::parallel::map_indices(triangle_squared.len(), |tri| {
            classify_triangle(triangle_squared[tri], r2)
        });
        let (edge_triangles, edge_squared) = (t.edge_triangles(), f.edge_squared());
        let (edges, vertices) = crate::parallel::join(
            || {
                crate::parallel::map_indices(edge_squared.len(), |e| {
                    let interior = edge_triangles[e]
                        .iter()
                        .filter(|&&s| s != NONE && triangles[s as usize] == Class::Interior)
                        .count();
                    classify_edge(interior, edge_squared[e], r2, mode)
                })
            },
            || {
                let (first, last) = (
                    f.vertex_first_triangle_squared(),
                    f.vertex_last_triangle_squared(),
                );
                crate::parallel::map_indices(first.len(), |v| {
                    classify_vertex([first[v], last[v], f.vertex_value(v)], r2, mode)
                })
            },
        );
        Classification {
            triangles,
            edges,
            vertices,
        }
    }
}

/// Who decides the class of every simplex of a family at an α: the CPU from the
/// filtration's values ([`Cpu`]), or a GPU that holds the family resident
/// (`alphashade_gpu::GpuAlphaShape`). Every shape is made from a classifier's classes by
/// one pipeline ([`AlphaShape::shape_with`](crate::AlphaShape::shape_with)).
///
/// ```
/// use alphashade_core::{Alpha, AlphaShape, Classifier, Cpu, Mode};
/// let family = AlphaShape::new(&[[0.0, 0.0], [1.0, 0.0], [0.25, 0.75]]).unwrap();
/// let alpha = Alpha::radius(0.6).unwrap();
/// assert_eq!(Cpu.classify(&family, alpha, Mode::General).unwrap(), family.classify(alpha, Mode::General));
/// assert!(Cpu.mirrors_the_values());
/// ```
pub trait Classifier {
    /// What a classification can fail with (the options' errors convert into it).
    type Error: From<Error>;

    /// The classes of `family`'s simplices at `alpha` in `mode`.
    fn classify(
        &self,
        family: &crate::AlphaShape,
        alpha: Alpha,
        mode: Mode,
    ) -> std::result::Result<Classification, Self::Error>;

    /// True when the classes are always those of `family`'s own filtration values compared
    /// with the α, as [`Classification::new`] compares them: then region forests built from
    /// those values label them.
    fn mirrors_the_values(&self) -> bool {
        false
    }
}

/// The CPU as a [`Classifier`]: [`Classification::new`] on the family's filtration.
#[derive(Debug, Clone, Copy, Default)]
pub struct Cpu;

impl Classifier for Cpu {
    type Error = Error;

    fn classify(
        &self,
        family: &crate::AlphaShape,
        alpha: Alpha,
        mode: Mode,
    ) -> Result<Classification> {
        Ok(family.classify(alpha, mode))
    }

    fn mirrors_the_values(&self) -> bool {
        true
    }
}

/// A triangle of value `value` at squared radius `r2`.
///
/// ```
/// use alphashade_core::{internals::classification::classify_triangle, Class};
/// assert_eq!(classify_triangle(0.25, 0.25), Class::Interior); // closed: value ≤ r²
/// assert_eq!(classify_triangle(0.26, 0.25), Class::Exterior);
/// ```
#[inline]
pub fn classify_triangle(value: f64, r2: f64) -> Class {
    if value <= r2 {
        Class::Interior
    } else {
        Class::Exterior
    }
}

/// An edge with `interior_triangles` interior neighbours and value `value`.
///
/// ```
/// use alphashade_core::{internals::classification::classify_edge, Class, Mode};
/// assert_eq!(classify_edge(2, 9.0, 1.0, Mode::Regularized), Class::Interior);
/// assert_eq!(classify_edge(1, 9.0, 1.0, Mode::Regularized), Class::Regular);
/// assert_eq!(classify_edge(0, 0.5, 1.0, Mode::General), Class::Singular);
/// assert_eq!(classify_edge(0, 0.5, 1.0, Mode::Regularized), Class::Exterior);
/// ```
#[inline]
pub fn classify_edge(interior_triangles: usize, value: f64, r2: f64, mode: Mode) -> Class {
    match interior_triangles {
        2 => Class::Interior,
        1 => Class::Regular,
        _ if mode == Mode::General && value <= r2 => Class::Singular,
        _ => Class::Exterior,
    }
}

/// The squared radius the classification compares with: α = ∞ becomes the largest finite
/// value, so every finite simplex value is in while the `+∞` of the vertex intervals (no
/// triangle at all; on the convex hull) still means "never": at α = ∞ a hull vertex is
/// REGULAR and a vertex without triangles SINGULAR, the limit of every finite α.
///
/// ```
/// use alphashade_core::{internals::classification::finite_squared_radius, Alpha};
/// assert_eq!(finite_squared_radius(Alpha::radius(2.0).unwrap()), 4.0);
/// assert_eq!(finite_squared_radius(Alpha::radius(f64::INFINITY).unwrap()), f64::MAX);
/// ```
pub fn finite_squared_radius(alpha: Alpha) -> f64 {
    alpha.as_squared().min(f64::MAX)
}

/// A vertex with CGAL interval (`first`, `last`) triangle values (`+∞`: none / on the hull,
/// never reached, even by `r2 = +∞`) and its own value (`own`: 0 unweighted).
///
/// ```
/// use alphashade_core::{internals::classification::classify_vertex, Class, Mode};
/// let inf = f64::INFINITY;
/// assert_eq!(classify_vertex([2.0, inf, 0.0], 1.0, Mode::General), Class::Singular);
/// assert_eq!(classify_vertex([2.0, inf, 1.5], 1.0, Mode::General), Class::Exterior); // not yet in
/// assert_eq!(classify_vertex([2.0, inf, 0.0], 1.0, Mode::Regularized), Class::Exterior);
/// assert_eq!(classify_vertex([0.5, inf, 0.0], 1.0, Mode::Regularized), Class::Regular); // on the hull
/// assert_eq!(classify_vertex([0.5, 0.8, 0.0], 1.0, Mode::Regularized), Class::Interior);
/// ```
#[inline]
pub fn classify_vertex([first, last, own]: [f64; 3], r2: f64, mode: Mode) -> Class {
    if first > r2 || first == f64::INFINITY {
        match mode {
            Mode::General if own <= r2 => Class::Singular,
            _ => Class::Exterior,
        }
    } else if last > r2 || last == f64::INFINITY {
        Class::Regular
    } else {
        Class::Interior
    }
}
