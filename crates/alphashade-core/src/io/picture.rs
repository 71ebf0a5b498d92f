//! The picture of a shape, shared by the SVG and PNG writers: the data's bounding box fitted
//! into a square of `size` units (y up, like the data), the colours, and the size of a dot.

/// Fill of the interior (RGBA).
pub const FILL: [u8; 4] = [0x4a, 0x90, 0xd9, 0x8c];
/// Regular edges (the polygons' outlines).
pub const OUTLINE: [u8; 4] = [0x1d, 0x4f, 0x91, 0xff];
/// Singular edges and vertices (GENERAL mode).
pub const SINGULAR: [u8; 4] = [0xd9, 0x53, 0x4f, 0xff];
/// Input points.
pub const POINT: [u8; 4] = [0x33, 0x33, 0x33, 0xff];

/// `#rrggbb` of a colour, for SVG (the alpha goes in an opacity attribute).
pub fn hex(rgba: [u8; 4]) -> String {
    format!("#{:02x}{:02x}{:02x}", rgba[0], rgba[1], rgba[2])
}

/// Where the data lands on the picture.
#[derive(Debug, Clone, Copy)]
pub struct View {
    origin: [f64; 2],
    top: f64,
    scale: f64,
    margin: f64,
    /// Picture width, in picture units.
    pub width: f64,
    /// Picture height.
    pub height: f64,
    /// Radius of a point's dot: smaller for denser data.
    pub dot: f64,
}

impl View {
    /// Fits `points` into a `size` × `size` box with a `margin` around it.
    pub fn fit(points: &[[f64; 2]], size: f64, margin: f64) -> View {
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for p in points {
            for k in 0..2 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        if points.is_empty() {
            (lo, hi) = ([0.0; 2], [1.0; 2]);
        }
        let span = (hi[0] - lo[0]).max(hi[1] - lo[1]).max(f64::MIN_POSITIVE);
        let scale = size / span;
        View {
            origin: lo,
            top: hi[1],
            scale,
            margin,
            width: (hi[0] - lo[0]) * scale + 2.0 * margin,
            height: (hi[1] - lo[1]) * scale + 2.0 * margin,
            dot: (size / (points.len().max(1) as f64).sqrt() / 8.0).clamp(0.3, 3.0),
        }
    }

    /// A data point on the picture (y down). Relative to the box's corner, so GIS-sized
    /// offsets keep their precision.
    pub fn map(&self, p: [f64; 2]) -> (f64, f64) {
        (
            (p[0] - self.origin[0]) * self.scale + self.margin,
            (self.top - p[1]) * self.scale + self.margin,
        )
    }
}
