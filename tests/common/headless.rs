//! The real editor stepped frame by frame without a window, each frame
//! tessellated as eframe does it: shared by the frame bench
//! (`benches/frame.rs`) and the GUI tests that count what a frame costs
//! (`#[path]`-included by both), and the big polygon both drag.
// Each user takes only some of these.
#![allow(dead_code, clippy::unwrap_used)]

use egui::{Event, Modifiers, PointerButton, Pos2, RawInput, Rect, Vec2};
use pnp_sketch::app::{AppOptions, EditorApp};
use pnp_sketch::drawing::Curve;
use pnp_sketch::drawing::Drawing;
use pnp_sketch::geom::{DVec2, Pnp, Scheme};

/// The screen, in points (one pixel per point).
pub const SIZE: Vec2 = Vec2::new(1280.0, 800.0);

/// The editor with its egui context, stepped frame by frame.
pub struct Headless {
    pub ctx: egui::Context,
    pub app: EditorApp,
    pub time: f64,
}

impl Headless {
    pub fn new(drawing: Drawing) -> Self {
        let mut h = Self {
            ctx: egui::Context::default(),
            app: EditorApp::new(drawing, None, AppOptions::default()),
            time: 0.0,
        };
        // Lay out, fit the view, load the fonts.
        for _ in 0..3 {
            h.frame(Vec::new());
        }
        h
    }

    /// The editor's UI for one frame 1/60 s after the last, with `events`;
    /// not tessellated. Its font textures are dropped (no renderer takes
    /// them here).
    pub fn run_ui(&mut self, events: Vec<Event>) -> egui::FullOutput {
        self.time += 1.0 / 60.0;
        let input = RawInput {
            screen_rect: Some(Rect::from_min_size(Pos2::ZERO, SIZE)),
            time: Some(self.time),
            predicted_dt: 1.0 / 60.0,
            events,
            ..RawInput::default()
        };
        let app = &mut self.app;
        let mut out = self.ctx.run_ui(input, |ui| app.show(ui));
        out.textures_delta.clear();
        out
    }

    /// One frame with `events`, tessellated; returns the number of vertices.
    pub fn frame(&mut self, events: Vec<Event>) -> usize {
        let out = self.run_ui(events);
        let prims = self.ctx.tessellate(out.shapes, out.pixels_per_point);
        prims
            .iter()
            .map(|p| match &p.primitive {
                egui::epaint::Primitive::Mesh(m) => m.vertices.len(),
                egui::epaint::Primitive::Callback(_) => 0,
            })
            .sum()
    }

    /// Presses on point `index` of curve `curve_ix` and starts dragging it;
    /// returns where.
    pub fn start_drag(&mut self, curve_ix: usize, index: usize) -> Pos2 {
        let at = self
            .app
            .screen_from_canvas(self.app.document().curves[curve_ix].pnps[index].p);
        self.frame(vec![Event::PointerMoved(at)]);
        self.frame(vec![Event::PointerButton {
            pos: at,
            button: PointerButton::Primary,
            pressed: true,
            modifiers: Modifiers::NONE,
        }]);
        for k in 1..=4 {
            self.frame(vec![Event::PointerMoved(at + Vec2::splat(k as f32))]);
        }
        at
    }
}

/// Where drag frame `k` moves the pointer, off where the drag started: a
/// slow wobble of a few points, so that every frame moves the point.
pub fn wobble(k: u32) -> Vec2 {
    Vec2::new((k as f32 * 0.2).sin() * 6.0, (k as f32 * 0.13).cos() * 4.0)
}

/// A closed 100,000-vertex polygon (a wobbly circle of radius 100).
pub fn big_polygon(scheme: Scheme) -> Curve {
    let n = 100_000;
    let pnps = (0..n)
        .map(|i| {
            let t = i as f64 / n as f64 * std::f64::consts::TAU;
            let r = 100.0 + 0.5 * (40.0 * t).sin();
            Pnp::new(r * DVec2::from_angle(t), DVec2::from_angle(t)).unwrap()
        })
        .collect();
    let mut c = Curve::new(true, pnps);
    c.scheme = scheme;
    c
}
