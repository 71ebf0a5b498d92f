//! Triangle filter options for meshes, with the semantics of BurstTriangulator's
//! `AlphaShapeSettings` (`ProtectPoints`, `PreventWindmills`), plus "largest region only".
//!
//! BurstTriangulator removes every Delaunay triangle with `R² > 1/α` (here: keeps the
//! triangles of circumradius ≤ `r`, the REGULARIZED α-shape) and then, on request, keeps
//! some triangles back. Here the options act on a REGULARIZED [`Classification`], in this
//! order, and never depend on thread count or on anything but the points:
//!
//! 1. [`protect_points`](MeshOptions::protect_points): every point on no triangle gets one
//!    back — its incident Delaunay triangle of smallest circumradius (ties: the lower
//!    triangle id). Triangles are only added.
//! 2. [`prevent_windmills`](MeshOptions::prevent_windmills): a *windmill* is a vertex whose
//!    triangles form several fans joined only at the vertex (a pinch: the mesh is not a
//!    manifold there, and it splits into pieces that touch at one point). At every such
//!    vertex the gaps between its fans are filled with their Delaunay triangles — around an
//!    interior vertex all gaps but the most expensive one (the one whose largest
//!    circumradius is largest), around a hull vertex all of them — until no windmill is
//!    left. Triangles are only added, so protected points stay protected; the result is a
//!    manifold mesh (every vertex's triangles form one fan).
//! 3. [`largest_region_only`](MeshOptions::largest_region_only): only the region (edge-connected
//!    component) of largest area is kept (ties: more triangles, then the lower region id).
//!    It runs last: points off that region are dropped even with `protect_points`.
//!
//! ```
//! use alphashade_core::{MeshOptions, Alpha, AlphaShape};
//! let points = alphashade_core::generate::uniform(300, 7);
//! let family = AlphaShape::new(&points).unwrap();
//! let alpha = Alpha::inverse_squared(2000.0).unwrap(); // BurstTriangulator's α = 1/r²
//! let options = MeshOptions { protect_points: true, prevent_windmills: true, ..Default::default() };
//! let mesh = family.mesh(alpha, &options).unwrap();
//! assert_eq!(mesh.vertices.len(), 300); // every point kept a triangle
//! assert!(mesh.windmill_vertices().is_empty());
//! ```

use crate::classification::{Class, Classification, Mode};
use crate::error::{Error, Result};
use crate::filtration::Filtration;
use crate::geometry::orientation;
use crate::measure::CompensatedSum;
use crate::polygons;
use crate::triangulation::{Triangulation, NONE};

/// Which triangles a mesh keeps beyond (or instead of) the REGULARIZED α-shape's interior.
/// The default changes nothing.
///
/// ```
/// use alphashade_core::{Alpha, AlphaShape, MeshOptions};
/// // Two triangles that touch only at the origin (a bow tie): the wide top and bottom
/// // triangles (circumradius ≈ 1.82) stay out at radius 1.
/// let points = [[0.0, 0.0], [1.0, 0.3], [1.0, -0.3], [-1.0, 0.3], [-1.0, -0.3]];
/// let family = AlphaShape::new(&points).unwrap();
/// let alpha = Alpha::radius(1.0).unwrap();
/// let count = |options: MeshOptions| family.mesh(alpha, &options).unwrap().triangle_count();
/// assert_eq!(count(MeshOptions::default()), 2);
/// assert_eq!(count(MeshOptions { prevent_windmills: true, ..Default::default() }), 3); // one gap filled
/// assert_eq!(count(MeshOptions { largest_region_only: true, ..Default::default() }), 1);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct MeshOptions {
    /// Every input point keeps at least one triangle (BurstTriangulator `ProtectPoints`).
    pub protect_points: bool,
    /// No vertex whose triangles split into several fans: a manifold mesh
    /// (BurstTriangulator `PreventWindmills`).
    pub prevent_windmills: bool,
    /// Only the region of largest area.
    pub largest_region_only: bool,
}

impl MeshOptions {
    /// True when it changes nothing.
    ///
    /// ```
    /// use alphashade_core::MeshOptions;
    /// assert!(MeshOptions::default().is_identity());
    /// assert!(!MeshOptions { protect_points: true, ..Default::default() }.is_identity());
    /// ```
    pub fn is_identity(&self) -> bool {
        *self == MeshOptions::default()
    }
}

impl Classification {
    /// Applies `options` to a REGULARIZED classification (triangles added or dropped, then
    /// edges and vertices classified again from their triangles); an error in GENERAL mode.
    ///
    /// ```
    /// use alphashade_core::{Alpha, AlphaShape, Class, MeshOptions, Mode};
    /// // Two triangles that touch only at the origin (a bow tie): the wide top and bottom
    /// // triangles (circumradius ≈ 1.82) stay out at radius 1.
    /// let points = [[0.0, 0.0], [1.0, 0.3], [1.0, -0.3], [-1.0, 0.3], [-1.0, -0.3]];
    /// let family = AlphaShape::new(&points).unwrap();
    /// let alpha = Alpha::radius(1.0).unwrap();
    /// let (t, f) = (family.triangulation(), family.filtration());
    /// let options = MeshOptions { prevent_windmills: true, ..Default::default() };
    /// let mut c = family.classify(alpha, Mode::Regularized);
    /// c.apply_mesh_options(t, f, Mode::Regularized, &options).unwrap();
    /// assert_eq!(c.triangles.iter().filter(|&&k| k == Class::Interior).count(), 3);
    /// let mut general = family.classify(alpha, Mode::General);
    /// assert!(general.apply_mesh_options(t, f, Mode::General, &options).is_err());
    /// ```
    pub fn apply_mesh_options(
        &mut self,
        t: &Triangulation,
        f: &Filtration,
        mode: Mode,
        options: &MeshOptions,
    ) -> Result<()> {
        if options.is_identity() {
            return Ok(());
        }
        if mode != Mode::Regularized {
            return Err(Error::Usage(
                "mesh options (protect points, prevent windmills, largest region) apply to the \
                 regularized shape (--mode regularized)"
                    .into(),
            ));
        }
        let mut kept: Vec<bool> = self
            .triangles
            .iter()
            .map(|&c| c == Class::Interior)
            .collect();
        let fans = Fans::new(t);
        if options.protect_points {
            protect_points(t, f, &fans, &mut kept);
        }
        if options.prevent_windmills {
            prevent_windmills(t, f, &fans, &mut kept);
        }
        if options.largest_region_only {
            keep_largest_region(t, &mut kept);
        }
        for (class, &k) in self.triangles.iter_mut().zip(&kept) {
            *class = if k { Class::Interior } else { Class::Exterior };
        }
        self.reclassify_from_triangles(t);
        Ok(())
    }
}

impl Classification {
    /// The area filter and the mesh options together, in the one order whose result
    /// satisfies each: the triangles the mesh options add (protected points, windmill
    /// gaps), then the area filter (filling a hole only merges the fans around its
    /// vertices, so no windmill comes back; dropping a region removes it whole), then the
    /// largest region. (Protected points and dropped regions can still contradict: a
    /// protected point's triangle may be a small region.)
    ///
    /// ```
    /// use alphashade_core::{AreaFilter, Alpha, AlphaShape, MeshOptions, Mode};
    /// let points = alphashade_core::generate::clusters(3000, 4, 0.08, 5);
    /// let family = AlphaShape::new(&points).unwrap();
    /// let (t, f) = (family.triangulation(), family.filtration());
    /// let no_holes = AreaFilter { fill_holes_below: f64::INFINITY, ..Default::default() };
    /// let manifold = MeshOptions { prevent_windmills: true, ..Default::default() };
    /// let mut c = family.classify(Alpha::radius(0.012).unwrap(), Mode::Regularized);
    /// c.apply_options(t, f, Mode::Regularized, &no_holes, &manifold).unwrap();
    /// let shape = alphashade_core::Shape::from_classification(t, &c, Alpha::radius(0.012).unwrap(), Mode::Regularized);
    /// assert_eq!(shape.holes, 0);
    /// assert!(alphashade_core::Mesh::from_classification(t, &c).windmill_vertices().is_empty());
    /// ```
    pub fn apply_options(
        &mut self,
        t: &Triangulation,
        f: &Filtration,
        mode: Mode,
        filter: &crate::area_filter::AreaFilter,
        options: &MeshOptions,
    ) -> Result<()> {
        let adding = MeshOptions {
            largest_region_only: false,
            ..*options
        };
        self.apply_mesh_options(t, f, mode, &adding)?;
        self.filter_areas(t, mode, filter)?;
        let largest = MeshOptions {
            largest_region_only: options.largest_region_only,
            ..MeshOptions::default()
        };
        self.apply_mesh_options(t, f, mode, &largest)
    }
}

/// The triangles around every vertex (compressed rows), and the walk around a vertex.
pub(crate) struct Fans<'a> {
    t: &'a Triangulation,
    start: Vec<u32>,
    triangles: Vec<u32>,
}

impl<'a> Fans<'a> {
    pub(crate) fn new(t: &'a Triangulation) -> Self {
        let v = t.unique_points();
        let mut start = vec![0u32; v + 1];
        for corners in t.triangles() {
            for &c in corners {
                start[c as usize + 1] += 1;
            }
        }
        for i in 0..v {
            start[i + 1] += start[i];
        }
        let mut fill = start.clone();
        let mut triangles = vec![0u32; start[v] as usize];
        for (tri, corners) in t.triangles().iter().enumerate() {
            for &c in corners {
                triangles[fill[c as usize] as usize] = tri as u32;
                fill[c as usize] += 1;
            }
        }
        Fans {
            t,
            start,
            triangles,
        }
    }

    /// The triangles incident to `v`, by id.
    pub(crate) fn around(&self, v: u32) -> &[u32] {
        &self.triangles[self.start[v as usize] as usize..self.start[v as usize + 1] as usize]
    }

    /// The triangle across the edge of `tri` at position `k`.
    fn across(&self, tri: u32, k: usize) -> u32 {
        let e = self.t.triangle_edges()[tri as usize][k] as usize;
        let [left, right] = self.t.edge_triangles()[e];
        if left == tri {
            right
        } else {
            left
        }
    }

    /// The triangles around `v` in counter-clockwise order, and whether the fan closes
    /// (an interior vertex) or is a path between two hull edges.
    pub(crate) fn ordered(&self, v: u32) -> (Vec<u32>, bool) {
        let around = self.around(v);
        let corner = |tri: u32| {
            let c = self.t.triangles()[tri as usize];
            (0..3).find(|&k| c[k] == v).unwrap_or(0)
        };
        // Counter-clockwise around v, the next triangle is across edge (corner+2): c → v;
        // clockwise, across edge (corner): v → b.
        let ccw = |tri: u32| self.across(tri, (corner(tri) + 2) % 3);
        let cw = |tri: u32| self.across(tri, corner(tri));
        let Some(&first) = around.first() else {
            return (Vec::new(), false);
        };
        // Rewind clockwise to the hull edge, if any.
        let mut start = first;
        let mut closed = true;
        for _ in 0..around.len() {
            let prev = cw(start);
            if prev == NONE {
                closed = false;
                break;
            }
            start = prev;
        }
        let mut order = Vec::with_capacity(around.len());
        let mut tri = start;
        while tri != NONE && order.len() < around.len() {
            order.push(tri);
            tri = ccw(tri);
            if tri == start {
                break;
            }
        }
        (order, closed)
    }

    /// Number of separate fans of kept triangles around `v` (0 when none is kept).
    pub(crate) fn kept_fans(&self, v: u32, kept: &[bool]) -> usize {
        let around = self.around(v);
        let kept_here = around.iter().filter(|&&tri| kept[tri as usize]).count();
        if kept_here == 0 {
            return 0;
        }
        // Each edge at v between two kept triangles joins two of them into one fan.
        let mut joined = 0;
        for &tri in around {
            if !kept[tri as usize] {
                continue;
            }
            let c = self.t.triangles()[tri as usize];
            let k = (0..3).find(|&k| c[k] == v).unwrap_or(0);
            let next = self.across(tri, (k + 2) % 3);
            if next != NONE && kept[next as usize] {
                joined += 1;
            }
        }
        // A closed fan kept whole has as many joins as triangles: still one fan.
        (kept_here - joined).max(1)
    }
}

fn protect_points(t: &Triangulation, f: &Filtration, fans: &Fans, kept: &mut [bool]) {
    let values = f.triangle_squared();
    // The points left out by the α filter, all found before any triangle comes back, so
    // that the result does not depend on the order of the points.
    let orphans: Vec<u32> = (0..t.unique_points() as u32)
        .filter(|&v| !fans.around(v).iter().any(|&tri| kept[tri as usize]))
        .collect();
    for v in orphans {
        let cheapest = fans.around(v).iter().copied().min_by(|&a, &b| {
            values[a as usize]
                .total_cmp(&values[b as usize])
                .then(a.cmp(&b))
        });
        if let Some(tri) = cheapest {
            kept[tri as usize] = true;
        }
    }
}

fn prevent_windmills(t: &Triangulation, f: &Filtration, fans: &Fans, kept: &mut [bool]) {
    let values = f.triangle_squared();
    let mut queued = vec![true; t.unique_points()];
    let mut queue: std::collections::VecDeque<u32> = (0..t.unique_points() as u32).collect();
    while let Some(v) = queue.pop_front() {
        queued[v as usize] = false;
        if fans.kept_fans(v, kept) < 2 {
            continue;
        }
        let (order, closed) = fans.ordered(v);
        // Gaps: maximal runs of dropped triangles between kept ones.
        let n = order.len();
        let is_kept = |i: usize| kept[order[i] as usize];
        let mut gaps: Vec<Vec<u32>> = Vec::new();
        if closed {
            // Start right after a kept triangle so no gap wraps around.
            let Some(first_kept) = (0..n).find(|&i| is_kept(i)) else {
                continue;
            };
            let mut gap = Vec::new();
            for step in 1..=n {
                let i = (first_kept + step) % n;
                if is_kept(i) {
                    if !gap.is_empty() {
                        gaps.push(std::mem::take(&mut gap));
                    }
                } else {
                    gap.push(order[i]);
                }
            }
            // All but the most expensive gap (ties: the longer, then the first).
            let cost = |g: &Vec<u32>| {
                g.iter()
                    .map(|&tri| values[tri as usize])
                    .fold(f64::NEG_INFINITY, f64::max)
            };
            let open = (0..gaps.len()).max_by(|&a, &b| {
                cost(&gaps[a])
                    .total_cmp(&cost(&gaps[b]))
                    .then(gaps[a].len().cmp(&gaps[b].len()))
                    .then(b.cmp(&a))
            });
            if let Some(open) = open {
                gaps.remove(open);
            }
        } else {
            // A path: the gaps strictly between the first and the last kept triangle.
            let (Some(lo), Some(hi)) =
                ((0..n).find(|&i| is_kept(i)), (0..n).rfind(|&i| is_kept(i)))
            else {
                continue;
            };
            gaps.push(
                (lo..=hi)
                    .filter(|&i| !is_kept(i))
                    .map(|i| order[i])
                    .collect(),
            );
        }
        for tri in gaps.into_iter().flatten() {
            kept[tri as usize] = true;
            for c in t.triangles()[tri as usize] {
                if !queued[c as usize] {
                    queued[c as usize] = true;
                    queue.push_back(c);
                }
            }
        }
    }
}

fn keep_largest_region(t: &Triangulation, kept: &mut [bool]) {
    let (region, regions) = polygons::regions(t, kept);
    if regions < 2 {
        return;
    }
    let mut area = vec![CompensatedSum::default(); regions];
    let mut count = vec![0usize; regions];
    for (tri, &r) in region.iter().enumerate() {
        if r != NONE {
            let [a, b, c] = t.triangle_points(tri as u32);
            area[r as usize].add(0.5 * orientation(a, b, c));
            count[r as usize] += 1;
        }
    }
    let largest = (0..regions)
        .max_by(|&a, &b| {
            area[a]
                .value()
                .total_cmp(&area[b].value())
                .then(count[a].cmp(&count[b]))
                .then(b.cmp(&a))
        })
        .unwrap_or(0) as u32;
    for (k, &r) in kept.iter_mut().zip(&region) {
        *k = r == largest;
    }
}
