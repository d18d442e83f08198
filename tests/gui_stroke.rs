//! The Stroke tool driven like a user through egui_kittest (no GPU): pointer
//! events along a circle and a sine wave, rounded to whole screen points as
//! a mouse reports them, become polygons whose MLR m=3 limit curve follows
//! the stroked path.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use egui::{Key, Modifiers, Pos2, Rect};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use pnp_sketch::app::{AppOptions, Camera, EditorApp, Tool};
use pnp_sketch::drawing::{Curve, Drawing};
use pnp_sketch::geom::analysis::{ChainTree, Samples};
use pnp_sketch::geom::{DVec2, Pnp, Polygon, Scheme, refine};

#[path = "common/editor.rs"]
mod editor;
use editor::{harness, wait_for_job};

/// How far, in screen points, the limit curve may be from the stroked path
/// (either way).
const FOLLOW_PX: f64 = 2.0;

/// The most pairs a fitted circle stroke may have (the circle average
/// reproduces a circle from three).
const MAX_CIRCLE_PAIRS: usize = 5;

/// The most pairs a fitted stroke of two sine periods may have.
const MAX_SINE_PAIRS: usize = 12;

/// How far the curvature of a fitted circle stroke's curve may be from the
/// true circle's, relative.
const CURVATURE_SPREAD: f64 = 0.05;

/// How far, in degrees, a refined normal of a fitted stroke may be from the
/// true wave's normal (measured 9.8° with 10 pairs; the fit trades normal
/// deviation against distance, see `geom::fit`; without that term some
/// are 60–90° off).
const NORMAL_DEGREES: f64 = 12.0;

/// An empty editor with the Stroke tool picked by its key.
fn editor() -> Harness<'static, EditorApp> {
    let mut h = harness(EditorApp::new(
        Drawing::default(),
        None,
        AppOptions::default(),
    ));
    h.key_press(Key::D);
    h.run();
    assert_eq!(h.state().view().tool, Tool::Stroke);
    h
}

/// The map from canvas units to the screen while a stroke was drawn (the
/// side panel may widen afterwards, to list the new polygon, and move the
/// viewport).
#[derive(Clone, Copy)]
struct Screen {
    camera: Camera,
    viewport: Rect,
}

impl Screen {
    fn of(h: &Harness<'_, EditorApp>) -> Self {
        Self {
            camera: *h.state().camera(),
            viewport: h.state().viewport(),
        }
    }

    fn screen_of(self, p: DVec2) -> DVec2 {
        let s = self.camera.screen_from_canvas(self.viewport, p);
        DVec2::new(f64::from(s.x), f64::from(s.y))
    }
}

/// Presses at the first point of `path`, moves through the others and
/// releases at the last, one frame per event; the positions are rounded to
/// whole points. Returns the path as fed, and the screen it was drawn on.
fn stroke(h: &mut Harness<'_, EditorApp>, path: &[Pos2]) -> (Vec<Pos2>, Screen) {
    let screen = Screen::of(h);
    let fed: Vec<Pos2> = path.iter().map(|p| p.round()).collect();
    h.hover_at(fed[0]);
    h.drag_at(fed[0]);
    for &p in &fed[1..] {
        h.hover_at(p);
    }
    h.drop_at(fed[fed.len() - 1]);
    h.run();
    // The fit runs in the background; the polygon comes when it ends.
    wait_for_job(h);
    (fed, screen)
}

/// A circle of radius 150 points round the viewport's centre, drawn
/// anticlockwise on the screen from its rightmost point, one event per 2°,
/// ending where it began.
fn circle_path(h: &Harness<'_, EditorApp>) -> Vec<Pos2> {
    let c = h.state().viewport().center();
    (0..=180)
        .map(|k| {
            let a = (k as f32 * 2.0).to_radians();
            Pos2::new(c.x + 150.0 * a.cos(), c.y - 150.0 * a.sin())
        })
        .collect()
}

/// Two periods of a sine wave of amplitude 80 and wavelength 300 points,
/// left to right through the viewport's centre, one event per 3 points.
fn sine_path(h: &Harness<'_, EditorApp>) -> Vec<Pos2> {
    let c = h.state().viewport().center();
    (0..=200)
        .map(|k| {
            let x = -300.0 + 3.0 * k as f32;
            Pos2::new(
                c.x + x,
                c.y - 80.0 * (std::f32::consts::TAU * x / 300.0).sin(),
            )
        })
        .collect()
}

/// The stroked path `fed` and the new polygon's limit curve (MLR m=3 at 7
/// levels, well under a point per segment), on the screen: the farthest the
/// curve gets from the path, and the path from the curve.
fn distances(h: &Harness<'_, EditorApp>, (fed, screen): &(Vec<Pos2>, Screen)) -> (f64, f64) {
    let curve = h.state().document().curves.last().unwrap();
    let limit = refine(Polygon::new(&curve.pnps, curve.closed), Scheme::mlr(3), 7)
        .unwrap()
        .pnps;
    let curve_screen: Vec<DVec2> = limit.iter().map(|q| screen.screen_of(q.p)).collect();
    let path: Vec<DVec2> = fed
        .iter()
        .map(|p| DVec2::new(f64::from(p.x), f64::from(p.y)))
        .collect();
    let path_grid = ChainTree::new(&path, false);
    let curve_grid = ChainTree::new(&curve_screen, curve.closed);
    let curve_to_path = curve_screen
        .iter()
        .map(|&p| path_grid.distance(p))
        .fold(0.0, f64::max);
    let path_to_curve = path
        .iter()
        .map(|&p| curve_grid.distance(p))
        .fold(0.0, f64::max);
    (curve_to_path, path_to_curve)
}

#[test]
fn a_circle_stroke_makes_a_closed_polygon_whose_curve_follows_it() {
    let mut h = editor();
    let path = circle_path(&h);
    let drawn = stroke(&mut h, &path);
    let d = h.state().document();
    assert_eq!(d.curves.len(), 1);
    let c = &d.curves[0];
    assert!(c.closed, "a stroke ending at its start is closed");
    assert_eq!(c.scheme, Scheme::mlr(3), "the default scheme");
    assert!(c.corners.is_empty(), "a circle has no corners");
    let (curve_to_path, path_to_curve) = distances(&h, &drawn);
    println!(
        "circle: {} pairs, curve→path {curve_to_path:.3} px, path→curve {path_to_curve:.3} px",
        c.pnps.len()
    );
    assert!(curve_to_path <= FOLLOW_PX, "curve→path {curve_to_path}");
    assert!(path_to_curve <= FOLLOW_PX, "path→curve {path_to_curve}");
    assert!(c.pnps.len() <= MAX_CIRCLE_PAIRS, "{} pairs", c.pnps.len());
    // The comb's curvature (the editor's own refined curve, through
    // `analysis`) is within 5 % of the true circle's, 1/150 per screen
    // point, everywhere.
    let refined = h.state().refined(0).unwrap();
    let samples = Samples::compute(refined, true);
    let want = 1.0 / (150.0 / drawn.1.camera.points_per_unit);
    let (lo, hi) = samples
        .curvature
        .iter()
        .map(|k| k.unwrap().abs())
        .fold((f64::INFINITY, 0.0_f64), |(lo, hi), k| {
            (lo.min(k), hi.max(k))
        });
    println!(
        "circle: curvature {:.4} … {:.4} of {want:.4}",
        lo / want,
        hi / want
    );
    assert!(
        lo >= (1.0 - CURVATURE_SPREAD) * want && hi <= (1.0 + CURVATURE_SPREAD) * want,
        "curvature {lo} … {hi}, true {want}"
    );
    // Drawn anticlockwise on the screen: the normals are on its left, inside
    // (canvas y is up, so the screen's y flips).
    let centre = drawn.1.viewport.center();
    for q in &c.pnps {
        let s = drawn.1.screen_of(q.p);
        let inward = DVec2::new(f64::from(centre.x) - s.x, s.y - f64::from(centre.y));
        assert!(q.n.dot(inward.normalize()) > 0.99, "{q:?}");
    }
    // One undo removes the stroke; the drawing is as before.
    assert!(h.state().can_undo());
    h.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    h.run();
    assert!(h.state().document().curves.is_empty());
    assert!(!h.state().can_undo());
}

#[test]
fn a_sine_stroke_makes_an_open_polygon_whose_curve_follows_it() {
    let mut h = editor();
    let path = sine_path(&h);
    let drawn = stroke(&mut h, &path);
    let d = h.state().document();
    assert_eq!(d.curves.len(), 1);
    let c = &d.curves[0];
    assert!(!c.closed);
    assert_eq!(c.scheme, Scheme::mlr(3));
    assert!(c.corners.is_empty(), "a sine has no corners");
    let (curve_to_path, path_to_curve) = distances(&h, &drawn);
    println!(
        "sine: {} pairs, curve→path {curve_to_path:.3} px, path→curve {path_to_curve:.3} px ({:?})",
        c.pnps.len(),
        h.state().status_message()
    );
    assert!(curve_to_path <= FOLLOW_PX, "curve→path {curve_to_path}");
    assert!(path_to_curve <= FOLLOW_PX, "path→curve {path_to_curve}");
    assert!(c.pnps.len() <= MAX_SINE_PAIRS, "{} pairs", c.pnps.len());
    // The curve's normals are the wave's own, on its left (drawn left to
    // right: up, canvas y being up): at screen x the wave's screen slope is
    // y' = −80·k·cos(k·x), k = 2π/300, so its canvas tangent is (1, −y') and
    // its left normal (y', 1). (The control normals of a fitted polygon are
    // unknowns of the fit, not samples of the wave: the refined normals are
    // what must match.) Measured away from the open ends' first 5 % and at
    // 7 levels.
    let centre = drawn.1.viewport.center();
    let k = std::f64::consts::TAU / 300.0;
    let limit = refine(Polygon::new(&c.pnps, false), c.scheme, 7)
        .unwrap()
        .pnps;
    let skip = limit.len() / 20;
    let worst = limit[skip..limit.len() - skip]
        .iter()
        .map(|q| {
            let x = drawn.1.screen_of(q.p).x - f64::from(centre.x);
            let slope = -80.0 * k * (k * x).cos();
            q.n.angle_to(DVec2::new(slope, 1.0)).abs().to_degrees()
        })
        .fold(0.0, f64::max);
    println!("sine: refined normals within {worst:.2}° of the wave's");
    assert!(
        worst < NORMAL_DEGREES,
        "a refined normal is {worst}° off the wave's"
    );
    h.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    h.run();
    assert!(h.state().document().curves.is_empty());
}

/// The triangle a stroke of [`triangle_path`] follows, on the screen.
fn triangle_vertices(h: &Harness<'_, EditorApp>) -> [Pos2; 3] {
    let c = h.state().viewport().center();
    [
        Pos2::new(c.x - 120.0, c.y + 80.0),
        Pos2::new(c.x + 120.0, c.y + 80.0),
        Pos2::new(c.x, c.y - 120.0),
    ]
}

/// Round the triangle of [`triangle_vertices`], one event per 3 points or
/// less, ending where it began.
fn triangle_path(h: &Harness<'_, EditorApp>) -> Vec<Pos2> {
    let v = triangle_vertices(h);
    let mut path = Vec::new();
    for i in 0..3 {
        let (a, b) = (v[i], v[(i + 1) % 3]);
        let steps = (a.distance(b) / 3.0).ceil() as usize;
        path.extend((0..steps).map(|k| a.lerp(b, k as f32 / steps as f32)));
    }
    path.push(v[0]);
    path
}

/// The stroke of a triangle gives three corners, near its vertices, and
/// straight sides: the curve between two corners is the segment between
/// them, and every refined point is within the tolerance of the triangle.
#[test]
fn a_triangle_stroke_makes_three_corners_and_straight_sides() {
    let mut h = editor();
    let path = triangle_path(&h);
    let vertices: Vec<DVec2> = triangle_vertices(&h)
        .iter()
        .map(|p| DVec2::new(f64::from(p.x.round()), f64::from(p.y.round())))
        .collect();
    let (_, screen) = stroke(&mut h, &path);
    let d = h.state().document();
    assert_eq!(d.curves.len(), 1);
    let c = &d.curves[0];
    assert!(c.closed);
    assert_eq!(c.corners.len(), 3, "{:?}", c.corners);
    assert_eq!(c.pnps.len(), 3, "{:?}", c.pnps);
    for corner in &c.corners {
        let at = screen.screen_of(c.pnps[corner.index].p);
        let near = vertices
            .iter()
            .map(|v| v.distance(at))
            .fold(f64::INFINITY, f64::min);
        assert!(near <= 1.5, "corner at {at} is {near} px from a vertex");
    }
    let refined = refine(
        Polygon::new(&c.pnps, true).with_corners(&c.corners),
        c.scheme,
        7,
    )
    .unwrap();
    // In canvas units: the screen map is in f32.
    let corner_at: Vec<DVec2> = refined
        .corners
        .iter()
        .map(|k| refined.pnps[k.index].p)
        .collect();
    assert_eq!(corner_at.len(), 3);
    for (j, q) in refined.pnps.iter().enumerate() {
        // The piece j is on: between corner `side` and the next.
        let side = refined.corners.iter().filter(|k| k.index <= j).count() - 1;
        let (a, b) = (corner_at[side], corner_at[(side + 1) % 3]);
        let off_chord = pnp_sketch::geom::analysis::point_segment_distance(q.p, a, b);
        assert!(
            off_chord <= 1e-9 * a.distance(b),
            "point {j} at {} is {off_chord} off its side",
            q.p
        );
        let p = screen.screen_of(q.p);
        let off_triangle = (0..3)
            .map(|i| {
                pnp_sketch::geom::analysis::point_segment_distance(
                    p,
                    vertices[i],
                    vertices[(i + 1) % 3],
                )
            })
            .fold(f64::INFINITY, f64::min);
        assert!(
            off_triangle <= FOLLOW_PX,
            "point {j} at {p} is {off_triangle} px off"
        );
    }
}

#[test]
fn the_tolerance_slider_sets_the_fit_tolerance() {
    let mut h = editor();
    // The slider is on the toolbar while the Stroke tool is on.
    assert!(
        h.query_all_by_label_contains("Simplify (px)")
            .next()
            .is_some()
    );
    let path = sine_path(&h);
    h.state_mut().settings_mut().stroke_tolerance_px = 0.8;
    stroke(&mut h, &path);
    let fine = h.state().document().curves[0].pnps.len();
    let fitted = |h: &Harness<'_, EditorApp>| {
        h.state()
            .status_message()
            .is_some_and(|m| m.contains("fitted within"))
    };
    assert!(fitted(&h), "{:?}", h.state().status_message());
    h.state_mut().settings_mut().stroke_tolerance_px = 8.0;
    stroke(&mut h, &path);
    let coarse = h.state().document().curves[1].pnps.len();
    assert!(fitted(&h), "{:?}", h.state().status_message());
    // A looser tolerance never needs more pairs (on this stroke both fits
    // take the same number: the normal-deviation term, weighted by the
    // tolerance, keeps the looser one from dropping any).
    assert!(coarse <= fine, "{coarse} points at 8 px, {fine} at 0.8 px");
    // Each stroke was one undo step.
    for left in [1, 0] {
        h.key_press_modifiers(Modifiers::COMMAND, Key::Z);
        h.run();
        assert_eq!(h.state().document().curves.len(), left);
    }
}

#[test]
fn a_stroke_over_a_point_draws_and_moves_nothing() {
    let mut h = harness(EditorApp::with_example());
    let before = h.state().document().clone();
    h.key_press(Key::D);
    h.run();
    let q = before.curves[0].pnps[0].p;
    let from = h.state().screen_from_canvas(q);
    let path: Vec<Pos2> = (0..=40)
        .map(|k| from + egui::Vec2::new(4.0 * k as f32, 0.0))
        .collect();
    stroke(&mut h, &path);
    let after = h.state().document();
    assert_eq!(after.curves.len(), before.curves.len() + 1);
    assert_eq!(&after.curves[..before.curves.len()], &before.curves[..]);
    assert_eq!(h.state().view().active, Some(before.curves.len()));
}

#[test]
fn a_dab_makes_no_polygon() {
    let mut h = editor();
    let c = h.state().viewport().center();
    // 8 points: a drag (past egui's click distance), shorter than 12.
    let dab = [
        c,
        c + egui::Vec2::new(4.0, 0.0),
        c + egui::Vec2::new(8.0, 0.0),
    ];
    stroke(&mut h, &dab);
    assert!(h.state().document().curves.is_empty());
    assert!(
        h.state()
            .status_message()
            .is_some_and(|m| m.contains("too short")),
        "{:?}",
        h.state().status_message()
    );
    assert!(!h.state().can_undo());
}

#[test]
fn simplify_polygon_refits_a_dense_circle_to_three_pairs_in_one_undo_step() {
    // A closed polygon of 31 pairs on a circle of radius 3 with radial
    // normals, its points a little uneven (as RDP keeps them): its curve is
    // the circle, which three pairs make.
    let pnps: Vec<Pnp> = (0..31)
        .map(|k| {
            let t =
                std::f64::consts::TAU * (f64::from(k) + 0.3 * (f64::from(k) * 1.7).sin()) / 31.0;
            let n = DVec2::from_angle(t);
            Pnp::new(3.0 * n, -n).unwrap()
        })
        .collect();
    let drawing = Drawing {
        curves: vec![Curve::new(true, pnps)],
        ..Drawing::default()
    };
    let mut h = harness(EditorApp::new(drawing, None, AppOptions::default()));
    h.state_mut().set_active(0);
    h.run();
    h.key_press(Key::Q);
    h.run();
    wait_for_job(&mut h);
    let c = &h.state().document().curves[0];
    assert_eq!(c.pnps.len(), 3, "{:?}", h.state().status_message());
    assert!(c.closed);
    let status = h.state().status_message().unwrap();
    assert!(status.contains("31 pairs to 3"), "{status}");
    // Still the circle: the refit's curve is within the tolerance (2 screen
    // points) of radius 3.
    let tolerance = 2.0 / h.state().camera().points_per_unit;
    for q in refine(Polygon::new(&c.pnps, true), c.scheme, 6)
        .unwrap()
        .pnps
    {
        assert!((q.p.length() - 3.0).abs() <= tolerance, "{q:?}");
    }
    // One undo step brings the 31 pairs back.
    h.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    h.run();
    assert_eq!(h.state().document().curves[0].pnps.len(), 31);
    // Three pairs cannot be simplified further: nothing changes.
    h.key_press_modifiers(Modifiers::COMMAND | Modifiers::SHIFT, Key::Z);
    h.run();
    h.key_press(Key::Q);
    h.run();
    wait_for_job(&mut h);
    assert_eq!(h.state().document().curves[0].pnps.len(), 3);
    assert!(h.state().status_message().unwrap().contains("as few"));
}

/// Simplify refits a polygon with corners piece by piece and keeps its
/// corners, each at its point exactly: a "D" of 13 pairs (a straight side
/// on x = 0 and a half circle of radius 3) becomes fewer pairs with the
/// same two corners, and its straight side stays on x = 0.
#[test]
fn simplify_refits_a_polygon_with_corners_and_keeps_them() {
    let (bottom, top) = (DVec2::new(0.0, -3.0), DVec2::new(0.0, 3.0));
    let mut pnps = vec![
        Pnp::new(bottom, DVec2::NEG_Y).unwrap(),
        Pnp::new(DVec2::new(0.0, -1.0), DVec2::NEG_X).unwrap(),
        Pnp::new(DVec2::new(0.0, 1.0), DVec2::NEG_X).unwrap(),
        Pnp::new(top, DVec2::NEG_X).unwrap(),
    ];
    // Clockwise from the top round the right, normals radial outwards
    // (left of the direction, as on the side).
    pnps.extend((1..10).map(|k| {
        let n = DVec2::from_angle(
            std::f64::consts::FRAC_PI_2 - std::f64::consts::PI * f64::from(k) / 10.0,
        );
        Pnp::new(3.0 * n, n).unwrap()
    }));
    let mut curve = Curve::new(true, pnps);
    curve.corners = vec![
        pnp_sketch::geom::Corner {
            index: 0,
            out: DVec2::NEG_X,
        },
        pnp_sketch::geom::Corner {
            index: 3,
            out: DVec2::Y,
        },
    ];
    let before = curve.clone();
    let drawing = Drawing {
        curves: vec![curve],
        ..Drawing::default()
    };
    let mut h = harness(EditorApp::new(drawing, None, AppOptions::default()));
    h.state_mut().set_active(0);
    h.run();
    h.key_press(Key::Q);
    h.run();
    wait_for_job(&mut h);
    let after = h.state().document().curves[0].clone();
    let status = h.state().status_message().unwrap();
    assert!(after.pnps.len() < 13, "{status}: {:?}", after.pnps);
    assert_eq!(after.corners.len(), 2, "{:?}", after.corners);
    let mut corner_points: Vec<DVec2> = after
        .corners
        .iter()
        .map(|k| after.pnps[k.index].p)
        .collect();
    corner_points.sort_by(|a, b| a.y.total_cmp(&b.y));
    assert_eq!(corner_points, [bottom, top]);
    let refined = refine(
        Polygon::new(&after.pnps, true).with_corners(&after.corners),
        after.scheme,
        6,
    )
    .unwrap();
    // The tolerance: the slider's default 2 screen points, in canvas units.
    let tolerance = 2.0 / h.state().camera().points_per_unit;
    for q in &refined.pnps {
        let on_side = q.p.x.abs() <= 1e-9;
        let on_arc = q.p.x > 0.0 && (q.p.length() - 3.0).abs() <= tolerance;
        assert!(
            on_side || on_arc,
            "{q:?} is on neither the side nor the arc"
        );
    }
    // One undo step restores it exactly, and redo brings the refit back.
    h.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    h.run();
    assert_eq!(h.state().document().curves[0], before);
    h.key_press_modifiers(Modifiers::COMMAND | Modifiers::SHIFT, Key::Z);
    h.run();
    assert_eq!(h.state().document().curves[0], after);
}

/// A hand's circle in the real editor: radius 150 points, one event per
/// 1.5°, each position jittered by σ = 1.5 points (a fixed sequence) and
/// rounded to whole points, drawn 20° past its start. It becomes a closed
/// polygon of at most four pairs, with no corner, within the tolerance
/// (the team's first try in a real window gave 38 points and 33 corners at
/// this jitter), and the status bar says the noise it found.
#[test]
fn a_jittered_circle_drawn_past_its_start_is_a_few_pairs_without_corners() {
    let mut h = editor();
    let c = h.state().viewport().center();
    let mut state: u64 = 0x9e37_79b9_7f4a_7c15;
    let mut uniform = || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        ((state >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    };
    let mut gauss = || {
        let (u, v) = (uniform(), uniform());
        ((-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()) as f32
    };
    let path: Vec<Pos2> = (0..=253)
        .map(|k| {
            let a = (k as f32 * 1.5).to_radians();
            Pos2::new(
                c.x + 150.0 * a.cos() + 1.5 * gauss(),
                c.y - 150.0 * a.sin() + 1.5 * gauss(),
            )
        })
        .collect();
    stroke(&mut h, &path);
    let d = h.state().document();
    assert_eq!(d.curves.len(), 1);
    let curve = &d.curves[0];
    let status = h.state().status_message().unwrap_or_default().to_owned();
    assert!(curve.closed, "{status}");
    assert!(curve.corners.is_empty(), "{:?}: {status}", curve.corners);
    assert!(
        curve.pnps.len() <= 4,
        "{} pairs: {status}",
        curve.pnps.len()
    );
    assert!(status.contains("fitted within"), "{status}");
    assert!(status.contains("noise"), "{status}");
}
