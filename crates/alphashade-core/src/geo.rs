//! The [geo](https://crates.io/crates/geo) ecosystem's types (feature `geo`): an α-shape of a
//! `MultiPoint` as a `MultiPolygon`, the way geo's `ConcaveHull` gives a hull, and a [`Shape`]'s
//! polygons as geo-types.
//!
//! ```
//! use alphashade_core::geo::ToAlphaShape;
//! use alphashade_core::Alpha;
//! use geo_types::MultiPoint;
//! let points = alphashade_core::generate::letter_a(3000, 1);
//! let letter = MultiPoint::from(points).alpha_shape(Alpha::radius(0.03)?)?;
//! assert_eq!((letter.0.len(), letter.0[0].interiors().len()), (1, 1)); // the A and its hole
//! # Ok::<(), alphashade_core::Error>(())
//! ```

use geo_types::{Coord, LineString, MultiPoint, MultiPolygon, Point, Polygon};

use crate::alpha::Alpha;
use crate::alpha_shape::AlphaShape;
use crate::classification::Mode;
use crate::error::Result;
use crate::shape::Shape;

/// Point sets that have an α-shape: the REGULARIZED shape's polygons with their holes
/// (exterior rings counter-clockwise, holes clockwise, every ring closed), valid OGC
/// geometry. To ask for several α, or anything else, build an [`AlphaShape`] once.
pub trait ToAlphaShape {
    /// The α-shape at `alpha`; an error for points the triangulation refuses (NaN, ∞, out
    /// of the exact range).
    fn alpha_shape(&self, alpha: Alpha) -> Result<MultiPolygon<f64>>;
}

impl ToAlphaShape for MultiPoint<f64> {
    fn alpha_shape(&self, alpha: Alpha) -> Result<MultiPolygon<f64>> {
        self.0.as_slice().alpha_shape(alpha)
    }
}

impl ToAlphaShape for [Point<f64>] {
    fn alpha_shape(&self, alpha: Alpha) -> Result<MultiPolygon<f64>> {
        let points: Vec<[f64; 2]> = self.iter().map(|p| [p.x(), p.y()]).collect();
        let shape = AlphaShape::new(&points)?.at(alpha, Mode::Regularized);
        Ok(to_multi_polygon(&shape, &points))
    }
}

impl ToAlphaShape for [Coord<f64>] {
    fn alpha_shape(&self, alpha: Alpha) -> Result<MultiPolygon<f64>> {
        let points: Vec<[f64; 2]> = self.iter().map(|c| [c.x, c.y]).collect();
        let shape = AlphaShape::new(&points)?.at(alpha, Mode::Regularized);
        Ok(to_multi_polygon(&shape, &points))
    }
}

/// A ring of input indices as a closed geo-types ring.
pub(crate) fn ring_coords(ring: &[u32], at: impl Fn(u32) -> [f64; 2]) -> LineString<f64> {
    // geo-types closes the ring (repeats the first coordinate), as OGC wants.
    ring.iter()
        .map(|&i| {
            let p = at(i);
            geo_types::coord! { x: p[0], y: p[1] }
        })
        .collect()
}

/// A shape's polygons as a geo-types MultiPolygon (exterior counter-clockwise, holes
/// clockwise); `points` are the shape's input points.
///
/// ```
/// use alphashade_core::{geo::to_multi_polygon, Alpha, AlphaShape, Mode};
/// let points = alphashade_core::generate::annulus(2000, 0.5, 1.0, 1);
/// let shape = AlphaShape::new(&points).unwrap().at(Alpha::radius(0.08).unwrap(), Mode::Regularized);
/// let multi = to_multi_polygon(&shape, &points);
/// assert_eq!((multi.0.len(), multi.0[0].interiors().len()), (1, 1)); // one polygon, one hole
/// let ring = &multi.0[0].exterior().0;
/// assert_eq!(ring.first(), ring.last()); // closed, as OGC wants
/// ```
pub fn to_multi_polygon(shape: &Shape, points: &[[f64; 2]]) -> MultiPolygon<f64> {
    multi_polygon(shape, |i| points[i as usize])
}

/// [`to_multi_polygon`] with the coordinates of input point `i` from `at(i)`.
pub(crate) fn multi_polygon(shape: &Shape, at: impl Fn(u32) -> [f64; 2]) -> MultiPolygon<f64> {
    MultiPolygon(
        shape
            .polygons
            .iter()
            .map(|p| {
                Polygon::new(
                    ring_coords(&p.exterior, &at),
                    p.holes.iter().map(|h| ring_coords(h, &at)).collect(),
                )
            })
            .collect(),
    )
}
