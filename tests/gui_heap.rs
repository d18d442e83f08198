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

#[path = "common/faults.rs"]
mod faults;
#[path = "common/headless.rs"]
mod headless;

use egui::{Event, Vec2};
use faults::minor_faults;
use headless::{Headless, big_polygon, wobble};
use pnp_sketch::drawing::Drawing;
use pnp_sketch::geom::Scheme;

#[test]
fn a_drag_frame_of_a_big_polygon_faults_in_no_fresh_memory() {
    let drawing = Drawing {
        curves: vec![big_polygon(Scheme::mlr(3))],
        ..Drawing::default()
    };
    let mut h = Headless::new(drawing);
    let start = h.app.document().curves[0].pnps[3].p;
    let at = h.start_drag(0, 3);
    let drag = |h: &mut Headless, k: u32| {
        h.frame(vec![Event::PointerMoved(at + Vec2::splat(8.0) + wobble(k))])
    };
    // The first moves grow what the drag keeps (caches, egui's memory).
    for k in 0..10 {
        drag(&mut h, k);
    }
    let (frames, before) = (20, minor_faults().unwrap());
    let mut vertices = 0;
    for k in 10..10 + frames {
        vertices = drag(&mut h, k);
    }
    let per_frame = (minor_faults().unwrap() - before) / u64::from(frames);
    // The frames draw the polygon: tens of thousands of vertices, 16 bytes
    // or more each, so a frame given fresh pages faults in hundreds.
    assert!(vertices > 50_000, "{vertices} vertices a frame");
    assert!(
        per_frame < 60,
        "{per_frame} page faults a drag frame ({vertices} vertices)"
    );
    // The drag moved the point.
    assert_ne!(h.app.document().curves[0].pnps[3].p, start);
}
