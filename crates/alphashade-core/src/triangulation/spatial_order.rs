//! The spatial order: vertices renumbered along a Hilbert curve and triangles sorted, so
//! that every later pass walks memory mostly in order.

use super::build::start_at_smallest;
use crate::parallel;

/// Renumbers vertices along a Hilbert curve (ties by position, so the order depends on the
/// points alone), renames the triangles' corners, starts each triangle at its smallest
/// corner and sorts the triangles by that corner then the next.
pub(super) fn spatial_order(
    vertices: Vec<[f64; 2]>,
    vertex_input: &[u32],
    triangles: Vec<[u32; 3]>,
) -> (Vec<[f64; 2]>, Vec<u32>, Vec<[u32; 3]>) {
    let n = vertices.len();
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in &vertices {
        for k in 0..2 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    let span = (hi[0] - lo[0]).max(hi[1] - lo[1]);
    let scale = if span > 0.0 { 65535.0 / span } else { 0.0 };
    let mut keyed: Vec<u64> = parallel::map_indices(n, |v| {
        let p = vertices[v];
        let q = |k: usize| (((p[k] - lo[k]) * scale) as u32).min(65535);
        (hilbert_index(q(0), q(1)) << 32) | v as u64
    });
    parallel::sort_by_key(&mut keyed, |&k| k);
    let mut begin = 0;
    while begin < keyed.len() {
        let cell = keyed[begin] >> 32;
        let mut end = begin + 1;
        while end < keyed.len() && keyed[end] >> 32 == cell {
            end += 1;
        }
        if end - begin > 1 {
            keyed[begin..end].sort_unstable_by(|&a, &b| {
                let (p, q) = (
                    vertices[(a & 0xffff_ffff) as usize],
                    vertices[(b & 0xffff_ffff) as usize],
                );
                p[0].total_cmp(&q[0]).then(p[1].total_cmp(&q[1]))
            });
        }
        begin = end;
    }
    let old_vertex = |new: usize| (keyed[new] & 0xffff_ffff) as usize;
    let mut vertex_new = vec![0u32; n];
    for new in 0..n {
        vertex_new[old_vertex(new)] = new as u32;
    }
    let new_vertices = parallel::map_indices(n, |new| vertices[old_vertex(new)]);
    let new_input = parallel::map_indices(n, |new| vertex_input[old_vertex(new)]);
    drop(keyed);
    let renamed = parallel::map_indices(triangles.len(), |t| {
        start_at_smallest(triangles[t].map(|v| vertex_new[v as usize]))
    });
    drop(triangles);
    let (tri_old, _) = order_by(
        n,
        &parallel::map_indices(renamed.len(), |t| [renamed[t][0], renamed[t][1]]),
    );
    let sorted = parallel::map_indices(tri_old.len(), |new| renamed[tri_old[new] as usize]);
    (new_vertices, new_input, sorted)
}

/// The position of `(x, y)` on the Hilbert curve filling the 2¹⁶ × 2¹⁶ grid.
pub(super) fn hilbert_index(mut x: u32, mut y: u32) -> u64 {
    let n: u32 = 1 << 16;
    let mut d = 0u64;
    let mut s = n / 2;
    while s > 0 {
        let rx = u32::from(x & s > 0);
        let ry = u32::from(y & s > 0);
        d += (s as u64) * (s as u64) * u64::from((3 * rx) ^ ry);
        if ry == 0 {
            if rx == 1 {
                x = n - 1 - x;
                y = n - 1 - y;
            }
            std::mem::swap(&mut x, &mut y);
        }
        s /= 2;
    }
    d
}

/// The order of items by `keys` (vertex ids `[first, second]`, distinct pairs), as
/// `(old id of each new position, new id of each old item)`. A counting sort on the first
/// key, then the few items of each bucket by the second: linear, where a comparison sort of
/// millions of keys was the most expensive step of the renumbering.
pub(super) fn order_by(vertices: usize, keys: &[[u32; 2]]) -> (Vec<u32>, Vec<u32>) {
    let mut start = vec![0u32; vertices + 1];
    for k in keys {
        start[k[0] as usize + 1] += 1;
    }
    for i in 0..vertices {
        start[i + 1] += start[i];
    }
    let bucket_ends = start[1..].to_vec();
    let mut old_of = vec![0u32; keys.len()];
    for (old, k) in keys.iter().enumerate() {
        old_of[start[k[0] as usize] as usize] = old as u32;
        start[k[0] as usize] += 1;
    }
    let mut begin = 0;
    for &end in &bucket_ends {
        old_of[begin..end as usize].sort_unstable_by_key(|&old| keys[old as usize][1]);
        begin = end as usize;
    }
    let mut new_of = vec![0u32; keys.len()];
    for (new, &old) in old_of.iter().enumerate() {
        new_of[old as usize] = new as u32;
    }
    (old_of, new_of)
}
