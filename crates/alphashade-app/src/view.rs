//! Pan and zoom: where data coordinates land on the screen (y up, like the data).

use eframe::egui::{Pos2, Rect, Vec2};

/// The data-to-screen transform: `screen = centre_screen + (p − centre) · scale`, y flipped.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct View {
    /// The data point at the middle of the canvas.
    pub centre: [f64; 2],
    /// Screen points per data unit.
    pub scale: f64,
}

impl View {
    /// The view that shows all of `points` in `canvas` with a margin.
    pub fn fit(points: &[[f64; 2]], canvas: Rect) -> View {
        let Some((lo, hi)) = alphashade::internals::geometry::bounding_box(points) else {
            return View {
                centre: [0.0, 0.0],
                scale: 1.0,
            };
        };
        let span = [(hi[0] - lo[0]).max(1e-300), (hi[1] - lo[1]).max(1e-300)];
        let scale = 0.9 * (canvas.width() as f64 / span[0]).min(canvas.height() as f64 / span[1]);
        View {
            centre: [0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1])],
            scale: if scale.is_finite() && scale > 0.0 {
                scale
            } else {
                1.0
            },
        }
    }

    /// A data point on the screen.
    pub fn to_screen(self, canvas: Rect, p: [f64; 2]) -> Pos2 {
        let c = canvas.center();
        Pos2::new(
            c.x + ((p[0] - self.centre[0]) * self.scale) as f32,
            c.y - ((p[1] - self.centre[1]) * self.scale) as f32,
        )
    }

    /// A screen point in data coordinates.
    pub fn to_data(self, canvas: Rect, s: Pos2) -> [f64; 2] {
        let c = canvas.center();
        [
            self.centre[0] + (s.x - c.x) as f64 / self.scale,
            self.centre[1] - (s.y - c.y) as f64 / self.scale,
        ]
    }

    /// Moves the data by a screen drag.
    pub fn pan(&mut self, drag: Vec2) {
        self.centre[0] -= drag.x as f64 / self.scale;
        self.centre[1] += drag.y as f64 / self.scale;
    }

    /// Zooms by `factor` keeping the data point under `anchor` where it is.
    pub fn zoom(&mut self, canvas: Rect, anchor: Pos2, factor: f64) {
        let before = self.to_data(canvas, anchor);
        self.scale = (self.scale * factor).clamp(1e-300, 1e300);
        let after = self.to_data(canvas, anchor);
        self.centre[0] += before[0] - after[0];
        self.centre[1] += before[1] - after[1];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fit_round_trip_and_anchored_zoom() {
        let canvas = Rect::from_min_size(Pos2::new(10.0, 20.0), Vec2::new(400.0, 300.0));
        let mut v = View::fit(&[[0.0, 0.0], [2.0, 1.0]], canvas);
        let s = v.to_screen(canvas, [2.0, 1.0]);
        assert!(canvas.contains(s));
        let back = v.to_data(canvas, s);
        assert!((back[0] - 2.0).abs() < 1e-5 && (back[1] - 1.0).abs() < 1e-5);
        let anchor = v.to_screen(canvas, [0.5, 0.5]);
        v.zoom(canvas, anchor, 3.0);
        let still = v.to_data(canvas, anchor);
        assert!((still[0] - 0.5).abs() < 1e-5 && (still[1] - 0.5).abs() < 1e-5);
        v.pan(Vec2::new(10.0, 0.0));
        assert!(v.to_data(canvas, anchor)[0] < 0.5);
    }
}
