//! The picture of a shape, one [`View`] for the SVG and PNG writers: the data's bounding box
//! fitted into a square of `size` units (y up, like the data), the colours, and the size of
//! a dot.

#[cfg(feature = "png")]
pub mod png;
pub(crate) mod svg;

/// Fill of the interior (RGBA).
///
/// ```
/// use alphashade_core::io::picture::{hex, FILL};
/// assert_eq!((hex(FILL), FILL[3]), ("#4a90d9".to_string(), 0x8c)); // translucent
/// ```
pub const FILL: [u8; 4] = [0x4a, 0x90, 0xd9, 0x8c];
/// Regular edges (the polygons' outlines).
///
/// ```
/// use alphashade_core::io::picture::{hex, OUTLINE};
/// assert_eq!((hex(OUTLINE), OUTLINE[3]), ("#1d4f91".to_string(), 0xff));
/// ```
pub const OUTLINE: [u8; 4] = [0x1d, 0x4f, 0x91, 0xff];
/// Singular edges and vertices (GENERAL mode).
///
/// ```
/// use alphashade_core::io::picture::{hex, SINGULAR};
/// assert_eq!(hex(SINGULAR), "#d9534f");
/// ```
pub const SINGULAR: [u8; 4] = [0xd9, 0x53, 0x4f, 0xff];
/// Input points.
///
/// ```
/// use alphashade_core::io::picture::{hex, POINT};
/// assert_eq!(hex(POINT), "#333333");
/// ```
pub const POINT: [u8; 4] = [0x33, 0x33, 0x33, 0xff];

/// `#rrggbb` of a colour, for SVG (the alpha goes in an opacity attribute).
///
/// ```
/// assert_eq!(alphashade_core::io::picture::hex([255, 0, 16, 128]), "#ff0010");
/// ```
pub fn hex(rgba: [u8; 4]) -> String {
    format!("#{:02x}{:02x}{:02x}", rgba[0], rgba[1], rgba[2])
}

/// Where the data lands on the picture.
///
/// ```
/// use alphashade_core::io::picture::View;
/// let view = View::fit(&[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]], 100.0, 10.0);
/// assert_eq!((view.width, view.height), (120.0, 120.0));
/// assert_eq!(view.map([0.0, 0.0]), (10.0, 110.0)); // y down: the bottom-left corner
/// assert_eq!(view.dot, 3.0); // few points: the largest dot
/// ```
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
    /// Fits `points` into a `size` × `size` box with a `margin` around it. Degenerate data
    /// still makes a picture: a single place (one point, or all of them copies) sits in the
    /// middle of a square, collinear points on a strip a hundredth as wide as long.
    ///
    /// ```
    /// use alphashade_core::io::picture::View;
    /// // The longer side fills `size`; the other keeps the aspect ratio.
    /// let view = View::fit(&[[0.0, 0.0], [2.0, 1.0]], 100.0, 0.0);
    /// assert_eq!((view.width, view.height), (100.0, 50.0));
    /// let one = View::fit(&[[3.0, 4.0]], 100.0, 5.0);
    /// assert_eq!((one.width, one.height, one.map([3.0, 4.0])), (110.0, 110.0, (55.0, 55.0)));
    /// let line = View::fit(&[[0.0, 0.0], [10.0, 0.0]], 100.0, 0.0);
    /// assert_eq!((line.width, line.height), (100.0, 1.0));
    /// ```
    pub fn fit(points: &[[f64; 2]], size: f64, margin: f64) -> View {
        let (mut lo, mut hi) =
            crate::geometry::bounding_box(points).unwrap_or(([0.0; 2], [1.0; 2]));
        let mut span = (hi[0] - lo[0]).max(hi[1] - lo[1]);
        if span.is_nan() || span <= 0.0 || span.is_infinite() {
            // One place: a unit square around it.
            let c = [0.5 * lo[0] + 0.5 * hi[0], 0.5 * lo[1] + 0.5 * hi[1]];
            let half = if c[0].abs().max(c[1].abs()) > 0.0 {
                c[0].abs().max(c[1].abs()) * 0.5
            } else {
                0.5
            };
            lo = [c[0] - half, c[1] - half];
            hi = [c[0] + half, c[1] + half];
            span = 2.0 * half;
        }
        for k in 0..2 {
            let thin = span / 100.0 - (hi[k] - lo[k]);
            if thin > 0.0 {
                lo[k] -= thin / 2.0;
                hi[k] += thin / 2.0;
            }
        }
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
    ///
    /// ```
    /// use alphashade_core::io::picture::View;
    /// let view = View::fit(&[[1e6, 1e6], [1e6 + 2.0, 1e6 + 1.0]], 100.0, 5.0);
    /// assert_eq!(view.map([1e6, 1e6 + 1.0]), (5.0, 5.0)); // top-left
    /// assert_eq!(view.map([1e6 + 2.0, 1e6]), (105.0, 55.0)); // bottom-right
    /// ```
    pub fn map(&self, p: [f64; 2]) -> (f64, f64) {
        (
            (p[0] - self.origin[0]) * self.scale + self.margin,
            (self.top - p[1]) * self.scale + self.margin,
        )
    }
}
