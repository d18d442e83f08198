//! Issue #5 on the editor side, headless (egui_kittest, no GPU): the
//! automatic depth follows the zoom, culling draws less of a zoomed-in view
//! without changing what is visible, drags are recomputed incrementally and
//! equal a full recompute, and nothing grows per frame over a long run.
//!
//! Speed is measured in `benches/frame.rs`, not here.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::collections::HashSet;
use std::sync::Mutex;

use egui::{Event, Modifiers, Pos2, Rect, Shape, Vec2};
use egui_kittest::Harness;
use pnp_sketch::app::cache::{Update, segment_count};
use pnp_sketch::app::{AppOptions, CurveCache, EditorApp};
use pnp_sketch::doc::{Curve, Drawing};
use pnp_sketch::geom::{DVec2, Pnp, Scheme};

/// The memory test reads the process's RSS: the tests of this file run one
/// at a time so that none allocates while another measures.
static SERIAL: Mutex<()> = Mutex::new(());

fn serial() -> std::sync::MutexGuard<'static, ()> {
    SERIAL
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
}

fn harness(app: EditorApp) -> Harness<'static, EditorApp> {
    let mut h = Harness::builder()
        .with_size([1280.0, 800.0])
        .with_step_dt(1.0 / 60.0)
        .with_max_steps(100_000)
        .build_ui_state(|ui, app: &mut EditorApp| app.show(ui), app);
    h.run();
    h
}

/// `polygons` closed wobbly loops of `vertices` pairs each, on a grid, MLR
/// m=3 and M4Pt in turn, Auto levels (the stress drawing of the benches).
fn stress_drawing(polygons: usize, vertices: usize) -> Drawing {
    let cols = (polygons as f64).sqrt().ceil() as usize;
    let curves = (0..polygons)
        .map(|k| {
            let centre = DVec2::new((k % cols) as f64 * 30.0, (k / cols) as f64 * 30.0);
            let pnps = (0..vertices)
                .map(|i| {
                    let t = i as f64 / vertices as f64 * std::f64::consts::TAU;
                    let r = 12.0 + 1.5 * (7.0 * t + k as f64).sin();
                    Pnp::new(centre + r * DVec2::from_angle(t), DVec2::from_angle(t)).unwrap()
                })
                .collect();
            let mut c = Curve::new(true, pnps);
            c.scheme = if k % 2 == 0 {
                Scheme::Mlr { m: 3 }
            } else {
                Scheme::M4pt
            };
            c
        })
        .collect();
    Drawing {
        curves,
        ..Drawing::default()
    }
}

fn wheel(h: &mut Harness<'_, EditorApp>, at: Pos2, delta_y: f32) {
    h.hover_at(at);
    h.event(Event::MouseWheel {
        unit: egui::MouseWheelUnit::Point,
        delta: Vec2::new(0.0, delta_y),
        phase: egui::TouchPhase::Move,
        modifiers: Modifiers::NONE,
        source: egui::MouseWheelSource::Wheel,
    });
    h.run();
}

fn levels(h: &Harness<'_, EditorApp>) -> Vec<u32> {
    (0..h.state().document().curves.len())
        .map(|c| h.state().cache(c).unwrap().modified.levels)
        .collect()
}

#[test]
fn auto_depth_refines_more_when_zooming_in_and_less_when_zooming_out() {
    let _guard = serial();
    let mut h = harness(EditorApp::with_example());
    let centre = h.state().viewport().center();
    let start = levels(&h);
    let ppu0 = h.state().camera().points_per_unit;
    for _ in 0..6 {
        wheel(&mut h, centre, 120.0);
    }
    let ppu_in = h.state().camera().points_per_unit;
    assert!(ppu_in > 4.0 * ppu0, "zoomed in: {ppu0} -> {ppu_in}");
    let zoomed_in = levels(&h);
    for _ in 0..14 {
        wheel(&mut h, centre, -120.0);
    }
    let ppu_out = h.state().camera().points_per_unit;
    assert!(ppu_out < ppu0 / 4.0, "zoomed out: {ppu0} -> {ppu_out}");
    let zoomed_out = levels(&h);
    for c in 0..start.len() {
        // Each zoom by 2^k moves the half-pixel depth by about k levels
        // (unless the pair budget caps it).
        assert!(
            zoomed_in[c] > start[c],
            "curve {c}: {start:?} -> {zoomed_in:?}"
        );
        assert!(
            zoomed_out[c] < start[c],
            "curve {c}: {start:?} -> {zoomed_out:?}"
        );
        // The refined segments stay about half a pixel or less where the
        // budget allows: the longest one is a few pixels at most.
        let cache = h.state().cache(c).unwrap();
        let longest = cache
            .modified
            .pnps
            .windows(2)
            .map(|w| w[0].p.distance(w[1].p))
            .fold(0.0, f64::max)
            * ppu_out;
        assert!(longest < 4.0, "curve {c}: {longest} px");
    }
}

/// Every point of every path painted in the last frame, bit for bit.
fn painted_path_points(h: &Harness<'_, EditorApp>) -> (HashSet<(u32, u32)>, usize) {
    fn walk(shape: &Shape, out: &mut HashSet<(u32, u32)>, count: &mut usize) {
        match shape {
            Shape::Vec(v) => v.iter().for_each(|s| walk(s, out, count)),
            Shape::Path(p) => {
                *count += p.points.len();
                out.extend(p.points.iter().map(|q| (q.x.to_bits(), q.y.to_bits())));
            }
            Shape::LineSegment { points, .. } => {
                *count += 2;
                out.extend(points.iter().map(|q| (q.x.to_bits(), q.y.to_bits())));
            }
            _ => {}
        }
    }
    let mut out = HashSet::new();
    let mut count = 0;
    for clipped in &h.output().shapes {
        walk(&clipped.shape, &mut out, &mut count);
    }
    (out, count)
}

fn tessellated_vertices(h: &Harness<'_, EditorApp>) -> usize {
    let out = h.output();
    h.ctx
        .tessellate(out.shapes.clone(), out.pixels_per_point)
        .iter()
        .map(|m| match &m.primitive {
            egui::epaint::Primitive::Mesh(mesh) => mesh.vertices.len(),
            egui::epaint::Primitive::Callback(_) => 0,
        })
        .sum()
}

#[test]
fn a_zoomed_in_view_paints_less_and_still_paints_everything_visible() {
    let _guard = serial();
    let mut h = harness(EditorApp::new(
        stress_drawing(16, 120),
        None,
        AppOptions::default(),
    ));
    let full_stats = h.state().stats();
    let full_vertices = tessellated_vertices(&h);
    let (_, full_points) = painted_path_points(&h);
    // Zoom in on one corner of one polygon.
    let q = h.state().document().curves[5].pnps[0].p;
    let at = h.state().screen_from_canvas(q);
    for _ in 0..5 {
        wheel(&mut h, at, 120.0);
    }
    let zoom_stats = h.state().stats();
    let zoom_vertices = tessellated_vertices(&h);
    let (painted, zoom_points) = painted_path_points(&h);
    // The zoom refined deeper (Auto), yet fewer segments are drawn than in
    // the full view, and far fewer than the curves now hold.
    let held: usize = (0..h.state().document().curves.len())
        .map(|c| segment_count(h.state().cache(c).unwrap().modified.pnps.len(), true))
        .sum();
    assert_eq!(full_stats.modified_segments, {
        let mut fresh = harness(EditorApp::new(
            stress_drawing(16, 120),
            None,
            AppOptions::default(),
        ));
        fresh.run();
        (0..16)
            .map(|c| segment_count(fresh.state().cache(c).unwrap().modified.pnps.len(), true))
            .sum::<usize>()
    });
    assert!(
        zoom_stats.modified_segments < full_stats.modified_segments,
        "{zoom_stats:?} vs {full_stats:?}"
    );
    assert!(
        zoom_stats.modified_segments * 8 < held,
        "{zoom_stats:?}: {held} segments held"
    );
    assert!(zoom_stats.control_points * 4 < full_stats.control_points);
    assert!(
        zoom_vertices * 2 < full_vertices,
        "{zoom_vertices} vs {full_vertices}"
    );
    assert!(
        zoom_points * 2 < full_points,
        "{zoom_points} vs {full_points}"
    );
    eprintln!(
        "full view: {full_stats:?}, {full_vertices} vertices; zoomed: {zoom_stats:?}, \
         {zoom_vertices} vertices, {held} segments held"
    );
    // What is visible is unchanged: every refined segment that reaches into
    // the view has both its ends painted, exactly where the camera puts them.
    let app = h.state();
    let vp: Rect = app.viewport();
    let mut visible = 0;
    for c in 0..app.document().curves.len() {
        let refined = &app.cache(c).unwrap().modified.pnps;
        let n = refined.len();
        for i in 0..n {
            let (a, b) = (refined[i].p, refined[(i + 1) % n].p);
            let (sa, sb) = (app.screen_from_canvas(a), app.screen_from_canvas(b));
            if Rect::from_two_pos(sa, sb).intersects(vp) {
                visible += 1;
                for s in [sa, sb] {
                    assert!(
                        painted.contains(&(s.x.to_bits(), s.y.to_bits())),
                        "curve {c} segment {i} at {s:?} not painted"
                    );
                }
            }
        }
    }
    assert!(visible > 100, "the view shows {visible} segments");
}

/// Presses on control point `index` of curve `curve` and returns where.
fn press_point(h: &mut Harness<'_, EditorApp>, curve: usize, index: usize) -> Pos2 {
    let at = h
        .state()
        .screen_from_canvas(h.state().document().curves[curve].pnps[index].p);
    h.hover_at(at);
    h.drag_at(at);
    h.step();
    at
}

#[test]
fn dragging_recomputes_incrementally_and_equals_a_full_recompute() {
    let _guard = serial();
    let mut h = harness(EditorApp::with_example());
    let start = press_point(&mut h, 0, 3);
    let counts0 = h.state().cache(0).unwrap().counts;
    let frames = 40;
    for k in 1..=frames {
        // Small steps, so the Auto level mostly stays.
        let d = Vec2::new((k as f32 * 0.7).sin() * 6.0, (k as f32 * 0.3).cos() * 4.0);
        h.hover_at(start + d);
        h.step();
        let app = h.state();
        let curve = &app.document().curves[0];
        let cache = app.cache(0).unwrap();
        let mut fresh = CurveCache::default();
        assert_eq!(fresh.update(curve, cache.modified.levels), Update::Full);
        assert_eq!(cache.modified.pnps, fresh.modified.pnps, "frame {k}");
        assert_eq!(cache.linear.pnps, fresh.linear.pnps, "frame {k}");
        assert_eq!(cache.modified.chunks, fresh.modified.chunks, "frame {k}");
        assert_eq!(cache.issues, fresh.issues, "frame {k}");
    }
    let counts = h.state().cache(0).unwrap().counts;
    let incremental = counts.incremental - counts0.incremental;
    let full = counts.full - counts0.full;
    assert!(incremental + full >= frames - 2, "{counts:?}");
    assert!(
        incremental >= frames * 3 / 4,
        "{incremental} incremental, {full} full"
    );
    // The other curve was left alone.
    assert_eq!(h.state().cache(1).unwrap().counts.full, 1);
    h.drop_at(start);
    h.run();
    // The drag moved point 3 only, and every frame's cache matched.
    let before = EditorApp::with_example().document().curves[0].pnps.clone();
    let after = &h.state().document().curves[0].pnps;
    for (i, (a, b)) in before.iter().zip(after).enumerate() {
        assert_eq!(a == b, i != 3, "pair {i}");
    }
}

fn rss_kib(field: &str) -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with(field))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

fn cache_bytes(app: &EditorApp) -> usize {
    (0..app.document().curves.len())
        .map(|c| app.cache(c).map_or(0, CurveCache::heap_bytes))
        .sum()
}

#[test]
fn nothing_grows_per_frame_over_five_thousand_frames() {
    let _guard = serial();
    let mut h = harness(EditorApp::with_example());
    // One long drag (one gesture, so one undo step at the end) back and
    // forth, with idle frames in between.
    let start = press_point(&mut h, 0, 5);
    let frames = 5000;
    let warm_up = 500;
    let mut rss_after_warm_up = 0;
    let mut bytes_after_warm_up = 0;
    let mut max_bytes_late = 0;
    for k in 0..frames {
        if k % 4 != 3 {
            let d = Vec2::new(
                (k as f32 * 0.05).sin() * 5.0,
                (k as f32 * 0.031).cos() * 3.0,
            );
            h.hover_at(start + d);
        }
        h.step();
        let bytes = cache_bytes(h.state());
        if k == warm_up {
            rss_after_warm_up = rss_kib("VmRSS:").unwrap_or(0);
            bytes_after_warm_up = bytes;
        }
        if k > warm_up {
            max_bytes_late = max_bytes_late.max(bytes);
        }
    }
    h.drop_at(start);
    h.run();
    let rss_end = rss_kib("VmRSS:").unwrap_or(0);
    // The caches hold the same memory throughout: the refined curves are
    // rewritten in place.
    assert!(bytes_after_warm_up > 0);
    assert_eq!(max_bytes_late, bytes_after_warm_up);
    // The process does not grow either, beyond allocator slack (8 MiB,
    // against a curve drawing's 4,500 frames).
    assert!(rss_after_warm_up > 0, "no VmRSS in /proc/self/status");
    assert!(
        rss_end <= rss_after_warm_up + 8 * 1024,
        "RSS grew from {rss_after_warm_up} KiB to {rss_end} KiB"
    );
}
