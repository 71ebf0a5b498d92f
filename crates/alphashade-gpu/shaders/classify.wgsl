// classify: CGAL's classification of every simplex at one α (class codes: 0 EXTERIOR,
// 1 SINGULAR, 2 REGULAR, 3 INTERIOR). CPU mirror: alphashade-core `classification`.
// Three independent entry points (the edges decide their triangles from the values).
// Arrays larger than one storage binding are walked in windows (indices here are within the
// window); only the triangle values, which the edges read at random, are bound whole for
// them, in up to two bindings.
#import precision
#import classes

const WORKGROUP = 256u;

struct Params {
    squared_radius: real,
    count: u32,
    grid_width: u32,
    general: u32,      // 1: GENERAL mode, 0: REGULARIZED
    values_split: u32, // the edges: triangle values below this in `triangle_value`, the
                       // rest in `triangle_value_high` (two bindings when one is too small)
    weighted: u32,     // 1: the vertices have values of their own in `vertex_own`; 0: all 0
}

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<storage, read> triangle_value: array<real>;
@group(0) @binding(2) var<storage, read> edge_value: array<real>;
@group(0) @binding(3) var<storage, read> edge_triangles: array<u32>;
@group(0) @binding(4) var<storage, read> vertex_first: array<real>; // smallest triangle value
@group(0) @binding(5) var<storage, read> vertex_last: array<real>;  // largest; +inf on the hull
@group(0) @binding(6) var<storage, read_write> triangle_class: array<u32>;
@group(0) @binding(7) var<storage, read_write> edge_class: array<u32>;
@group(0) @binding(8) var<storage, read_write> vertex_class: array<u32>;
@group(0) @binding(9) var<storage, read> triangle_value_high: array<real>;
@group(0) @binding(10) var<storage, read> vertex_own: array<real>; // weighted: −w, or later

fn element(wid: vec3<u32>, lid: u32) -> u32 {
    return (wid.x + wid.y * params.grid_width) * WORKGROUP + lid;
}

@compute @workgroup_size(256)
fn classify_triangles(@builtin(workgroup_id) wid: vec3<u32>, @builtin(local_invocation_index) lid: u32) {
    let t = element(wid, lid);
    if (t >= params.count) {
        return;
    }
    triangle_class[t] = select(EXTERIOR, INTERIOR, triangle_value[t] <= params.squared_radius);
}

// Decided from the triangle's value, as classify_triangles does, rather than read from its
// class: the edges need no triangle pass before them (a host asking only for the boundary
// skips it).
fn is_interior(t: u32) -> u32 {
    if (t == NONE) {
        return 0u;
    }
    var value: real;
    if (t < params.values_split) {
        value = triangle_value[t];
    } else {
        value = triangle_value_high[t - params.values_split];
    }
    return select(0u, 1u, value <= params.squared_radius);
}

@compute @workgroup_size(256)
fn classify_edges(@builtin(workgroup_id) wid: vec3<u32>, @builtin(local_invocation_index) lid: u32) {
    let e = element(wid, lid);
    if (e >= params.count) {
        return;
    }
    let interior = is_interior(edge_triangles[2u * e]) + is_interior(edge_triangles[2u * e + 1u]);
    var kind = EXTERIOR;
    if (interior == 2u) {
        kind = INTERIOR;
    } else if (interior == 1u) {
        kind = REGULAR;
    } else if (params.general == 1u && edge_value[e] <= params.squared_radius) {
        kind = SINGULAR;
    }
    edge_class[e] = kind;
}

@compute @workgroup_size(256)
fn classify_vertices(@builtin(workgroup_id) wid: vec3<u32>, @builtin(local_invocation_index) lid: u32) {
    let v = element(wid, lid);
    if (v >= params.count) {
        return;
    }
    var kind = INTERIOR;
    if (vertex_first[v] > params.squared_radius) {
        // In the complex from its own value on (0 unweighted: a negative α has none).
        var own = real(0.0);
        if (params.weighted == 1u) {
            own = vertex_own[v];
        }
        kind = select(EXTERIOR, SINGULAR, params.general == 1u && own <= params.squared_radius);
    } else if (vertex_last[v] > params.squared_radius) {
        kind = REGULAR;
    }
    vertex_class[v] = kind;
}
