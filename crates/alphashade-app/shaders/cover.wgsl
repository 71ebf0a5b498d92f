// cover: the compute half of the app's drawing — interior triangles and points marked in a
// per-pixel coverage buffer, one thread per simplex, instead of rasterized one primitive at
// a time. At a few pixels per triangle a rasterizer's per-triangle setup dominates (lavapipe:
// ~0.6 µs per triangle, 230 ms for the 400k triangles of 200k points); a thread testing the
// pixel centres of its triangle's bounding box is a handful of multiply-adds. The rule is
// the rasterizer's: a pixel belongs to a triangle when its centre does (edges inclusive, so
// neighbours leave no cracks). The boundary and singular edges are marked the same way, one
// thread per edge stepping along its pixels: drawn as lines they cost a vertex pair for
// every edge of the triangulation (hidden ones collapsed), which on lavapipe was more than
// the rest of the frame's shape. draw.wgsl's `composite` paints the marked pixels.
// The view, the class codes and the coverage bits are canvas.wgsl's (put in front).
#import canvas

const WORKGROUP = 256u;
// Pixel coordinates up to which f32 still tells pixels apart.
const FAR = 16777216.0;

struct Counts {
    triangles: u32,
    vertices: u32,
    grid_width: u32, // workgroups per row of a 2-D dispatch
    edges: u32,
}

@group(0) @binding(0) var<uniform> view: View;
@group(0) @binding(1) var<storage, read> positions: array<vec2<f32>>;
@group(0) @binding(2) var<storage, read> triangles: array<u32>;
@group(0) @binding(3) var<storage, read> triangle_class: array<u32>;
@group(0) @binding(4) var<storage, read> vertex_class: array<u32>;
@group(0) @binding(5) var<storage, read_write> coverage: array<atomic<u32>>;
@group(0) @binding(6) var<uniform> counts: Counts;
@group(0) @binding(7) var<storage, read> edges: array<u32>; // two ends an edge
@group(0) @binding(8) var<storage, read> edge_class: array<u32>;

// A vertex in pixels of the coverage buffer (y down, like the screen).
fn pixel(v: u32) -> vec2<f32> {
    let clip = positions[v] * view.scale + view.offset;
    return vec2<f32>((clip.x * 0.5 + 0.5) * f32(view.size.x), (0.5 - clip.y * 0.5) * f32(view.size.y));
}

fn cross2(u: vec2<f32>, v: vec2<f32>) -> f32 {
    return u.x * v.y - u.y * v.x;
}

@compute @workgroup_size(256)
fn cover_triangles(@builtin(workgroup_id) wid: vec3<u32>, @builtin(local_invocation_index) lid: u32) {
    let t = (wid.x + wid.y * counts.grid_width) * WORKGROUP + lid;
    if (t >= counts.triangles || triangle_class[t] != INTERIOR) {
        return;
    }
    let a = pixel(triangles[3u * t]);
    let b = pixel(triangles[3u * t + 1u]);
    let c = pixel(triangles[3u * t + 2u]);
    // Pixel centres x + 0.5 inside the bounding box, clipped to the buffer.
    let lo = max(ceil(min(a, min(b, c)) - 0.5), vec2<f32>(0.0));
    let hi = min(floor(max(a, max(b, c)) - 0.5), vec2<f32>(view.size) - 1.0);
    if (!(lo.x <= hi.x && lo.y <= hi.y)) {
        return; // outside the canvas, or not finite (a zoom beyond f32)
    }
    let area = cross2(b - a, c - a);
    if (area == 0.0) {
        return;
    }
    let s = sign(area);
    for (var y = i32(lo.y); y <= i32(hi.y); y++) {
        for (var x = i32(lo.x); x <= i32(hi.x); x++) {
            let p = vec2<f32>(f32(x) + 0.5, f32(y) + 0.5);
            if (s * cross2(b - a, p - a) >= 0.0 && s * cross2(c - b, p - b) >= 0.0 && s * cross2(a - c, p - c) >= 0.0) {
                atomicOr(&coverage[u32(y) * view.size.x + u32(x)], FILL_BIT);
            }
        }
    }
}

@compute @workgroup_size(256)
fn cover_points(@builtin(workgroup_id) wid: vec3<u32>, @builtin(local_invocation_index) lid: u32) {
    let v = (wid.x + wid.y * counts.grid_width) * WORKGROUP + lid;
    if (v >= counts.vertices) {
        return;
    }
    let singular = vertex_class[v] == SINGULAR;
    if (!singular && (view.layers & 4u) == 0u) {
        return;
    }
    let p = floor(pixel(v));
    if (p.x < 0.0 || p.y < 0.0 || p.x >= f32(view.size.x) || p.y >= f32(view.size.y)) {
        return;
    }
    atomicOr(&coverage[u32(p.y) * view.size.x + u32(p.x)], select(POINT_BIT, SINGULAR_BIT, singular));
}

// The part of segment a → b inside the buffer's pixel box (Liang–Barsky): the parameters
// (t0, t1) of its ends, t0 > t1 when nothing of it is inside.
fn clip(a: vec2<f32>, b: vec2<f32>) -> vec2<f32> {
    let d = b - a;
    let hi = vec2<f32>(view.size);
    var t = vec2<f32>(0.0, 1.0);
    for (var axis = 0u; axis < 2u; axis++) {
        if (d[axis] == 0.0) {
            if (a[axis] < 0.0 || a[axis] >= hi[axis]) {
                return vec2<f32>(1.0, 0.0);
            }
        } else {
            let enter = (0.0 - a[axis]) / d[axis];
            let leave = (hi[axis] - a[axis]) / d[axis];
            t = vec2<f32>(max(t.x, min(enter, leave)), min(t.y, max(enter, leave)));
        }
    }
    return t;
}

@compute @workgroup_size(256)
fn cover_edges(@builtin(workgroup_id) wid: vec3<u32>, @builtin(local_invocation_index) lid: u32) {
    let e = (wid.x + wid.y * counts.grid_width) * WORKGROUP + lid;
    if (e >= counts.edges) {
        return;
    }
    let kind = edge_class[e];
    var bit = 0u;
    if (kind == SINGULAR) {
        bit = SINGULAR_EDGE_BIT;
    } else if (kind == REGULAR && (view.layers & 2u) != 0u) {
        bit = BOUNDARY_BIT;
    } else {
        return;
    }
    let a = pixel(edges[2u * e]);
    let b = pixel(edges[2u * e + 1u]);
    // Ends beyond 2^24 pixels (a zoom where f32 has no pixel precision left) or not finite:
    // not drawn, rather than clipped wrongly or stepped forever. (NaN fails every test.)
    if (!(all(abs(a) <= vec2<f32>(FAR)) && all(abs(b) <= vec2<f32>(FAR)))) {
        return;
    }
    let t = clip(a, b);
    if (!(t.x <= t.y)) {
        return;
    }
    let start = a + (b - a) * t.x;
    let end = a + (b - a) * t.y;
    // One step a pixel along the longer axis (a DDA), both ends included; the clipped
    // segment is inside the canvas, so at most its width plus height.
    let length = ceil(max(abs(end.x - start.x), abs(end.y - start.y)));
    let steps = u32(min(length, f32(view.size.x + view.size.y)));
    let step = (end - start) / f32(max(steps, 1u));
    let last = vec2<f32>(view.size) - 1.0;
    for (var i = 0u; i <= steps; i++) {
        let p = clamp(floor(start + step * f32(i)), vec2<f32>(0.0), last);
        atomicOr(&coverage[u32(p.y) * view.size.x + u32(p.x)], bit);
    }
}
