//! Property tests (proptest) of the core invariants on arbitrary point sets: integer grids
//! (duplicates, collinear and cocircular degeneracies), arbitrary doubles, and mixes of
//! both, at radii read off each set's own spectrum and at arbitrary radii.
//!
//! `tests/properties.rs` checks the same invariants on a few seeded data sets; here every
//! one is checked on generated input, against quantities the test computes itself from the
//! shape's lists (a union-find of its own, its own Euler count, shoelace areas).
//!
//! Every property runs with a fixed seed and no failure persistence: the cases are the same
//! on every run and machine, and a failure reproduces (proptest prints the shrunk input).

use std::collections::{BTreeMap, BTreeSet};

use alphashade::internals::geometry::orientation;
use alphashade::{Alpha, AlphaShape, MeshOptions, Mode, Polygon, Shape};
use proptest::collection::vec;
use proptest::prelude::*;
use proptest::sample::Index;
use proptest::test_runner::{Config, RngAlgorithm, RngSeed};

// ---------------------------------------------------------------------------------------
// Configuration and strategies
// ---------------------------------------------------------------------------------------

/// `cases` cases from the fixed `seed` (ChaCha), nothing written to disk.
fn config(cases: u32, seed: u64) -> Config {
    Config {
        cases,
        failure_persistence: None,
        rng_algorithm: RngAlgorithm::ChaCha,
        rng_seed: RngSeed::Fixed(seed),
        max_shrink_iters: 4096,
        ..Config::default()
    }
}

/// Side of the integer grid: 144 cells for up to 300 points, so many duplicates.
const GRID: i32 = 12;

fn grid_point() -> BoxedStrategy<[f64; 2]> {
    (0..GRID, 0..GRID)
        .prop_map(|(x, y)| [f64::from(x), f64::from(y)])
        .boxed()
}

/// Coordinates the exact predicates accept (spade: 0 or |c| ≥ 2⁻¹⁴²). A uniform double in
/// [-1e3, 1e3] is never that small, but shrinking moves towards 0 and might get there.
fn clean(x: f64) -> f64 {
    if x.abs() < 1e-30 {
        0.0
    } else {
        x
    }
}

fn float_point() -> BoxedStrategy<[f64; 2]> {
    (-1e3..1e3f64, -1e3..1e3f64)
        .prop_map(|(x, y)| [clean(x), clean(y)])
        .boxed()
}

/// Arbitrary doubles at the grid's own scale.
fn small_float_point() -> BoxedStrategy<[f64; 2]> {
    (0.0..f64::from(GRID), 0.0..f64::from(GRID))
        .prop_map(|(x, y)| [clean(x), clean(y)])
        .boxed()
}

/// Grid points moved by a few nanounits: near-collinear slivers, near-cocircular quads.
fn jittered_grid_point() -> BoxedStrategy<[f64; 2]> {
    (grid_point(), -4i32..=4, -4i32..=4)
        .prop_map(|(p, dx, dy)| [p[0] + f64::from(dx) * 1e-9, p[1] + f64::from(dy) * 1e-9])
        .boxed()
}

/// Multiples of 1/8 in [-1000, 1000): shifting them by (+1000, −500) is exact.
fn dyadic_point() -> BoxedStrategy<[f64; 2]> {
    (-8000i32..8000, -8000i32..8000)
        .prop_map(|(x, y)| [f64::from(x) / 8.0, f64::from(y) / 8.0])
        .boxed()
}

/// 1..300 points, a third of the sets tiny (1..10 points: collinear and 0-D cases).
fn set_of(point: BoxedStrategy<[f64; 2]>) -> BoxedStrategy<Vec<[f64; 2]>> {
    prop_oneof![1 => vec(point.clone(), 1..10), 2 => vec(point, 1..300)].boxed()
}

fn grid_set() -> BoxedStrategy<Vec<[f64; 2]>> {
    set_of(grid_point())
}

fn float_set() -> BoxedStrategy<Vec<[f64; 2]>> {
    set_of(float_point())
}

fn mixed_set() -> BoxedStrategy<Vec<[f64; 2]>> {
    set_of(
        prop_oneof![
            grid_point(),
            float_point(),
            small_float_point(),
            jittered_grid_point()
        ]
        .boxed(),
    )
}

/// (a) grid, (b) doubles, (c) a mix.
fn point_set() -> BoxedStrategy<Vec<[f64; 2]>> {
    prop_oneof![grid_set(), float_set(), mixed_set()].boxed()
}

/// Point sets on which a translation by (+1000, −500) is exact.
fn exactly_translatable_set() -> BoxedStrategy<Vec<[f64; 2]>> {
    prop_oneof![grid_set(), set_of(dyadic_point())].boxed()
}

/// How to choose a radius once the point set (and so its spectrum) is known.
#[derive(Debug, Clone, Copy)]
enum Pick {
    /// A value of the GENERAL (`true`) or REGULARIZED spectrum.
    Spectrum(bool, Index),
    /// The middle of a gap of the GENERAL spectrum.
    Between(Index),
    /// Any positive radius, 10⁻³ to 10⁴.
    Free(f64),
}

fn pick() -> BoxedStrategy<Pick> {
    prop_oneof![
        (any::<bool>(), any::<Index>()).prop_map(|(g, i)| Pick::Spectrum(g, i)),
        any::<Index>().prop_map(Pick::Between),
        (-3.0..4.0f64).prop_map(|e| Pick::Free(10f64.powf(e))),
    ]
    .boxed()
}

fn radius(family: &AlphaShape, pick: Pick) -> f64 {
    match pick {
        Pick::Spectrum(general, i) => {
            let mode = if general {
                Mode::General
            } else {
                Mode::Regularized
            };
            let s = family.spectrum(mode);
            if s.is_empty() {
                1.0
            } else {
                s[i.index(s.len())]
            }
        }
        Pick::Between(i) => {
            let s = family.spectrum(Mode::General);
            match s.len() {
                0 => 1.0,
                1 => 0.5 * s[0],
                n => {
                    let k = i.index(n - 1);
                    0.5 * (s[k] + s[k + 1])
                }
            }
        }
        Pick::Free(r) => r,
    }
}

fn at(family: &AlphaShape, r: f64, mode: Mode) -> Shape {
    family.at(Alpha::radius(r).unwrap(), mode)
}

// ---------------------------------------------------------------------------------------
// Independent counts
// ---------------------------------------------------------------------------------------

/// A union-find of the test's own (path halving, no ranks).
struct UnionFind(Vec<usize>);

impl UnionFind {
    fn new(n: usize) -> Self {
        UnionFind((0..n).collect())
    }
    fn find(&mut self, mut x: usize) -> usize {
        while self.0[x] != x {
            self.0[x] = self.0[self.0[x]];
            x = self.0[x];
        }
        x
    }
    fn union(&mut self, a: usize, b: usize) {
        let (ra, rb) = (self.find(a), self.find(b));
        self.0[ra] = rb;
    }
}

fn undirected([a, b]: [u32; 2]) -> [u32; 2] {
    [a.min(b), a.max(b)]
}

fn sides(t: &[u32; 3]) -> [[u32; 2]; 3] {
    [
        undirected([t[0], t[1]]),
        undirected([t[1], t[2]]),
        undirected([t[2], t[0]]),
    ]
}

/// The complex of a shape, counted from its lists: the interior triangles, their sides,
/// the regular and singular edges, and all their vertices plus the singular vertices.
struct Complex {
    vertices: BTreeSet<u32>,
    edges: BTreeSet<[u32; 2]>,
    triangles: BTreeSet<[u32; 3]>,
}

fn complex(shape: &Shape) -> Complex {
    let mut c = Complex {
        vertices: BTreeSet::new(),
        edges: BTreeSet::new(),
        triangles: BTreeSet::new(),
    };
    for t in &shape.triangles {
        c.triangles.insert(*t);
        c.vertices.extend(t.iter().copied());
        c.edges.extend(sides(t));
    }
    for &e in shape.regular_edges.iter().chain(&shape.singular_edges) {
        c.vertices.extend(e);
        c.edges.insert(undirected(e));
    }
    c.vertices.extend(shape.singular_vertices.iter().copied());
    c
}

/// Connected components of a complex, by the test's union-find.
fn components(c: &Complex, input_points: usize) -> usize {
    let mut uf = UnionFind::new(input_points);
    for &[a, b] in &c.edges {
        uf.union(a as usize, b as usize);
    }
    c.vertices
        .iter()
        .filter(|&&v| uf.find(v as usize) == v as usize)
        .count()
}

/// Signed shoelace area of a ring (relative to its first point, against cancellation) and
/// the sum of the terms' magnitudes (the scale of its rounding error).
fn ring_area(ring: &[u32], points: &[[f64; 2]]) -> (f64, f64) {
    let o = points[ring[0] as usize];
    let (mut sum, mut scale) = (0.0, 0.0);
    for k in 0..ring.len() {
        let p = points[ring[k] as usize];
        let q = points[ring[(k + 1) % ring.len()] as usize];
        let (px, py, qx, qy) = (p[0] - o[0], p[1] - o[1], q[0] - o[0], q[1] - o[1]);
        sum += px * qy - qx * py;
        scale += (px * qy).abs() + (qx * py).abs();
    }
    (sum / 2.0, scale / 2.0)
}

/// Everything a shape says except the α it was asked at.
#[allow(clippy::type_complexity)]
fn view(
    s: &Shape,
) -> (
    &[[u32; 3]],
    &[[u32; 2]],
    &[[u32; 2]],
    &[u32],
    &[Polygon],
    usize,
    [usize; 2],
    u64,
    u64,
) {
    (
        &s.triangles,
        &s.regular_edges,
        &s.singular_edges,
        &s.singular_vertices,
        &s.polygons,
        s.regions,
        s.betti,
        s.area.to_bits(),
        s.perimeter.to_bits(),
    )
}

/// The representative input index of every unique point.
fn representatives(family: &AlphaShape) -> BTreeSet<u32> {
    family
        .triangulation()
        .vertex_input()
        .iter()
        .copied()
        .collect()
}

fn covers_all(shape: &Shape, reps: &BTreeSet<u32>) -> bool {
    let used: BTreeSet<u32> = shape.triangles.iter().flatten().copied().collect();
    &used == reps
}

fn sorted<T: Ord + Clone>(v: &[T]) -> Vec<T> {
    let mut v = v.to_vec();
    v.sort();
    v
}

const ALL_MESH_OPTIONS: [MeshOptions; 8] = {
    let mut out = [MeshOptions {
        protect_points: false,
        prevent_windmills: false,
        largest_region_only: false,
    }; 8];
    let mut k = 0;
    while k < 8 {
        out[k] = MeshOptions {
            protect_points: k & 1 != 0,
            prevent_windmills: k & 2 != 0,
            largest_region_only: k & 4 != 0,
        };
        k += 1;
    }
    out
};

// ---------------------------------------------------------------------------------------
// 1. No panic
// ---------------------------------------------------------------------------------------

proptest! {
    #![proptest_config(config(64, 0x0A1F_0001))]

    /// Every query answers, on any input; construction fails only on empty (or invalid)
    /// input.
    #[test]
    fn nothing_panics(points in point_set(), picks in vec(pick(), 1..4)) {
        prop_assert!(AlphaShape::new(&[]).is_err());
        let mut bad = points.clone();
        bad.push([f64::NAN, 0.0]);
        prop_assert!(AlphaShape::new(&bad).is_err());

        let family = AlphaShape::new(&points);
        prop_assert!(family.is_ok(), "{:?}", family.err());
        let family = family.unwrap();
        let mut radii: Vec<f64> = picks.iter().map(|&p| radius(&family, p)).collect();
        radii.extend([0.0, f64::INFINITY]);
        for &r in &radii {
            let alpha = Alpha::radius(r).unwrap();
            for mode in [Mode::General, Mode::Regularized] {
                let _ = family.at(alpha, mode);
            }
            for options in &ALL_MESH_OPTIONS {
                prop_assert!(family.mesh(alpha, options).is_ok());
            }
            let _ = family.union_of_disks(alpha);
        }
        let _ = family.spectrum(Mode::General);
        let _ = family.spectrum(Mode::Regularized);
        let _ = family.persistence();
        let _ = family.optimal_alpha();
        let _ = family.optimal_alpha_for_components(2);
    }
}

// ---------------------------------------------------------------------------------------
// 2. Nesting in α
// ---------------------------------------------------------------------------------------

proptest! {
    #![proptest_config(config(64, 0x0A1F_0002))]

    /// For r1 ≤ r2 everything of the shape at r1 is in the shape at r2; the area grows, and
    /// GENERAL b0 never grows (its vertices are all in from r = 0, edges only join).
    #[test]
    fn shapes_nest(points in point_set(), p1 in pick(), p2 in pick()) {
        let family = AlphaShape::new(&points).unwrap();
        let (mut r1, mut r2) = (radius(&family, p1), radius(&family, p2));
        if r1 > r2 {
            std::mem::swap(&mut r1, &mut r2);
        }
        for mode in [Mode::General, Mode::Regularized] {
            let (s1, s2) = (at(&family, r1, mode), at(&family, r2, mode));
            let (c1, c2) = (complex(&s1), complex(&s2));
            prop_assert!(c1.triangles.is_subset(&c2.triangles), "{mode:?} r1={r1} r2={r2}");
            prop_assert!(c1.edges.is_subset(&c2.edges), "{mode:?} r1={r1} r2={r2}");
            prop_assert!(c1.vertices.is_subset(&c2.vertices), "{mode:?} r1={r1} r2={r2}");
            prop_assert!(
                s1.area <= s2.area * (1.0 + 1e-12),
                "{mode:?} area {} > {}", s1.area, s2.area
            );
            if mode == Mode::General {
                prop_assert!(s2.betti[0] <= s1.betti[0]);
            }
        }
    }
}

// ---------------------------------------------------------------------------------------
// 3. Betti numbers and the Euler characteristic, counted independently
// ---------------------------------------------------------------------------------------

proptest! {
    #![proptest_config(config(64, 0x0A1F_0003))]

    /// b0 is the number of components found by the test's union-find, and
    /// V − E + T = b0 − b1 with V, E, T counted from the shape's lists; the regular edges are
    /// exactly the sides of one interior triangle; GENERAL mode holds every point.
    #[test]
    fn betti_numbers_agree_with_an_independent_count(points in point_set(), p in pick()) {
        let family = AlphaShape::new(&points).unwrap();
        let r = radius(&family, p);
        let reps = representatives(&family);
        for mode in [Mode::General, Mode::Regularized] {
            let shape = at(&family, r, mode);
            let c = complex(&shape);
            prop_assert_eq!(c.triangles.len(), shape.triangles.len(), "triangles repeated");
            if mode == Mode::General {
                prop_assert_eq!(&c.vertices, &reps, "GENERAL complex misses points, r={}", r);
                prop_assert!(shape.betti[0] >= 1);
            } else {
                prop_assert!(shape.singular_edges.is_empty());
                prop_assert!(shape.singular_vertices.is_empty());
                if !c.vertices.is_empty() {
                    prop_assert!(shape.betti[0] >= 1);
                }
            }
            // Regular edges: the sides of exactly one interior triangle, listed once.
            let mut side_count: BTreeMap<[u32; 2], usize> = BTreeMap::new();
            for t in &shape.triangles {
                for s in sides(t) {
                    *side_count.entry(s).or_default() += 1;
                }
            }
            let boundary: BTreeSet<[u32; 2]> = side_count
                .iter()
                .filter(|&(_, &n)| n == 1)
                .map(|(&s, _)| s)
                .collect();
            let regular: BTreeSet<[u32; 2]> =
                shape.regular_edges.iter().map(|&e| undirected(e)).collect();
            prop_assert_eq!(regular.len(), shape.regular_edges.len(), "regular edge twice");
            prop_assert_eq!(&regular, &boundary, "{:?} r={}", mode, r);
            for &e in &shape.singular_edges {
                prop_assert!(!side_count.contains_key(&undirected(e)), "singular side {e:?}");
            }
            // b0 by union-find, b1 by Euler.
            let b0 = components(&c, points.len());
            prop_assert_eq!(shape.betti[0], b0, "{:?} r={}", mode, r);
            let euler = c.vertices.len() as i64 - c.edges.len() as i64 + c.triangles.len() as i64;
            prop_assert_eq!(
                euler,
                shape.betti[0] as i64 - shape.betti[1] as i64,
                "{:?} r={}", mode, r
            );
        }
    }
}

// ---------------------------------------------------------------------------------------
// 4. Polygons
// ---------------------------------------------------------------------------------------

proptest! {
    #![proptest_config(config(64, 0x0A1F_0004))]

    /// The rings use every regular edge once, in its direction (interior on the left), and
    /// nothing else; rings are simple; their signed shoelace areas add up to the area; one
    /// polygon per region. GENERAL mode has the same interior (triangles, rings, area).
    #[test]
    fn polygons_trace_the_boundary(points in point_set(), p in pick()) {
        let family = AlphaShape::new(&points).unwrap();
        let r = radius(&family, p);
        let shape = at(&family, r, Mode::Regularized);
        prop_assert_eq!(shape.polygons.len(), shape.regions);

        let mut pairs: BTreeMap<[u32; 2], usize> = BTreeMap::new();
        let (mut total, mut scale) = (0.0, 0.0);
        for polygon in &shape.polygons {
            for (k, ring) in std::iter::once(&polygon.exterior).chain(&polygon.holes).enumerate() {
                prop_assert!(ring.len() >= 3, "ring {ring:?}");
                let distinct: BTreeSet<u32> = ring.iter().copied().collect();
                prop_assert_eq!(distinct.len(), ring.len(), "ring not simple: {:?}", ring);
                for i in 0..ring.len() {
                    *pairs.entry([ring[i], ring[(i + 1) % ring.len()]]).or_default() += 1;
                }
                let (a, s) = ring_area(ring, &points);
                let tol = 1e-12 * s;
                if k == 0 {
                    prop_assert!(a > -tol, "exterior ring clockwise: {a}");
                } else {
                    prop_assert!(a < tol, "hole counter-clockwise: {a}");
                }
                total += a;
                scale += s;
            }
        }
        prop_assert!(pairs.values().all(|&n| n == 1), "an edge used twice by the rings");
        let ring_edges: BTreeSet<[u32; 2]> = pairs.keys().copied().collect();
        let regular: BTreeSet<[u32; 2]> = shape.regular_edges.iter().copied().collect();
        prop_assert_eq!(&ring_edges, &regular, "r={}", r);
        prop_assert!(
            (total - shape.area).abs() <= 1e-9 * shape.area.abs() + 1e-12 * scale,
            "rings {} vs area {} (r={})", total, shape.area, r
        );

        let general = at(&family, r, Mode::General);
        prop_assert_eq!(&general.triangles, &shape.triangles);
        prop_assert_eq!(&general.regular_edges, &shape.regular_edges);
        prop_assert_eq!(&general.polygons, &shape.polygons);
        prop_assert_eq!(general.regions, shape.regions);
        prop_assert_eq!(general.area.to_bits(), shape.area.to_bits());
    }
}

// ---------------------------------------------------------------------------------------
// 5. Spectrum
// ---------------------------------------------------------------------------------------

/// Every gap of a short spectrum; about 40 spread over a long one (from `offset`).
fn gaps(len: usize, offset: Index) -> impl Iterator<Item = usize> {
    let gaps = len.saturating_sub(1);
    let step = gaps.div_ceil(40).max(1);
    (offset.index(step)..gaps).step_by(step)
}

/// A radius in `[a, b)`: their middle, or `a` where they are neighbouring doubles (distinct
/// exact values can be).
fn middle(a: f64, b: f64) -> f64 {
    let m = 0.5 * (a + b);
    if m < b {
        m
    } else {
        a
    }
}

proptest! {
    #![proptest_config(config(48, 0x0A1F_0005))]

    /// The spectrum is strictly ascending and positive, and the shape changes exactly at its
    /// values: it is constant inside each gap (the middle and the double just below the
    /// gap's end agree) and different at the gap's end; below the first value it is the
    /// shape at 0, and just above the last value it no longer changes (checked at 10⁶ times
    /// it; α = ∞ itself is `infinite_alpha_is_the_limit`).
    #[test]
    fn shape_changes_only_at_spectrum_values(points in point_set(), offset in any::<Index>()) {
        let family = AlphaShape::new(&points).unwrap();
        for mode in [Mode::General, Mode::Regularized] {
            let s = family.spectrum(mode);
            prop_assert!(s.iter().all(|&r| r > 0.0 && r.is_finite()), "{s:?}");
            prop_assert!(s.windows(2).all(|w| w[0] < w[1]), "not strictly ascending");
            let zero = at(&family, 0.0, mode);
            let Some(&last) = s.last() else {
                let beyond = at(&family, 1e6, mode);
                prop_assert_eq!(view(&zero), view(&beyond), "{:?}", mode);
                continue;
            };
            let (below, first) = (at(&family, 0.5 * s[0], mode), at(&family, s[0], mode));
            prop_assert_eq!(view(&below), view(&zero), "{:?}", mode);
            prop_assert_ne!(view(&first), view(&zero), "{:?}", mode);
            let (above, beyond) = (
                at(&family, last * (1.0 + 1e-12), mode),
                at(&family, last * 1e6, mode),
            );
            prop_assert_eq!(view(&above), view(&beyond), "{:?} above {}", mode, last);
            for k in gaps(s.len(), offset) {
                let (a, b) = (s[k], s[k + 1]);
                let mid = middle(a, b);
                let (sm, sj, sb) = (
                    at(&family, mid, mode),
                    at(&family, b.next_down(), mode),
                    at(&family, b, mode),
                );
                prop_assert_eq!(view(&sm), view(&sj), "{:?}: changes inside ({}, {})", mode, a, b);
                prop_assert_ne!(view(&sm), view(&sb), "{:?}: no change at {}", mode, b);
            }
        }
    }
}

proptest! {
    #![proptest_config(config(48, 0x0A1F_0025))]

    /// A spectrum value, passed back as α, gives the shape of the gap it opens (the shape at
    /// the gap's middle; at the last value, the shape of everything).
    #[test]
    fn spectrum_value_gives_the_shape_of_its_gap(points in point_set(), offset in any::<Index>()) {
        let family = AlphaShape::new(&points).unwrap();
        for mode in [Mode::General, Mode::Regularized] {
            let s = family.spectrum(mode);
            let Some(&last) = s.last() else {
                continue;
            };
            let (at_last, beyond) = (at(&family, last, mode), at(&family, last * 1e6, mode));
            prop_assert_eq!(view(&at_last), view(&beyond), "{:?} at the last value {}", mode, last);
            for k in gaps(s.len(), offset) {
                let (a, b) = (s[k], s[k + 1]);
                let (sa, sm) = (at(&family, a, mode), at(&family, middle(a, b), mode));
                prop_assert_eq!(view(&sa), view(&sm), "{:?}: changes inside ({}, {})", mode, a, b);
            }
        }
    }
}

proptest! {
    #![proptest_config(config(64, 0x0A1F_0015))]

    /// α = ∞ (documented: the convex hull) is the limit of large α: the shape at ∞ equals
    /// the shape above the last spectrum value, in both modes.
    #[test]
    fn infinite_alpha_is_the_limit(points in point_set()) {
        let family = AlphaShape::new(&points).unwrap();
        let top = family.spectrum(Mode::General).last().copied().unwrap_or(1.0);
        for mode in [Mode::General, Mode::Regularized] {
            let (finite, infinite) = (at(&family, 2.0 * top, mode), at(&family, f64::INFINITY, mode));
            prop_assert_eq!(view(&finite), view(&infinite), "{:?}", mode);
        }
    }
}

// ---------------------------------------------------------------------------------------
// 6. Persistence
// ---------------------------------------------------------------------------------------

proptest! {
    #![proptest_config(config(64, 0x0A1F_0006))]

    /// Births precede deaths; one dim-0 class per point, one of them essential (b0 of the
    /// GENERAL complex above the spectrum); no essential dim-1 class; the classes alive at
    /// any radius are the GENERAL Betti numbers there.
    #[test]
    fn persistence_matches_the_shapes(points in point_set(), picks in vec(pick(), 1..4)) {
        let family = AlphaShape::new(&points).unwrap();
        let pairs = family.persistence();
        for p in &pairs {
            prop_assert!(p.dimension <= 1 && p.birth >= 0.0, "{p:?}");
            if let Some(d) = p.death {
                prop_assert!(p.birth <= d, "{p:?}");
            }
        }
        let dim0 = pairs.iter().filter(|p| p.dimension == 0).count();
        prop_assert_eq!(dim0, family.triangulation().unique_points());
        let essential = |dim: usize| {
            pairs.iter().filter(|p| p.dimension == dim && p.death.is_none()).count()
        };
        let top = family.spectrum(Mode::General).last().copied().unwrap_or(1.0);
        let above = at(&family, 2.0 * top, Mode::General);
        prop_assert_eq!(essential(0), above.betti[0]);
        prop_assert_eq!(essential(0), 1);
        prop_assert_eq!(essential(1), 0);
        for &p in &picks {
            let r = radius(&family, p);
            let alive = |dim: usize| {
                pairs
                    .iter()
                    .filter(|q| q.dimension == dim && q.birth <= r && q.death.is_none_or(|d| d > r))
                    .count()
            };
            prop_assert_eq!([alive(0), alive(1)], at(&family, r, Mode::General).betti, "r={}", r);
        }
    }
}

// ---------------------------------------------------------------------------------------
// 7. Optimal α
// ---------------------------------------------------------------------------------------

proptest! {
    #![proptest_config(config(64, 0x0A1F_0007))]

    /// `all_points` is the smallest α whose regularized shape covers every point (nothing
    /// below it does, neither the previous spectrum value nor the next double down);
    /// `one_region` is the smallest α ≥ it with one region too.
    #[test]
    fn optimal_alpha_is_minimal(points in point_set()) {
        let family = AlphaShape::new(&points).unwrap();
        let reps = representatives(&family);
        let best = family.optimal_alpha();
        let has_triangles = !family.triangulation().triangles().is_empty();
        prop_assert_eq!(best.all_points.is_some(), has_triangles);
        prop_assert_eq!(best.one_region.is_some(), has_triangles);
        let Some(all) = best.all_points else {
            return Ok(());
        };
        let v = all.as_squared();
        prop_assert!(covers_all(&family.at(all, Mode::Regularized), &reps));
        let below = Alpha::squared(v.next_down()).unwrap();
        prop_assert!(!covers_all(&family.at(below, Mode::Regularized), &reps));
        let s = family.spectrum(Mode::Regularized);
        let squared = |r: f64| Alpha::radius(r).unwrap().as_squared();
        if let Some(&previous) = s.iter().rev().find(|&&r| squared(r) < v) {
            prop_assert!(!covers_all(&at(&family, previous, Mode::Regularized), &reps));
        }
        let one = best.one_region.unwrap();
        prop_assert!(one >= all);
        let shape = family.at(one, Mode::Regularized);
        prop_assert!(covers_all(&shape, &reps) && shape.regions == 1);
        let w = one.as_squared().next_down();
        let before = family.at(Alpha::squared(w).unwrap(), Mode::Regularized);
        prop_assert!(!(covers_all(&before, &reps) && before.regions == 1));
    }
}

// ---------------------------------------------------------------------------------------
// 8. Meshes
// ---------------------------------------------------------------------------------------

proptest! {
    #![proptest_config(config(64, 0x0A1F_0008))]

    /// With `protect_points` and `prevent_windmills` every point is a mesh vertex and no
    /// vertex is a windmill; the options only add triangles to the regularized shape;
    /// meshes are counter-clockwise and deterministic (twice, and from a fresh build);
    /// `largest_region_only` leaves one region at most.
    #[test]
    fn protected_manifold_meshes(points in point_set(), p in pick()) {
        let family = AlphaShape::new(&points).unwrap();
        let alpha = Alpha::radius(radius(&family, p)).unwrap();
        let options = MeshOptions {
            protect_points: true,
            prevent_windmills: true,
            largest_region_only: false,
        };
        let mesh = family.mesh(alpha, &options).unwrap();
        let reps = representatives(&family);
        let vertices: BTreeSet<u32> = mesh.input_indices.iter().copied().collect();
        if family.triangulation().triangles().is_empty() {
            prop_assert!(mesh.vertices.is_empty() && mesh.indices.is_empty());
        } else {
            prop_assert_eq!(&vertices, &reps, "a point left out of the mesh");
        }
        prop_assert_eq!(vertices.len(), mesh.vertices.len());
        let windmills = mesh.windmill_vertices();
        prop_assert!(windmills.is_empty(), "windmills at {windmills:?}");
        for (k, &i) in mesh.input_indices.iter().enumerate() {
            prop_assert_eq!(mesh.vertices[k], points[i as usize]);
        }
        let as_input: BTreeSet<[u32; 3]> = mesh
            .triangles()
            .map(|t| {
                let [a, b, c] = t.map(|v| mesh.input_indices[v as usize]);
                prop_assert!(orientation(points[a as usize], points[b as usize], points[c as usize]) > 0.0);
                let mut ids = [a, b, c];
                let start = (0..3).min_by_key(|&k| ids[k]).unwrap();
                ids.rotate_left(start);
                Ok(ids)
            })
            .collect::<Result<_, TestCaseError>>()?;
        prop_assert_eq!(as_input.len(), mesh.triangle_count());
        let shape = family.at(alpha, Mode::Regularized);
        prop_assert!(shape.triangles.iter().all(|t| as_input.contains(t)), "a triangle dropped");
        prop_assert_eq!(mesh.triangle_regions.len(), mesh.triangle_count());
        prop_assert!(mesh.triangle_regions.iter().all(|&r| (r as usize) < mesh.regions));

        prop_assert_eq!(&family.mesh(alpha, &options).unwrap(), &mesh);
        let fresh = AlphaShape::new(&points).unwrap();
        prop_assert_eq!(&fresh.mesh(alpha, &options).unwrap(), &mesh);

        let largest = MeshOptions { largest_region_only: true, ..options };
        prop_assert!(family.mesh(alpha, &largest).unwrap().regions <= 1);
    }
}

// ---------------------------------------------------------------------------------------
// 9. Union of disks
// ---------------------------------------------------------------------------------------

proptest! {
    #![proptest_config(config(64, 0x0A1F_0009))]

    /// π r² ≤ area ≤ n π r², 0 ≤ perimeter ≤ n 2π r, the α-shape lies inside the union, and
    /// disjoint disks (r below half the smallest distance) add up exactly.
    #[test]
    fn union_of_disks_is_bounded(points in point_set(), p in pick()) {
        use std::f64::consts::PI;
        let family = AlphaShape::new(&points).unwrap();
        let unique = family.triangulation().vertices();
        let n = unique.len() as f64;
        let r = radius(&family, p);
        let union = family.union_of_disks(Alpha::radius(r).unwrap());
        prop_assert_eq!(union.vertices, unique.len());
        let (disk, circle) = (PI * r * r, 2.0 * PI * r);
        prop_assert!(union.area <= n * disk * (1.0 + 1e-9), "{} > n π r² = {}", union.area, n * disk);
        prop_assert!(union.area >= disk * (1.0 - 1e-9), "{} < π r² = {}", union.area, disk);
        prop_assert!(union.perimeter >= -1e-9 * n * circle, "perimeter {}", union.perimeter);
        prop_assert!(union.perimeter <= n * circle * (1.0 + 1e-9));
        let shape = at(&family, r, Mode::General);
        prop_assert!(
            shape.area <= union.area + 1e-9 * n * disk,
            "α-shape {} outside the union {}", shape.area, union.area
        );

        let mut closest = f64::INFINITY;
        for i in 0..unique.len() {
            for j in 0..i {
                let d = (unique[i][0] - unique[j][0]).hypot(unique[i][1] - unique[j][1]);
                closest = closest.min(d);
            }
        }
        let small = if closest.is_finite() { 0.49 * closest } else { 1.0 };
        let apart = family.union_of_disks(Alpha::radius(small).unwrap());
        let expected = n * PI * small * small;
        prop_assert_eq!(apart.edges, 0);
        prop_assert!(
            (apart.area - expected).abs() <= 1e-12 * expected,
            "{} vs {}", apart.area, expected
        );
        let perimeter = n * 2.0 * PI * small;
        prop_assert!((apart.perimeter - perimeter).abs() <= 1e-12 * perimeter);
    }
}

// ---------------------------------------------------------------------------------------
// 10. Translation invariance
// ---------------------------------------------------------------------------------------

proptest! {
    #![proptest_config(config(64, 0x0A1F_000A))]

    /// Translating by (+1000, −500), exact on these coordinates, changes no simplex value
    /// (the spectra are equal bit for bit) and no shape at the same α.
    #[test]
    fn exact_translation_changes_nothing(points in exactly_translatable_set(), picks in vec(pick(), 1..4)) {
        let moved: Vec<[f64; 2]> = points.iter().map(|p| [p[0] + 1000.0, p[1] - 500.0]).collect();
        let base = AlphaShape::new(&points).unwrap();
        let other = AlphaShape::new(&moved).unwrap();
        for mode in [Mode::General, Mode::Regularized] {
            prop_assert_eq!(base.spectrum(mode), other.spectrum(mode), "{:?}", mode);
        }
        for &p in &picks {
            let r = radius(&base, p);
            for mode in [Mode::General, Mode::Regularized] {
                let (a, b) = (at(&base, r, mode), at(&other, r, mode));
                prop_assert_eq!(sorted(&a.triangles), sorted(&b.triangles), "{:?} r={}", mode, r);
                prop_assert_eq!(sorted(&a.regular_edges), sorted(&b.regular_edges));
                prop_assert_eq!(sorted(&a.singular_edges), sorted(&b.singular_edges));
                prop_assert_eq!(&a.singular_vertices, &b.singular_vertices);
                prop_assert_eq!(&a.polygons, &b.polygons);
                prop_assert_eq!((a.regions, a.betti), (b.regions, b.betti));
                prop_assert!((a.area - b.area).abs() <= 1e-12 * a.area);
            }
        }
    }
}
