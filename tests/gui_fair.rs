//! Fair normals in the editor (issue 28), driven like a user through
//! egui_kittest: Shift+N makes the active polygon's normals fair in one undo
//! step, the status bar says the bending energy before → after, and undo
//! gives the normals back bit for bit; with points selected only theirs
//! change. Keep normals fair: dragging a point re-solves its
//! neighbourhood's normals, the dragged point's own among them, and a pinned
//! normal stays.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use egui::{Key, Modifiers, Pos2};
use egui_kittest::Harness;
use pnp_sketch::app::{AppOptions, EditorApp};
use pnp_sketch::drawing::{Curve, Drawing, Levels};
use pnp_sketch::geom::{DVec2, FairOptions, Pnp, Polygon, Scheme, fair_normals, naive_normals};

#[path = "common/editor.rs"]
mod editor;
use editor::harness;

/// Figure 10's polygon with naive normals, M4Pt at level 6.
fn figure10() -> Curve {
    let pts: Vec<DVec2> = [
        [18.0, 0.0],
        [17.74, -5.13],
        [26.9, -8.21],
        [27.27, -8.56],
        [32.59, -7.39],
        [33.24, -6.89],
        [28.2, -3.25],
    ]
    .iter()
    .map(|&[x, y]| DVec2::new(x, y))
    .collect();
    let (normals, _) = naive_normals(&pts, true, &[]).unwrap();
    let pnps = pts
        .iter()
        .zip(&normals)
        .map(|(&p, &n)| Pnp { p, n })
        .collect();
    let mut c = Curve::new(true, pnps);
    c.scheme = Scheme::m4pt();
    c.levels = Levels::Fixed(6);
    c
}

fn editor_with(c: Curve) -> Harness<'static, EditorApp> {
    let drawing = Drawing {
        curves: vec![c],
        ..Drawing::default()
    };
    harness(EditorApp::new(drawing, None, AppOptions::default()))
}

fn pnps(h: &Harness<'_, EditorApp>) -> Vec<Pnp> {
    h.state().document().curves[0].pnps.clone()
}

fn shift_n(h: &mut Harness<'_, EditorApp>) {
    h.key_press_modifiers(Modifiers::SHIFT, Key::N);
    h.run();
}

#[test]
fn shift_n_makes_the_normals_fair_in_one_undo_step() {
    let mut h = editor_with(figure10());
    h.run();
    let before = pnps(&h);
    shift_n(&mut h);
    let after = pnps(&h);
    // The normals are geom::fair_normals' (normalised again by the edit,
    // so to an ulp), the points unchanged.
    let expected = fair_normals(
        Polygon::new(&before, true),
        &FairOptions::new(Scheme::m4pt(), 6),
    )
    .unwrap();
    for ((a, b), n) in after.iter().zip(&before).zip(&expected.normals) {
        assert_eq!(a.p, b.p);
        assert!((a.n - *n).length() < 1e-15, "{:?} against {n:?}", a.n);
    }
    assert_ne!(after, before);
    let status = h.state().status_message().unwrap_or("").to_string();
    assert!(
        status.starts_with("Fair normals: bending energy 1115.") && status.contains("-> 35."),
        "{status}"
    );
    h.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    h.run();
    assert_eq!(pnps(&h), before, "undo restores the normals bit for bit");
    h.key_press_modifiers(Modifiers::COMMAND | Modifiers::SHIFT, Key::Z);
    h.run();
    assert_eq!(pnps(&h), after, "redo brings the fair ones back");
}

fn drag(h: &mut Harness<'_, EditorApp>, from: Pos2, to: Pos2) {
    h.hover_at(from);
    h.drag_at(from);
    for k in 1..=8 {
        h.hover_at(from + (to - from) * (k as f32 / 8.0));
    }
    h.drop_at(to);
    h.run();
}

/// Figure 10 with fair normals and Keep normals fair on, `pins` pinned.
fn keep_fair(pins: &[usize]) -> Harness<'static, EditorApp> {
    let mut c = figure10();
    let fair = fair_normals(
        Polygon::new(&c.pnps, true),
        &FairOptions::new(Scheme::m4pt(), 6),
    )
    .unwrap();
    for (q, n) in c.pnps.iter_mut().zip(fair.normals) {
        // As the editor keeps them: normalised once more.
        q.n = Pnp::new(q.p, n).unwrap().n;
    }
    c.extra.insert("keep_normals_fair".into(), true.into());
    if !pins.is_empty() {
        c.extra
            .insert("pinned_normals".into(), pins.to_vec().into());
    }
    let mut h = editor_with(c);
    h.run();
    h
}

/// Drags point 0 (18, 0) 1.5 canvas units to the left and returns the pairs
/// before and after.
fn drag_point_0(h: &mut Harness<'_, EditorApp>) -> (Vec<Pnp>, Vec<Pnp>) {
    let before = pnps(h);
    let from = h.state().screen_from_canvas(before[0].p);
    let to = h
        .state()
        .screen_from_canvas(before[0].p - DVec2::new(1.5, 0.0));
    drag(h, from, to);
    let after = pnps(h);
    assert!((after[0].p - before[0].p).length() > 0.5, "the point moved");
    (before, after)
}

#[test]
fn keep_fair_drag_re_solves_the_dragged_points_normal() {
    let mut h = keep_fair(&[]);
    let (before, after) = drag_point_0(&mut h);
    assert_ne!(
        after[0].n, before[0].n,
        "the dragged point's normal follows"
    );
    // Points 0 ± 2 are free (7 points, closed: 5, 6, 0, 1, 2); 3 and 4 stay
    // bit for bit.
    assert_eq!(after[3].n, before[3].n);
    assert_eq!(after[4].n, before[4].n);
    // One undo step for the whole drag.
    h.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    h.run();
    assert_eq!(pnps(&h), before);
}

#[test]
fn keep_fair_drag_leaves_a_pinned_normal() {
    let mut h = keep_fair(&[1]);
    let (before, after) = drag_point_0(&mut h);
    assert_ne!(after[0].n, before[0].n);
    assert_eq!(after[1].n, before[1].n, "the pinned normal did not move");
}
