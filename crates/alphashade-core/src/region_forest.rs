//! The regions of every α at once: a merge forest of the triangles, built once in
//! filtration order, so a new α finds the region of a triangle by climbing a few links
//! instead of labelling every interior triangle again.
//!
//! Triangles enter in ascending value (ties by id). When a triangle enters it is united
//! with each neighbour (across an edge) that entered before it: two triangles are in one
//! region at α exactly when a chain of such unions, each at a value ≤ α², joins them. The
//! unions link roots by size (no path compression), and each link keeps the value at which
//! it was made. Values only grow while the forest is built, so they never decrease up a
//! path to the root: the region of an interior triangle at α is the first node on its path
//! whose link is above α² (or the root). Paths are at most log₂(triangles) links long.
//!
//! A forest for a few α known up front ([`RegionForest::at_squared_radii`]) is the same
//! with coarser steps: the triangles enter a radius at a time (each at the first of those
//! radii it is interior at), every link of a step keeps that step's radius, and it answers
//! at exactly those radii.

use crate::radius_steps::{
    distinct_radii, first_index, index_of_radius, triangle_steps, RadiusSteps,
};
use crate::triangulation::{Triangulation, NONE};

/// The merge forest of the triangles, over the whole filtration or for a few radii
/// (12 bytes a triangle).
///
/// ```
/// use alphashade_core::{internals::region_forest::RegionForest, AlphaShape};
/// // A unit square with its centre: four triangles of squared circumradius 0.25.
/// let points = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.5, 0.5]];
/// let family = AlphaShape::new(&points).unwrap();
/// let forest = RegionForest::new(family.triangulation(), family.filtration().triangle_squared());
/// // At r² = 0.25 all four are one region: one representative.
/// let roots: Vec<u32> = (0..4).map(|tri| forest.find(tri, 0.25)).collect();
/// assert!(roots.iter().all(|&r| r == roots[0]));
/// ```
#[derive(Debug, Clone)]
pub struct RegionForest {
    parent: Vec<u32>,
    /// The squared radius at which a triangle's set was linked under its parent
    /// (`+∞` for a root).
    link_squared: Vec<f64>,
    /// The squared radii it answers at, ascending (`None`: every one).
    radii: Option<Vec<f64>>,
}

fn check_values(t: &Triangulation, triangle_squared: &[f64]) {
    assert_eq!(
        triangle_squared.len(),
        t.triangles().len(),
        "one value a triangle is needed to build a region forest"
    );
}

impl RegionForest {
    /// Builds the forest of `t`'s triangles with their values `triangle_squared`.
    ///
    /// # Panics
    /// If `triangle_squared` does not hold one value a triangle.
    ///
    /// ```
    /// use alphashade_core::{internals::region_forest::RegionForest, AlphaShape};
    /// let family = AlphaShape::new(&alphashade_core::generate::uniform(2000, 1)).unwrap();
    /// let forest = RegionForest::new(family.triangulation(), family.filtration().triangle_squared());
    /// assert_eq!(forest.heap_bytes(), 12 * family.triangulation().triangles().len());
    /// ```
    pub fn new(t: &Triangulation, triangle_squared: &[f64]) -> Self {
        check_values(t, triangle_squared);
        let n = t.triangles().len();
        // The values in order (non-negative ones order like their bits, negative ones as
        // `f64::total_cmp` has them) with every NaN last — whatever its sign bit (x86 makes
        // 0/0 a negative NaN): a triangle that is never interior must never link two
        // regions. The id breaks ties, so "entered before" is a strict total order.
        let key = |tri: u32| {
            let value = triangle_squared[tri as usize];
            let bits = value.to_bits();
            if value.is_nan() {
                u64::MAX
            } else if bits >> 63 == 1 {
                !bits
            } else {
                bits | 1 << 63
            }
        };
        // NaN triangles never enter: left out.
        let mut order: Vec<(u64, u32)> = (0..n as u32)
            .map(|tri| (key(tri), tri))
            .filter(|&(k, _)| k != u64::MAX)
            .collect();
        crate::parallel::sort_by_key(&mut order, |&k| k);
        let order: Vec<u32> = order.into_iter().map(|(_, tri)| tri).collect();
        Self::merge(t, &order, key, |tri| triangle_squared[tri as usize], None)
    }

    /// The forest for queries at the squared radii `squared_radii` only (each a
    /// [`crate::classification::finite_squared_radius`]; any order, repeats allowed, NaN
    /// ignored): the
    /// triangles enter a radius at a time, each at the first radius it is interior at, in
    /// id order within one — no sort, and the merging walks memory in order: about three
    /// labellings of the regions (at 1M points and 8 radii, 125–150 ms), the whole
    /// filtration's forest about ten (a sort, then a walk in value order). What several α
    /// known up front share.
    ///
    /// ```
    /// use alphashade_core::{internals::region_forest::RegionForest, AlphaShape};
    /// let family = AlphaShape::new(&alphashade_core::generate::uniform(2000, 1)).unwrap();
    /// let (t, f) = (family.triangulation(), family.filtration());
    /// let radii = [4e-4, 1e-4];
    /// let coarse = RegionForest::at_squared_radii(t, f.triangle_squared(), &radii);
    /// assert!(coarse.answers(1e-4) && !coarse.answers(2e-4));
    /// let exact = RegionForest::new(t, f.triangle_squared());
    /// assert!(exact.answers(2e-4));
    /// // The same regions at those radii (representatives may differ).
    /// let inside: Vec<u32> = (0..t.triangles().len() as u32)
    ///     .filter(|&tri| f.triangle_squared()[tri as usize] <= 1e-4)
    ///     .collect();
    /// assert!(!inside.is_empty());
    /// for &a in &inside {
    ///     for &b in &inside {
    ///         let same = |forest: &RegionForest| forest.find(a, 1e-4) == forest.find(b, 1e-4);
    ///         assert_eq!(same(&coarse), same(&exact));
    ///     }
    /// }
    /// ```
    ///
    /// # Panics
    /// If `triangle_squared` does not hold one value a triangle.
    pub fn at_squared_radii(
        t: &Triangulation,
        triangle_squared: &[f64],
        squared_radii: &[f64],
    ) -> Self {
        check_values(t, triangle_squared);
        let radii = distinct_radii(squared_radii);
        if radii.len() <= RadiusSteps::MAX_RADII {
            return Self::from_steps(t, &radii, &triangle_steps(&radii, triangle_squared));
        }
        // More radii than steps hold: the same keys, in full.
        let keys: Vec<u32> = crate::parallel::map_indices(t.triangles().len(), |tri| {
            let value = triangle_squared[tri];
            first_index(&radii, |r2| value <= r2) as u32
        });
        Self::from_keys(t, radii, |tri| keys[tri as usize])
    }

    /// [`Self::at_squared_radii`] from the first step each triangle is interior at among
    /// `radii` (ascending, distinct; `radii.len()`: never) — those of a
    /// [`RadiusSteps`].
    pub(crate) fn from_steps(t: &Triangulation, radii: &[f64], steps: &[u8]) -> Self {
        assert_eq!(steps.len(), t.triangles().len(), "one step a triangle");
        Self::from_keys(t, radii.to_vec(), |tri| u32::from(steps[tri as usize]))
    }

    /// The forest for `radii` (ascending, distinct) where triangle `tri` is first interior
    /// at the radius of index `key(tri)` (`radii.len()`: at none).
    fn from_keys(t: &Triangulation, radii: Vec<f64>, key: impl Fn(u32) -> u32 + Sync) -> Self {
        // A counting sort of the triangles by key, ids ascending within one.
        let (n, never) = (t.triangles().len(), radii.len() as u32);
        let mut start = vec![0usize; radii.len() + 2];
        for tri in 0..n as u32 {
            start[key(tri) as usize + 1] += 1;
        }
        for i in 1..start.len() {
            start[i] += start[i - 1];
        }
        let mut order = vec![0u32; start[never as usize]];
        for tri in 0..n as u32 {
            let k = key(tri);
            if k != never {
                order[start[k as usize]] = tri;
                start[k as usize] += 1;
            }
        }
        let link = |tri: u32| radii[key(tri) as usize];
        Self::merge(
            t,
            &order,
            |tri| u64::from(key(tri)),
            link,
            Some(radii.clone()),
        )
    }

    /// The forest made by the triangles entering in `order`, each united with the
    /// neighbours that entered before it, the links keeping `link_value` of the triangle
    /// entering. `order` must be exactly the triangles in ascending `(key, id)` whose key is
    /// below every left-out triangle's (a left-out triangle never enters): "entered before"
    /// is decided from the keys.
    fn merge(
        t: &Triangulation,
        order: &[u32],
        key: impl Fn(u32) -> u64 + Sync,
        link_value: impl Fn(u32) -> f64,
        radii: Option<Vec<f64>>,
    ) -> Self {
        let n = t.triangles().len();
        debug_assert!(order
            .windows(2)
            .all(|w| (key(w[0]), w[0]) < (key(w[1]), w[1])));
        let twins = t.half_edge_twins();
        let mut parent: Vec<u32> = (0..n as u32).collect();
        let mut link_squared = vec![f64::INFINITY; n];
        // The sets being merged — `[parent, size]` side by side (the visits are in entry
        // order, all over memory when that is the values': one cache line a visit), path
        // halving — whose roots are the forest's.
        let mut sets: Vec<[u32; 2]> = (0..n as u32).map(|tri| [tri, 1]).collect();
        let find = |sets: &mut [[u32; 2]], mut x: u32| {
            while sets[x as usize][0] != x {
                let grand = sets[sets[x as usize][0] as usize][0];
                sets[x as usize][0] = grand;
                x = grand;
            }
            x
        };
        // Which neighbours each triangle meets when it enters (those that entered before
        // it): found in triangle order, side by side — neighbours are near in memory — so
        // the merging below, a chain of dependent loads in entry order, reads one entry a
        // triangle.
        let entered = |tri: u32| (key(tri), tri);
        let meets: Vec<[u32; 3]> = crate::parallel::map_indices(n, |tri| {
            let me = entered(tri as u32);
            let mut met = [NONE; 3];
            for (k, &h) in twins[3 * tri..3 * tri + 3].iter().enumerate() {
                if h != NONE && entered(h / 3) < me {
                    met[k] = h / 3;
                }
            }
            met
        });
        for &tri in order {
            let mut root = tri; // a triangle entering is a set of its own
            for other in meets[tri as usize] {
                if other == NONE {
                    continue;
                }
                let (mut a, mut b) = (root, find(&mut sets, other));
                if a == b {
                    continue;
                }
                if sets[a as usize][1] < sets[b as usize][1] {
                    std::mem::swap(&mut a, &mut b);
                }
                // `b`'s set goes under `a` at the value of the triangle entering now.
                sets[b as usize][0] = a;
                sets[a as usize][1] += sets[b as usize][1];
                parent[b as usize] = a;
                link_squared[b as usize] = link_value(tri);
                root = a;
            }
        }
        RegionForest {
            parent,
            link_squared,
            radii,
        }
    }

    /// Whether [`Self::find`] answers at squared radius `r2`: at any for the whole
    /// filtration's forest, at its own radii only for [`Self::at_squared_radii`]'.
    pub fn answers(&self, r2: f64) -> bool {
        match &self.radii {
            None => true,
            Some(radii) => index_of_radius(radii, r2).is_some(),
        }
    }

    /// The representative of the region of triangle `tri` at squared radius `r2` (`r2`
    /// above `f64::MAX` counts as `f64::MAX`, as in the classification, so triangles of
    /// value `+∞` are never joined); `tri` must be interior at `r2` (its value ≤ `r2`), and
    /// the forest must answer at `r2` ([`Self::answers`]: a forest for a few radii gives
    /// wrong regions between them). Two
    /// interior triangles are in one region at `r2` exactly when their representatives are
    /// equal.
    ///
    /// ```
    /// use alphashade_core::{internals::region_forest::RegionForest, AlphaShape};
    /// // Two far triangles: never one region, however large α.
    /// let points = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [100.0, 0.0], [101.0, 0.0], [100.0, 1.0]];
    /// let family = AlphaShape::new(&points).unwrap();
    /// let (t, f) = (family.triangulation(), family.filtration());
    /// let forest = RegionForest::new(t, f.triangle_squared());
    /// let small: Vec<u32> = (0..t.triangles().len() as u32)
    ///     .filter(|&tri| f.triangle_squared()[tri as usize] < 1.0)
    ///     .collect();
    /// assert_eq!(small.len(), 2);
    /// assert_ne!(forest.find(small[0], 1.0), forest.find(small[1], 1.0));
    /// ```
    #[inline]
    pub fn find(&self, mut tri: u32, r2: f64) -> u32 {
        let r2 = r2.min(f64::MAX); // roots link at +∞: never climbed past
        while self.link_squared[tri as usize] <= r2 {
            tri = self.parent[tri as usize];
        }
        tri
    }

    /// Heap memory held, in bytes.
    ///
    /// ```
    /// use alphashade_core::{internals::region_forest::RegionForest, Triangulation};
    /// let t = Triangulation::new(&[[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]).unwrap();
    /// assert_eq!(RegionForest::new(&t, &[0.5]).heap_bytes(), 12);
    /// ```
    pub fn heap_bytes(&self) -> usize {
        self.parent.capacity() * 4
            + self.link_squared.capacity() * 8
            + self.radii.as_ref().map_or(0, |r| r.capacity() * 8)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{generate, polygons, Alpha, AlphaShape, Mode};

    /// Two interior triangles (value ≤ `r2`) share a representative exactly when the direct
    /// labelling puts them in one region.
    fn check(t: &crate::Triangulation, values: &[f64], forest: &RegionForest, r2: f64) {
        let interior: Vec<bool> = values.iter().map(|&v| v <= r2).collect();
        let (region, count) = polygons::regions(t, &interior);
        let mut representative = vec![NONE; count];
        let mut owner = std::collections::HashMap::new();
        for tri in (0..interior.len()).filter(|&tri| interior[tri]) {
            let root = forest.find(tri as u32, r2);
            let r = region[tri] as usize;
            if representative[r] == NONE {
                representative[r] = root;
            }
            assert_eq!(representative[r], root, "r² {r2}");
            assert_eq!(*owner.entry(root).or_insert(r), r, "r² {r2}");
        }
    }

    /// Values that are not plain positive numbers (∞ from an overflowing circumradius, and,
    /// though the filtration never makes them, NaN of either sign and −0) keep their place:
    /// such triangles never join a region they are not in.
    #[test]
    fn odd_values_keep_their_place() {
        let points: Vec<[f64; 2]> = (0..900)
            .map(|i| [(i % 30) as f64, (i / 30) as f64 * 1.01])
            .collect();
        let t = crate::Triangulation::new(&points).unwrap();
        let negative_nan = -f64::NAN; // the sign bit set, as x86 makes 0/0
        let odd = [f64::INFINITY, f64::NAN, negative_nan, -0.0, 0.0, f64::MAX];
        let values: Vec<f64> = (0..t.triangles().len())
            .map(|tri| {
                if tri % 7 == 3 {
                    odd[tri % odd.len()]
                } else {
                    ((tri * 37) % 101) as f64
                }
            })
            .collect();
        let forest = RegionForest::new(&t, &values);
        let radii = [-1.0, -0.0, 0.0, 10.0, 50.0, 100.0, f64::MAX, f64::INFINITY];
        let coarse = RegionForest::at_squared_radii(&t, &values, &radii);
        for r2 in radii {
            check(&t, &values, &forest, r2.min(f64::MAX));
            assert!(coarse.answers(r2));
            check(&t, &values, &coarse, r2.min(f64::MAX));
        }
    }

    /// More radii than a step holds: the keys are kept in full, with the same regions.
    #[test]
    fn more_radii_than_steps() {
        let points = generate::uniform(400, 9);
        let family = AlphaShape::new(&points).unwrap();
        let (t, f) = (family.triangulation(), family.filtration());
        let values = f.triangle_squared();
        let top = values.iter().copied().fold(0.0, f64::max);
        let many: Vec<f64> = (0..=RadiusSteps::MAX_RADII)
            .map(|i| top * i as f64 / RadiusSteps::MAX_RADII as f64)
            .collect();
        let forest = RegionForest::at_squared_radii(t, values, &many);
        for &r2 in many.iter().step_by(16).chain(many.last()) {
            assert!(forest.answers(r2));
            check(t, values, &forest, r2);
        }
        assert!(!forest.answers(f64::NAN));
        // NaN is no radius even of a set with +∞ (as `f64::MAX`) among them.
        let with_infinity = RegionForest::at_squared_radii(t, values, &[1.0, f64::INFINITY]);
        assert!(with_infinity.answers(f64::INFINITY) && with_infinity.answers(f64::MAX));
        assert!(!with_infinity.answers(f64::NAN));
    }

    /// At every α tried, two interior triangles share a representative exactly when the
    /// direct labelling puts them in one region.
    #[test]
    fn representatives_match_the_direct_labelling() {
        let mut grid: Vec<[f64; 2]> = (0..400)
            .map(|i| [(i % 20) as f64, (i / 20) as f64])
            .collect();
        grid.extend([[50.0, 50.0], [50.0, 51.0], [51.0, 50.0]]);
        for points in [
            generate::uniform(3000, 5),
            generate::clusters(2000, 5, 0.03, 6),
            generate::annulus(1500, 0.3, 1.0, 7),
            grid,
        ] {
            let family = AlphaShape::new(&points).unwrap();
            let (t, f) = (family.triangulation(), family.filtration());
            let forest = RegionForest::new(t, f.triangle_squared());
            let spectrum = family.spectrum(Mode::Regularized);
            let mut radii = Vec::new();
            for k in (0..spectrum.len()).step_by(spectrum.len().div_ceil(30).max(1)) {
                for radius in [spectrum[k], spectrum[k] * (1.0 - 1e-9)] {
                    let r2 = Alpha::radius(radius).unwrap().as_squared();
                    check(t, f.triangle_squared(), &forest, r2);
                    radii.push(r2);
                }
            }
            // The forest for just those radii (given out of order, one twice): the same
            // regions at each of them, and no answer between them.
            radii.reverse();
            radii.push(radii[3]);
            let coarse = RegionForest::at_squared_radii(t, f.triangle_squared(), &radii);
            for &r2 in &radii {
                assert!(coarse.answers(r2));
                check(t, f.triangle_squared(), &coarse, r2);
            }
            assert!(
                !coarse.answers(radii[0] * 2.0) && !coarse.answers((radii[1] + radii[2]) / 2.0)
            );
        }
    }
}
