//! The Delaunay triangulation built in vertical strips side by side, then stitched.
//!
//! spade's bulk load is single-threaded and slows down per point as the triangulation
//! outgrows the caches (10M points in one piece took twice as long as in eight). So the
//! points are cut into strips by x, each strip is triangulated on its own (in parallel with
//! the `parallel` feature), and the seams are re-triangulated:
//!
//! - A strip's triangle is **final** when its closed circumdisk lies strictly inside the
//!   strip's x-range: no point of another strip can be in it, so the triangle is Delaunay
//!   for the whole set.
//! - The **seam** is everything else. Its points `S` are the corners of the non-final
//!   triangles, and its border is the set of final triangles' edges whose other side is
//!   non-final or outside the strip's hull. Every Delaunay triangle of the whole set that is
//!   not final has its corners in `S`, so the seam is tiled by the constrained Delaunay
//!   triangulation of `S` with the border edges as constraints: its triangles on the seam
//!   side of the border, found by a flood fill that does not cross a constraint.
//! - Every edge of the result is locally Delaunay (inside a strip or the seam by
//!   construction; across the border because a final triangle's open disk holds no point),
//!   so the result is a Delaunay triangulation of the whole set — with cocircular points,
//!   possibly another one than a single bulk load picks. `resolve_cocircular` then makes it
//!   the unique one of CGAL's perturbation, so the final triangulation does not depend on
//!   the strips.
//!
//! The final-triangle test is done in f64 with a generous margin; a triangle it cannot
//! decide (slivers, or sizes near the coordinates' rounding) counts as non-final, which only
//! moves work to the seam.

use spade::handles::FixedVertexHandle;
use spade::{ConstrainedDelaunayTriangulation, DelaunayTriangulation, Point2, Triangulation as _};

use super::{InputVertex, NONE};

/// A triangulation as spade leaves it, before edges and adjacency: unique vertices (each
/// with one of its input indices) and counter-clockwise triangles.
pub(super) struct Raw {
    pub vertices: Vec<[f64; 2]>,
    pub vertex_input: Vec<u32>,
    pub triangles: Vec<[u32; 3]>,
}

/// Why the strips could not be stitched (never expected; the caller falls back to one
/// bulk load).
#[derive(Debug)]
pub(super) struct StitchFailure(pub String);

/// One spade bulk load of every point.
pub(super) fn single(input: Vec<InputVertex>) -> Result<Raw, String> {
    let dt: DelaunayTriangulation<InputVertex> =
        DelaunayTriangulation::bulk_load(input).map_err(|e| format!("{e:?}"))?;
    let mut vertices = Vec::with_capacity(dt.num_vertices());
    let mut vertex_input = Vec::with_capacity(dt.num_vertices());
    for v in dt.vertices() {
        let p = v.position();
        vertices.push([p.x, p.y]);
        vertex_input.push(v.data().input);
    }
    let triangles = dt
        .inner_faces()
        .map(|f| f.vertices().map(|v| v.fix().index() as u32))
        .collect();
    Ok(Raw {
        vertices,
        vertex_input,
        triangles,
    })
}

/// The strips' boundaries: up to `strips - 1` increasing x values from a sample's
/// quantiles. Strip `i` holds the points with `cuts[i - 1] <= x < cuts[i]`, so equal
/// positions (and equal x) always share a strip.
fn cuts(input: &[InputVertex], strips: usize) -> Vec<f64> {
    let step = (input.len() / 65_536).max(1);
    let mut sample: Vec<f64> = input.iter().step_by(step).map(|v| v.position.x).collect();
    sample.sort_unstable_by(f64::total_cmp);
    let mut cuts: Vec<f64> = (1..strips)
        .map(|k| sample[k * sample.len() / strips])
        .collect();
    cuts.dedup();
    // A cut at the smallest x would leave the first strip empty.
    cuts.retain(|&c| c > sample[0]);
    cuts
}

/// What one strip contributes: its vertices (strip-local ids), its final triangles, which
/// of its vertices belong to the seam, and the border edges (directed with the final
/// triangle on their left).
struct Strip {
    vertices: Vec<InputVertex>,
    final_triangles: Vec<[u32; 3]>,
    in_seam: Vec<bool>,
    border: Vec<[u32; 2]>,
}

fn triangulate_strip(points: Vec<InputVertex>, x_range: (f64, f64)) -> Result<Strip, String> {
    if points.len() < 3 || all_collinear(&points) {
        // No triangles (and spade's bulk load is slow on a line): all of it is seam, one
        // vertex per position as a bulk load would keep (which input index stays does not
        // matter: duplicates get their group's smallest afterwards).
        let mut points = points;
        let key = |v: &InputVertex| {
            (
                (v.position.x + 0.0).to_bits(),
                (v.position.y + 0.0).to_bits(),
            )
        };
        points.sort_unstable_by_key(key);
        points.dedup_by_key(|v| key(v));
        return Ok(Strip {
            in_seam: vec![true; points.len()],
            vertices: points,
            final_triangles: Vec::new(),
            border: Vec::new(),
        });
    }
    let dt: DelaunayTriangulation<InputVertex> =
        DelaunayTriangulation::bulk_load(points).map_err(|e| format!("{e:?}"))?;
    let vertices: Vec<InputVertex> = dt.vertices().map(|v| *v.data()).collect();
    // Inner faces have ids 1..=n (0 is the outer face).
    let mut is_final = vec![false; dt.num_all_faces()];
    for f in dt.inner_faces() {
        let [a, b, c] = f.vertices().map(|v| v.data().position);
        is_final[f.fix().index()] = disk_inside(a, b, c, x_range);
    }
    let mut in_seam = vec![false; vertices.len()];
    let mut final_triangles = Vec::new();
    let mut border = Vec::new();
    for f in dt.inner_faces() {
        let corners = f.vertices().map(|v| v.fix().index() as u32);
        if !is_final[f.fix().index()] {
            for v in corners {
                in_seam[v as usize] = true;
            }
            continue;
        }
        final_triangles.push(corners);
        for e in f.adjacent_edges() {
            let other = e.rev().face().fix().index();
            if other == 0 || !is_final[other] {
                let (from, to) = (e.from().fix().index(), e.to().fix().index());
                in_seam[from] = true;
                in_seam[to] = true;
                border.push([from as u32, to as u32]);
            }
        }
    }
    Ok(Strip {
        vertices,
        final_triangles,
        in_seam,
        border,
    })
}

/// Whether the closed circumdisk of counter-clockwise `a b c` lies surely inside
/// `lo <= x < hi` — `false` when f64 cannot tell.
fn disk_inside(a: Point2<f64>, b: Point2<f64>, c: Point2<f64>, (lo, hi): (f64, f64)) -> bool {
    let (dx, dy, ex, ey) = (b.x - a.x, b.y - a.y, c.x - a.x, c.y - a.y);
    let (d2, e2) = (dx * dx + dy * dy, ex * ex + ey * ey);
    let f2 = (c.x - b.x).powi(2) + (c.y - b.y).powi(2);
    let det = dx * ey - dy * ex;
    // Angles at `a` under ~0.06° or edges near the coordinates' rounding: undecided.
    if det <= 1e-3 * (d2 * e2).sqrt() {
        return false;
    }
    let magnitude = [a, b, c]
        .iter()
        .fold(0.0f64, |m, p| m.max(p.x.abs()).max(p.y.abs()));
    let shortest = d2.min(e2).min(f2).sqrt();
    // The differences carry a rounding of ε·magnitude; through the solve (condition ≤ 1e3
    // by the test above) that moves the centre by at most ~1e4·ε·magnitude/shortest of r.
    let relative = 1e-9 + 1e4 * f64::EPSILON * magnitude / shortest;
    if relative >= 0.1 {
        return false;
    }
    let ux = (ey * d2 - dy * e2) / (2.0 * det);
    let uy = (dx * e2 - ex * d2) / (2.0 * det);
    let radius = (ux * ux + uy * uy).sqrt(); // no overflow: |coordinates| ≤ 2²⁰¹
    let centre = a.x + ux;
    let margin = radius * relative + 4.0 * f64::EPSILON * centre.abs();
    centre - radius - margin > lo && centre + radius + margin < hi
}

fn all_collinear(points: &[InputVertex]) -> bool {
    let p0 = points[0].position;
    let Some(p1) = points.iter().map(|v| v.position).find(|&p| p != p0) else {
        return true;
    };
    let c = |p: Point2<f64>| robust::Coord { x: p.x, y: p.y };
    points
        .iter()
        .all(|v| robust::orient2d(c(p0), c(p1), c(v.position)) == 0.0)
}

/// Triangulates `input` in `strips` strips and stitches them.
pub(super) fn in_strips(input: Vec<InputVertex>, strips: usize) -> Result<Raw, StitchFailure> {
    let cuts = cuts(&input, strips);
    let strip_of = |x: f64| cuts.partition_point(|&c| c <= x);
    let mut pieces: Vec<Vec<InputVertex>> = vec![Vec::new(); cuts.len() + 1];
    for v in input {
        pieces[strip_of(v.position.x)].push(v);
    }
    let ranges: Vec<(f64, f64)> = (0..pieces.len())
        .map(|i| {
            let lo = if i == 0 {
                f64::NEG_INFINITY
            } else {
                cuts[i - 1]
            };
            let hi = cuts.get(i).copied().unwrap_or(f64::INFINITY);
            (lo, hi)
        })
        .collect();
    let jobs: Vec<(Vec<InputVertex>, (f64, f64))> = pieces.into_iter().zip(ranges).collect();
    let strips: Vec<Strip> =
        crate::parallel::map_items(jobs, |(points, range)| triangulate_strip(points, range))
            .into_iter()
            .collect::<Result<_, String>>()
            .map_err(StitchFailure)?;

    // Global ids: the strips' vertices one after another.
    let mut offsets = Vec::with_capacity(strips.len());
    let mut total = 0u32;
    for s in &strips {
        offsets.push(total);
        total += s.vertices.len() as u32;
    }
    let mut vertices = Vec::with_capacity(total as usize);
    let mut vertex_input = Vec::with_capacity(total as usize);
    let mut triangles = Vec::new();
    let mut seam = Vec::new();
    let mut border = Vec::new();
    for (s, &offset) in strips.iter().zip(&offsets) {
        for (local, v) in s.vertices.iter().enumerate() {
            vertices.push([v.position.x, v.position.y]);
            vertex_input.push(v.input);
            if s.in_seam[local] {
                // A seam vertex carries its id in the whole triangulation.
                seam.push(InputVertex {
                    position: v.position,
                    input: offset + local as u32,
                });
            }
        }
        triangles.extend(s.final_triangles.iter().map(|t| t.map(|v| v + offset)));
        border.extend(s.border.iter().map(|e| e.map(|v| v + offset)));
    }
    drop(strips);

    // Seam-local ids of the border's ends.
    let mut seam_id = vec![NONE; total as usize];
    for (i, v) in seam.iter().enumerate() {
        seam_id[v.input as usize] = i as u32;
    }
    let constraints: Vec<[usize; 2]> = border
        .iter()
        .map(|e| e.map(|v| seam_id[v as usize] as usize))
        .collect();
    let seam_len = seam.len();
    let mut conflicts = 0usize;
    let cdt: ConstrainedDelaunayTriangulation<InputVertex> =
        ConstrainedDelaunayTriangulation::try_bulk_load_cdt(seam, constraints, |_| conflicts += 1)
            .map_err(|e| StitchFailure(format!("seam: {e:?}")))?;
    if conflicts > 0 || cdt.num_vertices() != seam_len {
        return Err(StitchFailure(format!(
            "seam: {conflicts} crossing border edges, {} of {seam_len} vertices kept",
            cdt.num_vertices()
        )));
    }

    // The seam's triangles: everything when no triangle was final, else the flood fill
    // from the seam side of every border edge, never across a constraint.
    let mut taken = vec![border.is_empty(); cdt.num_all_faces()];
    taken[0] = false; // the outer face
    let mut stack = Vec::new();
    for &[a, b] in &border {
        let (a, b) = (seam_id[a as usize] as usize, seam_id[b as usize] as usize);
        let edge = cdt
            .get_edge_from_neighbors(
                FixedVertexHandle::from_index(b),
                FixedVertexHandle::from_index(a),
            )
            .ok_or_else(|| StitchFailure("seam: a border edge is missing".into()))?;
        if let Some(face) = edge.face().as_inner() {
            if !taken[face.fix().index()] {
                taken[face.fix().index()] = true;
                stack.push(face.fix());
            }
        }
    }
    while let Some(face) = stack.pop() {
        for e in cdt.face(face).adjacent_edges() {
            if e.is_constraint_edge() {
                continue;
            }
            if let Some(next) = e.rev().face().as_inner() {
                if !taken[next.fix().index()] {
                    taken[next.fix().index()] = true;
                    stack.push(next.fix());
                }
            }
        }
    }
    for f in cdt.inner_faces() {
        if taken[f.fix().index()] {
            triangles.push(f.vertices().map(|v| v.data().input));
        }
    }
    Ok(Raw {
        vertices,
        vertex_input,
        triangles,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn vertices(points: &[[f64; 2]]) -> Vec<InputVertex> {
        points
            .iter()
            .enumerate()
            .map(|(i, p)| InputVertex {
                position: Point2::new(p[0], p[1]),
                input: i as u32,
            })
            .collect()
    }

    #[test]
    fn most_of_a_strip_is_final_and_the_border_closes() {
        let points: Vec<[f64; 2]> = crate::generate::uniform(40_000, 1)
            .into_iter()
            .filter(|p| (0.25..0.5).contains(&p[0]))
            .collect();
        let strip = triangulate_strip(vertices(&points), (0.25, 0.5)).unwrap();
        let all = 2 * points.len(); // about 2n triangles
        assert!(
            strip.final_triangles.len() > all * 8 / 10,
            "{}",
            strip.final_triangles.len()
        );
        // The border is closed: every vertex has as many border edges in as out.
        let mut balance = vec![0i32; points.len()];
        for &[a, b] in &strip.border {
            balance[a as usize] += 1;
            balance[b as usize] -= 1;
        }
        assert!(balance.iter().all(|&d| d == 0));
        assert!(strip.border.iter().all(|e| strip.in_seam[e[0] as usize]));
    }

    #[test]
    fn the_disk_test_is_conservative() {
        let p = |x, y| Point2::new(x, y);
        // Circumcircle of the unit right triangle: centre (0.5, 0.5), radius √2/2.
        let (a, b, c) = (p(0.0, 0.0), p(1.0, 0.0), p(0.0, 1.0));
        let r = 0.5f64.sqrt();
        assert!(disk_inside(a, b, c, (0.5 - r - 1e-6, 0.5 + r + 1e-6)));
        assert!(!disk_inside(a, b, c, (0.5 - r + 1e-6, 10.0)));
        assert!(!disk_inside(a, b, c, (-10.0, 0.5 + r - 1e-6)));
        // A sliver is never decided.
        assert!(!disk_inside(a, b, p(0.5, 1e-9), (-1e9, 1e9)));
        // Clockwise (never given) is not final either.
        assert!(!disk_inside(a, c, b, (-1e9, 1e9)));
    }
}
