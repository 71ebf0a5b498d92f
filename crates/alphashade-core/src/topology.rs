//! Topology of the α-complex: Betti numbers at one α, and (over the whole filtration)
//! persistence pairs and the optimal α values, all with union-find in filtration order.

use crate::alpha::{covering_radius, Alpha};
use crate::classification::{Class, Classification, Mode};
use crate::filtration::{Filtration, Simplex};
use crate::parallel::join;
use crate::triangulation::{Triangulation, NONE};
use crate::union_find::{unite_smallest, DisjointSets};

/// `[b0, b1]` of the complex: in GENERAL mode the vertices in it (all of them, unweighted),
/// the non-exterior edges and the interior triangles; in REGULARIZED mode only the interior triangles and their faces.
/// `b0` by union-find, `b1` from the Euler characteristic `V − E + T = b0 − b1` (the complex
/// is planar, so `b2 = 0`).
///
/// ```
/// use alphashade_core::{internals::topology::betti, Alpha, AlphaShape, Mode};
/// // Edges enter at 0.15625, 0.25 and 0.28125, the triangle at 0.3125 (squared radii).
/// let family = AlphaShape::new(&[[0.0, 0.0], [1.0, 0.0], [0.25, 0.75]]).unwrap();
/// let at = |r2: f64| betti(family.triangulation(), &family.classify(Alpha::squared(r2).unwrap(), Mode::General), Mode::General);
/// assert_eq!(at(0.1), [3, 0]); // three points
/// assert_eq!(at(0.3), [1, 1]); // a closed loop of edges around an empty triangle
/// assert_eq!(at(0.4), [1, 0]); // the triangle fills it
/// ```
pub fn betti(t: &Triangulation, c: &Classification, mode: Mode) -> [usize; 2] {
    let in_complex_edge = |k: Class| match mode {
        Mode::General => k != Class::Exterior,
        Mode::Regularized => k == Class::Regular || k == Class::Interior,
    };
    let vertices = c.vertices.iter().filter(|&&k| k != Class::Exterior).count();
    let triangles = c
        .triangles
        .iter()
        .filter(|&&k| k == Class::Interior)
        .count();
    let mut sets = DisjointSets::new(t.unique_points());
    let mut edges = 0usize;
    let mut merges = 0usize;
    for (e, &k) in c.edges.iter().enumerate() {
        if in_complex_edge(k) {
            edges += 1;
            let [a, b] = t.edges()[e];
            if sets.union(a, b).is_some() {
                merges += 1;
            }
        }
    }
    let b0 = vertices - merges;
    // V − E + T = b0 − b1.
    let b1 = (b0 + edges) - (vertices + triangles);
    [b0, b1]
}

/// [`betti`] from what the shape has already found — the region of each triangle on the
/// boundary, the number of regions and of interior triangles, and one boundary half-edge
/// per regular edge (`3·t + k`, interior triangle `t` on its left) —
/// instead of a union-find over every edge: the complex's components are the regions
/// joined where they share a vertex, plus (GENERAL mode) the singular edges and vertices.
/// So the cost follows the boundary, not the triangulation.
pub(crate) fn betti_from_regions(
    t: &Triangulation,
    c: &Classification,
    mode: Mode,
    (region, regions): (&[u32], usize),
    triangles: usize,
    boundary: &[u32],
) -> [usize; 2] {
    let counted = |k: Class| k != Class::Exterior;
    let vertices = c.vertices.iter().filter(|&&k| counted(k)).count();
    // Every interior triangle has three edges: an interior edge is on two of them, a
    // regular edge on one.
    let regular = boundary.len();
    let mut edges = (3 * triangles + regular) / 2;
    // Nodes: the regions, then each vertex of the complex outside every region (SINGULAR,
    // GENERAL mode only); a vertex on a region is that region's node.
    let mut node_of = vec![NONE; t.unique_points()];
    let mut nodes = regions as u32;
    for (v, &k) in c.vertices.iter().enumerate() {
        if counted(k) && k != Class::Regular && k != Class::Interior {
            node_of[v] = nodes;
            nodes += 1;
        }
    }
    let singular: Vec<[u32; 2]> = match mode {
        Mode::General => (0..c.edges.len())
            .filter(|&e| c.edges[e] == Class::Singular)
            .map(|e| t.edges()[e])
            .collect(),
        Mode::Regularized => Vec::new(),
    };
    edges += singular.len();
    // (A vertex is never left without a node: a REGULAR vertex starts a boundary
    // half-edge. The spare nodes keep that an assumption, not a requirement.)
    let mut sets = DisjointSets::new(nodes as usize + 2 * singular.len());
    let mut fresh = nodes;
    for &h in boundary {
        let (tri, k) = ((h / 3) as usize, (h % 3) as usize);
        let v = t.triangles()[tri][k];
        if node_of[v as usize] == NONE {
            node_of[v as usize] = region[tri];
        } else {
            sets.union(node_of[v as usize], region[tri]);
        }
    }
    for &[a, b] in &singular {
        for v in [a, b] {
            if node_of[v as usize] == NONE {
                node_of[v as usize] = fresh;
                fresh += 1;
            }
        }
        sets.union(node_of[a as usize], node_of[b as usize]);
    }
    // A component holds a region, or else a vertex outside every region.
    let mut seen = vec![false; fresh as usize];
    let mut b0 = 0;
    for x in 0..fresh {
        let root = sets.find(x) as usize;
        if !seen[root] {
            seen[root] = true;
            b0 += 1;
        }
    }
    // V − E + T = b0 − b1.
    [b0, (b0 + edges) - (vertices + triangles)]
}

/// The Betti curve of the GENERAL α-complex: `(radius, b0, b1)` at radius 0 and after each
/// step of the spectrum (values with one covering radius are one step; a weighted family's
/// values up to 0 are all at radius 0), by one union-find sweep: b0 grows when a vertex
/// enters and drops when an edge joins two components, and `b1 = b0 − V + E − T`.
///
/// ```
/// use alphashade_core::{internals::topology, AlphaShape};
/// let family = AlphaShape::new(&[[0.0, 0.0], [1.0, 0.0], [0.25, 0.75]]).unwrap();
/// let curve = topology::betti_curve(family.triangulation(), family.filtration());
/// assert_eq!(curve.first(), Some(&(0.0, 3, 0)));
/// assert_eq!(curve.last().map(|c| (c.1, c.2)), Some((1, 0)));
/// assert!(curve.iter().any(|c| c.2 == 1)); // the hole before the triangle fills it
/// ```
pub fn betti_curve(t: &Triangulation, f: &Filtration) -> Vec<(f64, usize, usize)> {
    let reach = |radius: f64| Alpha::radius(radius).map_or(f64::INFINITY, |a| a.as_squared());
    // The first group is radius 0: the values up to 0 (weighted families), maybe none.
    betti_sweep(t, f, 0.0, reach, covering_radius)
}

/// The Betti curve of the GENERAL α-complex in squared values: `(A, b0, b1)` after every
/// value up to A, at each distinct value of the filtration (a weighted family's negative
/// ones included) — the curve in the unit of [`Filtration::spectrum_squared`].
///
/// ```
/// use alphashade_core::{internals::topology, AlphaShape};
/// // Points entering at −w: 0.3, 0.2, 0.1 apart; the first row is the first vertex alone.
/// let family = AlphaShape::weighted(&[[0.0, 0.0], [1.0, 0.0], [0.25, 0.75]], &[0.3, 0.2, 0.1]).unwrap();
/// let curve = topology::betti_curve_squared(family.triangulation(), family.filtration());
/// assert_eq!(curve[..3], [(-0.3, 1, 0), (-0.2, 2, 0), (-0.1, 3, 0)]);
/// assert_eq!(curve.last().map(|c| (c.1, c.2)), Some((1, 0)));
/// ```
pub fn betti_curve_squared(t: &Triangulation, f: &Filtration) -> Vec<(f64, usize, usize)> {
    let first = f.order().first().map_or(0.0, |o| o.0);
    betti_sweep(t, f, first, |a| a, |a| a)
}

/// One union-find sweep of the order in groups: each row holds the complex after every
/// value up to `reach(group)`; the next group is `group_of` the next value.
fn betti_sweep(
    t: &Triangulation,
    f: &Filtration,
    first_group: f64,
    reach: impl Fn(f64) -> f64,
    group_of: impl Fn(f64) -> f64,
) -> Vec<(f64, usize, usize)> {
    let order = f.order();
    let mut sets = DisjointSets::new(t.unique_points());
    // Unweighted vertices are all in from the start; weighted ones enter in the order.
    let v0 = if f.vertex_squared().is_some() {
        0
    } else {
        t.unique_points()
    };
    let (mut v, mut b0, mut edges, mut triangles) = (v0, v0, 0usize, 0usize);
    let mut out = Vec::new();
    let mut i = 0;
    let mut group = first_group;
    loop {
        let reach = reach(group);
        while i < order.len() && order[i].0 <= reach {
            match order[i].1 {
                Simplex::Vertex(_) => {
                    v += 1;
                    b0 += 1;
                }
                Simplex::Edge(e) => {
                    edges += 1;
                    let [a, b] = t.edges()[e as usize];
                    if sets.union(a, b).is_some() {
                        b0 -= 1;
                    }
                }
                Simplex::Triangle(_) => triangles += 1,
            }
            i += 1;
        }
        let b1 = (b0 + edges) - (v + triangles);
        out.push((group, b0, b1));
        match order.get(i) {
            Some(&(value, _)) => group = group_of(value),
            None => break,
        }
    }
    out
}

/// One persistence pair of the GENERAL α-filtration, as radii ([`persistence`]) or as
/// squared values ([`persistence_squared`]); `death: None` is infinite.
///
/// ```
/// use alphashade_core::{AlphaShape, PersistencePair};
/// let family = AlphaShape::new(&[[0.0, 0.0], [1.0, 0.0], [0.25, 0.75]]).unwrap();
/// let pairs = family.persistence();
/// // The edge of length 1 merges two points at radius 0.5; one component lives forever.
/// assert!(pairs.contains(&PersistencePair { dimension: 0, birth: 0.0, death: Some(0.5) }));
/// assert!(pairs.contains(&PersistencePair { dimension: 0, birth: 0.0, death: None }));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PersistencePair {
    /// Homology dimension (0: components, 1: holes).
    pub dimension: usize,
    /// Radius (or squared value) at which the class is born.
    pub birth: f64,
    /// Radius (or squared value) at which it dies (`None`: never).
    pub death: Option<f64>,
}

/// Persistence pairs of dimensions 0 and 1 of the GENERAL filtration (like GUDHI), in
/// O(n α(n)) after the sort:
/// - H0: union-find over vertices in filtration order; an edge joining two components kills
///   the younger (unweighted vertices are all born at 0, weighted ones at their values).
/// - H1: by planar duality, an edge that does not merge vertex components creates a cycle;
///   going backwards over the triangles (the outer face first, born at +∞), the edge merges
///   two dual components and the younger one — the smaller top value — is the triangle that
///   kills its cycle.
///
/// The two sweeps are independent (and run side by side with the `parallel` feature): the
/// edges that merge vertex components form the minimum spanning tree of the triangulation
/// in filtration order, and in a plane graph the other edges form, dually, the maximum
/// spanning tree of the triangles and the outer face — so the backward sweep recognises a
/// cycle-creating edge by its two sides being in different dual components, with no word
/// from the forward sweep.
///
/// Zero-length pairs are dropped. Radii: each value's covering radius (a weighted
/// family's values up to 0 all at radius 0), pairs of no length in radius dropped too.
///
/// ```
/// use alphashade_core::{internals::topology::persistence, AlphaShape};
/// let family = AlphaShape::new(&[[0.0, 0.0], [1.0, 0.0], [0.25, 0.75]]).unwrap();
/// let pairs = persistence(family.triangulation(), family.filtration());
/// assert_eq!(pairs.iter().filter(|p| p.dimension == 0).count(), 3);
/// // The loop closed by the last edge, filled by the triangle.
/// let hole = pairs.iter().find(|p| p.dimension == 1).unwrap();
/// assert!(hole.birth < hole.death.unwrap());
/// ```
pub fn persistence(t: &Triangulation, f: &Filtration) -> Vec<PersistencePair> {
    persistence_squared(t, f)
        .into_iter()
        .filter_map(|p| {
            let birth = covering_radius(p.birth);
            let death = p.death.map(covering_radius);
            (death.is_none_or(|d| d > birth)).then_some(PersistencePair { birth, death, ..p })
        })
        .collect()
}

/// [`persistence`] in the filtration's own unit: squared values, signed for a weighted
/// family (GUDHI's), pairs born and dying at one value dropped.
///
/// ```
/// use alphashade_core::{internals::topology::persistence_squared, AlphaShape};
/// let family = AlphaShape::new(&[[0.0, 0.0], [1.0, 0.0], [0.25, 0.75]]).unwrap();
/// let pairs = persistence_squared(family.triangulation(), family.filtration());
/// // The edge of length 1 merges two points at (1/2)².
/// assert!(pairs.iter().any(|p| p.dimension == 0 && p.death == Some(0.25)));
/// ```
pub fn persistence_squared(t: &Triangulation, f: &Filtration) -> Vec<PersistencePair> {
    let order = f.order();
    let (mut out, holes) = join(|| components(t, f, order), || holes(t, f, order));
    out.extend(holes);
    out
}

/// The H0 pairs: the forward sweep over the edges, each component known by its eldest
/// vertex (smallest value, then id).
fn components(t: &Triangulation, f: &Filtration, order: &[(f64, Simplex)]) -> Vec<PersistencePair> {
    let mut out = Vec::with_capacity(t.unique_points());
    let mut vertices = DisjointSets::new(t.unique_points());
    let n = t.unique_points() as u32;
    let mut eldest: Vec<u32> = (0..n).collect();
    let birth = |v: u32| f.vertex_value(v as usize);
    // The edges' ends gathered first (see `holes`).
    let ends: Vec<(f64, [u32; 2])> = order
        .iter()
        .filter_map(|&(value, s)| match s {
            Simplex::Edge(e) => Some((value, t.edges()[e as usize])),
            Simplex::Vertex(_) | Simplex::Triangle(_) => None,
        })
        .collect();
    for (value, [a, b]) in ends {
        let (ra, rb) = (vertices.find(a), vertices.find(b));
        let Some(root) = vertices.union(ra, rb) else {
            continue;
        };
        // The elder (smaller value, then id) lives on; the younger dies here.
        let (x, y) = (eldest[ra as usize], eldest[rb as usize]);
        let (elder, younger) = if (birth(x), x) <= (birth(y), y) {
            (x, y)
        } else {
            (y, x)
        };
        eldest[root as usize] = elder;
        if value > birth(younger) {
            out.push(PersistencePair {
                dimension: 0,
                birth: birth(younger),
                death: Some(value),
            });
        }
    }
    let roots = (0..n).filter(|&v| vertices.find(v) == v);
    out.extend(roots.map(|v| PersistencePair {
        dimension: 0,
        birth: birth(eldest[v as usize]),
        death: None,
    }));
    out
}

/// The H1 pairs: the backward sweep over the edges, on the dual (see [`persistence`]).
fn holes(t: &Triangulation, f: &Filtration, order: &[(f64, Simplex)]) -> Vec<PersistencePair> {
    // Dual sets: nodes are the triangles plus the outer face (index T), each set rooted at
    // its eldest member in reverse time (largest value, then id; the outer face is the
    // eldest of all).
    let mut out = Vec::new();
    let outer = t.triangles().len() as u32;
    let mut dual = DualSets::new(f.triangle_squared());
    // The edges' sides gathered first, in sweep order: independent loads the processor
    // overlaps, where the union-find's own loads wait on each other.
    let sides: Vec<(f64, [u32; 2])> = order
        .iter()
        .rev()
        .filter_map(|&(value, s)| match s {
            Simplex::Edge(e) => Some((value, t.edge_triangles()[e as usize])),
            Simplex::Vertex(_) | Simplex::Triangle(_) => None,
        })
        .collect();
    for (value, sides) in sides {
        let [a, b] = sides.map(|x| if x == NONE { outer } else { x });
        let Some(death) = dual.union(a, b) else {
            continue; // an edge of the minimum spanning tree: it merged vertex components
        };
        if death > value && death.is_finite() {
            out.push(PersistencePair {
                dimension: 1,
                birth: value,
                death: Some(death),
            });
        }
    }
    out
}

/// The dual union-find of [`holes`]: each set's root is its eldest member (largest value,
/// then id; the outer face is the eldest of all), so a node is just its parent — four
/// bytes, where a size and an eldest beside it made the random walks of the sweep touch
/// six times the memory. (Linking by age instead of size still keeps the finds short with
/// path halving: O(log n) amortized at worst.)
struct DualSets<'a> {
    parent: Vec<u32>,
    top: &'a [f64],
}

impl<'a> DualSets<'a> {
    /// One set per triangle (valued `top`) and one for the outer face (+∞).
    fn new(top: &'a [f64]) -> Self {
        DualSets {
            parent: (0..=top.len() as u32).collect(),
            top,
        }
    }

    /// `(value, id)` of node `x`: the outer face (the last node) is +∞.
    fn age(&self, x: u32) -> (f64, u32) {
        (
            self.top.get(x as usize).copied().unwrap_or(f64::INFINITY),
            x,
        )
    }

    fn find(&mut self, mut x: u32) -> u32 {
        while self.parent[x as usize] != x {
            let grand = self.parent[self.parent[x as usize] as usize];
            self.parent[x as usize] = grand;
            x = grand;
        }
        x
    }

    /// Joins the sets of `a` and `b`; the value of the younger eldest (the class that dies
    /// here), or `None` when they were one set already.
    fn union(&mut self, a: u32, b: u32) -> Option<f64> {
        let (ra, rb) = (self.find(a), self.find(b));
        if ra == rb {
            return None;
        }
        let (aa, ab) = (self.age(ra), self.age(rb));
        let (elder, younger) = if aa >= ab { (aa, ab) } else { (ab, aa) };
        self.parent[younger.1 as usize] = elder.1;
        Some(younger.0)
    }
}

/// The automatic α values of the REGULARIZED shape (squared radii; `None` when the shape
/// never qualifies, e.g. with fewer than 3 non-collinear points).
///
/// ```
/// use alphashade_core::{AlphaShape, OptimalAlpha};
/// // The four triangles around the centre of a unit square all have r² = 0.25.
/// let points = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.5, 0.5]];
/// let best = AlphaShape::new(&points).unwrap().optimal_alpha();
/// assert!((best.all_points.unwrap().as_squared() - 0.25).abs() < 1e-15);
/// assert!(best.one_region.unwrap() >= best.all_points.unwrap());
/// let line = AlphaShape::new(&[[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]]).unwrap();
/// assert_eq!(line.optimal_alpha(), OptimalAlpha { all_points: None, one_region: None });
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct OptimalAlpha {
    /// The smallest α at which every point lies on an interior triangle (CGAL's
    /// `find_alpha_solid`).
    pub all_points: Option<Alpha>,
    /// The smallest spectrum value ≥ `all_points` at which the interior triangles form one
    /// region (CGAL 5.5's `find_optimal_alpha(1)` returns one spectrum value too far).
    pub one_region: Option<Alpha>,
}

/// The smallest α ≥ `all_points` at which the regularized shape has at most `k` regions
/// (every point covered): the shape at `all_points` labelled at once, then a union-find
/// sweep over the later triangles in filtration order.
///
/// ```
/// use alphashade_core::{internals::topology::optimal_alpha_for_components, AlphaShape, Mode};
/// let family = AlphaShape::new(&alphashade_core::generate::clusters(600, 3, 0.05, 1)).unwrap();
/// let (t, f) = (family.triangulation(), family.filtration());
/// let three = optimal_alpha_for_components(t, f, 3).unwrap();
/// let one = optimal_alpha_for_components(t, f, 1).unwrap();
/// assert!(three <= one);
/// assert!(family.at(three, Mode::Regularized).regions <= 3);
/// assert_eq!(family.at(one, Mode::Regularized).regions, 1);
/// ```
pub fn optimal_alpha_for_components(t: &Triangulation, f: &Filtration, k: usize) -> Option<Alpha> {
    let all_points = all_points_squared(f)?;
    // No answer lies below `all_points`: start from the shape there, labelled at once (in
    // parallel), and sweep on from it only while it has more than k regions.
    let squared = f.triangle_squared();
    let mut interior: Vec<bool> = squared.iter().map(|&v| v <= all_points).collect();
    let (labels, mut regions) = crate::polygons::regions(t, &interior);
    if (1..=k).contains(&regions) {
        return Alpha::squared(all_points).ok();
    }
    // Each triangle's parent: its region's smallest triangle (`regions` numbers regions in
    // that order), for the smallest-root union-find.
    let mut first = vec![NONE; regions];
    let mut parent: Vec<u32> = (0..labels.len() as u32).collect();
    for (tri, &r) in labels.iter().enumerate() {
        if r != NONE {
            if first[r as usize] == NONE {
                first[r as usize] = tri as u32;
            }
            parent[tri] = first[r as usize];
        }
    }
    let order = f.order();
    let mut i = order.partition_point(|&(v, _)| v <= all_points);
    while i < order.len() {
        let value = order[i].0;
        // Add every simplex of this value before looking at the count.
        while i < order.len() && order[i].0 == value {
            if let Simplex::Triangle(tri) = order[i].1 {
                interior[tri as usize] = true;
                regions += 1;
                for e in t.triangle_edges()[tri as usize] {
                    for other in t.edge_triangles()[e as usize] {
                        if other != NONE
                            && other != tri
                            && interior[other as usize]
                            && unite_smallest(&mut parent, 0, tri, other)
                        {
                            regions -= 1;
                        }
                    }
                }
            }
            i += 1;
        }
        if regions <= k && regions > 0 {
            return Alpha::squared(value).ok();
        }
    }
    None
}

/// Persistence pairs and both optimal α values together: the sweeps share nothing but the
/// sorted order, so they run side by side (with the `parallel` feature).
///
/// ```
/// use alphashade_core::{internals::topology, AlphaShape};
/// let family = AlphaShape::new(&alphashade_core::generate::uniform(300, 2)).unwrap();
/// let (t, f) = (family.triangulation(), family.filtration());
/// let (pairs, optimal) = topology::persistence_and_optimal(t, f);
/// assert_eq!(pairs, topology::persistence(t, f));
/// assert_eq!(optimal, topology::optimal_alpha(t, f));
/// ```
pub fn persistence_and_optimal(
    t: &Triangulation,
    f: &Filtration,
) -> (Vec<PersistencePair>, OptimalAlpha) {
    f.order(); // sort once, before the two sweeps read it
    join(|| persistence(t, f), || optimal_alpha(t, f))
}

/// Both optimal α values.
///
/// ```
/// use alphashade_core::{internals::topology::optimal_alpha, AlphaShape, Mode};
/// let family = AlphaShape::new(&alphashade_core::generate::uniform(300, 3)).unwrap();
/// let best = optimal_alpha(family.triangulation(), family.filtration());
/// let solid = family.at(best.all_points.unwrap(), Mode::Regularized);
/// let used: std::collections::HashSet<u32> = solid.triangles.iter().flatten().copied().collect();
/// assert_eq!(used.len(), 300); // every point on a triangle
/// assert_eq!(family.at(best.one_region.unwrap(), Mode::Regularized).regions, 1);
/// ```
pub fn optimal_alpha(t: &Triangulation, f: &Filtration) -> OptimalAlpha {
    OptimalAlpha {
        all_points: all_points_squared(f).and_then(|v| Alpha::squared(v).ok()),
        one_region: optimal_alpha_for_components(t, f, 1),
    }
}

/// max over vertices of the smallest value of its triangles.
fn all_points_squared(f: &Filtration) -> Option<f64> {
    let v = f
        .vertex_first_triangle_squared()
        .iter()
        .copied()
        .fold(f64::NEG_INFINITY, f64::max);
    v.is_finite().then_some(v)
}
