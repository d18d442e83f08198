//! The editor keeps the memory its frames free (glibc): a drag frame of a
//! 100,000-vertex polygon, its meshes tessellated as eframe does each frame,
//! faults in no fresh pages (it faulted in about 1,200, 5 MB, when glibc
//! gave each frame's meshes back to the system; see
//! `app::platform::keep_freed_memory`). This file holds one test, so that no
//! other test allocates in its process while it counts.
//!
//! Speed is measured in `benches/frame.rs` (`FRAME_DRAG`), not here.
#![cfg(all(target_os = "linux", target_env = "gnu"))]
#![allow(clippy::unwrap_used, clippy::expect_used)]

use egui::{Event, Modifiers, PointerButton, Pos2, RawInput, Rect, Vec2};
use pnp_sketch::app::{AppOptions, EditorApp};
use pnp_sketch::drawing::{Curve, Drawing};
use pnp_sketch::geom::{DVec2, Pnp, Scheme};

/// The process's minor page faults so far (`/proc/self/stat`, field 10).
fn minor_faults() -> u64 {
    let stat = std::fs::read_to_string("/proc/self/stat").unwrap();
    // Fields after the command's `(…)`, which may hold spaces: state is 3.
    let (_, rest) = stat.rsplit_once(')').unwrap();
    rest.split_whitespace().nth(7).unwrap().parse().unwrap()
}

/// The editor and its context, a frame at a time, tessellated.
struct Frames {
    ctx: egui::Context,
    app: EditorApp,
    time: f64,
}

impl Frames {
    fn frame(&mut self, events: Vec<Event>) -> usize {
        self.time += 1.0 / 60.0;
        let input = RawInput {
            screen_rect: Some(Rect::from_min_size(Pos2::ZERO, Vec2::new(1280.0, 800.0))),
            time: Some(self.time),
            predicted_dt: 1.0 / 60.0,
            events,
            ..RawInput::default()
        };
        let app = &mut self.app;
        let mut out = self.ctx.run_ui(input, |ui| app.show(ui));
        // No renderer takes the font textures here.
        out.textures_delta.clear();
        let prims = self.ctx.tessellate(out.shapes, out.pixels_per_point);
        prims
            .iter()
            .map(|p| match &p.primitive {
                egui::epaint::Primitive::Mesh(m) => m.vertices.len(),
                egui::epaint::Primitive::Callback(_) => 0,
            })
            .sum()
    }
}

#[test]
fn a_drag_frame_of_a_big_polygon_faults_in_no_fresh_memory() {
    let n = 100_000;
    let pnps = (0..n)
        .map(|i| {
            let t = f64::from(i) / f64::from(n) * std::f64::consts::TAU;
            let r = 100.0 + 0.5 * (40.0 * t).sin();
            Pnp::new(r * DVec2::from_angle(t), DVec2::from_angle(t)).unwrap()
        })
        .collect();
    let mut curve = Curve::new(true, pnps);
    curve.scheme = Scheme::mlr(3);
    let drawing = Drawing {
        curves: vec![curve],
        ..Drawing::default()
    };
    let mut f = Frames {
        ctx: egui::Context::default(),
        app: EditorApp::new(drawing, None, AppOptions::default()),
        time: 0.0,
    };
    for _ in 0..3 {
        f.frame(Vec::new());
    }
    let start = f.app.document().curves[0].pnps[3].p;
    let at = f.app.screen_from_canvas(start);
    f.frame(vec![Event::PointerMoved(at)]);
    f.frame(vec![Event::PointerButton {
        pos: at,
        button: PointerButton::Primary,
        pressed: true,
        modifiers: Modifiers::NONE,
    }]);
    let drag = |f: &mut Frames, k: u32| {
        let d = Vec2::new((k as f32 * 0.2).sin() * 6.0, (k as f32 * 0.13).cos() * 4.0);
        f.frame(vec![Event::PointerMoved(at + Vec2::splat(8.0) + d)])
    };
    // The first moves grow what the drag keeps (caches, egui's memory).
    for k in 0..10 {
        drag(&mut f, k);
    }
    let (frames, before) = (20, minor_faults());
    let mut vertices = 0;
    for k in 10..10 + frames {
        vertices = drag(&mut f, k);
    }
    let per_frame = (minor_faults() - before) / u64::from(frames);
    // The frames draw the polygon: tens of thousands of vertices, 16 bytes
    // or more each, so a frame given fresh pages faults in hundreds.
    assert!(vertices > 50_000, "{vertices} vertices a frame");
    assert!(
        per_frame < 60,
        "{per_frame} page faults a drag frame ({vertices} vertices)"
    );
    // The drag moved the point.
    assert_ne!(f.app.document().curves[0].pnps[3].p, start);
}
