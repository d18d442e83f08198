//! The camera: the map between canvas space and screen space.
//!
//! *Canvas* space is the document's: `f64`, y up. *Screen* space is egui's:
//! points (logical pixels), y down, origin at the window's top-left corner. A
//! *viewport* is the screen rectangle a view is drawn in; its centre shows
//! [`Camera::center_canvas`]. In the side-by-side view both halves use the one
//! camera, each with its own viewport.

use egui::{Pos2, Rect, Vec2};

use crate::geom::DVec2;

/// Where the view looks and how close.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Camera {
    /// The canvas point shown at the centre of the viewport.
    pub center_canvas: DVec2,
    /// Screen points per canvas unit.
    pub points_per_unit: f64,
}

impl Default for Camera {
    fn default() -> Self {
        Self {
            center_canvas: DVec2::ZERO,
            points_per_unit: 100.0,
        }
    }
}

impl Camera {
    /// The smallest zoom, in screen points per canvas unit.
    pub const MIN_ZOOM: f64 = 1e-6;
    /// The largest zoom, in screen points per canvas unit.
    pub const MAX_ZOOM: f64 = 1e9;

    /// The screen position of a canvas point, in the viewport `viewport_screen`.
    #[must_use]
    pub fn screen_from_canvas(&self, viewport_screen: Rect, pos_canvas: DVec2) -> Pos2 {
        let c = viewport_screen.center();
        let d = (pos_canvas - self.center_canvas) * self.points_per_unit;
        Pos2::new(c.x + d.x as f32, c.y - d.y as f32)
    }

    /// The canvas point under a screen position, in the viewport `viewport_screen`.
    #[must_use]
    pub fn canvas_from_screen(&self, viewport_screen: Rect, pos_screen: Pos2) -> DVec2 {
        let c = viewport_screen.center();
        let d = DVec2::new(f64::from(pos_screen.x - c.x), f64::from(c.y - pos_screen.y));
        self.center_canvas + d / self.points_per_unit
    }

    /// A canvas direction (a normal) as a unit screen direction.
    #[must_use]
    pub fn screen_dir_from_canvas(dir_canvas: DVec2) -> Vec2 {
        let d = dir_canvas.normalize_or_zero();
        Vec2::new(d.x as f32, -d.y as f32)
    }

    /// A screen displacement as a canvas displacement.
    #[must_use]
    pub fn canvas_delta_from_screen(&self, delta_screen: Vec2) -> DVec2 {
        DVec2::new(f64::from(delta_screen.x), -f64::from(delta_screen.y)) / self.points_per_unit
    }

    /// Moves the view so that the content follows a screen drag by `delta_screen`.
    pub fn pan_by(&mut self, delta_screen: Vec2) {
        let next = self.center_canvas - self.canvas_delta_from_screen(delta_screen);
        if next.is_finite() {
            self.center_canvas = next;
        }
    }

    /// Zooms by `factor`, keeping the canvas point under `pos_screen` fixed.
    pub fn zoom_at(&mut self, viewport_screen: Rect, pos_screen: Pos2, factor: f64) {
        if !factor.is_finite() || factor <= 0.0 {
            return;
        }
        let anchor_canvas = self.canvas_from_screen(viewport_screen, pos_screen);
        let zoom = (self.points_per_unit * factor).clamp(Self::MIN_ZOOM, Self::MAX_ZOOM);
        let next =
            anchor_canvas - (anchor_canvas - self.center_canvas) * (self.points_per_unit / zoom);
        if next.is_finite() {
            self.points_per_unit = zoom;
            self.center_canvas = next;
        }
    }

    /// The spacing of the grid, in canvas units: the smallest 1-2-5 step
    /// (1, 2, 5, 10, 20, …, times a power of ten) that is at least 24 points
    /// on screen. `None` when the zoom makes it non-finite.
    #[must_use]
    pub fn grid_step_canvas(&self) -> Option<f64> {
        let min_step = 24.0 / self.points_per_unit;
        let base = 10f64.powf(min_step.log10().floor());
        let step = [1.0, 2.0, 5.0, 10.0]
            .iter()
            .map(|k| k * base)
            .find(|&s| s >= min_step)
            .unwrap_or(10.0 * base);
        (step.is_finite() && step > 0.0).then_some(step)
    }

    /// Frames the canvas box `(min, max)` in the viewport with a margin.
    pub fn fit(&mut self, viewport_screen: Rect, bounds_canvas: (DVec2, DVec2)) {
        let (lo, hi) = bounds_canvas;
        if !lo.is_finite() || !hi.is_finite() {
            return;
        }
        let size = (hi - lo).max(DVec2::splat(1e-9));
        let margin = 0.12;
        let w = f64::from(viewport_screen.width()).max(1.0) * (1.0 - 2.0 * margin);
        let h = f64::from(viewport_screen.height()).max(1.0) * (1.0 - 2.0 * margin);
        let zoom = (w / size.x).min(h / size.y);
        if zoom.is_finite() {
            self.points_per_unit = zoom.clamp(Self::MIN_ZOOM, Self::MAX_ZOOM);
            self.center_canvas = (lo + hi) * 0.5;
        }
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn screen_and_canvas_round_trip_and_y_points_up() {
        let vp = Rect::from_min_size(Pos2::new(10.0, 20.0), Vec2::new(400.0, 300.0));
        let cam = Camera {
            center_canvas: DVec2::new(1.0, 2.0),
            points_per_unit: 50.0,
        };
        assert_eq!(
            cam.screen_from_canvas(vp, DVec2::new(1.0, 2.0)),
            vp.center()
        );
        // One unit up is 50 points higher on the screen.
        let up = cam.screen_from_canvas(vp, DVec2::new(1.0, 3.0));
        assert_eq!(up, vp.center() - Vec2::new(0.0, 50.0));
        let back = cam.canvas_from_screen(vp, Pos2::new(123.0, 45.0));
        assert_eq!(cam.screen_from_canvas(vp, back), Pos2::new(123.0, 45.0));
    }

    #[test]
    fn zoom_keeps_the_anchor_fixed() {
        let vp = Rect::from_min_size(Pos2::ZERO, Vec2::new(400.0, 300.0));
        let mut cam = Camera::default();
        let anchor = Pos2::new(300.0, 50.0);
        let before = cam.canvas_from_screen(vp, anchor);
        cam.zoom_at(vp, anchor, 2.5);
        assert_eq!(cam.points_per_unit, 250.0);
        assert!((cam.canvas_from_screen(vp, anchor) - before).length() < 1e-12);
        cam.zoom_at(vp, anchor, f64::NAN);
        assert_eq!(cam.points_per_unit, 250.0);
    }
}
