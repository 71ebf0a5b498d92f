// draw: the α-shape drawn straight from the resident buffers (the app's paint callback).
// The fill and the points come from cover.wgsl's per-pixel coverage (`composite`, one
// full-screen triangle); edges are lines, by vertex pulling: no vertex buffers, each vertex
// reads its edge, the edge's class (left by the classify kernel in the same submission) and
// its end's position. An edge that is not drawn collapses onto one point outside the clip
// volume, so it costs no fragments.
// The view, the class codes and the coverage bits are canvas.wgsl's (put in front).

@group(0) @binding(0) var<uniform> view: View;
@group(0) @binding(1) var<storage, read> positions: array<vec2<f32>>;
@group(0) @binding(2) var<storage, read> edges: array<u32>;
@group(0) @binding(3) var<storage, read> edge_class: array<u32>;
@group(0) @binding(4) var<storage, read> coverage: array<u32>;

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

fn hidden() -> Out {
    return Out(vec4<f32>(2.0, 2.0, 2.0, 1.0), vec4<f32>(0.0));
}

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

// The covered pixels: singular vertices over points over the fill.
@fragment
fn composite_fragment(in: Quad) -> @location(0) vec4<f32> {
    let x = min(u32(in.uv.x * f32(view.size.x)), view.size.x - 1u);
    let y = min(u32(in.uv.y * f32(view.size.y)), view.size.y - 1u);
    let bits = coverage[y * view.size.x + x];
    if ((bits & SINGULAR_BIT) != 0u) {
        return SINGULAR_COLOUR;
    }
    if ((bits & POINT_BIT) != 0u) {
        return POINT;
    }
    if ((bits & FILL_BIT) != 0u) {
        return FILL;
    }
    discard;
}

// Edges, two vertices each (a line list of 2 · edges vertices). Instance 0 draws the whole
// triangulation in grey (under the fill), instance 1 the boundary and the singular edges.
@vertex
fn edge_vertex(@builtin(vertex_index) i: u32, @builtin(instance_index) layer: u32) -> Out {
    let kind = edge_class[i / 2u];
    var colour = MESH;
    if (layer == 0u) {
        if ((view.layers & 1u) == 0u) {
            return hidden();
        }
    } else if (kind == REGULAR && (view.layers & 2u) != 0u) {
        colour = BOUNDARY;
    } else if (kind == SINGULAR) {
        colour = SINGULAR_COLOUR;
    } else {
        return hidden();
    }
    return at(edges[i], colour);
}

@fragment
fn fragment(in: Out) -> @location(0) vec4<f32> {
    return in.colour;
}
