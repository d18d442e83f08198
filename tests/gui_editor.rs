//! The editor driven like a user, headless (egui_kittest, no GPU): pointer
//! and key events go into the real app, and the document and the refined
//! curves are checked after each action.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use egui::{Key, Modifiers, Pos2, Vec2};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use pnp_sketch::app::{AppOptions, EditorApp, Pending, Problem};
use pnp_sketch::drawing::{Curve, Drawing};
use pnp_sketch::geom::{self, DVec2, Pnp, Scheme, circle_average};

fn harness(app: EditorApp) -> Harness<'static, EditorApp> {
    harness_with_step(app, 1.0 / 60.0)
}

/// The editor in a harness whose clock advances `dt` seconds per frame.
fn harness_with_step(app: EditorApp, dt: f32) -> Harness<'static, EditorApp> {
    let mut h = Harness::builder()
        .with_size([1280.0, 800.0])
        .with_step_dt(dt)
        .build_ui_state(|ui, app: &mut EditorApp| app.show(ui), app);
    h.run();
    h
}

fn example() -> Harness<'static, EditorApp> {
    harness(EditorApp::with_example())
}

/// A press at `from`, a move in steps, a release at `to`.
fn drag(h: &mut Harness<'_, EditorApp>, from: Pos2, to: Pos2) {
    h.hover_at(from);
    h.drag_at(from);
    for k in 1..=8 {
        h.hover_at(from + (to - from) * (k as f32 / 8.0));
    }
    h.drop_at(to);
    h.run();
}

fn click(h: &mut Harness<'_, EditorApp>, at: Pos2) {
    h.hover_at(at);
    h.drag_at(at);
    h.drop_at(at);
    h.run();
}

fn press(h: &mut Harness<'_, EditorApp>, key: Key) {
    h.key_press(key);
    h.run();
}

fn press_cmd(h: &mut Harness<'_, EditorApp>, modifiers: Modifiers, key: Key) {
    h.key_press_modifiers(modifiers, key);
    h.run();
}

fn pnp(x: f64, y: f64, nx: f64, ny: f64) -> Pnp {
    Pnp::new(DVec2::new(x, y), DVec2::new(nx, ny)).unwrap()
}

/// One open polygon along the x axis, normals up, MLR m=3, on its own.
fn line_drawing() -> Drawing {
    Drawing {
        curves: vec![Curve::new(
            false,
            vec![
                pnp(0.0, 0.0, 0.0, 1.0),
                pnp(1.0, 0.3, 0.0, 1.0),
                pnp(2.0, 0.0, 0.0, 1.0),
                pnp(3.0, 0.3, 0.0, 1.0),
            ],
        )],
        ..Drawing::default()
    }
}

/// The curve the editor shows for `curve_ix` is a fresh refinement of its
/// control pairs at the shown levels.
fn assert_shows_a_fresh_refinement(h: &Harness<'_, EditorApp>, curve_ix: usize) {
    let c = &h.state().document().curves[curve_ix];
    let levels = h.state().cache(curve_ix).unwrap().modified.levels;
    assert_eq!(
        h.state().refined(curve_ix).unwrap(),
        geom::refine(geom::Polygon::new(&c.pnps, c.closed), c.scheme, levels)
            .map(|r| r.pnps)
            .unwrap()
            .as_slice()
    );
}

fn point(h: &Harness<'_, EditorApp>, curve_ix: usize, index: usize) -> Pnp {
    h.state().document().curves[curve_ix].pnps[index]
}

#[test]
fn dragging_a_point_moves_it_by_the_dragged_amount_and_changes_the_curve() {
    let mut h = example();
    let before = h.state().document().clone();
    let curve_before = h.state().refined(0).unwrap().to_vec();
    assert!(!curve_before.is_empty());
    let q = point(&h, 0, 3);
    let from = h.state().screen_from_canvas(q.p);
    let delta = Vec2::new(40.0, -30.0);
    drag(&mut h, from, from + delta);

    let ppu = h.state().camera().points_per_unit;
    let moved = point(&h, 0, 3);
    // Screen y points down, canvas y up.
    let want = q.p + DVec2::new(f64::from(delta.x), -f64::from(delta.y)) / ppu;
    assert!(
        (moved.p - want).length() * ppu < 0.01,
        "moved to {:?}, want {want:?}",
        moved.p
    );
    assert_eq!(moved.n, q.n, "a point drag keeps the normal");
    // Only that point changed.
    let mut expected = before.clone();
    expected.curves[0].pnps[3].p = moved.p;
    assert_eq!(h.state().document(), &expected);
    // The curve was recomputed from the moved point.
    let curve_after = h.state().refined(0).unwrap();
    assert_ne!(curve_after, curve_before.as_slice());
    assert_shows_a_fresh_refinement(&h, 0);
    // The whole drag is one undo step.
    press_cmd(&mut h, Modifiers::COMMAND, Key::Z);
    assert_eq!(h.state().document(), &before);
}

#[test]
fn rotating_a_normal_keeps_the_point_and_changes_the_curve() {
    let mut h = example();
    let q = point(&h, 1, 2);
    let curve_before = h.state().refined(1).unwrap().to_vec();
    let tip = h.state().normal_tip_screen(1, 2).unwrap();
    let centre = h.state().screen_from_canvas(q.p);
    // Drag the tip a quarter turn around the point.
    let r = tip - centre;
    let to = centre + Vec2::new(-r.y, r.x);
    drag(&mut h, tip, to);

    let after = point(&h, 1, 2);
    assert_eq!(after.p, q.p, "rotating keeps the point");
    let want_screen = (to - centre).normalized();
    let want = DVec2::new(f64::from(want_screen.x), -f64::from(want_screen.y));
    assert!(
        (after.n - want).length() < 1e-3,
        "{:?} vs {want:?}",
        after.n
    );
    assert!((after.n.length() - 1.0).abs() < 1e-12);
    assert_ne!(h.state().refined(1).unwrap(), curve_before.as_slice());
}

#[test]
fn shift_snaps_the_normal_to_15_degree_steps() {
    let mut h = example();
    let q = point(&h, 1, 0);
    let tip = h.state().normal_tip_screen(1, 0).unwrap();
    let centre = h.state().screen_from_canvas(q.p);
    h.event(egui::Event::ModifiersChanged(Modifiers::SHIFT));
    let to = centre + Vec2::new(37.0, -11.0);
    drag(&mut h, tip, to);
    h.event(egui::Event::ModifiersChanged(Modifiers::NONE));
    h.run();
    let n = point(&h, 1, 0).n;
    let deg = n.y.atan2(n.x).to_degrees();
    assert!(
        ((deg / 15.0).round() * 15.0 - deg).abs() < 1e-9,
        "{deg}° is not a 15° step"
    );
    // 11/37 up is 16.6°: the nearest step is 15°.
    assert!((deg - 15.0).abs() < 1e-9, "{deg}");
}

#[test]
fn undo_and_redo_restore_exactly() {
    let mut h = example();
    let mut states = vec![h.state().document().clone()];
    // Edit 1: drag a point.
    let from = h.state().screen_from_canvas(point(&h, 0, 5).p);
    drag(&mut h, from, from + Vec2::new(25.0, 13.0));
    states.push(h.state().document().clone());
    // Edit 2: reflect the active polygon left-right (J).
    press(&mut h, Key::J);
    states.push(h.state().document().clone());
    // Edit 3: naive normals for the whole polygon (N).
    press(&mut h, Key::N);
    states.push(h.state().document().clone());
    for w in states.windows(2) {
        assert_ne!(w[0], w[1], "each edit changed the drawing");
    }
    for want in states.iter().rev().skip(1) {
        press_cmd(&mut h, Modifiers::COMMAND, Key::Z);
        assert_eq!(h.state().document(), want);
    }
    // Redo with Ctrl+Shift+Z, then Ctrl+Y, then Ctrl+Shift+Z.
    let redo = [
        Modifiers::COMMAND | Modifiers::SHIFT,
        Modifiers::COMMAND,
        Modifiers::COMMAND | Modifiers::SHIFT,
    ];
    for (k, m) in redo.into_iter().enumerate() {
        let key = if m.shift { Key::Z } else { Key::Y };
        press_cmd(&mut h, m, key);
        assert_eq!(h.state().document(), &states[k + 1]);
    }
    // And the refined curve matches the restored document.
    assert_shows_a_fresh_refinement(&h, 0);
}

#[test]
fn inserting_on_an_edge_uses_the_circle_average_normal() {
    let mut h = harness(EditorApp::new(
        turning_drawing(),
        None,
        AppOptions::default(),
    ));
    let (a, b) = (point(&h, 0, 1), point(&h, 0, 2));
    let t = 0.3;
    let at = h.state().screen_from_canvas(a.p.lerp(b.p, t));
    press(&mut h, Key::I);
    click(&mut h, at);
    let c = &h.state().document().curves[0];
    assert_eq!(c.pnps.len(), 5);
    let new = c.pnps[2];
    let ppu = h.state().camera().points_per_unit;
    assert!(
        (new.p - a.p.lerp(b.p, t)).length() * ppu < 0.6,
        "{:?}",
        new.p
    );
    // The parameter the click projects to, and the circle average there.
    let t_hit = (new.p - a.p).dot(b.p - a.p) / (b.p - a.p).length_squared();
    let want = circle_average(a, b, t_hit).unwrap().n;
    assert!((new.n - want).length() < 1e-12);
    assert_eq!(c.pnps[1], a);
    assert_eq!(c.pnps[3], b);
}

/// [`line_drawing`] with normals that turn from pair to pair, so that the
/// circle average's normal differs from the linear one and from either end's.
fn turning_drawing() -> Drawing {
    let mut d = line_drawing();
    for (q, nx) in d.curves[0].pnps.iter_mut().zip([-0.5, 0.2, 0.7, -0.3]) {
        q.n = DVec2::new(nx, 1.0).normalize();
    }
    d
}

#[test]
fn double_click_on_the_curve_inserts_a_point() {
    let mut h = harness(EditorApp::new(
        turning_drawing(),
        None,
        AppOptions::default(),
    ));
    // Hide the control polygon so that the click can only hit the curve.
    h.state_mut().settings_mut().show_control_polygon = false;
    h.run();
    let refined = h.state().refined(0).unwrap().to_vec();
    let target = refined[refined.len() / 2].p;
    let at = h.state().screen_from_canvas(target);
    h.hover_at(at);
    for _ in 0..2 {
        h.drag_at(at);
        h.event(egui::Event::PointerButton {
            pos: at,
            button: egui::PointerButton::Primary,
            pressed: false,
            modifiers: Modifiers::NONE,
        });
    }
    h.run();
    let c = &h.state().document().curves[0];
    assert_eq!(c.pnps.len(), 5, "one point inserted");
    let old = &turning_drawing().curves[0].pnps;
    let k = (0..5).find(|&k| !old.contains(&c.pnps[k])).unwrap();
    let inserted = c.pnps[k];
    assert!(k > 0 && k < 4, "inserted inside, at {k}");
    // The others are untouched, in order.
    assert_eq!([&c.pnps[..k], &c.pnps[k + 1..]].concat(), *old);
    let ppu = h.state().camera().points_per_unit;
    // The new point is on the curve where it was clicked.
    let nearest = refined
        .iter()
        .map(|q| (q.p - inserted.p).length())
        .fold(f64::INFINITY, f64::min);
    assert!(nearest * ppu < 1.0);
    // Its normal is the circle average of its edge's pairs at the parameter
    // of its projection onto the edge.
    let (a, b) = (old[k - 1], old[k]);
    let t = ((inserted.p - a.p).dot(b.p - a.p) / (b.p - a.p).length_squared()).clamp(0.0, 1.0);
    let want = circle_average(a, b, t).unwrap().n;
    assert!(
        (inserted.n - want).length() < 1e-12,
        "normal {:?}, circle average at t = {t}: {want:?}",
        inserted.n
    );
    // Not merely one of the end normals.
    assert!((inserted.n - a.n).length() > 1e-3 && (inserted.n - b.n).length() > 1e-3);
}

#[test]
fn deleting_selected_points() {
    let mut h = harness(EditorApp::new(line_drawing(), None, AppOptions::default()));
    let before = h.state().document().curves[0].pnps.clone();
    let at = h.state().screen_from_canvas(before[1].p);
    click(&mut h, at);
    assert_eq!(
        h.state()
            .view()
            .selected
            .iter()
            .copied()
            .collect::<Vec<_>>(),
        vec![1]
    );
    press(&mut h, Key::Delete);
    let after = &h.state().document().curves[0].pnps;
    assert_eq!(after, &vec![before[0], before[2], before[3]]);
    assert_eq!(
        h.state().refined(0).unwrap().first().unwrap().p,
        before[0].p
    );
}

#[test]
fn extending_an_open_polygon_at_either_end_and_starting_a_new_one() {
    let mut h = harness(EditorApp::new(line_drawing(), None, AppOptions::default()));
    let ppu = h.state().camera().points_per_unit;
    press(&mut h, Key::E);
    // Beyond the last point: appended.
    let last = point(&h, 0, 3).p;
    let at = h.state().screen_from_canvas(last + DVec2::new(0.25, -0.2));
    click(&mut h, at);
    let c = &h.state().document().curves[0];
    assert_eq!(c.pnps.len(), 5);
    assert!((c.pnps[4].p - (last + DVec2::new(0.25, -0.2))).length() * ppu < 0.6);
    // The new normal is perpendicular to the new edge, on the side of the old normal.
    let edge = c.pnps[4].p - c.pnps[3].p;
    assert!(c.pnps[4].n.dot(edge).abs() < 1e-9);
    assert!(c.pnps[4].n.dot(c.pnps[3].n) > 0.0);
    // Before the first point: prepended.
    let first = point(&h, 0, 0).p;
    let at = h.state().screen_from_canvas(first - DVec2::new(0.25, 0.0));
    click(&mut h, at);
    let c = &h.state().document().curves[0];
    assert_eq!(c.pnps.len(), 6);
    assert!((c.pnps[0].p - (first - DVec2::new(0.25, 0.0))).length() * ppu < 0.6);
    // A new polygon: P, then clicks.
    press(&mut h, Key::P);
    for (x, y) in [(0.5, -1.0), (1.5, -1.2), (2.5, -1.0)] {
        let at = h.state().screen_from_canvas(DVec2::new(x, y));
        click(&mut h, at);
    }
    let d = h.state().document();
    assert_eq!(d.curves.len(), 2);
    assert_eq!(d.curves[1].pnps.len(), 3);
    assert!(!d.curves[1].closed);
    assert!(h.state().refined(1).unwrap().len() > 3);
    // Close it with C: the curve is now periodic.
    press(&mut h, Key::C);
    assert!(h.state().document().curves[1].closed);
}

#[test]
fn reflecting_mirrors_points_and_normals() {
    let mut h = example();
    let before = h.state().document().curves[0].pnps.clone();
    let cx = before.iter().map(|q| q.p.x).sum::<f64>() / before.len() as f64;
    let cy = before.iter().map(|q| q.p.y).sum::<f64>() / before.len() as f64;
    // Left-right, through the centroid.
    press(&mut h, Key::J);
    for (a, b) in before.iter().zip(&h.state().document().curves[0].pnps) {
        assert!((b.p.x - (2.0 * cx - a.p.x)).abs() < 1e-12);
        assert_eq!(b.p.y, a.p.y);
        assert!((b.n - DVec2::new(-a.n.x, a.n.y)).length() < 1e-12);
    }
    press_cmd(&mut h, Modifiers::COMMAND, Key::Z);
    // Top-bottom.
    press(&mut h, Key::H);
    for (a, b) in before.iter().zip(&h.state().document().curves[0].pnps) {
        assert_eq!(b.p.x, a.p.x);
        assert!((b.p.y - (2.0 * cy - a.p.y)).abs() < 1e-12);
        assert!((b.n - DVec2::new(a.n.x, -a.n.y)).length() < 1e-12);
    }
    press_cmd(&mut h, Modifiers::COMMAND, Key::Z);
    assert_eq!(h.state().document().curves[0].pnps, before);
    // Across a line picked with two clicks: the vertical line x = 3 (far
    // from every point, so the clicks hit nothing).
    press(&mut h, Key::R);
    let vp = h.state().viewport();
    let x3 = h.state().screen_from_canvas(DVec2::new(3.0, 0.0)).x;
    click(&mut h, Pos2::new(x3, vp.top() + 5.0));
    click(&mut h, Pos2::new(x3, vp.bottom() - 5.0));
    let ppu = h.state().camera().points_per_unit;
    for (a, b) in before.iter().zip(&h.state().document().curves[0].pnps) {
        assert!((b.p.x - (6.0 - a.p.x)).abs() * ppu < 0.05, "{a:?} → {b:?}");
        assert!((b.p.y - a.p.y).abs() * ppu < 0.05);
        assert!((b.n - DVec2::new(-a.n.x, a.n.y)).length() < 1e-3);
    }
}

#[test]
fn switching_the_scheme_from_the_side_panel() {
    let mut h = harness(EditorApp::new(line_drawing(), None, AppOptions::default()));
    let before = h.state().refined(0).unwrap().to_vec();
    h.get_by_label("Scheme").click();
    h.run();
    h.get_by_label("M4Pt").click();
    h.run();
    let c = h.state().document().curves[0].clone();
    assert_eq!(c.scheme, Scheme::m4pt());
    let levels = h.state().cache(0).unwrap().modified.levels;
    let want = geom::refine(geom::Polygon::new(&c.pnps, false), Scheme::m4pt(), levels)
        .unwrap()
        .pnps;
    assert_eq!(h.state().refined(0).unwrap(), want.as_slice());
    assert_ne!(h.state().refined(0).unwrap(), before.as_slice());
    // The linear twin follows: L4Pt, which interpolates the control points.
    let lin = h.state().refined_comparison(0).unwrap();
    assert_eq!(
        lin,
        geom::refine(geom::Polygon::new(&c.pnps, false), Scheme::L4pt, levels)
            .map(|r| r.pnps)
            .unwrap()
            .as_slice()
    );
    // Undo brings MLR back.
    press_cmd(&mut h, Modifiers::COMMAND, Key::Z);
    assert_eq!(h.state().document().curves[0].scheme, Scheme::mlr(3));
}

#[test]
fn toggling_the_comparison_overlay_and_the_side_by_side_view() {
    let mut h = example();
    assert!(h.state().settings().show_comparison);
    let drawn = h.state().stats();
    assert!(drawn.comparison_segments > 0 && drawn.modified_segments > 0);
    press(&mut h, Key::L);
    assert!(!h.state().settings().show_comparison);
    assert_eq!(h.state().stats().comparison_segments, 0);
    assert_eq!(h.state().stats().modified_segments, drawn.modified_segments);
    // The checkbox does the same.
    h.get_by_label("Comparison overlay, dashed (L)").click();
    h.run();
    assert!(h.state().settings().show_comparison);
    assert_eq!(
        h.state().stats().comparison_segments,
        drawn.comparison_segments
    );
    // Side by side, overlay off: modified left, linear right, one camera.
    press(&mut h, Key::L);
    press(&mut h, Key::B);
    press(&mut h, Key::F);
    let vps = h.state().view().viewports_screen.clone();
    assert_eq!(vps.len(), 2);
    assert!(vps[0].right() <= vps[1].left());
    let stats = h.state().stats();
    assert!(stats.comparison_segments > 0 && stats.modified_segments > 0);
    // An edit in the right half shows in both.
    let q = point(&h, 0, 2);
    let cam = *h.state().camera();
    let from = cam.screen_from_canvas(vps[1], q.p);
    drag(&mut h, from, from + Vec2::new(20.0, 0.0));
    let moved = point(&h, 0, 2);
    assert!((moved.p.x - q.p.x - 20.0 / cam.points_per_unit).abs() * cam.points_per_unit < 0.01);
}

#[test]
fn a_failed_load_keeps_the_document_and_names_the_problem() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("broken.json");
    std::fs::write(
        &bad,
        "{\"version\": 1, \"curves\": [\n  {\"points\": [[0, 0], [1, oops]]}\n]}\n",
    )
    .unwrap();
    let mut h = example();
    // Make a change so that the document is not the pristine example.
    press(&mut h, Key::J);
    let before = h.state().document().clone();
    // Open through the in-app path entry (Ctrl+O), as on a bare X session.
    press_cmd(&mut h, Modifiers::COMMAND, Key::O);
    h.get_by_label("Path").click();
    h.run();
    h.event(egui::Event::Text(bad.display().to_string()));
    h.run();
    h.get_by_label("Open").click();
    h.run();
    // Unsaved changes: the discard prompt comes first.
    assert_eq!(h.state().pending(), Some(&Pending::Open(bad.clone())));
    h.get_by_label("Discard").click();
    h.run();
    let message = h
        .state()
        .error_message()
        .expect("an error dialog")
        .to_owned();
    assert!(message.contains("broken.json"), "{message}");
    assert!(message.contains("line 2"), "{message}");
    assert_eq!(h.state().document(), &before);
    assert!(h.state().is_dirty(), "the unsaved changes are still there");
    assert_eq!(h.state().path(), None);
    h.get_by_label("OK").click();
    h.run();
    assert!(h.state().error_message().is_none());
}

#[test]
fn the_title_shows_the_file_and_a_dirty_marker_and_ctrl_s_saves_there() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("sketch.json");
    pnp_sketch::format::save_path_atomic(&file, &line_drawing()).unwrap();
    let drawing = pnp_sketch::format::load_path(&file).unwrap();
    let mut h = harness(EditorApp::new(
        drawing,
        Some(file.clone()),
        AppOptions::default(),
    ));
    assert_eq!(h.state().window_title(), "pnp-sketch — sketch.json");
    let from = h.state().screen_from_canvas(point(&h, 0, 2).p);
    drag(&mut h, from, from + Vec2::new(0.0, -50.0));
    assert!(h.state().is_dirty());
    assert_eq!(h.state().window_title(), "pnp-sketch — sketch.json *");
    // Undo back to the saved state: clean again.
    press_cmd(&mut h, Modifiers::COMMAND, Key::Z);
    assert_eq!(h.state().window_title(), "pnp-sketch — sketch.json");
    press_cmd(&mut h, Modifiers::COMMAND | Modifiers::SHIFT, Key::Z);
    assert!(h.state().is_dirty());
    press_cmd(&mut h, Modifiers::COMMAND, Key::S);
    assert!(!h.state().is_dirty());
    assert_eq!(h.state().window_title(), "pnp-sketch — sketch.json");
    let saved = pnp_sketch::format::load_path(&file).unwrap();
    assert_eq!(&saved, h.state().document());
    let text = std::fs::read_to_string(&file).unwrap();
    assert!(text.contains("\"version\": 1"), "{text}");
}

#[test]
fn the_discard_prompt_guards_new() {
    let mut h = example();
    press_cmd(&mut h, Modifiers::COMMAND, Key::N);
    // Clean: New happens at once.
    assert!(h.state().document().curves.is_empty());
    assert!(h.state().pending().is_none());
    // Dirty it: start a polygon.
    press(&mut h, Key::P);
    click(&mut h, Pos2::new(700.0, 400.0));
    assert!(h.state().is_dirty());
    let before = h.state().document().clone();
    press_cmd(&mut h, Modifiers::COMMAND, Key::N);
    assert_eq!(h.state().pending(), Some(&Pending::New));
    h.get_by_label("Cancel").click();
    h.run();
    assert!(h.state().pending().is_none());
    assert_eq!(h.state().document(), &before);
    press_cmd(&mut h, Modifiers::COMMAND, Key::N);
    h.get_by_label("Discard").click();
    h.run();
    assert!(h.state().document().curves.is_empty());
    assert!(!h.state().is_dirty());
    assert_eq!(h.state().window_title(), "pnp-sketch — untitled");
}

/// The issues of curve 0's cache, as (edge, problem).
fn issues(h: &Harness<'_, EditorApp>) -> Vec<(usize, Problem)> {
    h.state()
        .cache(0)
        .unwrap()
        .issues
        .iter()
        .map(|i| (i.edge, i.problem))
        .collect()
}

#[test]
fn opposite_normals_alone_are_highlighted_and_nothing_else_breaks() {
    let mut d = line_drawing();
    // Point 2's normal turned down: opposite normals on edges 1–2 and 2–3;
    // no two points coincide.
    d.curves[0].pnps[2].n = DVec2::new(0.0, -1.0);
    let mut h = harness(EditorApp::new(d, None, AppOptions::default()));
    assert_eq!(
        issues(&h),
        vec![(1, Problem::OppositeNormals), (2, Problem::OppositeNormals)]
    );
    assert_eq!(h.state().stats().highlighted_edges, 2);
    let c = h.state().cache(0).unwrap();
    assert!(c.modified.error.is_some());
    assert!(c.modified.pnps.iter().all(Pnp::is_finite));
    assert!(!c.comparison.pnps.is_empty());
    press(&mut h, Key::F1);
    h.get_by_label("Keyboard shortcuts");
}

#[test]
fn coincident_points_alone_are_highlighted_and_nothing_else_breaks() {
    // Points 2 and 3 coincide; every normal is the same, so no edge has
    // opposite normals.
    let mut d = line_drawing();
    d.curves[0].pnps[3].p = d.curves[0].pnps[2].p;
    let mut h = harness(EditorApp::new(d, None, AppOptions::default()));
    assert_eq!(issues(&h), vec![(2, Problem::CoincidentPoints)]);
    assert_eq!(h.state().stats().highlighted_edges, 1);
    assert!(
        h.state()
            .cache(0)
            .unwrap()
            .modified
            .pnps
            .iter()
            .all(Pnp::is_finite)
    );
    // Dragging the doubled point away clears the highlight.
    let at = h.state().screen_from_canvas(point(&h, 0, 3).p);
    drag(&mut h, at, at + Vec2::new(30.0, 20.0));
    assert!(h.state().document().is_finite());
    assert_eq!(issues(&h), vec![]);
    assert_eq!(h.state().stats().highlighted_edges, 0);
}

#[test]
fn export_writes_csv_of_the_shown_curve_and_a_png_of_the_asked_size() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = harness(EditorApp::new(line_drawing(), None, AppOptions::default()));
    // CSV through the export dialog.
    press_cmd(&mut h, Modifiers::COMMAND, Key::E);
    h.get_by_label("CSV").click();
    h.run();
    let csv = dir.path().join("curve.csv");
    h.get_by_label("Path").click();
    h.run();
    h.event(egui::Event::Text(csv.display().to_string()));
    h.get_by_label("Export").click();
    h.run();
    assert!(
        h.state().error_message().is_none(),
        "{:?}",
        h.state().error_message()
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    let refined = h.state().refined(0).unwrap();
    let rows: Vec<&str> = text.lines().collect();
    assert_eq!(rows[0], "curve,index,x,y,nx,ny");
    assert_eq!(rows.len(), 1 + refined.len());
    let last: Vec<f64> = rows[rows.len() - 1]
        .split(',')
        .skip(2)
        .map(|v| v.parse().unwrap())
        .collect();
    let q = refined[refined.len() - 1];
    assert_eq!(last, vec![q.p.x, q.p.y, q.n.x, q.n.y]);
    // PNG of an exact size.
    {
        let o = h.state_mut().export_options_mut();
        o.format = pnp_sketch::app::export::ExportFormat::Png;
        o.width = 321;
        o.height = 123;
        o.transparent = true;
    }
    let png = dir.path().join("curve.png");
    h.state_mut().export_to(&png);
    let img = image::open(&png).unwrap().to_rgba8();
    assert_eq!(img.dimensions(), (321, 123));
    assert!(img.pixels().any(|p| p[3] == 0), "transparent background");
    assert!(img.pixels().any(|p| p[3] == 255), "something drawn");
}

#[test]
fn autosave_writes_a_recovery_copy_that_the_next_start_offers() {
    let dir = tempfile::tempdir().unwrap();
    let slots = dir.path().join("data");
    // The first editor gets slot 0.
    let recovery = slots.join("0.json");
    let options = AppOptions {
        recovery_dir: Some(slots.clone()),
        trace: false,
    };
    let mut h = slow_clock(EditorApp::new(line_drawing(), None, options.clone()));
    assert!(!h.state().recovery_offered());
    // One frame at a time (a second each): the frame that makes the drawing
    // dirty starts the clock, and the copy appears exactly 30 frames later.
    let now = |h: &Harness<'_, EditorApp>| h.ctx.input(|i| i.time);
    h.step();
    assert!(!h.state().is_dirty());
    // `step` runs one frame per queued event: the key-down frame, one second
    // after this one, makes the drawing dirty.
    let dirty_at = now(&h) + 1.0;
    h.key_press(Key::J);
    h.step();
    assert!(h.state().is_dirty());
    let mut written_at = None;
    for _ in 0..40 {
        h.step();
        if recovery.exists() {
            written_at = Some(now(&h));
            break;
        }
    }
    assert_eq!(
        written_at.map(|t| t - dirty_at),
        Some(pnp_sketch::app::files::AUTOSAVE_SECONDS),
        "the recovery copy is written {} s after the first unsaved change",
        pnp_sketch::app::files::AUTOSAVE_SECONDS
    );
    let dirty = h.state().document().clone();
    assert_eq!(pnp_sketch::format::load_path(&recovery).unwrap(), dirty);
    // The process dies here (no shutdown). The next start offers the copy.
    drop(h);
    let mut h = harness(EditorApp::new(line_drawing(), None, options.clone()));
    assert!(h.state().recovery_offered());
    h.get_by_label("Recover").click();
    h.run();
    assert_eq!(h.state().document(), &dirty);
    assert!(h.state().is_dirty(), "recovered work is unsaved");
    assert!(!recovery.exists(), "taken");
    // A clean exit leaves nothing behind.
    h.state_mut().shutdown();
    drop(h);
    let h = harness(EditorApp::new(line_drawing(), None, options));
    assert!(!h.state().recovery_offered());
}

/// An editor whose clock runs a second per frame, so autosave comes soon.
fn slow_clock(app: EditorApp) -> Harness<'static, EditorApp> {
    harness_with_step(app, 1.0)
}

#[test]
fn two_running_editors_autosave_apart_and_only_a_dead_one_s_copy_is_offered() {
    let dir = tempfile::tempdir().unwrap();
    let options = AppOptions {
        recovery_dir: Some(dir.path().to_path_buf()),
        trace: false,
    };
    let mut first = slow_clock(EditorApp::new(line_drawing(), None, options.clone()));
    let mut second = slow_clock(EditorApp::new(line_drawing(), None, options.clone()));
    // Different work in each, autosaved.
    press(&mut first, Key::J);
    press(&mut second, Key::H);
    first.run_steps(35);
    second.run_steps(35);
    let first_work = first.state().document().clone();
    let second_work = second.state().document().clone();
    assert_ne!(first_work, second_work);
    let copies: Vec<Drawing> = (0..2)
        .map(|n| pnp_sketch::format::load_path(&dir.path().join(format!("{n}.json"))).unwrap())
        .collect();
    assert!(copies.contains(&first_work) && copies.contains(&second_work));
    // A third editor, started while both run, offers nothing.
    let third = harness(EditorApp::new(line_drawing(), None, options.clone()));
    assert!(!third.state().recovery_offered());
    drop(third);
    // The second one dies; the next start offers exactly its work.
    drop(second);
    let mut next = harness(EditorApp::new(line_drawing(), None, options.clone()));
    assert!(next.state().recovery_offered());
    next.get_by_label("Recover").click();
    next.run();
    assert_eq!(next.state().document(), &second_work);
    // The first one's copy is still there, untouched, until it exits
    // cleanly.
    let on_disk = || -> Vec<Drawing> {
        std::fs::read_dir(dir.path())
            .unwrap()
            .filter_map(Result::ok)
            .map(|e| e.path())
            .filter(|p| p.extension().is_some_and(|x| x == "json"))
            .map(|p| pnp_sketch::format::load_path(&p).unwrap())
            .collect()
    };
    assert!(on_disk().contains(&first_work));
    first.state_mut().shutdown();
    assert!(!on_disk().contains(&first_work));
}

#[test]
fn a_background_image_is_kept_relative_to_the_document() {
    let dir = tempfile::tempdir().unwrap();
    let img_path = dir.path().join("trace.png");
    image::RgbaImage::from_pixel(40, 20, image::Rgba([200, 100, 50, 255]))
        .save(&img_path)
        .unwrap();
    let file = dir.path().join("doc.json");
    let mut h = harness(EditorApp::new(
        line_drawing(),
        Some(file.clone()),
        AppOptions::default(),
    ));
    h.state_mut().choose_background(&img_path);
    h.run();
    assert_eq!(h.state().background_size(), Some([40, 20]));
    let bg = pnp_sketch::drawing::Background::of(h.state().document()).unwrap();
    assert_eq!(bg.path, "trace.png");
    assert!(bg.scale > 0.0 && bg.opacity > 0.0 && bg.opacity <= 1.0);
    press_cmd(&mut h, Modifiers::COMMAND, Key::S);
    let saved = pnp_sketch::format::load_path(&file).unwrap();
    assert_eq!(
        saved.extra.get("background"),
        h.state().document().extra.get("background")
    );
    // Opening the saved file finds the image again.
    let mut h = harness(EditorApp::new(saved, Some(file), AppOptions::default()));
    assert_eq!(h.state().background_size(), Some([40, 20]));
    // The export paints it, blended with its opacity over the white page.
    let opacity = pnp_sketch::drawing::Background::of(h.state().document())
        .unwrap()
        .opacity;
    let blend = |c: u8| (f64::from(c) * opacity + 255.0 * (1.0 - opacity)).round();
    let want = [blend(200), blend(100), blend(50)];
    let shows = |png: &std::path::Path| {
        image::open(png)
            .unwrap()
            .to_rgba8()
            .pixels()
            .any(|p| (0..3).all(|k| (f64::from(p[k]) - want[k]).abs() <= 2.0))
    };
    let png = dir.path().join("export.png");
    h.state_mut().export_options_mut().format = pnp_sketch::app::export::ExportFormat::Png;
    h.state_mut().export_to(&png);
    assert!(h.state().error_message().is_none());
    assert!(shows(&png), "the background is not in the export");
    // Unticked, it is left out.
    h.state_mut().export_options_mut().layers.background = false;
    h.state_mut().export_to(&png);
    assert!(!shows(&png));
    // An image gone from disk: the export is still written, without it, and
    // the status bar names the image.
    h.state_mut().export_options_mut().layers.background = true;
    std::fs::remove_file(&img_path).unwrap();
    h.state_mut().export_to(&png);
    assert!(h.state().error_message().is_none());
    let status = h.state().status_message().unwrap_or_default().to_string();
    assert!(
        status.contains("without the background") && status.contains("trace.png"),
        "{status}"
    );
    assert!(!shows(&png));
}

#[test]
fn the_inspector_sets_exact_coordinates_and_angles() {
    let mut h = harness(EditorApp::new(line_drawing(), None, AppOptions::default()));
    let at = h.state().screen_from_canvas(point(&h, 0, 1).p);
    click(&mut h, at);
    let x = 0.123_456_789_012_345_6;
    h.get_by_label("#1  x").set_value_accesskit(x);
    h.run();
    assert_eq!(point(&h, 0, 1).p.x, x);
    assert_eq!(point(&h, 0, 1).p.y, 0.3);
    h.get_by_label("normal °").set_value_accesskit(30.0);
    h.run();
    let n = point(&h, 0, 1).n;
    assert!((n - DVec2::from_angle(30f64.to_radians())).length() < 1e-15);
    assert!((n.y.atan2(n.x).to_degrees() - 30.0).abs() < 1e-12);
    // Two edits, two undo steps.
    press_cmd(&mut h, Modifiers::COMMAND, Key::Z);
    press_cmd(&mut h, Modifiers::COMMAND, Key::Z);
    assert_eq!(h.state().document(), &line_drawing());
}

/// A file dropped on the window, as the platform hands it over.
#[derive(Debug)]
struct Dropped(std::path::PathBuf);

impl egui::DroppedFile for Dropped {
    fn path(&self) -> &std::path::Path {
        &self.0
    }
    fn bytes(&self) -> Result<Vec<u8>, String> {
        std::fs::read(&self.0).map_err(|e| e.to_string())
    }
}

#[test]
fn dropping_a_file_opens_it_and_remembers_it() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("dropped.json");
    pnp_sketch::format::save_path_atomic(&file, &line_drawing()).unwrap();
    let mut h = example();
    h.input_mut()
        .dropped_files
        .push(std::sync::Arc::new(Dropped(file.clone())));
    h.run();
    assert_eq!(
        h.state().document(),
        &pnp_sketch::format::load_path(&file).unwrap()
    );
    assert_eq!(h.state().path(), Some(file.as_path()));
    assert_eq!(h.state().window_title(), "pnp-sketch — dropped.json");
    let canonical = std::fs::canonicalize(&file).unwrap();
    assert_eq!(h.state().settings().recent_files.first(), Some(&canonical));
}

#[test]
fn f1_and_question_mark_toggle_the_help() {
    let mut h = example();
    assert!(!h.state().help_open());
    press(&mut h, Key::F1);
    assert!(h.state().help_open());
    h.get_by_label("Undo");
    press(&mut h, Key::F1);
    assert!(!h.state().help_open());
    h.key_press_modifiers(Modifiers::SHIFT, Key::Questionmark);
    h.run();
    assert!(h.state().help_open());
    press(&mut h, Key::Escape);
    assert!(!h.state().help_open());
}

#[test]
fn save_as_follows_the_extension_and_quit_asks_first() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = harness(EditorApp::new(line_drawing(), None, AppOptions::default()));
    press(&mut h, Key::J);
    // File ▸ Quit with unsaved changes: the prompt, and Cancel keeps editing.
    h.get_by_label("File").click();
    h.run();
    h.get_by_label("Quit").click();
    h.run();
    assert_eq!(h.state().pending(), Some(&Pending::Quit));
    h.get_by_label("Cancel").click();
    h.run();
    assert!(h.state().pending().is_none());
    // Ctrl+S without a file opens Save As; an .obj path writes OBJ-style text.
    press_cmd(&mut h, Modifiers::COMMAND, Key::S);
    let obj = dir.path().join("pairs.obj");
    h.get_by_label("Path").click();
    h.run();
    h.event(egui::Event::Text(obj.display().to_string()));
    h.get_by_label("Save").click();
    h.run();
    assert!(!h.state().is_dirty());
    let text = std::fs::read_to_string(&obj).unwrap();
    assert!(text.lines().any(|l| l.starts_with("vn ")), "{text}");
    let back = pnp_sketch::format::load_path(&obj).unwrap();
    assert_eq!(back.curves[0].pnps, h.state().document().curves[0].pnps);
    assert_eq!(h.state().window_title(), "pnp-sketch — pairs.obj");
}

#[test]
fn dragging_one_of_several_selected_points_moves_them_together() {
    let mut h = harness(EditorApp::new(line_drawing(), None, AppOptions::default()));
    let before = h.state().document().clone();
    let at = |h: &Harness<'_, EditorApp>, i: usize| h.state().screen_from_canvas(point(h, 0, i).p);
    // Select points 1 and 2 (click, Shift+click).
    let (p1, p2) = (at(&h, 1), at(&h, 2));
    click(&mut h, p1);
    h.event(egui::Event::ModifiersChanged(Modifiers::SHIFT));
    click(&mut h, p2);
    h.event(egui::Event::ModifiersChanged(Modifiers::NONE));
    h.run();
    let from = at(&h, 2);
    let delta = Vec2::new(30.0, -20.0);
    drag(&mut h, from, from + delta);
    let ppu = h.state().camera().points_per_unit;
    let moved = DVec2::new(f64::from(delta.x), -f64::from(delta.y)) / ppu;
    let after = h.state().document().curves[0].pnps.clone();
    for (i, (a, b)) in before.curves[0].pnps.iter().zip(&after).enumerate() {
        if i == 1 || i == 2 {
            assert!(((b.p - a.p) - moved).length() * ppu < 0.01, "point {i}");
            assert_eq!(b.n, a.n);
        } else {
            assert_eq!(a, b, "point {i} moved");
        }
    }
    // The curve follows, and the whole drag is one undo step.
    let c = &h.state().document().curves[0];
    let levels = h.state().cache(0).unwrap().modified.levels;
    assert_eq!(
        h.state().refined(0).unwrap(),
        geom::refine(geom::Polygon::new(&c.pnps, c.closed), c.scheme, levels)
            .map(|r| r.pnps)
            .unwrap()
            .as_slice()
    );
    press_cmd(&mut h, Modifiers::COMMAND, Key::Z);
    assert_eq!(h.state().document(), &before);
}

#[test]
fn shift_dragging_on_empty_canvas_selects_the_points_in_the_rectangle() {
    let mut h = harness(EditorApp::new(line_drawing(), None, AppOptions::default()));
    let before = h.state().document().clone();
    let camera_before = *h.state().camera();
    let at = |h: &Harness<'_, EditorApp>, i: usize| h.state().screen_from_canvas(point(h, 0, i).p);
    // A rectangle around points 1 and 2 only, starting on empty canvas.
    let (p1, p2) = (at(&h, 1), at(&h, 2));
    let from = Pos2::new(p1.x - 15.0, p1.y.min(p2.y) - 60.0);
    let to = Pos2::new(p2.x + 15.0, p1.y.max(p2.y) + 60.0);
    h.event(egui::Event::ModifiersChanged(Modifiers::SHIFT));
    drag(&mut h, from, to);
    h.event(egui::Event::ModifiersChanged(Modifiers::NONE));
    h.run();
    let selected: Vec<usize> = h.state().view().selected.iter().copied().collect();
    assert_eq!(selected, vec![1, 2]);
    // Nothing moved, and the view did not pan.
    assert_eq!(h.state().document(), &before);
    assert_eq!(h.state().camera(), &camera_before);
    // Ctrl+A selects every point; Escape clears.
    press_cmd(&mut h, Modifiers::COMMAND, Key::A);
    let all: Vec<usize> = h.state().view().selected.iter().copied().collect();
    assert_eq!(all, vec![0, 1, 2, 3]);
    press(&mut h, Key::Escape);
    assert!(h.state().view().selected.is_empty());
}

#[test]
fn the_name_field_renames_the_active_polygon_in_one_undo_step() {
    let mut h = harness(EditorApp::new(line_drawing(), None, AppOptions::default()));
    h.get_by_label("Name").click();
    h.run();
    h.event(egui::Event::Text("Left wing".into()));
    h.run();
    // Nothing is written while typing.
    assert_eq!(h.state().document().curves[0].name, "");
    press(&mut h, Key::Enter);
    assert_eq!(h.state().document().curves[0].name, "Left wing");
    assert!(h.state().is_dirty());
    press_cmd(&mut h, Modifiers::COMMAND, Key::Z);
    assert_eq!(h.state().document().curves[0].name, "");
    assert_eq!(h.state().document(), &line_drawing());
}

#[path = "common/atomic.rs"]
mod atomic;

/// Which editor writer [`editor_writer_child`] runs.
const WRITER_ENV: &str = "PNP_SKETCH_TEST_WRITER";
/// The folder it writes in.
const WRITER_DIR_ENV: &str = "PNP_SKETCH_TEST_WRITER_DIR";

/// The child half of [`every_editor_writer_goes_through_write_atomic`]: run
/// as its own process with the fault point armed, it makes the editor write
/// one file (and is killed while doing so). Without its variables it does
/// nothing.
#[test]
#[ignore = "a child process of every_editor_writer_goes_through_write_atomic"]
fn editor_writer_child() {
    let (Some(writer), Some(dir)) = (
        std::env::var_os(WRITER_ENV),
        std::env::var_os(WRITER_DIR_ENV),
    ) else {
        return;
    };
    let dir = std::path::PathBuf::from(dir);
    let writer = writer.to_str().unwrap();
    match writer {
        "save-json" | "save-obj" => {
            let ext = &writer[5..];
            let file = dir.join(format!("drawing.{ext}"));
            let mut h = harness(EditorApp::new(
                line_drawing(),
                Some(file),
                AppOptions::default(),
            ));
            press(&mut h, Key::J);
            press_cmd(&mut h, Modifiers::COMMAND, Key::S);
        }
        "export-png" | "export-svg" | "export-csv" => {
            let mut h = harness(EditorApp::new(line_drawing(), None, AppOptions::default()));
            let format = match writer {
                "export-png" => pnp_sketch::app::export::ExportFormat::Png,
                "export-svg" => pnp_sketch::app::export::ExportFormat::Svg,
                _ => pnp_sketch::app::export::ExportFormat::Csv,
            };
            h.state_mut().export_options_mut().format = format;
            let ext = &writer[7..];
            h.state_mut().export_to(&dir.join(format!("export.{ext}")));
        }
        "work-then-wait" => {
            // Unsaved work, autosaved; then the editor idles like a user's
            // would, until it is killed.
            let options = AppOptions {
                recovery_dir: Some(dir.join("data")),
                trace: false,
            };
            let mut h = slow_clock(EditorApp::new(line_drawing(), None, options));
            press(&mut h, Key::J);
            h.run_steps(40);
            assert!(h.state().is_dirty());
            loop {
                h.step();
                std::thread::sleep(std::time::Duration::from_millis(50));
            }
        }
        "autosave" => {
            let options = AppOptions {
                recovery_dir: Some(dir.join("data")),
                trace: false,
            };
            let mut h = slow_clock(EditorApp::new(line_drawing(), None, options));
            press(&mut h, Key::J);
            h.run_steps(40);
        }
        _ => panic!("unknown writer {writer}"),
    }
    // The fault point never returns: reaching this line means that the
    // writer did not go through write_atomic.
}

/// Every file the editor writes goes through `write_atomic`: Ctrl+S to JSON
/// and to OBJ, Export to PNG, SVG and CSV, and the autosave copy. Each runs
/// in a child process (this test binary, [`editor_writer_child`]) paused by
/// the fault point between writing its temporary file and the rename, and
/// SIGKILLed there: the old file must be intact. A writer that wrote some
/// other way would exit without pausing, and fail this test.
#[test]
fn every_editor_writer_goes_through_write_atomic() {
    let exe = std::env::current_exe().unwrap();
    for (writer, file) in [
        ("save-json", "drawing.json"),
        ("save-obj", "drawing.obj"),
        ("export-png", "export.png"),
        ("export-svg", "export.svg"),
        ("export-csv", "export.csv"),
        ("autosave", "data/0.json"),
    ] {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join(file);
        // The old file; autosave has none (an old copy in the slot would be
        // offered for recovery, which holds autosave back).
        let old = (writer != "autosave").then(|| format!("old {file}\n"));
        if let Some(old) = &old {
            std::fs::write(&target, old).unwrap();
        }
        let mut cmd = std::process::Command::new(&exe);
        cmd.args([
            "--exact",
            "editor_writer_child",
            "--ignored",
            "--test-threads",
            "1",
        ])
        .env(WRITER_ENV, writer)
        .env(WRITER_DIR_ENV, dir.path());
        let tmp = atomic::kill_in_window_keeps_old(
            cmd,
            &dir.path().join("marker"),
            &target,
            old.as_deref().map(str::as_bytes),
            writer,
        );
        // What was about to replace it is the complete new file.
        match writer {
            "save-json" | "autosave" => {
                let text = String::from_utf8(tmp).unwrap();
                let d = pnp_sketch::format::from_json_str(&text, writer).unwrap();
                assert_eq!(d.curves[0].pnps.len(), line_drawing().curves[0].pnps.len());
                assert_ne!(d, line_drawing(), "{writer}: the edit is in the new file");
            }
            "save-obj" => {
                let text = String::from_utf8(tmp).unwrap();
                pnp_sketch::format::from_obj_str(&text, writer).unwrap();
            }
            "export-png" => {
                image::load_from_memory(&tmp).unwrap();
            }
            "export-svg" => {
                let text = String::from_utf8(tmp).unwrap();
                assert_eq!(
                    pnp_sketch::format::from_svg_str(&text, writer).unwrap(),
                    line_drawing()
                );
            }
            _ => {
                let text = String::from_utf8(tmp).unwrap();
                assert!(text.starts_with("curve,index,x,y,nx,ny"), "{text}");
            }
        }
    }
}

/// Crash recovery with a real crash: an editor in a child process (this test
/// binary, [`editor_writer_child`]) has unsaved, autosaved work and is killed
/// with SIGKILL. While it runs, a second editor offers nothing (the slot is
/// alive); after the kill, a new editor offers its copy and recovers exactly
/// its work.
#[test]
fn an_editor_killed_with_sigkill_is_recovered_by_the_next_one() {
    let dir = tempfile::tempdir().unwrap();
    let options = AppOptions {
        recovery_dir: Some(dir.path().join("data")),
        trace: false,
    };
    let copy = dir.path().join("data/0.json");
    // The work the child does: line_drawing mirrored left–right (J).
    let mut reference = harness(EditorApp::new(line_drawing(), None, AppOptions::default()));
    press(&mut reference, Key::J);
    let work = reference.state().document().clone();
    assert_ne!(work, line_drawing());

    let mut child = std::process::Command::new(std::env::current_exe().unwrap())
        .args([
            "--exact",
            "editor_writer_child",
            "--ignored",
            "--test-threads",
            "1",
        ])
        .env(WRITER_ENV, "work-then-wait")
        .env(WRITER_DIR_ENV, dir.path())
        .stdout(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let start = std::time::Instant::now();
    while pnp_sketch::format::load_path(&copy).ok().as_ref() != Some(&work) {
        assert!(
            child.try_wait().unwrap().is_none(),
            "the editor exited by itself"
        );
        assert!(start.elapsed().as_secs() < 300, "no recovery copy in 300 s");
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    // Alive: its slot is taken, and nothing is offered.
    let alive = harness(EditorApp::new(line_drawing(), None, options.clone()));
    assert!(!alive.state().recovery_offered());
    drop(alive);
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    let mut next = harness(EditorApp::new(line_drawing(), None, options));
    assert!(next.state().recovery_offered());
    next.get_by_label("Recover").click();
    next.run();
    assert_eq!(next.state().document(), &work);
    assert!(next.state().is_dirty(), "recovered work is unsaved");
}

/// A path on the command line that does not exist opens an empty drawing
/// bound to it, and the status bar says it is a new file (a typo is seen);
/// Ctrl+S creates it. An existing file, or no path, says nothing of the kind.
#[test]
fn a_command_line_path_that_does_not_exist_says_new_file() {
    let dir = tempfile::tempdir().unwrap();
    let typo = dir.path().join("skecth.json");
    let h = harness(EditorApp::for_path(
        Some(typo.clone()),
        AppOptions::default(),
    ));
    assert!(h.state().document().curves.is_empty());
    let said = format!("New file: {} (not saved yet)", typo.display());
    h.get_by_label(&said);
    assert!(!typo.exists(), "nothing is written before a save");
    let mut h = h;
    h.key_press_modifiers(Modifiers::COMMAND, Key::S);
    h.run();
    assert!(
        pnp_sketch::format::load_path(&typo)
            .unwrap()
            .curves
            .is_empty()
    );

    let file = dir.path().join("sketch.json");
    pnp_sketch::format::save_path_atomic(&file, &line_drawing()).unwrap();
    let h = harness(EditorApp::for_path(Some(file), AppOptions::default()));
    assert_eq!(h.state().document().curves.len(), 1);
    assert!(h.query_by_label_contains("New file").is_none());
    let h = harness(EditorApp::for_path(None, AppOptions::default()));
    assert!(h.query_by_label_contains("New file").is_none());
}

/// The help overlay fits an 860-point-high window: the whole window (its
/// title bar too) is on the screen, and its last row ("F1, ?  This help", after the level keys `[`
/// and `]`) can be scrolled to and then lies on the screen too.
#[test]
fn the_help_scrolls_to_its_last_row_in_an_860_high_window() {
    let size = Vec2::new(1280.0, 860.0);
    let mut h = Harness::builder()
        .with_size(size)
        .with_step_dt(1.0 / 60.0)
        .build_ui_state(
            |ui, app: &mut EditorApp| app.show(ui),
            EditorApp::with_example(),
        );
    h.run();
    press(&mut h, Key::F1);
    let screen = egui::Rect::from_min_size(Pos2::ZERO, size);
    let window = h.get_by_label("Keyboard shortcuts").rect();
    assert!(
        screen.contains_rect(window),
        "the help window at {window:?}"
    );
    h.get_by_label("This help").scroll_to_me();
    h.run();
    let last = h.get_by_label("This help").rect();
    assert!(screen.contains_rect(last), "last row at {last:?}");
    let keys = h.get_by_label("F1, ?").rect();
    assert!(screen.contains_rect(keys), "its keys at {keys:?}");
}

/// The Export dialog names the dashed curve for what it is (the comparison
/// curve, any scheme) and has the curvature-comb switch that `render --comb`
/// has: ticking both puts the comparison curves and the combs in the SVG.
#[test]
fn the_export_dialog_offers_the_comparison_curves_and_the_combs() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = harness(EditorApp::new(line_drawing(), None, AppOptions::default()));
    press_cmd(&mut h, Modifiers::COMMAND, Key::E);
    h.get_by_label("SVG").click();
    h.run();
    assert!(h.query_by_label("linear curves").is_none());
    h.get_by_label("comparison curves").click();
    h.get_by_label("curvature combs").click();
    h.run();
    let svg = dir.path().join("combs.svg");
    h.get_by_label("Path").click();
    h.run();
    h.event(egui::Event::Text(svg.display().to_string()));
    h.get_by_label("Export").click();
    h.run();
    assert!(
        h.state().error_message().is_none(),
        "{:?}",
        h.state().error_message()
    );
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(
        text.contains("<g id=\"curvature-combs\""),
        "no combs in the SVG"
    );
    assert!(text.contains("id=\"comb-curve-0\""), "no comb of curve 0");
    assert!(
        text.contains("id=\"comb-comparison-0\""),
        "no comb of its comparison curve"
    );
    assert!(
        text.contains("<g id=\"comparison-curves\""),
        "no comparison curves"
    );
}

/// Opens the menu `menu` and clicks its item `item`: a button, whose
/// accessible label is its text and its key hint (`Undo Ctrl+Z`).
fn click_menu_item(h: &mut Harness<'_, EditorApp>, menu: &str, item: &str) {
    // The menu's button comes first: the Edit tool's button of the same
    // name stands after the menus.
    h.get_all_by_label(menu).next().unwrap().click();
    h.run();
    h.get_by_role_and_label(egui::accesskit::Role::Button, item)
        .click();
    h.run();
}

/// A menu item does exactly what its key does: Help ▸ Keyboard shortcuts
/// toggles the help as F1 does (it used to only open it), both ways; the key
/// hints are the keymap's; Edit ▸ Undo undoes as Ctrl+Z does, and a tool's
/// button picks the tool as its key does.
#[test]
fn a_menu_item_runs_its_action_as_the_key_does() {
    let mut h = example();
    let help = "Keyboard shortcuts F1";
    click_menu_item(&mut h, "Help", help);
    assert!(h.state().help_open());
    click_menu_item(&mut h, "Help", help);
    assert!(!h.state().help_open(), "the menu item toggles, as F1 does");
    press(&mut h, Key::F1);
    assert!(h.state().help_open());
    click_menu_item(&mut h, "Help", help);
    assert!(!h.state().help_open());

    let before = point(&h, 0, 1);
    press(&mut h, Key::J);
    assert_ne!(point(&h, 0, 1), before);
    click_menu_item(&mut h, "Edit", "Undo Ctrl+Z");
    assert_eq!(point(&h, 0, 1), before, "Edit ▸ Undo undoes the reflection");

    h.get_by_label("Stroke").click();
    h.run();
    assert_eq!(h.state().view().tool, pnp_sketch::app::tools::Tool::Stroke);
}

/// The cursor over the canvas comes from the current tool's `INFO`: the Edit
/// tool grabs a point and shows a crosshair on a normal's tip, the Insert
/// tool shows Copy over an edge, the Move tool Move over a point, the
/// Extend tool a crosshair everywhere, and empty canvas shows the default
/// arrow in the Edit tool.
#[test]
fn each_tool_shows_its_own_cursor() {
    use egui::CursorIcon;
    let mut h = harness(EditorApp::new(line_drawing(), None, AppOptions::default()));
    let cursor_at = |h: &mut Harness<'_, EditorApp>, key: Key, at: Pos2| {
        press(h, key);
        h.hover_at(at);
        h.run();
        h.output().platform_output.cursor_icon
    };
    let on_point = h.state().screen_from_canvas(point(&h, 0, 1).p);
    let on_tip = h.state().normal_tip_screen(0, 1).unwrap();
    let mid = (point(&h, 0, 1).p + point(&h, 0, 2).p) / 2.0;
    let on_edge = h.state().screen_from_canvas(mid);
    // Below the line, away from every point, edge and (upward) normal.
    let empty = on_edge + Vec2::new(0.0, 80.0);
    assert!(h.state().viewport().contains(empty));
    assert_eq!(cursor_at(&mut h, Key::V, on_point), CursorIcon::Grab);
    assert_eq!(cursor_at(&mut h, Key::V, on_tip), CursorIcon::Crosshair);
    assert_eq!(cursor_at(&mut h, Key::V, empty), CursorIcon::Default);
    assert_eq!(cursor_at(&mut h, Key::I, on_edge), CursorIcon::Copy);
    assert_eq!(cursor_at(&mut h, Key::I, on_point), CursorIcon::Default);
    assert_eq!(cursor_at(&mut h, Key::M, on_point), CursorIcon::Move);
    assert_eq!(cursor_at(&mut h, Key::E, empty), CursorIcon::Crosshair);
}
