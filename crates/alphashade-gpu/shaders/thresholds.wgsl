// thresholds: the α value (a squared radius) of every triangle and edge.
// CPU mirror: alphashade-core `filtration::{triangle_values, edge_values}` — keep the
// arithmetic line for line the same (same operations, same order) so that an adapter without
// contraction (lavapipe) gives bit-identical values.
//
// `real` and the refinement thresholds come from the precision tier's prelude
// (`shared/real_f64.wgsl`, `shared/real_f32.wgsl`). A value whose determinant or Gabriel dot
// product is ill-conditioned is flagged; the CPU recomputes exactly those.
//
// Arrays larger than one storage binding are walked in windows: each dispatch binds one
// window of every per-element array (indices here are within the window), while the points
// and, for the edges, the triangle values are read at random: bound whole, in up to two
// bindings each.
#import precision
#import classes

const WORKGROUP = 256u;

struct Params {
    count: u32,
    grid_width: u32,
    points_split: u32, // points below this are in `points`, the rest in `points_high`
    values_split: u32, // the same for the triangle values the edges read
}

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<storage, read> points: array<vec2<real>>;
@group(0) @binding(2) var<storage, read> triangles: array<u32>;      // 3 per triangle, CCW
@group(0) @binding(4) var<storage, read> edge_triangles: array<u32>; // 2 per edge, NONE = outer
@group(0) @binding(5) var<storage, read_write> triangle_value: array<real>;
@group(0) @binding(6) var<storage, read_write> edge_value: array<real>;
@group(0) @binding(7) var<storage, read_write> flags: array<u32>;    // 1: refine on the CPU
@group(0) @binding(8) var<storage, read> edge_corners: array<u32>;   // 4 per edge: its ends,
                                                                     // then the corner opposite
                                                                     // it on each side (NONE)
@group(0) @binding(9) var<storage, read> points_high: array<vec2<real>>;
@group(0) @binding(10) var<storage, read> values: array<real>;       // the triangle values,
@group(0) @binding(11) var<storage, read> values_high: array<real>;  // read by the edges

// The arrays read at random may take two bindings (twice the points one binding holds): the
// host binds their halves, or the same whole array twice with the split at its end.
fn point(i: u32) -> vec2<real> {
    if (i < params.points_split) {
        return points[i];
    }
    return points_high[i - params.points_split];
}

fn value_of(t: u32) -> real {
    if (t < params.values_split) {
        return values[t];
    }
    return values_high[t - params.values_split];
}

fn element(wid: vec3<u32>, lid: u32) -> u32 {
    // 2-D dispatch: more than 65 535 workgroups are laid out in rows of grid_width.
    return (wid.x + wid.y * params.grid_width) * WORKGROUP + lid;
}

fn squared_distance(p: vec2<real>, q: vec2<real>) -> real {
    let dx = q.x - p.x;
    let dy = q.y - p.y;
    return dx * dx + dy * dy;
}

@compute @workgroup_size(256)
fn triangle_thresholds(@builtin(workgroup_id) wid: vec3<u32>, @builtin(local_invocation_index) lid: u32) {
    let t = element(wid, lid);
    if (t >= params.count) {
        return;
    }
    let a = point(triangles[3u * t]);
    let b = point(triangles[3u * t + 1u]);
    let c = point(triangles[3u * t + 2u]);
    let ux = b.x - a.x;
    let uy = b.y - a.y;
    let vx = c.x - a.x;
    let vy = c.y - a.y;
    let l = ux * vy;
    let r = uy * vx;
    let det = l - r;
    let refine = abs(det) < real(ILL_CONDITIONED_RATIO) * (abs(l) + abs(r))
        || abs(det) < real(INPUT_ROUNDING) * (abs(ux) + abs(uy) + abs(vx) + abs(vy));
    let ab = squared_distance(a, b);
    let bc = squared_distance(b, c);
    let ca = squared_distance(c, a);
    let two_d = real(2.0) * det;
    triangle_value[t] = (ab * bc / two_d) * (ca / two_d);
    flags[t] = select(0u, 1u, refine);
}

@compute @workgroup_size(256)
fn edge_thresholds(@builtin(workgroup_id) wid: vec3<u32>, @builtin(local_invocation_index) lid: u32) {
    let e = element(wid, lid);
    if (e >= params.count) {
        return;
    }
    let a = point(edge_corners[4u * e]);
    let b = point(edge_corners[4u * e + 1u]);
    var attached = false;
    var value = real(0.0);
    var refine = false;
    for (var side = 0u; side < 2u; side++) {
        let t = edge_triangles[2u * e + side];
        if (t == NONE) {
            continue;
        }
        let c = point(edge_corners[4u * e + 2u + side]);
        let px = a.x - c.x;
        let py = a.y - c.y;
        let qx = b.x - c.x;
        let qy = b.y - c.y;
        let s = px * qx;
        let u = py * qy;
        let dot = s + u;
        if (abs(dot) < real(ILL_CONDITIONED_RATIO) * (abs(s) + abs(u))) {
            refine = true;
        } else if (dot < real(0.0)) {
            let v = value_of(t);
            value = select(v, min(value, v), attached);
            attached = true;
        }
    }
    if (!attached) {
        value = squared_distance(a, b) / real(4.0);
    }
    edge_value[e] = value;
    flags[e] = select(0u, 1u, refine);
}
