//! A shape as the features of a GIS layer: one polygon per region with its own measures, and
//! in GENERAL mode the singular edges and vertices. What the GeoJSON (`--explode`),
//! GeoPackage and FlatGeobuf writers share.

use super::document::{DocumentPoints, ShapeDocument};
use crate::geo::{multi_polygon, ring_coords};
use crate::measure::CompensatedSum;
use crate::shape::Shape;

/// One region of a shape: its polygon (exterior counter-clockwise, holes clockwise, rings
/// closed) and the measures of that polygon alone.
pub(super) struct Region {
    pub polygon: geo_types::Polygon<f64>,
    pub area: f64,
    pub perimeter: f64,
    pub holes: usize,
}

/// The regions of the document's shape, in the order of [`Shape::polygons`].
pub(super) fn regions(doc: &ShapeDocument<'_>) -> Vec<Region> {
    let ring_measures = |ring: &[u32]| {
        let (mut twice_area, mut length) = (CompensatedSum::default(), CompensatedSum::default());
        // Relative to the ring's first vertex: far from the origin, the products of absolute
        // coordinates would cancel the area away.
        let o = doc.points.at(ring[0]);
        let local = |i: u32| {
            let p = doc.points.at(i);
            [p[0] - o[0], p[1] - o[1]]
        };
        for (k, &i) in ring.iter().enumerate() {
            let (a, b) = (local(i), local(ring[(k + 1) % ring.len()]));
            twice_area.add(a[0] * b[1] - a[1] * b[0]);
            length.add((b[0] - a[0]).hypot(b[1] - a[1]));
        }
        (0.5 * twice_area.value().abs(), length.value())
    };
    multi_polygon(doc.shape, |i| doc.points.at(i))
        .0
        .into_iter()
        .zip(&doc.shape.polygons)
        .map(|(polygon, rings)| {
            let (mut area, mut perimeter) = ring_measures(&rings.exterior);
            for hole in &rings.holes {
                let (a, p) = ring_measures(hole);
                area -= a;
                perimeter += p;
            }
            Region {
                polygon,
                area,
                perimeter,
                holes: rings.holes.len(),
            }
        })
        .collect()
}

/// Each singular edge as a two-point line.
pub(super) fn singular_edges(
    shape: &Shape,
    points: DocumentPoints<'_>,
) -> Vec<geo_types::LineString<f64>> {
    shape
        .singular_edges
        .iter()
        .map(|e| {
            let mut line = ring_coords(e, |i| points.at(i));
            line.0.truncate(2); // ring_coords closes the "ring"
            line
        })
        .collect()
}

/// Each singular vertex as a point.
pub(super) fn singular_vertices(
    shape: &Shape,
    points: DocumentPoints<'_>,
) -> Vec<geo_types::Point<f64>> {
    shape
        .singular_vertices
        .iter()
        .map(|&i| {
            let [x, y] = points.at(i);
            geo_types::Point::new(x, y)
        })
        .collect()
}
