//! The filtration cut at a few radii known up front: every simplex keeps the index of the
//! first of those radii at which it is in (its *step*), so the class of every simplex at
//! one of them is a comparison of small integers — a pass over 7 bytes a triangle instead
//! of the values, the edges' sides and their triangles' classes. What several α of one run
//! share, with the [`crate::region_forest::RegionForest`] built from the same steps.
//!
//! A step is found with the very comparison [`crate::classification`] makes at one radius
//! (monotone in the radius: the radii are bisected, or for a few of them the ones not yet
//! in counted), so the class at a step is exactly the class at its radius — NaN and `+∞`
//! included.

use crate::classification::{Class, Classification, Mode};
use crate::filtration::Filtration;
use crate::triangulation::{Triangulation, NONE};

/// The squared radii a set of steps (or a forest) answers at: `squared_radii` with NaN
/// left out, `+∞` as `f64::MAX` (as [`crate::classification::finite_squared_radius`]
/// has it), −0 as 0, ascending, each once.
pub(crate) fn distinct_radii(squared_radii: &[f64]) -> Vec<f64> {
    let mut radii: Vec<f64> = squared_radii
        .iter()
        .filter(|r2| !r2.is_nan())
        .map(|r2| r2.min(f64::MAX) + 0.0)
        .collect();
    radii.sort_by(f64::total_cmp);
    radii.dedup();
    radii
}

/// The index of squared radius `r2` among `radii` (as [`distinct_radii`] made them: `+∞`
/// counts as `f64::MAX`, −0 as 0), if it is one of them — never for NaN.
pub(crate) fn index_of_radius(radii: &[f64], r2: f64) -> Option<usize> {
    if r2.is_nan() {
        return None;
    }
    let r2 = r2.min(f64::MAX) + 0.0;
    radii.binary_search_by(|x| x.total_cmp(&r2)).ok()
}

/// The first index of `radii` (ascending) at which `is_in` holds — `radii.len()` when at
/// none; `is_in` must hold at every radius above one where it holds.
#[inline]
pub(crate) fn first_index(radii: &[f64], is_in: impl Fn(f64) -> bool) -> usize {
    radii.partition_point(|&r2| !is_in(r2))
}

/// [`first_index`] as a step (`radii` no longer than [`RadiusSteps::MAX_RADII`]): for a few
/// radii, the number of them not yet in — the same index, `is_in` being monotone — counted
/// without a branch, which a bisection's unpredictable ones made several times slower.
#[inline]
fn first_step(radii: &[f64], is_in: impl Fn(f64) -> bool) -> u8 {
    if radii.len() <= 16 {
        radii.iter().map(|&r2| u8::from(!is_in(r2))).sum()
    } else {
        first_index(radii, is_in) as u8
    }
}

/// The step of every simplex of a filtration at a few squared radii (7 bytes a triangle).
///
/// ```
/// use alphashade_core::{internals::radius_steps::RadiusSteps, Alpha, AlphaShape, Mode};
/// let family = AlphaShape::new(&alphashade_core::generate::uniform(3000, 1)).unwrap();
/// let (t, f) = (family.triangulation(), family.filtration());
/// let radii = [0.02, 0.01, 0.03]; // any order
/// let squared: Vec<f64> = radii.iter().map(|r| r * r).collect();
/// let steps = RadiusSteps::new(t, f, &squared).unwrap();
/// assert_eq!(steps.squared_radii().len(), 3); // ascending
/// assert!(steps.squared_radii().windows(2).all(|w| w[0] < w[1]));
/// for r in radii {
///     let alpha = Alpha::radius(r).unwrap();
///     let step = steps.step_of(alpha.as_squared()).unwrap();
///     for mode in [Mode::General, Mode::Regularized] {
///         assert_eq!(steps.classify(step, mode), family.classify(alpha, mode));
///     }
/// }
/// assert_eq!(steps.step_of(2e-4), None); // between the radii: no answer
/// ```
#[derive(Debug, Clone)]
pub struct RadiusSteps {
    squared_radii: Vec<f64>,
    /// By triangle: the first step it is interior at.
    triangle: Vec<u8>,
    /// By edge: the first step with an interior triangle on one side, with interior
    /// triangles on both, and with its own value in (singular in GENERAL mode).
    edge_one: Vec<u8>,
    edge_both: Vec<u8>,
    edge_own: Vec<u8>,
    /// By vertex: the first step it has an interior triangle, the first it has only
    /// interior triangles (off the hull), and (weighted families only; else empty, read
    /// as step 0) the first with its own value in.
    vertex_some: Vec<u8>,
    vertex_all: Vec<u8>,
    vertex_own: Vec<u8>,
    /// The first step at or above 0, where unweighted vertices are in (0 when weighted:
    /// `vertex_own` says).
    zero_step: u8,
}

/// Simplices classified a chunk at a time, each chunk's loop over plain arrays.
const CHUNK: usize = 1 << 16;

/// The class of each item from its bytes in `a`, `b` and `c` (as long as `a`; `b` and `c`
/// may be empty, then read as 0), `class` a plain select of small integers (no branch), so
/// that each chunk's loop runs on vectors; the byte becomes a [`Class`] through
/// [`class_of`], which compiles to nothing. `class` must hold what it uses by value (a
/// `move` closure): held by reference, each is loaded again after every store — a byte,
/// which may alias anything — and the loop stays scalar, about ten times slower.
fn classes([a, b, c]: [&[u8]; 3], class: impl Fn(u8, u8, u8) -> u8 + Sync) -> Vec<Class> {
    debug_assert!([b, c].iter().all(|x| x.is_empty() || x.len() == a.len()));
    let mut out = vec![Class::Exterior; a.len()];
    crate::parallel::map_chunks_mut(&mut out, CHUNK, |(k, piece)| {
        let range = k * CHUNK..k * CHUNK + piece.len();
        match (b.get(range.clone()), c.get(range.clone())) {
            (Some(b), Some(c)) => {
                for (((slot, &x), &y), &z) in piece.iter_mut().zip(&a[range.clone()]).zip(b).zip(c)
                {
                    *slot = class_of(class(x, y, z));
                }
            }
            (Some(b), None) => {
                for ((slot, &x), &y) in piece.iter_mut().zip(&a[range.clone()]).zip(b) {
                    *slot = class_of(class(x, y, 0));
                }
            }
            _ => {
                for (slot, &x) in piece.iter_mut().zip(&a[range.clone()]) {
                    *slot = class_of(class(x, 0, 0));
                }
            }
        }
    });
    out
}

/// The [`Class`] of its `u8` (0–3, as `Class` is numbered).
#[inline(always)]
fn class_of(k: u8) -> Class {
    match k & 3 {
        0 => Class::Exterior,
        1 => Class::Singular,
        2 => Class::Regular,
        _ => Class::Interior,
    }
}

impl RadiusSteps {
    /// The most radii a set of steps holds (the step past the last one, "never", is a byte
    /// too).
    pub const MAX_RADII: usize = u8::MAX as usize;

    /// The steps of `t`'s simplices (with their values `f`) at `squared_radii` (any order,
    /// repeats allowed, NaN ignored; see [`Self::squared_radii`]); `None` with more than
    /// [`Self::MAX_RADII`] distinct ones.
    ///
    /// # Panics
    /// If `f` is not `t`'s filtration (not one value a simplex).
    pub fn new(t: &Triangulation, f: &Filtration, squared_radii: &[f64]) -> Option<Self> {
        let radii = distinct_radii(squared_radii);
        if radii.len() > Self::MAX_RADII {
            return None;
        }
        assert_eq!(f.triangle_squared().len(), t.triangles().len());
        assert_eq!(f.edge_squared().len(), t.edges().len());
        let triangle = triangle_steps(&radii, f.triangle_squared());
        let never = radii.len() as u8;
        let step = |side: u32| {
            if side == NONE {
                never
            } else {
                triangle[side as usize]
            }
        };
        let (edge_triangles, edge_squared) = (t.edge_triangles(), f.edge_squared());
        let (first, last) = (
            f.vertex_first_triangle_squared(),
            f.vertex_last_triangle_squared(),
        );
        // As `classify_vertex` decides: in from `first ≤ r²` (never at +∞), all in from
        // `last ≤ r²` (never at +∞: on the hull).
        let from = |value: f64| move |r2: f64| !(value > r2 || value == f64::INFINITY);
        // Each array made directly, side by side.
        use crate::parallel::map_indices as map;
        let ((edge_one, edge_both), (edge_own, (vertex_some, vertex_all))) = crate::parallel::join(
            || {
                let sides = |e: usize| edge_triangles[e].map(step);
                crate::parallel::join(
                    || map(edge_squared.len(), |e| sides(e)[0].min(sides(e)[1])),
                    || map(edge_squared.len(), |e| sides(e)[0].max(sides(e)[1])),
                )
            },
            || {
                crate::parallel::join(
                    || {
                        map(edge_squared.len(), |e| {
                            let value = edge_squared[e];
                            first_step(&radii, |r2| value <= r2)
                        })
                    },
                    || {
                        crate::parallel::join(
                            || map(first.len(), |v| first_step(&radii, from(first[v]))),
                            || map(last.len(), |v| first_step(&radii, from(last[v]))),
                        )
                    },
                )
            },
        );
        let vertex_own = f.vertex_squared().map_or_else(Vec::new, |own| {
            map(own.len(), |v| first_step(&radii, |r2| own[v] <= r2))
        });
        let zero_step = match f.vertex_squared() {
            Some(_) => 0,
            None => first_step(&radii, |r2| 0.0 <= r2),
        };
        Some(RadiusSteps {
            squared_radii: radii,
            triangle,
            edge_one,
            edge_both,
            edge_own,
            vertex_some,
            vertex_all,
            vertex_own,
            zero_step,
        })
    }

    /// The squared radii answered at, ascending and distinct (`+∞` as `f64::MAX`, −0 as 0).
    pub fn squared_radii(&self) -> &[f64] {
        &self.squared_radii
    }

    /// The step of the squared radius `r2` (`+∞` counts as `f64::MAX`), if it is one of them
    /// (never for NaN).
    pub fn step_of(&self, r2: f64) -> Option<usize> {
        index_of_radius(&self.squared_radii, r2)
    }

    /// The first step each triangle is interior at ([`Self::squared_radii`]`.len()`: never).
    pub fn triangle_steps(&self) -> &[u8] {
        &self.triangle
    }

    /// By edge: the first step with an interior triangle on one side, on both sides, and
    /// with its own value in.
    pub(crate) fn edge_steps(&self) -> [&[u8]; 3] {
        [&self.edge_one, &self.edge_both, &self.edge_own]
    }

    /// The class of every simplex at step `step` in `mode`: [`Classification::new`] at
    /// that step's radius.
    ///
    /// # Panics
    /// If `step` is not below the number of radii.
    pub fn classify(&self, step: usize, mode: Mode) -> Classification {
        assert!(step < self.squared_radii.len(), "no such step");
        let s = step as u8;
        // The classes as numbers (`Class` is numbered in this order): INTERIOR 3, REGULAR 2,
        // SINGULAR 1 (GENERAL mode), EXTERIOR 0 — for an edge, the first that holds of the
        // chain of `Classification::new` is the largest of the ones that hold.
        let general = u8::from(mode == Mode::General);
        let is_in = move |step: u8| u8::from(step <= s);
        let triangles = || classes([&self.triangle, &[], &[]], move |t, _, _| 3 * is_in(t));
        let edges = || {
            let columns = [&self.edge_one[..], &self.edge_both, &self.edge_own];
            classes(columns, move |one, both, own| {
                (3 * is_in(both))
                    .max(2 * is_in(one))
                    .max(general * is_in(own))
            })
        };
        // Off every interior triangle: SINGULAR (GENERAL, its own value in) or EXTERIOR;
        // else on one, REGULAR while not all of its triangles are interior, then INTERIOR.
        let zero = self.zero_step;
        let vertices = || {
            let columns = [&self.vertex_some[..], &self.vertex_all, &self.vertex_own];
            classes(columns, move |some, all, own| {
                let on = is_in(some);
                on * (2 + is_in(all)) + (1 - on) * general * is_in(own.max(zero))
            })
        };
        let (triangles, (edges, vertices)) =
            crate::parallel::join(triangles, || crate::parallel::join(edges, vertices));
        Classification {
            triangles,
            edges,
            vertices,
        }
    }

    /// Heap memory held, in bytes.
    pub fn heap_bytes(&self) -> usize {
        self.squared_radii.capacity() * 8
            + self.triangle.capacity()
            + self.edge_one.capacity()
            + self.edge_both.capacity()
            + self.edge_own.capacity()
            + self.vertex_some.capacity()
            + self.vertex_all.capacity()
            + self.vertex_own.capacity()
    }
}

/// The first step each triangle of values `triangle_squared` is interior at (`value ≤ r²`,
/// as [`crate::classification::classify_triangle`]; never for NaN) among `radii`
/// (ascending, distinct, at most [`RadiusSteps::MAX_RADII`]).
pub(crate) fn triangle_steps(radii: &[f64], triangle_squared: &[f64]) -> Vec<u8> {
    debug_assert!(radii.len() <= RadiusSteps::MAX_RADII);
    crate::parallel::map_indices(triangle_squared.len(), |tri| {
        let value = triangle_squared[tri];
        first_step(radii, |r2| value <= r2)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{generate, Alpha, AlphaShape};

    /// At every radius of the set, in both modes, the classification of the steps is the
    /// one at that radius — over uniform points, a cocircular grid, points with duplicates,
    /// and radii at the spectrum's values (every tie), just below them, 0 and +∞.
    #[test]
    fn steps_classify_as_the_radius_does() {
        let mut grid: Vec<[f64; 2]> = (0..400)
            .map(|i| [(i % 20) as f64, (i / 20) as f64])
            .collect();
        grid.extend([[50.0, 50.0], [50.0, 50.0], [51.0, 50.0]]);
        for points in [
            generate::uniform(2500, 3),
            generate::annulus(1500, 0.3, 1.0, 4),
            grid,
        ] {
            let family = AlphaShape::new(&points).unwrap();
            let (t, f) = (family.triangulation(), family.filtration());
            let spectrum = family.spectrum(Mode::General);
            let mut alphas = vec![
                Alpha::squared(0.0).unwrap(),
                Alpha::radius(f64::INFINITY).unwrap(),
            ];
            for k in (0..spectrum.len()).step_by(spectrum.len().div_ceil(40).max(1)) {
                alphas.push(Alpha::radius(spectrum[k]).unwrap());
                alphas.push(Alpha::radius(spectrum[k] * (1.0 - 1e-12)).unwrap());
            }
            // All of them (bisected), and a few (counted: see `first_step`).
            let few: Vec<Alpha> = alphas.iter().step_by(6).copied().collect();
            assert!(few.len() <= 16 && alphas.len() > 16);
            for alphas in [alphas, few] {
                let squared: Vec<f64> = alphas.iter().rev().map(|a| a.as_squared()).collect();
                let steps = RadiusSteps::new(t, f, &squared).unwrap();
                for &alpha in &alphas {
                    let step = steps.step_of(alpha.as_squared()).unwrap();
                    for mode in [Mode::General, Mode::Regularized] {
                        assert_eq!(steps.classify(step, mode), family.classify(alpha, mode));
                    }
                }
            }
        }
    }

    /// Values that are not plain numbers keep their place: NaN is never in for a triangle
    /// or an edge, and a vertex interval decides as the comparison does.
    #[test]
    fn odd_values_step_as_they_compare() {
        let radii = distinct_radii(&[4.0, f64::NAN, -0.0, 1.0, 1.0, f64::INFINITY]);
        assert_eq!(radii, [0.0, 1.0, 4.0, f64::MAX]);
        let triangle = triangle_steps(&radii, &[f64::NAN, f64::INFINITY, 2.0, 0.0, -1.0, f64::MAX]);
        assert_eq!(triangle, [4, 4, 2, 0, 0, 3]);
        let from = |value: f64| move |r2: f64| !(value > r2 || value == f64::INFINITY);
        assert_eq!(first_step(&radii, from(f64::NAN)), 0); // as `classify_vertex` has NaN
        assert_eq!(first_step(&radii, from(f64::INFINITY)), 4);
        assert_eq!(first_step(&radii, from(f64::MAX)), 3);
    }

    #[test]
    fn too_many_radii_are_refused() {
        let family = AlphaShape::new(&generate::uniform(50, 1)).unwrap();
        let (t, f) = (family.triangulation(), family.filtration());
        let many: Vec<f64> = (0..=RadiusSteps::MAX_RADII).map(|i| i as f64).collect();
        assert!(RadiusSteps::new(t, f, &many).is_none());
        assert!(RadiusSteps::new(t, f, &many[1..]).is_some());
    }
}
