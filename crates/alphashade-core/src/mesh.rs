//! [`Mesh`]: the interior triangles as vertex and index buffers (the shape of lyon's
//! `VertexBuffers`), with per-triangle region ids and per-vertex boundary flags — what a
//! game or a procedural-map generator uploads to its renderer.

use crate::classification::{Class, Classification};
use crate::geometry::orientation;
use crate::measure::CompensatedSum;
use crate::polygons;
use crate::triangulation::{Triangulation, NONE};

/// A triangle mesh of the interior triangles of a shape.
///
/// Only the points on a triangle are vertices, in ascending input order: when every input
/// point is used and none is duplicated, vertex `i` is input point `i`. Triangles keep the
/// triangulation's (spatially coherent) order, counter-clockwise, each starting at its
/// smallest index. The same points give the same mesh, bit for bit, on the CPU and GPU
/// paths and in every run.
///
/// ```
/// use alphashade_core::{MeshOptions, Alpha, AlphaShape};
/// // A unit square with its centre: four triangles around vertex 4.
/// let points = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.5, 0.5]];
/// let family = AlphaShape::new(&points).unwrap();
/// let mesh = family.mesh(Alpha::radius(1.0).unwrap(), &MeshOptions::default()).unwrap();
/// assert_eq!(mesh.vertices.len(), 5);
/// assert_eq!(mesh.indices.len(), 12);
/// assert_eq!(mesh.boundary_vertices, vec![true, true, true, true, false]);
/// assert_eq!((mesh.regions, mesh.area()), (1, 1.0));
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Mesh {
    /// Vertex positions.
    pub vertices: Vec<[f64; 2]>,
    /// Three indices into `vertices` per triangle, counter-clockwise.
    pub indices: Vec<u32>,
    /// Per vertex: the input point it is (the smallest index of a group of duplicates).
    pub input_indices: Vec<u32>,
    /// Per triangle: its region (edge-connected component), `0..regions`, numbered in the
    /// order of the regions' first triangles.
    pub triangle_regions: Vec<u32>,
    /// Per vertex: on the mesh's boundary (an edge with a triangle on one side only).
    pub boundary_vertices: Vec<bool>,
    /// Number of regions.
    pub regions: usize,
}

impl Mesh {
    /// The mesh of the INTERIOR triangles of `c`.
    ///
    /// ```
    /// use alphashade_core::{Alpha, AlphaShape, Mesh, MeshOptions, Mode};
    /// let points = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.5, 0.5]];
    /// let family = AlphaShape::new(&points).unwrap();
    /// let alpha = Alpha::radius(1.0).unwrap();
    /// let mesh = Mesh::from_classification(family.triangulation(), &family.classify(alpha, Mode::Regularized));
    /// assert_eq!(mesh.input_indices, vec![0, 1, 2, 3, 4]); // vertex i is point i
    /// assert_eq!(mesh, family.mesh(alpha, &MeshOptions::default()).unwrap());
    /// ```
    pub fn from_classification(t: &Triangulation, c: &Classification) -> Mesh {
        let interior: Vec<bool> = c.triangles.iter().map(|&k| k == Class::Interior).collect();
        let reps = t.vertex_input();

        // Used vertices, renumbered in ascending input order.
        let mut used = vec![false; t.unique_points()];
        for (tri, corners) in t.triangles().iter().enumerate() {
            if interior[tri] {
                for &v in corners {
                    used[v as usize] = true;
                }
            }
        }
        let mut by_input: Vec<u32> = (0..t.unique_points() as u32)
            .filter(|&v| used[v as usize])
            .collect();
        by_input.sort_unstable_by_key(|&v| reps[v as usize]);
        let mut index_of = vec![NONE; t.unique_points()];
        for (i, &v) in by_input.iter().enumerate() {
            index_of[v as usize] = i as u32;
        }
        let (region, regions) = polygons::regions(t, &interior);

        let mut indices = Vec::new();
        let mut triangle_regions = Vec::new();
        for (tri, corners) in t.triangles().iter().enumerate() {
            if !interior[tri] {
                continue;
            }
            let mut ids = corners.map(|v| index_of[v as usize]);
            let start = (0..3).min_by_key(|&k| ids[k]).unwrap_or(0);
            ids.rotate_left(start);
            indices.extend_from_slice(&ids);
            triangle_regions.push(region[tri]);
        }

        let mut boundary_vertices = vec![false; by_input.len()];
        for (ab, sides) in t.edges().iter().zip(t.edge_triangles()) {
            let inside = |s: u32| s != NONE && interior[s as usize];
            if inside(sides[0]) != inside(sides[1]) {
                for &v in ab {
                    boundary_vertices[index_of[v as usize] as usize] = true;
                }
            }
        }

        Mesh {
            vertices: by_input.iter().map(|&v| t.vertex(v)).collect(),
            input_indices: by_input.iter().map(|&v| reps[v as usize]).collect(),
            indices,
            triangle_regions,
            boundary_vertices,
            regions,
        }
    }

    /// Number of triangles.
    ///
    /// ```
    /// # use alphashade_core::{Alpha, AlphaShape, MeshOptions};
    /// # let points = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.5, 0.5]];
    /// # let family = AlphaShape::new(&points).unwrap();
    /// # let mesh = family.mesh(Alpha::radius(1.0).unwrap(), &MeshOptions::default()).unwrap();
    /// assert_eq!(mesh.triangle_count(), 4);
    /// ```
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    /// The triangles as index triples.
    ///
    /// ```
    /// # use alphashade_core::{Alpha, AlphaShape, MeshOptions};
    /// # let points = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.5, 0.5]];
    /// # let family = AlphaShape::new(&points).unwrap();
    /// # let mesh = family.mesh(Alpha::radius(1.0).unwrap(), &MeshOptions::default()).unwrap();
    /// assert_eq!(mesh.triangles().len(), 4);
    /// // Each starts at its smallest index; all four share the centre, vertex 4.
    /// assert!(mesh.triangles().all(|[a, b, c]| a < b && a < c && [a, b, c].contains(&4)));
    /// ```
    pub fn triangles(&self) -> impl ExactSizeIterator<Item = [u32; 3]> + '_ {
        self.indices.chunks_exact(3).map(|c| [c[0], c[1], c[2]])
    }

    /// Positions as `f32` for a vertex buffer, relative to `origin` (subtract a point near
    /// the data, such as the first vertex, so that far-from-origin coordinates keep their
    /// precision).
    ///
    /// ```
    /// # use alphashade_core::{Alpha, AlphaShape, MeshOptions};
    /// # let points = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.5, 0.5]];
    /// # let family = AlphaShape::new(&points).unwrap();
    /// # let mesh = family.mesh(Alpha::radius(1.0).unwrap(), &MeshOptions::default()).unwrap();
    /// let local = mesh.vertices_f32([0.5, 0.5]);
    /// assert_eq!((local[0], local[4]), ([-0.5, -0.5], [0.0, 0.0]));
    /// ```
    pub fn vertices_f32(&self, origin: [f64; 2]) -> Vec<[f32; 2]> {
        self.vertices
            .iter()
            .map(|p| [(p[0] - origin[0]) as f32, (p[1] - origin[1]) as f32])
            .collect()
    }

    /// [`Self::vertices_f32`] as 3D positions in the plane z = 0, the vertex layout of
    /// engines that take `[f32; 3]` (Bevy's `Mesh::ATTRIBUTE_POSITION`, three-d).
    ///
    /// ```
    /// # use alphashade_core::{Alpha, AlphaShape, MeshOptions};
    /// # let points = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.5, 0.5]];
    /// # let family = AlphaShape::new(&points).unwrap();
    /// # let mesh = family.mesh(Alpha::radius(1.0).unwrap(), &MeshOptions::default()).unwrap();
    /// let positions = mesh.positions_f32([0.5, 0.5]);
    /// assert_eq!((positions[0], positions[4]), ([-0.5, -0.5, 0.0], [0.0, 0.0, 0.0]));
    /// ```
    pub fn positions_f32(&self, origin: [f64; 2]) -> Vec<[f32; 3]> {
        self.vertices_f32(origin)
            .into_iter()
            .map(|[x, y]| [x, y, 0.0])
            .collect()
    }

    /// Σ of the triangles' areas (compensated).
    ///
    /// ```
    /// # use alphashade_core::{Alpha, AlphaShape, MeshOptions};
    /// # let points = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.5, 0.5]];
    /// # let family = AlphaShape::new(&points).unwrap();
    /// # let mesh = family.mesh(Alpha::radius(1.0).unwrap(), &MeshOptions::default()).unwrap();
    /// assert_eq!(mesh.area(), 1.0);
    /// ```
    pub fn area(&self) -> f64 {
        let mut sum = CompensatedSum::default();
        for [a, b, c] in self.triangles() {
            let p = |i: u32| self.vertices[i as usize];
            sum.add(0.5 * orientation(p(a), p(b), p(c)));
        }
        sum.value()
    }

    /// Vertices (by mesh index) whose triangles form more than one fan: the pinch points
    /// that make a mesh non-manifold. Empty after
    /// [`prevent_windmills`](crate::mesh_options::MeshOptions::prevent_windmills).
    ///
    /// ```
    /// use alphashade_core::{Alpha, AlphaShape, MeshOptions};
    /// // Two triangles that touch only at the origin (a bow tie): the wide top and bottom
    /// // triangles (circumradius ≈ 1.82) stay out at radius 1.
    /// let points = [[0.0, 0.0], [1.0, 0.3], [1.0, -0.3], [-1.0, 0.3], [-1.0, -0.3]];
    /// let family = AlphaShape::new(&points).unwrap();
    /// let alpha = Alpha::radius(1.0).unwrap();
    /// assert_eq!(family.mesh(alpha, &MeshOptions::default()).unwrap().windmill_vertices(), vec![0]);
    /// let manifold = MeshOptions { prevent_windmills: true, ..Default::default() };
    /// assert!(family.mesh(alpha, &manifold).unwrap().windmill_vertices().is_empty());
    /// ```
    pub fn windmill_vertices(&self) -> Vec<u32> {
        windmills(self.vertices.len(), &self.indices)
    }
}

/// Vertices of a triangle list whose triangles form several fans, counted from the mesh
/// alone: fans at v = triangles at v − edges at v shared by two of them (a closed fan counts
/// one).
fn windmills(vertex_count: usize, indices: &[u32]) -> Vec<u32> {
    let mut triangles_at = vec![0usize; vertex_count];
    // Directed edges a→b of every triangle; an undirected edge with both directions present
    // is shared by two triangles.
    let mut directed = std::collections::HashSet::new();
    for c in indices.chunks_exact(3) {
        for k in 0..3 {
            triangles_at[c[k] as usize] += 1;
            directed.insert((c[k], c[(k + 1) % 3]));
        }
    }
    let mut shared_at = vec![0usize; vertex_count];
    for &(a, b) in &directed {
        if a < b && directed.contains(&(b, a)) {
            shared_at[a as usize] += 1;
            shared_at[b as usize] += 1;
        }
    }
    (0..vertex_count as u32)
        .filter(|&v| {
            let (n, s) = (triangles_at[v as usize], shared_at[v as usize]);
            n > 0 && n.saturating_sub(s) > 1
        })
        .collect()
}
