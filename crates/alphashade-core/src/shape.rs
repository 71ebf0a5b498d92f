//! The α-shape at one α: what [`crate::AlphaShape::at`] returns, assembled from a
//! [`Classification`] (computed on the CPU or by the GPU `classify` kernel — the assembly
//! is shared, so both paths give the same `Shape`).

use crate::alpha::Alpha;
use crate::classification::{finite_squared_radius, Class, Classification, Mode};
use crate::measure::CompensatedSum;
use crate::parallel::join;
use crate::polygons::{self, Polygon};
use crate::radius_steps::RadiusSteps;
use crate::region_forest::RegionForest;
use crate::topology;
use crate::triangulation::{Triangulation, NONE};

/// The α-shape of a point set at one α and mode. Every index is a representative input
/// index (0-based, the smallest of a group of duplicates).
///
/// ```
/// use alphashade_core::{Alpha, AlphaShape, Mode};
/// // GENERAL mode below the triangle's value: two edges and three vertices, no triangle.
/// let family = AlphaShape::new(&[[0.0, 0.0], [1.0, 0.0], [0.25, 0.75]]).unwrap();
/// let shape = family.at(Alpha::squared(0.27).unwrap(), Mode::General);
/// assert!(shape.triangles.is_empty() && shape.polygons.is_empty());
/// assert_eq!(shape.singular_edges.len(), 2);
/// assert_eq!(shape.singular_vertices, vec![0, 1, 2]);
/// assert_eq!((shape.area, shape.betti), (0.0, [1, 0])); // connected, no hole
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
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
    /// Edge-connected components of interior triangles: `polygons.len()`.
    pub regions: usize,
    /// Holes over all polygons. `regions` and `holes` count polygons and their holes; the
    /// Betti numbers count parts that touch at a single vertex as one component, and the
    /// cycles such a touch (or, in GENERAL mode, a singular edge) closes as holes.
    pub holes: usize,
    /// `[b0, b1]` of the complex in this mode.
    pub betti: [usize; 2],
}

/// Triangles (or edges) are assembled in chunks of this many, each chunk on any thread,
/// the chunks joined in order: the result is the same for any number of threads.
const CHUNK: usize = 1 << 16;

/// Maps `f` over `0..len` in fixed chunks (in parallel with the `parallel` feature) and
/// returns the chunk results in order.
fn chunked<R: Send>(len: usize, f: impl Fn(std::ops::Range<usize>) -> R + Sync) -> Vec<R> {
    let chunks = len.div_ceil(CHUNK);
    crate::parallel::map_items((0..chunks).collect(), |i| f(chunk_range(i, len)))
}

/// The items of chunk `i` of [`chunked`] over `0..len`.
fn chunk_range(i: usize, len: usize) -> std::ops::Range<usize> {
    i * CHUNK..((i + 1) * CHUNK).min(len)
}

/// Edge `e`'s ends (representative input indices) oriented with the interior on the left —
/// side 0 is the triangle left of `a → b`, so `left_inside` keeps them — and the triangle on
/// that side.
fn oriented_ends(t: &Triangulation, e: usize, left_inside: bool) -> ([u32; 2], u32) {
    let reps = t.vertex_input();
    let [a, b] = t.edges()[e].map(|v| reps[v as usize]);
    let [left, right] = t.edge_triangles()[e];
    if left_inside {
        ([a, b], left)
    } else {
        ([b, a], right)
    }
}

/// Edge `e`'s length.
fn edge_length(t: &Triangulation, e: usize) -> f64 {
    let [a, b] = t.edges()[e];
    crate::geometry::squared_distance(t.vertex(a), t.vertex(b)).sqrt()
}

#[derive(Default)]
struct EdgeLists {
    regular: Vec<[u32; 2]>,
    boundary: Vec<u32>,
    singular: Vec<[u32; 2]>,
    perimeter: CompensatedSum,
    /// With a region forest: the representative of each boundary half-edge's region.
    representatives: Vec<u32>,
}

impl EdgeLists {
    /// A REGULAR edge: its oriented ends, its half-edge in the interior triangle, its
    /// length and (with a forest) its region's representative.
    fn push_regular(&mut self, ends: [u32; 2], half_edge: u32, length: f64, root: Option<u32>) {
        self.perimeter.add(length);
        self.regular.push(ends);
        self.boundary.push(half_edge);
        self.representatives.extend(root);
    }

    /// A SINGULAR edge, `[smaller, larger]`.
    fn push_singular(&mut self, [p, q]: [u32; 2]) {
        self.singular.push([p.min(q), p.max(q)]);
    }
}

/// What the assembly reads of each edge that is REGULAR (or SINGULAR) at one of the steps
/// of a [`RadiusSteps`] — at the few α a run asks for, most edges never are: the edges of
/// each chunk of [`chunked`] in order, with their steps, their ends (oriented with the
/// interior on the left: the side that comes in first, the same at every step where the
/// edge is REGULAR), their half-edge in that triangle and their length. An α's edge lists
/// are then a pass over these alone, each a sequential read; the same lists, the
/// perimeter summed over the same edges in the same chunks.
#[derive(Debug, Default)]
pub(crate) struct StepEdges {
    chunks: Vec<StepEdgeChunk>,
}

#[derive(Debug, Default)]
struct StepEdgeChunk {
    /// `[one, both, own]` as in [`RadiusSteps`].
    steps: Vec<[u8; 3]>,
    ends: Vec<[u32; 2]>,
    half_edges: Vec<u32>,
    lengths: Vec<f64>,
}

impl StepEdges {
    pub(crate) fn new(t: &Triangulation, steps: &RadiusSteps) -> Self {
        let never = steps.squared_radii().len() as u8;
        let [one, both, own] = steps.edge_steps();
        let chunks = chunked(t.edges().len(), |range| {
            let mut chunk = StepEdgeChunk::default();
            for e in range {
                let (o, b, w) = (one[e], both[e], own[e]);
                // REGULAR at some step: one ≤ s < both; SINGULAR: own ≤ s < one.
                if !(o < b && o < never || w < o && w < never) {
                    continue;
                }
                let left = t.edge_triangles()[e][0];
                let left_first = left != NONE && steps.triangle_steps()[left as usize] == o;
                let (ends, inside) = oriented_ends(t, e, left_first);
                chunk.steps.push([o, b, w]);
                chunk.ends.push(ends);
                // (`inside` is NONE only for an edge with no triangle on either side, of
                // collinear points: never REGULAR, its half-edge never read.)
                chunk.half_edges.push(if inside == NONE {
                    NONE
                } else {
                    polygons::half_edge_of(t, inside, e as u32)
                });
                chunk.lengths.push(edge_length(t, e));
            }
            chunk
        });
        StepEdges { chunks }
    }

    /// Heap memory held, in bytes.
    pub(crate) fn heap_bytes(&self) -> usize {
        self.chunks
            .iter()
            .map(|c| {
                c.steps.capacity() * 3
                    + c.ends.capacity() * 8
                    + c.half_edges.capacity() * 4
                    + c.lengths.capacity() * 8
            })
            .sum::<usize>()
            + self.chunks.capacity() * std::mem::size_of::<StepEdgeChunk>()
    }
}

/// Where the assembly finds its edges' classes: in a [`Classification`], or as a step of
/// the [`StepEdges`] it was made from.
#[derive(Clone, Copy)]
pub(crate) enum EdgeSource<'a> {
    Classes,
    Steps(&'a StepEdges, u8),
}

/// The region labels [`polygons::polygons`] and the Betti numbers need, from the
/// representative of each boundary half-edge's region: every triangle with a boundary edge
/// gets its region's id (numbered in boundary order), and so may the representative itself
/// (it is in that region); other triangles stay [`NONE`]. Every region has a boundary, so
/// each is numbered; the ring tracing only ever asks for the region of a triangle it
/// entered across a boundary edge.
fn regions_from_representatives(
    t: &Triangulation,
    boundary: &[u32],
    representatives: &[u32],
) -> (Vec<u32>, usize) {
    let mut region = vec![NONE; t.triangles().len()];
    let mut count = 0u32;
    for (&h, &root) in boundary.iter().zip(representatives) {
        if region[root as usize] == NONE {
            region[root as usize] = count;
            count += 1;
        }
        region[(h / 3) as usize] = region[root as usize];
    }
    (region, count as usize)
}

impl Shape {
    /// Assembles the shape from the class of every simplex.
    ///
    /// ```
    /// use alphashade_core::{Alpha, AlphaShape, Mode, Shape};
    /// let family = AlphaShape::new(&alphashade_core::generate::uniform(300, 1)).unwrap();
    /// let (alpha, mode) = (Alpha::radius(0.08).unwrap(), Mode::General);
    /// let c = family.classify(alpha, mode);
    /// let shape = Shape::from_classification(family.triangulation(), &c, alpha, mode);
    /// assert_eq!(shape, family.at(alpha, mode));
    /// ```
    pub fn from_classification(
        t: &Triangulation,
        c: &Classification,
        alpha: Alpha,
        mode: Mode,
    ) -> Shape {
        Self::assemble(t, c, alpha, mode, None, EdgeSource::Classes)
    }

    /// [`Self::from_classification`] for the classification of the filtration at `alpha`
    /// itself (not an area-filtered one), with the regions found through `forest` — built
    /// from the same filtration — instead of by labelling every interior triangle: only the
    /// triangles on the boundary are looked up. The same shape.
    ///
    /// ```
    /// use alphashade_core::{internals::region_forest::RegionForest, Alpha, AlphaShape, Mode, Shape};
    /// let family = AlphaShape::new(&alphashade_core::generate::annulus(3000, 0.4, 1.0, 1)).unwrap();
    /// let (t, f) = (family.triangulation(), family.filtration());
    /// let forest = RegionForest::new(t, f.triangle_squared());
    /// let (alpha, mode) = (Alpha::radius(0.05).unwrap(), Mode::General);
    /// let c = family.classify(alpha, mode);
    /// let shape = Shape::from_classification_and_forest(t, &c, &forest, alpha, mode);
    /// assert_eq!(shape, Shape::from_classification(t, &c, alpha, mode));
    /// ```
    pub fn from_classification_and_forest(
        t: &Triangulation,
        c: &Classification,
        forest: &RegionForest,
        alpha: Alpha,
        mode: Mode,
    ) -> Shape {
        Self::assemble(t, c, alpha, mode, Some(forest), EdgeSource::Classes)
    }

    /// The shape from `c` — with its edges' classes from `edges`, which must agree with
    /// `c` — and its regions from `forest` when there is one.
    pub(crate) fn assemble(
        t: &Triangulation,
        c: &Classification,
        alpha: Alpha,
        mode: Mode,
        forest: Option<&RegionForest>,
        edges: EdgeSource<'_>,
    ) -> Shape {
        let r2 = finite_squared_radius(alpha);
        debug_assert!(
            forest.is_none_or(|f| f.answers(r2)),
            "a forest for other radii"
        );
        let reps = t.vertex_input();
        let rep = |v: u32| reps[v as usize];
        let interior = |tri: usize| c.triangles[tri] == Class::Interior;

        // Interior triangles (input indices, rotated to start at the smallest) and their area,
        // each chunk's counted first so that all are written in place, in order.
        let (inputs, areas) = (t.input_triangles(), t.triangle_areas());
        let triangle_list = || {
            let counts = chunked(t.triangles().len(), |range| {
                range.filter(|&tri| interior(tri)).count()
            });
            let mut list = vec![[0u32; 3]; counts.iter().sum()];
            let sums = crate::parallel::map_pieces_mut(&mut list, &counts, |(k, piece)| {
                let mut area = CompensatedSum::default();
                let range = chunk_range(k, t.triangles().len());
                let mut slots = piece.iter_mut();
                for tri in range.filter(|&tri| interior(tri)) {
                    area.add(areas[tri]);
                    if let Some(slot) = slots.next() {
                        *slot = inputs[tri];
                    }
                }
                area
            });
            let mut area = CompensatedSum::default();
            for sum in sums {
                area.add(sum.value());
            }
            (list, area)
        };
        // Regular edges (interior on the left), their half-edges, singular edges, perimeter.
        let from_classes = |range: std::ops::Range<usize>| {
            let mut out = EdgeLists::default();
            for e in range {
                // (The ends are read only for the edges in the lists: most are not.)
                match c.edges[e] {
                    Class::Regular => {
                        let left = t.edge_triangles()[e][0];
                        let (ends, inside) =
                            oriented_ends(t, e, left != NONE && interior(left as usize));
                        out.push_regular(
                            ends,
                            polygons::half_edge_of(t, inside, e as u32),
                            edge_length(t, e),
                            forest.map(|f| f.find(inside, r2)),
                        );
                    }
                    Class::Singular => out.push_singular(oriented_ends(t, e, true).0),
                    _ => {}
                }
            }
            out
        };
        // The same lists from the edges REGULAR or SINGULAR at some step, read in order.
        let from_steps = |edges: &StepEdges, step: u8, k: usize| {
            let mut out = EdgeLists::default();
            let Some(chunk) = edges.chunks.get(k) else {
                return out;
            };
            let general = mode == Mode::General;
            for (i, &[one, both, own]) in chunk.steps.iter().enumerate() {
                if one <= step && step < both {
                    let h = chunk.half_edges[i];
                    let root = forest.map(|f| f.find(h / 3, r2));
                    out.push_regular(chunk.ends[i], h, chunk.lengths[i], root);
                } else if general && own <= step && step < one {
                    out.push_singular(chunk.ends[i]);
                }
            }
            out
        };
        let edge_chunks = || match edges {
            EdgeSource::Classes => chunked(c.edges.len(), from_classes),
            EdgeSource::Steps(prepared, step) => chunked(c.edges.len(), |range| {
                from_steps(prepared, step, range.start / CHUNK)
            }),
        };

        // Without a forest the regions (which need only the triangles' classes) are
        // labelled beside the lists; the rings and the Betti numbers, which need both
        // regions and boundary, come after.
        let regions_of = || match forest {
            None => {
                let interior: Vec<bool> = (0..c.triangles.len()).map(interior).collect();
                Some(polygons::regions(t, &interior))
            }
            Some(_) => None,
        };
        let singular_vertices = || {
            let mut singular: Vec<u32> = c
                .vertices
                .iter()
                .enumerate()
                .filter(|&(_, &k)| k == Class::Singular)
                .map(|(v, _)| rep(v as u32))
                .collect();
            singular.sort_unstable();
            singular
        };

        let ((((triangles, area), edge_chunks), labelled), singular_vertices) = join(
            || join(|| join(triangle_list, edge_chunks), regions_of),
            singular_vertices,
        );

        // What the rings need is gathered first; the edge lists are gathered beside the
        // regions, rings and Betti numbers.
        let interior_triangles = triangles.len();
        let gather = |part: fn(&EdgeLists) -> &Vec<u32>| -> Vec<u32> {
            let mut all = Vec::with_capacity(edge_chunks.iter().map(|c| part(c).len()).sum());
            for chunk in &edge_chunks {
                all.extend_from_slice(part(chunk));
            }
            all
        };
        let boundary = gather(|c| &c.boundary);
        let representatives = gather(|c| &c.representatives);
        let lists = || {
            let mut edges = EdgeLists::default();
            for chunk in &edge_chunks {
                edges.regular.extend_from_slice(&chunk.regular);
                edges.singular.extend_from_slice(&chunk.singular);
                edges.perimeter.add(chunk.perimeter.value());
            }
            edges
        };
        let rings = || {
            let (region, regions) = match labelled {
                Some(labelled) => labelled,
                None => regions_from_representatives(t, &boundary, &representatives),
            };
            let (polygons, betti) = join(
                || polygons::polygons(t, &region, regions, &boundary),
                || {
                    let labels = (&region[..], regions);
                    topology::betti_from_regions(t, c, mode, labels, interior_triangles, &boundary)
                },
            );
            (polygons, betti, regions)
        };
        let (edges, (polygons, betti, regions)) = join(lists, rings);
        let polygons_holes = polygons.iter().map(|p| p.holes.len()).sum();

        Shape {
            alpha,
            mode,
            triangles,
            regular_edges: edges.regular,
            singular_edges: edges.singular,
            singular_vertices,
            polygons,
            area: area.value(),
            perimeter: edges.perimeter.value(),
            regions,
            holes: polygons_holes,
            betti,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{generate, AlphaShape};

    /// The Betti numbers from regions and boundary equal the union-find over every edge
    /// (`topology::betti`), across the spectrum, in both modes, on sets with pinches,
    /// holes, singular edges and isolated points; and the shape found through the region
    /// forest is the shape found by labelling the regions.
    #[test]
    fn betti_from_regions_equals_the_union_find_over_all_edges() {
        let mut sets = vec![
            generate::uniform(3000, 1),
            generate::clusters(2500, 7, 0.02, 2),
            generate::annulus(2000, 0.4, 1.0, 3),
            generate::letter_a(1500, 4),
        ];
        // A grid with a gap and a few far points: cocircular squares, bridges, isolated ones.
        let mut grid: Vec<[f64; 2]> = (0..900)
            .map(|i| [(i % 30) as f64, (i / 30) as f64])
            .filter(|p| !(10.0..14.0).contains(&p[0]) || p[1] > 20.0)
            .collect();
        grid.extend([[100.0, 100.0], [100.0, 101.5], [-40.0, 3.0]]);
        sets.push(grid);
        for points in sets {
            let family = AlphaShape::new(&points).unwrap();
            let forest = RegionForest::new(
                family.triangulation(),
                family.filtration().triangle_squared(),
            );
            let forest = &forest;
            for mode in [Mode::General, Mode::Regularized] {
                let spectrum = family.spectrum(mode);
                for k in (0..spectrum.len()).step_by(spectrum.len().div_ceil(40).max(1)) {
                    for radius in [spectrum[k], spectrum[k] * (1.0 - 1e-9)] {
                        let alpha = Alpha::radius(radius).unwrap();
                        let c = family.classify(alpha, mode);
                        let shape =
                            Shape::from_classification(family.triangulation(), &c, alpha, mode);
                        let reference = topology::betti(family.triangulation(), &c, mode);
                        assert_eq!(shape.betti, reference, "{mode:?} at radius {radius}");
                        let t = family.triangulation();
                        let through_forest =
                            Shape::from_classification_and_forest(t, &c, forest, alpha, mode);
                        assert_eq!(through_forest, shape, "{mode:?} at radius {radius}");
                    }
                }
            }
        }
    }

    /// The edge lists read from the edges of the steps are the ones read from the classes:
    /// at every step, in both modes, with and without a forest — on sets with cocircular
    /// squares (steps shared by both sides of an edge), singular edges, duplicates, hull
    /// edges, radii at 0 and +∞ and as many radii as a set of steps holds.
    #[test]
    fn edges_from_steps_are_the_edges_from_classes() {
        let mut grid: Vec<[f64; 2]> = (0..400)
            .map(|i| [(i % 20) as f64, (i / 20) as f64])
            .filter(|p| !(6.0..9.0).contains(&p[0]) || p[1] > 14.0)
            .collect();
        grid.extend([
            [60.0, 60.0],
            [60.0, 61.5],
            [-20.0, 3.0],
            [0.0, 0.0],
            [5.0, 5.0],
        ]);
        let sets = [
            generate::uniform(2500, 3),
            generate::clusters(2000, 6, 0.02, 5),
            generate::annulus(1500, 0.4, 1.0, 2),
            grid,
        ];
        let mut full_sets = 0;
        for points in sets {
            let family = AlphaShape::new(&points).unwrap();
            let (t, f) = (family.triangulation(), family.filtration());
            let forest = RegionForest::new(t, f.triangle_squared());
            let spectrum = family.spectrum(Mode::General);
            let mut radii: Vec<f64> = vec![0.0, f64::MAX];
            let stride = spectrum.len().div_ceil(200).max(1);
            for &r in spectrum.iter().step_by(stride) {
                radii.extend([r * r, r * r * (1.0 - 1e-9)]);
            }
            radii.truncate(RadiusSteps::MAX_RADII);
            let steps = RadiusSteps::new(t, f, &radii).unwrap();
            full_sets += usize::from(steps.squared_radii().len() == RadiusSteps::MAX_RADII);
            let edges = StepEdges::new(t, &steps);
            for (k, &r2) in steps.squared_radii().iter().enumerate() {
                let alpha = Alpha::squared(r2).unwrap();
                for mode in [Mode::General, Mode::Regularized] {
                    let c = steps.classify(k, mode);
                    for forest in [None, Some(&forest)] {
                        let from = |source| Shape::assemble(t, &c, alpha, mode, forest, source);
                        assert_eq!(
                            from(EdgeSource::Steps(&edges, k as u8)),
                            from(EdgeSource::Classes),
                            "{mode:?} at r² {r2}"
                        );
                    }
                }
            }
        }
        assert!(full_sets > 0, "no set of steps held all it can");
    }
}
