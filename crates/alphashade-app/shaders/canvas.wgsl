// canvas: what the app's two drawing shaders share (`#import canvas` in draw.wgsl and
// cover.wgsl, composed by alphashade-gpu's `wgsl::compose`), so the view, the class codes
// (the pipeline's own, imported) and the coverage bits cannot drift apart. `ViewUniform` in
// gpu_canvas.rs mirrors `View`.
#import classes

// Bits of a coverage pixel (cover.wgsl marks them, draw.wgsl's `composite` paints them).
const FILL_BIT = 1u;
const POINT_BIT = 2u;
const SINGULAR_BIT = 4u; // a singular vertex
const BOUNDARY_BIT = 8u; // a regular edge passes
const SINGULAR_EDGE_BIT = 16u; // a singular edge passes

struct View {
    // clip = position · scale + offset (positions are f32, relative to the data's centre).
    scale: vec2<f32>,
    offset: vec2<f32>,
    // The coverage buffer's pixels.
    size: vec2<u32>,
    // Bit 0: the whole triangulation, bit 1: the boundary, bit 2: the points.
    layers: u32,
    _pad: u32,
}
