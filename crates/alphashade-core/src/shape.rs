//! The α-shape at one α: what [`crate::AlphaShape::at`] returns, assembled from a
//! [`Classification`] (computed on the CPU or by the GPU `classify` kernel — the assembly
//! is shared, so both paths give the same `Shape`).

use crate::alpha::Alpha;
use crate::classification::{Class, Classification, Mode};
use crate::geometry::orientation;
use crate::measure::CompensatedSum;
use crate::polygons::{self, Polygon};
use crate::topology;
use crate::triangulation::{Triangulation, NONE};

/// The α-shape of a point set at one α and mode. Every index is a representative input
/// index (0-based, the smallest of a group of duplicates).
#[derive(Debug, Clone, PartialEq)]
pub struct Shape {
    /// The α it was computed at.
    pub alpha: Alpha,
    /// GENERAL or REGULARIZED.
    pub mode: Mode,
    /// INTERIOR triangles, counter-clockwise, each starting at its smallest index.
    pub triangles: Vec<[u32; 3]>,
    /// REGULAR (boundary) edges, oriented with the interior triangle on the left.
    pub regular_edges: Vec<[u32; 2]>,
    /// SINGULAR edges (GENERAL mode only), `[smaller, larger]`.
    pub singular_edges: Vec<[u32; 2]>,
    /// SINGULAR vertices (GENERAL mode only), ascending.
    pub singular_vertices: Vec<u32>,
    /// One polygon per region: counter-clockwise exterior, clockwise holes.
    pub polygons: Vec<Polygon>,
    /// Σ of the interior triangles' areas (compensated).
    pub area: f64,
    /// Σ of the regular edges' lengths (compensated).
    pub perimeter: f64,
    /// Edge-connected components of interior triangles.
    pub regions: usize,
    /// `[b0, b1]` of the complex in this mode.
    pub betti: [usize; 2],
}

impl Shape {
    /// Assembles the shape from the class of every simplex.
    pub fn from_classification(
        t: &Triangulation,
        c: &Classification,
        alpha: Alpha,
        mode: Mode,
    ) -> Shape {
        let reps = t.vertex_input();
        let rep = |v: u32| reps[v as usize];
        let interior: Vec<bool> = c.triangles.iter().map(|&k| k == Class::Interior).collect();

        let mut triangles = Vec::new();
        let mut area = CompensatedSum::default();
        for (tri, corners) in t.triangles().iter().enumerate() {
            if !interior[tri] {
                continue;
            }
            let [a, b, cc] = corners.map(|v| t.vertex(v));
            area.add(0.5 * orientation(a, b, cc));
            let mut ids = corners.map(rep);
            let start = (0..3).min_by_key(|&k| ids[k]).unwrap_or(0);
            ids.rotate_left(start);
            triangles.push(ids);
        }

        let mut regular_edges = Vec::new();
        let mut singular_edges = Vec::new();
        let mut perimeter = CompensatedSum::default();
        for (e, &class) in c.edges.iter().enumerate() {
            let [a, b] = t.edges()[e];
            match class {
                Class::Regular => {
                    perimeter
                        .add(crate::geometry::squared_distance(t.vertex(a), t.vertex(b)).sqrt());
                    // Side 0 is the triangle left of a→b.
                    let left = t.edge_triangles()[e][0];
                    if left != NONE && interior[left as usize] {
                        regular_edges.push([rep(a), rep(b)]);
                    } else {
                        regular_edges.push([rep(b), rep(a)]);
                    }
                }
                Class::Singular => {
                    let (p, q) = (rep(a), rep(b));
                    singular_edges.push([p.min(q), p.max(q)]);
                }
                _ => {}
            }
        }
        let mut singular_vertices: Vec<u32> = c
            .vertices
            .iter()
            .enumerate()
            .filter(|&(_, &k)| k == Class::Singular)
            .map(|(v, _)| rep(v as u32))
            .collect();
        singular_vertices.sort_unstable();

        let (region, regions) = polygons::regions(t, &interior);
        let polygons = polygons::polygons(t, &region, regions);
        let betti = topology::betti(t, c, mode);
        Shape {
            alpha,
            mode,
            triangles,
            regular_edges,
            singular_edges,
            singular_vertices,
            polygons,
            area: area.value(),
            perimeter: perimeter.value(),
            regions,
            betti,
        }
    }

    /// Number of holes over all polygons.
    pub fn holes(&self) -> usize {
        self.polygons.iter().map(|p| p.holes.len()).sum()
    }
}
