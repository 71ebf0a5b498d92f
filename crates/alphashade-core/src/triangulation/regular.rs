//! The regular (weighted Delaunay) triangulation: the projection of the lower convex hull
//! of the lifted points `(x, y, x² + y² − w)`. A point whose lift lies above that hull has
//! an empty power cell: it is *hidden*, not a vertex.
//!
//! Built as Edelsbrunner and Shah's incremental flipping does it, with CGAL's rules where
//! the lift alone leaves a choice: the convex hull first (its corners are always vertices;
//! a point on a hull edge is one unless its lift lies strictly above the chain of lifts
//! along that edge), triangulated and flipped to regular; then every other point in
//! Hilbert order, hidden when its lift lies strictly above the triangle it falls in, else
//! inserted and its star flipped — 2-2 flips, and 3-1 / 4-2 flips that hide a vertex made
//! redundant. Four lifts on one plane are decided by CGAL's symbolic perturbation (the one
//! `Delaunay_triangulation_2` uses for cocircular points), so equal weights give exactly
//! the Delaunay triangulation [`Triangulation::new`] makes.
//!
//! Predicates are exact: orientation by `robust`, the power test by a floating-point filter
//! and exact dyadic arithmetic where the filter cannot decide.

use std::collections::HashMap;

use super::build::{check_points, InputVertex};
use super::flips::{coord, perturbed_in_circle};
use super::input::positions_in_groups;
use super::spatial_order::hilbert_index;
use super::{strips, Triangulation, NONE};
use crate::error::{Error, Result};
use crate::exact::Dyadic;

/// A weighted point: position and weight (the squared radius of its disk).
#[derive(Clone, Copy, Debug)]
struct Site {
    p: [f64; 2],
    w: f64,
}

fn orient(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    robust::orient2d(coord(a), coord(b), coord(c))
}

/// The power test of `d` against counter-clockwise `a b c`: positive when the lift of `d`
/// lies below the plane through the lifts of `a b c` (`d` conflicts: the triangle is not
/// regular with it), negative above, zero on it. Exact.
fn power(a: Site, b: Site, c: Site, d: Site) -> i32 {
    let (adx, ady) = (a.p[0] - d.p[0], a.p[1] - d.p[1]);
    let (bdx, bdy) = (b.p[0] - d.p[0], b.p[1] - d.p[1]);
    let (cdx, cdy) = (c.p[0] - d.p[0], c.p[1] - d.p[1]);
    let (aw, bw, cw) = (a.w - d.w, b.w - d.w, c.w - d.w);
    let alift = adx * adx + ady * ady - aw;
    let blift = bdx * bdx + bdy * bdy - bw;
    let clift = cdx * cdx + cdy * cdy - cw;
    let (bc, ca, ab) = (
        bdx * cdy - bdy * cdx,
        cdx * ady - cdy * adx,
        adx * bdy - ady * bdx,
    );
    let det = alift * bc + blift * ca + clift * ab;
    let size = |x: f64, y: f64, w: f64| x * x + y * y + w.abs();
    let permanent = size(adx, ady, aw) * ((bdx * cdy).abs() + (bdy * cdx).abs())
        + size(bdx, bdy, bw) * ((cdx * ady).abs() + (cdy * adx).abs())
        + size(cdx, cdy, cw) * ((adx * bdy).abs() + (ady * bdx).abs());
    // A generous bound (a few dozen roundings of the permanent); tiny or non-finite
    // permanents, where underflow or overflow could spoil it, go to the exact test.
    if permanent.is_finite() && permanent > 1e-250 && det.abs() > 4e-15 * permanent {
        return if det > 0.0 { 1 } else { -1 };
    }
    power_exact(a, b, c, d)
}

fn dyadic(x: f64) -> Dyadic {
    Dyadic::from_f64(x).expect("finite input")
}

/// The lifted height `x² + y² − w`, exactly.
fn lift(s: Site) -> Dyadic {
    let (x, y) = (dyadic(s.p[0]), dyadic(s.p[1]));
    x.mul(&x).add(&y.mul(&y)).sub(&dyadic(s.w))
}

fn power_exact(a: Site, b: Site, c: Site, d: Site) -> i32 {
    let ld = lift(d);
    let row = |s: Site| {
        (
            dyadic(s.p[0]).sub(&dyadic(d.p[0])),
            dyadic(s.p[1]).sub(&dyadic(d.p[1])),
            lift(s).sub(&ld),
        )
    };
    let (a, b, c) = (row(a), row(b), row(c));
    let minor =
        |(x0, y0): (&Dyadic, &Dyadic), (x1, y1): (&Dyadic, &Dyadic)| x0.mul(y1).sub(&y0.mul(x1));
    let det =
        a.2.mul(&minor((&b.0, &b.1), (&c.0, &c.1)))
            .add(&b.2.mul(&minor((&c.0, &c.1), (&a.0, &a.1))))
            .add(&c.2.mul(&minor((&a.0, &a.1), (&b.0, &b.1))));
    det.signum()
}

/// The power test along a line: for `m` on the line through `a` and `b` (distinct), positive
/// when the lift of `m` lies below the line through the lifts of `a` and `b`, negative
/// above, zero on it. Exact (only collinear input takes it).
fn power_on_line(a: Site, b: Site, m: Site) -> i32 {
    // The coordinate along the line: the axis on which a and b differ more.
    let axis = usize::from((b.p[0] - a.p[0]).abs() < (b.p[1] - a.p[1]).abs());
    let t = |s: Site| dyadic(s.p[axis]);
    let (ta, tb, tm) = (t(a), t(b), t(m));
    let (la, lb, lm) = (lift(a), lift(b), lift(m));
    // orientation of (ta, la), (tb, lb), (tm, lm) in the (t, lift) plane, taken left to right
    let o = tb
        .sub(&ta)
        .mul(&lm.sub(&la))
        .sub(&lb.sub(&la).mul(&tm.sub(&ta)));
    let rightwards = tb.sub(&ta).signum();
    -(o.signum() * rightwards)
}

/// CGAL's perturbed conflict: `d` against counter-clockwise `a b c`, ties decided by the
/// symbolic perturbation.
fn conflicts(a: Site, b: Site, c: Site, d: Site) -> bool {
    match power(a, b, c, d) {
        0 => perturbed_in_circle(a.p, b.p, c.p, d.p),
        s => s > 0,
    }
}

/// Where a point falls in the triangulation.
enum Location {
    /// Strictly inside this triangle.
    Face(u32),
    /// Strictly inside the edge opposite corner `k` of triangle `t`.
    Edge(u32, usize),
}

/// The triangles under construction: corners counter-clockwise, `nbr[t][k]` the triangle
/// across the edge opposite corner `k` (`NONE` on the hull).
struct Mesh {
    sites: Vec<Site>,
    tri: Vec<[u32; 3]>,
    nbr: Vec<[u32; 3]>,
    alive: Vec<bool>,
    free: Vec<u32>,
    /// A triangle at each vertex (`NONE` before it is inserted, or once it is hidden).
    face_of: Vec<u32>,
    hidden: Vec<bool>,
}

impl Mesh {
    fn site(&self, v: u32) -> Site {
        self.sites[v as usize]
    }

    fn corners(&self, t: u32) -> [Site; 3] {
        self.tri[t as usize].map(|v| self.site(v))
    }

    fn new_slot(&mut self) -> u32 {
        if let Some(t) = self.free.pop() {
            self.alive[t as usize] = true;
            return t;
        }
        self.tri.push([NONE; 3]);
        self.nbr.push([NONE; 3]);
        self.alive.push(true);
        (self.tri.len() - 1) as u32
    }

    fn kill(&mut self, t: u32) {
        self.alive[t as usize] = false;
        self.free.push(t);
    }

    /// The corner of `t` opposite its edge `{a, b}`, if it has that edge.
    fn opposite(&self, t: u32, a: u32, b: u32) -> Option<usize> {
        let c = self.tri[t as usize];
        (0..3).find(|&k| {
            let (x, y) = (c[(k + 1) % 3], c[(k + 2) % 3]);
            (x == a && y == b) || (x == b && y == a)
        })
    }

    /// Replaces the triangles `old` by `new` (corners counter-clockwise; the region they
    /// cover is the same), reusing the slots, and sets the adjacency: among the new ones,
    /// and with the old ones' outer neighbours. Returns the new triangles' ids.
    fn replace(&mut self, old: &[u32], new: &[[u32; 3]]) -> Vec<u32> {
        let mut outer: Vec<u32> = Vec::new();
        for &t in old {
            for &n in &self.nbr[t as usize] {
                if n != NONE && !old.contains(&n) && !outer.contains(&n) {
                    outer.push(n);
                }
            }
        }
        let mut ids: Vec<u32> = old.iter().copied().take(new.len()).collect();
        for &t in &old[ids.len()..] {
            self.kill(t);
        }
        while ids.len() < new.len() {
            ids.push(self.new_slot());
        }
        for (&t, &corners) in ids.iter().zip(new) {
            self.tri[t as usize] = corners;
            self.nbr[t as usize] = [NONE; 3];
            for v in corners {
                self.face_of[v as usize] = t;
            }
        }
        for (i, &t) in ids.iter().enumerate() {
            for k in 0..3 {
                let c = self.tri[t as usize];
                let (a, b) = (c[(k + 1) % 3], c[(k + 2) % 3]);
                let inner = ids
                    .iter()
                    .enumerate()
                    .find(|&(j, &u)| j != i && self.opposite(u, a, b).is_some());
                let across = match inner {
                    Some((_, &u)) => Some(u),
                    None => outer
                        .iter()
                        .copied()
                        .find(|&u| self.opposite(u, a, b).is_some()),
                };
                if let Some(u) = across {
                    self.nbr[t as usize][k] = u;
                    let j = self.opposite(u, a, b).expect("shares the edge");
                    self.nbr[u as usize][j] = t;
                }
            }
        }
        ids
    }

    /// Points `t`'s outer neighbour `u` (if any) at `to` instead of `from`.
    fn repoint(&mut self, u: u32, from: u32, to: u32) {
        if u != NONE && from != to {
            let k = self.nbr[u as usize].iter().position(|&x| x == from);
            self.nbr[u as usize][k.expect("neighbours point at each other")] = to;
        }
    }

    /// Splits triangle `t` at `v` strictly inside it (1-3): [`replace`](Self::replace)'s
    /// result, without its searches (the common step of every insertion).
    fn split(&mut self, t: u32, v: u32) -> [u32; 3] {
        let [a, b, c] = self.tri[t as usize];
        let [na, nb, nc] = self.nbr[t as usize];
        let (t0, t1, t2) = (t, self.new_slot(), self.new_slot());
        self.tri[t0 as usize] = [v, b, c];
        self.tri[t1 as usize] = [v, c, a];
        self.tri[t2 as usize] = [v, a, b];
        self.nbr[t0 as usize] = [na, t1, t2];
        self.nbr[t1 as usize] = [nb, t2, t0];
        self.nbr[t2 as usize] = [nc, t0, t1];
        self.repoint(nb, t, t1);
        self.repoint(nc, t, t2);
        for (x, f) in [(v, t0), (b, t0), (c, t1), (a, t2)] {
            self.face_of[x as usize] = f;
        }
        [t0, t1, t2]
    }

    /// Flips the edge `{x, y}` between `f = v x y` and `n = z y x` (2-2): `f` becomes
    /// `v x z` and `n` becomes `v z y` — [`replace`](Self::replace)'s result, without its
    /// searches (the common step of every flip).
    fn flip(&mut self, f: u32, n: u32, v: u32) -> [u32; 2] {
        let cf = self.tri[f as usize];
        let i = cf.iter().position(|&c| c == v).expect("v is a corner of f");
        let (x, y) = (cf[(i + 1) % 3], cf[(i + 2) % 3]);
        let j = self.opposite(n, x, y).expect("neighbours share the edge");
        let z = self.tri[n as usize][j];
        let (f_yv, f_vx) = (
            self.nbr[f as usize][(i + 1) % 3],
            self.nbr[f as usize][(i + 2) % 3],
        );
        let (n_xz, n_zy) = (
            self.nbr[n as usize][(j + 1) % 3],
            self.nbr[n as usize][(j + 2) % 3],
        );
        self.tri[f as usize] = [v, x, z];
        self.tri[n as usize] = [v, z, y];
        self.nbr[f as usize] = [n_xz, n, f_vx];
        self.nbr[n as usize] = [n_zy, f_yv, f];
        self.repoint(n_xz, n, f);
        self.repoint(f_yv, f, n);
        for (c, t) in [(v, f), (x, f), (z, n), (y, n)] {
            self.face_of[c as usize] = t;
        }
        [f, n]
    }

    /// The triangles around interior vertex `v`, counter-clockwise, or `None` on the hull
    /// (and past 64 triangles: only degrees 3 and 4 are asked for).
    fn star(&self, v: u32) -> Option<Vec<u32>> {
        let start = self.face_of[v as usize];
        let mut out = Vec::new();
        let mut t = start;
        loop {
            out.push(t);
            let c = self.tri[t as usize];
            let k = c.iter().position(|&x| x == v)?;
            // Counter-clockwise around v: across the edge from v to its previous corner.
            let next = self.nbr[t as usize][(k + 1) % 3];
            if next == NONE || out.len() > 64 {
                return None;
            }
            t = next;
            if t == start {
                return Some(out);
            }
        }
    }

    /// Where `p` falls, walking from triangle `start`.
    fn locate(&self, p: [f64; 2], start: u32) -> Option<Location> {
        let mut t = start;
        let mut steps = 0usize;
        'walk: loop {
            steps += 1;
            if steps > 4 * self.tri.len() + 16 {
                return self.locate_by_scan(p);
            }
            let c = self.tri[t as usize];
            // Start at a corner that varies with the step, so the walk cannot circle.
            let first = steps % 3;
            for j in 0..3 {
                let k = (first + j) % 3;
                let (a, b) = (c[(k + 1) % 3], c[(k + 2) % 3]);
                if orient(self.site(a).p, self.site(b).p, p) < 0.0 {
                    let n = self.nbr[t as usize][k];
                    if n == NONE {
                        return None;
                    }
                    t = n;
                    continue 'walk;
                }
            }
            return Some(self.classify_in(t, p));
        }
    }

    fn locate_by_scan(&self, p: [f64; 2]) -> Option<Location> {
        (0..self.tri.len() as u32)
            .filter(|&t| self.alive[t as usize])
            .find(|&t| {
                let c = self.tri[t as usize];
                (0..3).all(|k| {
                    let (a, b) = (c[(k + 1) % 3], c[(k + 2) % 3]);
                    orient(self.site(a).p, self.site(b).p, p) >= 0.0
                })
            })
            .map(|t| self.classify_in(t, p))
    }

    /// `p` inside or on triangle `t`: on an edge, or strictly inside.
    fn classify_in(&self, t: u32, p: [f64; 2]) -> Location {
        let c = self.tri[t as usize];
        for k in 0..3 {
            let (a, b) = (c[(k + 1) % 3], c[(k + 2) % 3]);
            if orient(self.site(a).p, self.site(b).p, p) == 0.0 {
                return Location::Edge(t, k);
            }
        }
        Location::Face(t)
    }

    /// Inserts vertex `v` (not hidden) where it falls; returns the triangles around it.
    fn insert(&mut self, v: u32, at: Location) -> Vec<u32> {
        match at {
            Location::Face(t) => self.split(t, v).to_vec(),
            Location::Edge(t, k) => {
                let ct = self.tri[t as usize];
                let (c, a, b) = (ct[k], ct[(k + 1) % 3], ct[(k + 2) % 3]);
                let u = self.nbr[t as usize][k];
                if u == NONE {
                    self.replace(&[t], &[[c, a, v], [c, v, b]])
                } else {
                    let j = self.opposite(u, a, b).expect("neighbours share the edge");
                    let d = self.tri[u as usize][j];
                    self.replace(&[t, u], &[[c, a, v], [c, v, b], [d, b, v], [d, v, a]])
                }
            }
        }
    }

    /// Flips the star of the newly inserted `v` until it is regular (CGAL's `stack_flip`).
    fn regularize(&mut self, v: u32, around: Vec<u32>) {
        let mut stack = around;
        while let Some(f) = stack.pop() {
            if !self.alive[f as usize] {
                continue;
            }
            let c = self.tri[f as usize];
            let Some(i) = c.iter().position(|&x| x == v) else {
                continue;
            };
            let n = self.nbr[f as usize][i];
            if n == NONE {
                continue; // a hull edge: its ends are vertices for good
            }
            let [n0, n1, n2] = self.corners(n);
            if !conflicts(n0, n1, n2, self.site(v)) {
                continue;
            }
            let (x, y) = (c[(i + 1) % 3], c[(i + 2) % 3]);
            let j = self.opposite(n, x, y).expect("neighbours share the edge");
            let z = self.tri[n as usize][j];
            let (pv, px, py, pz) = (
                self.site(v).p,
                self.site(x).p,
                self.site(y).p,
                self.site(z).p,
            );
            let at_x = orient(pv, px, pz); // the quad v x z y turns left at x when > 0
            let at_y = orient(pv, py, pz);
            if at_x > 0.0 && at_y < 0.0 {
                // Convex: 2-2.
                stack.extend(self.flip(f, n, v));
            } else if at_x < 0.0 && self.star(x).is_some_and(|s| s.len() == 3) {
                stack.extend(self.remove(x));
            } else if at_y > 0.0 && self.star(y).is_some_and(|s| s.len() == 3) {
                stack.extend(self.remove(y));
            } else if at_x == 0.0 && self.star(x).is_some_and(|s| s.len() == 4) {
                stack.extend(self.remove_towards(x, v));
            } else if at_y == 0.0 && self.star(y).is_some_and(|s| s.len() == 4) {
                stack.extend(self.remove_towards(y, v));
            }
            // Otherwise the edge waits: flips elsewhere in the star change its quad.
        }
    }

    /// Hides interior vertex `q` of degree 3 (3-1): its three triangles become one.
    fn remove(&mut self, q: u32) -> Vec<u32> {
        let star = self.star(q).expect("an interior vertex");
        let link: Vec<u32> = star
            .iter()
            .map(|&t| {
                let c = self.tri[t as usize];
                c[(c.iter().position(|&x| x == q).unwrap() + 1) % 3]
            })
            .collect();
        self.hide(q);
        self.replace(&star, &[[link[0], link[1], link[2]]])
    }

    /// Hides interior vertex `q` of degree 4 lying on the segment from `v` to the vertex
    /// across it (4-2): its four triangles become two, split by that segment.
    fn remove_towards(&mut self, q: u32, v: u32) -> Vec<u32> {
        let star = self.star(q).expect("an interior vertex");
        let mut link: Vec<u32> = star
            .iter()
            .map(|&t| {
                let c = self.tri[t as usize];
                c[(c.iter().position(|&x| x == q).unwrap() + 1) % 3]
            })
            .collect();
        let at = link.iter().position(|&x| x == v).expect("v is a neighbour");
        link.rotate_left(at);
        self.hide(q);
        self.replace(
            &star,
            &[[link[0], link[1], link[2]], [link[0], link[2], link[3]]],
        )
    }

    fn hide(&mut self, q: u32) {
        self.hidden[q as usize] = true;
        self.face_of[q as usize] = NONE;
    }

    /// Lawson flips until every inner edge is regular (the vertex set fixed: used on the
    /// hull's own points, where no vertex is ever redundant).
    fn flip_to_regular(&mut self) {
        let mut stack: Vec<u32> = (0..self.tri.len() as u32).collect();
        while let Some(t) = stack.pop() {
            if !self.alive[t as usize] {
                continue;
            }
            for k in 0..3 {
                let n = self.nbr[t as usize][k];
                if n == NONE {
                    continue;
                }
                let c = self.tri[t as usize];
                let (v, x, y) = (c[k], c[(k + 1) % 3], c[(k + 2) % 3]);
                let j = self.opposite(n, x, y).expect("neighbours share the edge");
                let z = self.tri[n as usize][j];
                let [n0, n1, n2] = self.corners(n);
                if !conflicts(n0, n1, n2, self.site(v)) {
                    continue;
                }
                let (pv, px, py, pz) = (
                    self.site(v).p,
                    self.site(x).p,
                    self.site(y).p,
                    self.site(z).p,
                );
                if orient(pv, px, pz) > 0.0 && orient(pv, py, pz) < 0.0 {
                    stack.extend(self.flip(t, n, v));
                    break;
                }
            }
        }
    }

    /// Whether every inner edge is regular under the perturbed power test (the check of the
    /// result).
    fn is_regular(&self) -> bool {
        (0..self.tri.len()).filter(|&t| self.alive[t]).all(|t| {
            (0..3).all(|k| {
                let n = self.nbr[t][k];
                n == NONE || {
                    let [n0, n1, n2] = self.corners(n);
                    !conflicts(n0, n1, n2, self.site(self.tri[t][k]))
                }
            })
        })
    }
}

/// The duplicate groups of weighted input: each group `[representative, others
/// ascending]`, the representative the largest weight (ties: the smallest index); groups
/// ordered by their smallest index. Also every input point's representative.
fn weighted_duplicates(points: &[[f64; 2]], weights: &[f64]) -> (Vec<u32>, Vec<Vec<u32>>) {
    let mut representative: Vec<u32> = (0..points.len() as u32).collect();
    let mut groups = Vec::new();
    for group in positions_in_groups(points) {
        let heaviest = |i: &u32, j: &u32| {
            weights[*i as usize]
                .total_cmp(&weights[*j as usize])
                .then(j.cmp(i))
        };
        let rep = group.iter().copied().max_by(heaviest).expect("a group");
        for &i in &group {
            representative[i as usize] = rep;
        }
        let mut g = vec![rep];
        g.extend(group.iter().copied().filter(|&i| i != rep));
        groups.push(g);
    }
    groups.sort_unstable_by_key(|g| g.iter().copied().min());
    (representative, groups)
}

impl Triangulation {
    /// The regular triangulation of weighted points (`weights[i]` is the squared radius of
    /// point `i`'s disk; any finite real, negative ones included). Points whose power cell
    /// is empty are hidden ([`Triangulation::hidden_vertices`]); of identical positions the
    /// largest weight stands for the group (ties: the smallest index). Equal weights give
    /// exactly [`Triangulation::new`]'s triangulation.
    ///
    /// ```
    /// use alphashade_core::Triangulation;
    /// let points = [[0.0, 0.0], [4.0, 0.0], [0.0, 4.0], [1.0, 1.0]];
    /// // A light point inside the heavy corners' disks is hidden…
    /// let t = Triangulation::weighted(&points, &[9.0, 9.0, 9.0, 0.0]).unwrap();
    /// assert_eq!((t.triangles().len(), t.hidden_vertices()), (1, &[3u32][..]));
    /// // …a heavy one is a vertex.
    /// let t = Triangulation::weighted(&points, &[0.0, 0.0, 0.0, 1.0]).unwrap();
    /// assert_eq!((t.triangles().len(), t.hidden_vertices().len()), (3, 0));
    /// assert!(Triangulation::weighted(&points, &[0.0, f64::NAN, 0.0, 0.0]).is_err());
    /// ```
    pub fn weighted(points: &[[f64; 2]], weights: &[f64]) -> Result<Self> {
        check_points(points)?;
        if weights.len() != points.len() {
            return Err(Error::Usage(format!(
                "{} weights for {} points",
                weights.len(),
                points.len()
            )));
        }
        if let Some(i) = weights.iter().position(|w| !w.is_finite()) {
            return Err(Error::NonFiniteWeight {
                source_name: "<points>".into(),
                line: i + 1,
                value: weights[i],
            });
        }
        let (representative, duplicate_groups) = weighted_duplicates(points, weights);
        let reps: Vec<u32> = (0..points.len() as u32)
            .filter(|&i| representative[i as usize] == i)
            .collect();
        let sites: Vec<Site> = reps
            .iter()
            .map(|&i| Site {
                p: [points[i as usize][0] + 0.0, points[i as usize][1] + 0.0],
                w: weights[i as usize],
            })
            .collect();
        let (kept, triangles) = match regular(&sites)? {
            Some((hidden, triangles)) => (hidden, triangles),
            None => return Ok(collinear(points, weights, &reps, &sites, duplicate_groups)),
        };
        // Local ids → the vertices that stand, then the shared flattening.
        let mut vertex_of = vec![NONE; sites.len()];
        let mut vertices = Vec::new();
        let mut vertex_input = Vec::new();
        let mut hidden = Vec::new();
        for (local, &is_hidden) in kept.iter().enumerate() {
            if is_hidden {
                hidden.push(reps[local]);
            } else {
                vertex_of[local] = vertices.len() as u32;
                vertices.push(sites[local].p);
                vertex_input.push(reps[local]);
            }
        }
        let triangles = triangles
            .into_iter()
            .map(|t| t.map(|v| vertex_of[v as usize]))
            .collect();
        hidden.sort_unstable();
        let raw = strips::Raw {
            vertices,
            vertex_input,
            triangles,
        };
        let t = Triangulation::from_parts(raw, points.len(), |_| duplicate_groups);
        Ok(t.with_weights(weights, hidden))
    }

    /// Each vertex's weight (from its representative's input weight), and the hidden points.
    fn with_weights(mut self, weights: &[f64], hidden: Vec<u32>) -> Self {
        self.weights = self
            .vertex_input
            .iter()
            .map(|&i| weights[i as usize])
            .collect();
        self.hidden = hidden;
        self
    }
}

/// The 2-D regular triangulation of distinct `sites`: which are hidden, and the triangles
/// (local ids); `None` when the sites all lie on one line.
#[allow(clippy::type_complexity)]
fn regular(sites: &[Site]) -> Result<Option<(Vec<bool>, Vec<[u32; 3]>)>> {
    let n = sites.len();
    // The convex hull with the points on its edges, counter-clockwise (Andrew's chains,
    // collinear points kept).
    let mut order: Vec<u32> = (0..n as u32).collect();
    let p = |v: u32| sites[v as usize].p;
    order.sort_unstable_by(|&a, &b| {
        p(a)[0]
            .total_cmp(&p(b)[0])
            .then(p(a)[1].total_cmp(&p(b)[1]))
    });
    let chain = |order: &mut dyn Iterator<Item = u32>| {
        let mut c: Vec<u32> = Vec::new();
        for v in order {
            while c.len() >= 2 && orient(p(c[c.len() - 2]), p(c[c.len() - 1]), p(v)) < 0.0 {
                c.pop();
            }
            c.push(v);
        }
        c
    };
    let lower = chain(&mut order.iter().copied());
    let upper = chain(&mut order.iter().rev().copied());
    let mut ring: Vec<u32> = lower[..lower.len() - 1].to_vec();
    ring.extend_from_slice(&upper[..upper.len() - 1]);
    let m = ring.len();
    let turn = |k: usize| orient(p(ring[(k + m - 1) % m]), p(ring[k]), p(ring[(k + 1) % m]));
    let corners: Vec<usize> = (0..m).filter(|&k| turn(k) != 0.0).collect();
    if corners.len() < 3 {
        return Ok(None);
    }
    let mut mesh = Mesh {
        sites: sites.to_vec(),
        tri: Vec::new(),
        nbr: Vec::new(),
        alive: Vec::new(),
        free: Vec::new(),
        face_of: vec![NONE; n],
        hidden: vec![false; n],
    };
    // Along each hull edge, the points whose lift lies strictly above the chain of lifts are
    // hidden; the rest are vertices for good.
    let mut on_hull = vec![false; n];
    let mut boundary: Vec<u32> = Vec::new();
    for (c, &k) in corners.iter().enumerate() {
        let end = corners[(c + 1) % corners.len()];
        let run: Vec<u32> = (0..)
            .map(|s| ring[(k + s) % m])
            .take((end + m - k) % m + 1)
            .collect();
        let mut kept: Vec<u32> = Vec::new();
        for &v in &run {
            while kept.len() >= 2 {
                let (a, mid) = (kept[kept.len() - 2], kept[kept.len() - 1]);
                if power_on_line(sites[a as usize], sites[v as usize], sites[mid as usize]) < 0 {
                    mesh.hidden[mid as usize] = true;
                    kept.pop();
                } else {
                    break;
                }
            }
            kept.push(v);
        }
        for &v in &run {
            on_hull[v as usize] = true;
        }
        boundary.extend(kept[1..kept.len() - 1].iter().copied());
    }
    // The corners, Delaunay-triangulated, then flipped to regular.
    let corner_ids: Vec<u32> = corners.iter().map(|&k| ring[k]).collect();
    let input = corner_ids
        .iter()
        .map(|&v| InputVertex {
            position: spade::Point2::new(p(v)[0], p(v)[1]),
            input: v,
        })
        .collect();
    let raw = strips::single(input).map_err(Error::Triangulation)?;
    let triangles: Vec<[u32; 3]> = raw
        .triangles
        .iter()
        .map(|t| t.map(|v| raw.vertex_input[v as usize]))
        .collect();
    let mut edge_owner: HashMap<(u32, u32), (u32, usize)> = HashMap::new();
    for (t, c) in triangles.iter().enumerate() {
        mesh.tri.push(*c);
        mesh.nbr.push([NONE; 3]);
        mesh.alive.push(true);
        for k in 0..3 {
            let (a, b) = (c[(k + 1) % 3], c[(k + 2) % 3]);
            mesh.face_of[a as usize] = t as u32;
            if let Some(&(u, j)) = edge_owner.get(&(b, a)) {
                mesh.nbr[t][k] = u;
                mesh.nbr[u as usize][j] = t as u32;
            } else {
                edge_owner.insert((a, b), (t as u32, k));
            }
        }
    }
    mesh.flip_to_regular();
    // The hull's other vertices, then the inner points, in Hilbert order.
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for s in sites {
        for k in 0..2 {
            lo[k] = lo[k].min(s.p[k]);
            hi[k] = hi[k].max(s.p[k]);
        }
    }
    let span = (hi[0] - lo[0]).max(hi[1] - lo[1]);
    let scale = 65535.0 / span;
    let hilbert = |v: u32| {
        let q = |k: usize| (((p(v)[k] - lo[k]) * scale) as u32).min(65535);
        hilbert_index(q(0), q(1))
    };
    let mut inner: Vec<u32> = (0..n as u32).filter(|&v| !on_hull[v as usize]).collect();
    inner.sort_by_cached_key(|&v| (hilbert(v), v));
    let mut hint = 0u32;
    for v in boundary.into_iter().chain(inner) {
        let Some(at) = mesh.locate(p(v), hint) else {
            return Err(Error::Triangulation(format!(
                "weighted point {v} fell outside the hull"
            )));
        };
        let t = match at {
            Location::Face(t) | Location::Edge(t, _) => t,
        };
        let [a, b, c] = mesh.corners(t);
        hint = t;
        if power(a, b, c, sites[v as usize]) < 0 {
            mesh.hidden[v as usize] = true;
            continue;
        }
        let around = mesh.insert(v, at);
        hint = around[0];
        mesh.regularize(v, around);
        if !mesh.alive[hint as usize] {
            hint = mesh.face_of[v as usize];
        }
    }
    if !mesh.is_regular() {
        return Err(Error::Triangulation(
            "the weighted triangulation is not regular after its flips".into(),
        ));
    }
    let triangles = (0..mesh.tri.len())
        .filter(|&t| mesh.alive[t])
        .map(|t| mesh.tri[t])
        .collect();
    Ok(Some((mesh.hidden, triangles)))
}

/// The 1-D (or 0-D) regular triangulation of sites on one line: sorted along it, the lower
/// chain of their lifts; the points strictly above it are hidden.
fn collinear(
    points: &[[f64; 2]],
    weights: &[f64],
    reps: &[u32],
    sites: &[Site],
    duplicate_groups: Vec<Vec<u32>>,
) -> Triangulation {
    let mut order: Vec<usize> = (0..sites.len()).collect();
    order.sort_unstable_by(|&a, &b| {
        let (p, q) = (sites[a].p, sites[b].p);
        p[0].total_cmp(&q[0]).then(p[1].total_cmp(&q[1]))
    });
    let mut kept: Vec<usize> = Vec::new();
    let mut hidden: Vec<u32> = Vec::new();
    for &v in &order {
        while kept.len() >= 2 {
            let (a, mid) = (kept[kept.len() - 2], kept[kept.len() - 1]);
            if power_on_line(sites[a], sites[v], sites[mid]) < 0 {
                hidden.push(reps[mid]);
                kept.pop();
            } else {
                break;
            }
        }
        kept.push(v);
    }
    hidden.sort_unstable();
    let vertices: Vec<[f64; 2]> = kept.iter().map(|&v| sites[v].p).collect();
    let vertex_input: Vec<u32> = kept.iter().map(|&v| reps[v]).collect();
    Triangulation::along_a_line(vertices, vertex_input, points.len(), duplicate_groups)
        .with_weights(weights, hidden)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::generate;

    /// The regular triangulation by its definition: a triangle of sites stands when no
    /// other site conflicts with it (general position), and a site is hidden when it lies in
    /// no such triangle's vertex set.
    fn brute_force(sites: &[Site]) -> (Vec<[u32; 3]>, Vec<bool>) {
        let n = sites.len() as u32;
        let mut out = Vec::new();
        for a in 0..n {
            for b in a + 1..n {
                for c in a + 1..n {
                    if c == b {
                        continue;
                    }
                    let (sa, sb, sc) = (sites[a as usize], sites[b as usize], sites[c as usize]);
                    if orient(sa.p, sb.p, sc.p) <= 0.0 {
                        continue;
                    }
                    if (0..n)
                        .filter(|&d| d != a && d != b && d != c)
                        .all(|d| power(sa, sb, sc, sites[d as usize]) < 0)
                    {
                        out.push(start([a, b, c]));
                    }
                }
            }
        }
        out.sort_unstable();
        let mut used = vec![false; n as usize];
        for t in &out {
            for &v in t {
                used[v as usize] = true;
            }
        }
        (out, used.into_iter().map(|u| !u).collect())
    }

    fn start([a, b, c]: [u32; 3]) -> [u32; 3] {
        super::super::build::start_at_smallest([a, b, c])
    }

    fn ours(sites: &[Site]) -> (Vec<[u32; 3]>, Vec<bool>) {
        let (hidden, triangles) = regular(sites).unwrap().unwrap();
        let mut t: Vec<[u32; 3]> = triangles.into_iter().map(start).collect();
        t.sort_unstable();
        (t, hidden)
    }

    /// A small xorshift for the weights: the same sequence everywhere.
    fn unit_values(seed: u64) -> impl FnMut() -> f64 {
        let mut r = seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1;
        move || {
            r ^= r << 13;
            r ^= r >> 7;
            r ^= r << 17;
            (r % 1_000_000) as f64 / 1_000_000.0
        }
    }

    #[test]
    fn random_weights_give_the_lower_hull() {
        let mut hidden = 0;
        for seed in 0..120u64 {
            let n = 4 + (seed as usize * 7) % 60;
            let offset = if seed % 3 == 0 { 1e6 } else { 0.0 };
            let mut next = unit_values(seed);
            let spacing = 1.0 / n as f64;
            let sites: Vec<Site> = generate::uniform(n, seed)
                .into_iter()
                .map(|[x, y]| {
                    let w = match seed % 4 {
                        // About the squared spacing, some negative: many points hidden.
                        0 | 1 => 4.0 * spacing * (next() - 0.3),
                        // Mixed radii: a few big discs over many tiny points.
                        2 => {
                            if next() < 0.15 {
                                30.0 * spacing
                            } else {
                                0.0
                            }
                        }
                        _ => -2.0 * next(),
                    };
                    Site {
                        p: [x + offset, y + offset],
                        w,
                    }
                })
                .collect();
            let (want, want_hidden) = brute_force(&sites);
            let (got, got_hidden) = ours(&sites);
            assert_eq!(got, want, "seed {seed}");
            assert_eq!(got_hidden, want_hidden, "seed {seed}");
            hidden += got_hidden.iter().filter(|&&h| h).count();
        }
        assert!(
            hidden > 300,
            "too few hidden points to test hiding: {hidden}"
        );
    }

    #[test]
    fn equal_weights_give_the_delaunay_triangulation_even_on_a_grid() {
        let mut grid = Vec::new();
        for i in 0..9 {
            for j in 0..7 {
                grid.push([i as f64, j as f64]);
            }
        }
        for points in [grid, generate::uniform(500, 3)] {
            let delaunay = Triangulation::new(&points).unwrap();
            let w = vec![0.25; points.len()];
            let regular = Triangulation::weighted(&points, &w).unwrap();
            let mut a = delaunay.input_triangles().to_vec();
            let mut b = regular.input_triangles().to_vec();
            a.sort_unstable();
            b.sort_unstable();
            assert_eq!(a, b);
            assert!(regular.hidden_vertices().is_empty());
        }
    }

    #[test]
    fn hull_edges_hide_points_above_their_chain_and_duplicates_keep_the_heaviest() {
        // (1, 0) on the bottom edge, light: above the chain of (0, 0) and (2, 0).
        let points = [[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [1.0, 2.0], [1.0, 0.0]];
        let t = Triangulation::weighted(&points, &[1.0, -0.5, 1.0, 0.0, -1.0]).unwrap();
        assert_eq!(t.hidden_vertices(), &[1]);
        assert_eq!(t.duplicate_groups(), &[vec![1, 4]]);
        assert_eq!(t.triangles().len(), 1);
        // Heavier, it stands.
        let t = Triangulation::weighted(&points, &[0.0, 0.5, 0.0, 0.0, 0.7]).unwrap();
        assert!(t.hidden_vertices().is_empty());
        assert_eq!(t.duplicate_groups(), &[vec![4, 1]]);
        assert_eq!(t.triangles().len(), 2);
        // On a line: the lower chain.
        let line = [[0.0, 0.0], [1.0, 1.0], [2.0, 2.0], [3.0, 3.0]];
        let t = Triangulation::weighted(&line, &[0.0, -5.0, 0.0, 0.0]).unwrap();
        assert_eq!((t.hidden_vertices(), t.edges().len()), (&[1u32][..], 2));
    }
}
