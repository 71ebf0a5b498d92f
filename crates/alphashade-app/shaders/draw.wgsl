// draw: the α-shape drawn straight from the resident buffers (the app's paint callback).
// The fill, the boundary and singular edges and the points come from cover.wgsl's
// per-pixel coverage (`composite`, one full-screen triangle). The whole triangulation
// (grey, under the fill, off by default) is lines, by vertex pulling: no vertex buffers,
// each vertex reads its edge and its end's position.
// The view, the class codes and the coverage bits are canvas.wgsl's (put in front).
#import canvas

@group(0) @binding(0) var<uniform> view: View;
@group(0) @binding(1) var<storage, read> positions: array<vec2<f32>>;
@group(0) @binding(2) var<storage, read> edges: array<u32>;
@group(0) @binding(3) var<storage, read> coverage: array<u32>;

struct Out {
    @builtin(position) position: vec4<f32>,
    @location(0) @interpolate(flat) colour: vec4<f32>,
}

// Premultiplied colours (egui blends premultiplied alpha).
const FILL = vec4<f32>(0.290, 0.565, 0.851, 1.0) * 0.55;
const BOUNDARY = vec4<f32>(0.114, 0.310, 0.569, 1.0);
const SINGULAR_COLOUR = vec4<f32>(0.851, 0.325, 0.310, 1.0);
const MESH = vec4<f32>(0.78, 0.78, 0.78, 1.0);
const POINT = vec4<f32>(0.2, 0.2, 0.2, 1.0);
const WHITE = vec4<f32>(1.0);

fn at(v: u32, colour: vec4<f32>) -> Out {
    return Out(vec4<f32>(positions[v] * view.scale + view.offset, 0.0, 1.0), colour);
}

struct Quad {
    @builtin(position) position: vec4<f32>,
    // 0..1 across the canvas, y down.
    @location(0) uv: vec2<f32>,
}

// One triangle over the whole canvas (vertex indices 0, 1, 2).
@vertex
fn composite_vertex(@builtin(vertex_index) i: u32) -> Quad {
    let uv = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    return Quad(vec4<f32>(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0, 0.0, 1.0), uv);
}

// The covered pixels: edges over vertices over the fill, singular over regular, all over
// the canvas' white, painted here so each pixel is shaded once — unless the triangulation
// is shown, whose grey lines are drawn first (on a white rectangle of egui's) and show
// through the fill.
@fragment
fn composite_fragment(in: Quad) -> @location(0) vec4<f32> {
    let x = min(u32(in.uv.x * f32(view.size.x)), view.size.x - 1u);
    let y = min(u32(in.uv.y * f32(view.size.y)), view.size.y - 1u);
    let bits = coverage[y * view.size.x + x];
    var colour = vec4<f32>(0.0);
    if ((bits & SINGULAR_EDGE_BIT) != 0u) {
        colour = SINGULAR_COLOUR;
    } else if ((bits & BOUNDARY_BIT) != 0u) {
        colour = BOUNDARY;
    } else if ((bits & SINGULAR_BIT) != 0u) {
        colour = SINGULAR_COLOUR;
    } else if ((bits & POINT_BIT) != 0u) {
        colour = POINT;
    } else if ((bits & FILL_BIT) != 0u) {
        colour = FILL;
    }
    if ((view.layers & 1u) != 0u) {
        if (colour.a == 0.0) {
            discard;
        }
        return colour;
    }
    return colour + (1.0 - colour.a) * WHITE; // premultiplied "over"
}

// Edges of the whole triangulation in grey, two vertices each (a line list of 2 · edges
// vertices), drawn under the fill when that layer is on.
@vertex
fn edge_vertex(@builtin(vertex_index) i: u32) -> Out {
    return at(edges[i], MESH);
}

@fragment
fn fragment(in: Out) -> @location(0) vec4<f32> {
    return in.colour;
}
