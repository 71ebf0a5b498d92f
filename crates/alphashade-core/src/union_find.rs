//! Disjoint sets (union by size, path halving): components of vertices, regions of
//! triangles, and the merges of the persistence computation.

/// A forest of disjoint sets over `0..len`.
///
/// ```
/// use alphashade_core::internals::union_find::DisjointSets;
/// let mut sets = DisjointSets::new(5);
/// sets.union(0, 1);
/// sets.union(3, 4);
/// assert_eq!(sets.find(0), sets.find(1));
/// assert_ne!(sets.find(1), sets.find(3));
/// ```
#[derive(Debug, Clone)]
pub struct DisjointSets {
    parent: Vec<u32>,
    size: Vec<u32>,
}

impl DisjointSets {
    /// `len` singleton sets.
    ///
    /// ```
    /// let mut sets = alphashade_core::internals::union_find::DisjointSets::new(3);
    /// assert_eq!((0..3).map(|x| sets.find(x)).collect::<Vec<_>>(), [0, 1, 2]); // singletons
    /// ```
    pub fn new(len: usize) -> Self {
        DisjointSets {
            parent: (0..len as u32).collect(),
            size: vec![1; len],
        }
    }

    /// The representative of `x`'s set.
    ///
    /// ```
    /// let mut sets = alphashade_core::internals::union_find::DisjointSets::new(4);
    /// let root = sets.union(2, 3).unwrap();
    /// assert_eq!((sets.find(2), sets.find(3)), (root, root));
    /// assert_eq!(sets.find(0), 0);
    /// ```
    #[inline]
    pub fn find(&mut self, mut x: u32) -> u32 {
        while self.parent[x as usize] != x {
            let grand = self.parent[self.parent[x as usize] as usize];
            self.parent[x as usize] = grand;
            x = grand;
        }
        x
    }

    /// Merges the sets of `a` and `b`; returns the new root, or `None` if already one set.
    ///
    /// ```
    /// let mut sets = alphashade_core::internals::union_find::DisjointSets::new(3);
    /// assert!(sets.union(0, 1).is_some());
    /// assert_eq!(sets.union(1, 0), None); // already one set
    /// ```
    #[inline]
    pub fn union(&mut self, a: u32, b: u32) -> Option<u32> {
        let (mut ra, mut rb) = (self.find(a), self.find(b));
        if ra == rb {
            return None;
        }
        if self.size[ra as usize] < self.size[rb as usize] {
            std::mem::swap(&mut ra, &mut rb);
        }
        self.parent[rb as usize] = ra;
        self.size[ra as usize] += self.size[rb as usize];
        Some(ra)
    }

    /// Merges `child`'s set into `root`'s set keeping `root` as the representative (the
    /// elder rule of persistence needs to choose who survives).
    ///
    /// ```
    /// let mut sets = alphashade_core::internals::union_find::DisjointSets::new(5);
    /// sets.union(3, 4);
    /// sets.attach(2, 4); // 2 survives, whatever the sizes
    /// assert_eq!((sets.find(3), sets.find(4)), (2, 2));
    /// ```
    #[inline]
    pub fn attach(&mut self, root: u32, child: u32) {
        let (r, c) = (self.find(root), self.find(child));
        if r != c {
            self.parent[c as usize] = r;
            self.size[r as usize] += self.size[c as usize];
        }
    }
}

/// Union-find on a forest where every set's representative is its **smallest** element
/// (`parent[x] ≤ x` always), over the ids `base..base + parent.len()`: a union links the
/// larger root under the smaller. The representatives do not depend on the order of the
/// unions, so disjoint id ranges can be united side by side and their results joined — and
/// labelling sets in id order needs one pass, as each element's parent is labelled first.
///
/// ```
/// use alphashade_core::internals::union_find::{smallest_root, unite_smallest};
/// let mut parent: Vec<u32> = (10..16).collect(); // ids 10..16
/// assert!(unite_smallest(&mut parent, 10, 15, 12));
/// assert!(unite_smallest(&mut parent, 10, 12, 11));
/// assert!(!unite_smallest(&mut parent, 10, 11, 15)); // already one set
/// assert_eq!(smallest_root(&mut parent, 10, 15), 11);
/// ```
#[inline]
pub fn smallest_root(parent: &mut [u32], base: u32, mut x: u32) -> u32 {
    loop {
        let p = parent[(x - base) as usize];
        if p == x {
            return x;
        }
        let grand = parent[(p - base) as usize];
        parent[(x - base) as usize] = grand;
        x = grand;
    }
}

/// Unites the sets of `a` and `b` (see [`smallest_root`]); `false` when already one set.
///
/// ```
/// use alphashade_core::internals::union_find::{smallest_root, unite_smallest};
/// let mut parent: Vec<u32> = (0..4).collect();
/// unite_smallest(&mut parent, 0, 3, 2);
/// assert_eq!(smallest_root(&mut parent, 0, 3), 2);
/// ```
#[inline]
pub fn unite_smallest(parent: &mut [u32], base: u32, a: u32, b: u32) -> bool {
    let (ra, rb) = (
        smallest_root(parent, base, a),
        smallest_root(parent, base, b),
    );
    if ra == rb {
        return false;
    }
    parent[(ra.max(rb) - base) as usize] = ra.min(rb);
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sets_merge() {
        let mut s = DisjointSets::new(5);
        assert!(s.union(0, 1).is_some());
        assert!(s.union(3, 4).is_some());
        assert!(s.union(1, 0).is_none());
        assert_eq!(s.find(0), s.find(1));
        assert_ne!(s.find(1), s.find(3));
        s.attach(2, 4);
        assert_eq!(s.find(3), 2);
    }
}
