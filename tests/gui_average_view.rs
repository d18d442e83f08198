//! The average view (issue 21 §2), a side-panel section: the selected
//! edge's circle average with its special cases named, driven through the
//! real editor (egui_kittest, no GPU).
#![allow(clippy::unwrap_used, clippy::expect_used)]

#[path = "common/editor.rs"]
mod editor;

use editor::harness;
use egui::Pos2;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use pnp_sketch::app::panels::average_view::{
    CONIC_COLOUR, MARKER_RADIUS, OMEGA_COLOUR, PICTURE_LABEL, PictureTransform, arc_extent,
    arc_points, pairs_of, picture_extent, primitive_of, transform_id,
};
use pnp_sketch::app::{AppOptions, EditorApp};
use pnp_sketch::drawing::{Curve, Drawing};
use pnp_sketch::geom::{
    Average, AverageCase, DVec2, EdgeRule, Pnp, Polygon, Scheme, average_construction,
    circle_average, edge_conic, refine,
};

fn pnp(x: f64, y: f64, angle_deg: f64) -> Pnp {
    Pnp::new(DVec2::new(x, y), DVec2::from_angle(angle_deg.to_radians())).unwrap()
}

fn click(h: &mut Harness<'_, EditorApp>, at: Pos2) {
    h.hover_at(at);
    h.drag_at(at);
    h.drop_at(at);
    h.run();
}

/// Pairs 0 → 1 with parallel normals, 1 → 2 turning by 45°, 2 → 3 with
/// opposite normals.
fn drawing() -> Drawing {
    Drawing {
        curves: vec![Curve::new(
            false,
            vec![
                pnp(0.0, 0.0, 90.0),
                pnp(2.0, 0.0, 90.0),
                pnp(4.0, 1.0, 45.0),
                pnp(6.0, 0.0, 225.0),
            ],
        )],
        ..Drawing::default()
    }
}

/// Clicking a point shows the edge to the next one, and the view names its
/// case: the segment, the arc (with its θ), the undefined average.
#[test]
fn the_view_names_each_case_of_the_selected_edge() {
    let mut h = harness(EditorApp::new(drawing(), None, AppOptions::default()));
    h.run();
    assert!(
        h.query_by_label_contains("Select an edge's point")
            .is_some()
    );
    let points: Vec<DVec2> = h.state().document().curves[0]
        .pnps
        .iter()
        .map(|q| q.p)
        .collect();
    for (i, want) in [
        (0, "parallel normals: the segment"),
        (1, "arc of the selected circle"),
        (2, "opposite normals: undefined"),
    ] {
        let at = h.state().screen_from_canvas(points[i]);
        click(&mut h, at);
        h.run();
        assert!(
            h.query_by_label_contains(want).is_some(),
            "pair {i}: {want}"
        );
    }
    let at = h.state().screen_from_canvas(points[1]);
    click(&mut h, at);
    h.run();
    assert!(h.query_by_label_contains("θ = 45.00°").is_some());
}

/// The arc the view draws, for ω from −1 to 2 in steps of 1/8 (−1/8 and 9/8
/// among them), lies on the construction's selected circle, whose centre and
/// radius come from the chord and θ alone.
#[test]
fn the_drawn_arc_lies_on_the_selected_circle() {
    let d = drawing();
    let (a, b) = (d.curves[0].pnps[1], d.curves[0].pnps[2]);
    let c = average_construction(a, b);
    assert_eq!(c.case, AverageCase::Arc);
    let circle = c.circle().unwrap();
    let points = arc_points(a, b, -1.0, 2.0, 24).unwrap();
    assert_eq!(points.len(), 25);
    for (k, p) in points.iter().enumerate() {
        let off = ((*p - circle.centre).length() - circle.radius).abs();
        assert!(off < 1e-12, "ω = {}: {off}", -1.0 + k as f64 / 8.0);
    }
    assert_eq!(pairs_of(&[3], 4, false), Some((2, 3)));
    assert_eq!(pairs_of(&[3], 4, true), Some((3, 0)));
    assert_eq!(pairs_of(&[0, 2], 4, false), Some((0, 2)));
    assert_eq!(pairs_of(&[], 4, false), None);
}

/// The centres of the painted `p_ω` markers of the last frame (filled
/// circles of the marker's radius and colour), in screen points.
fn omega_markers(h: &Harness<'_, EditorApp>) -> Vec<Pos2> {
    fn walk(shape: &egui::Shape, out: &mut Vec<Pos2>) {
        match shape {
            egui::Shape::Vec(shapes) => shapes.iter().for_each(|s| walk(s, out)),
            egui::Shape::Circle(c) if c.fill == OMEGA_COLOUR && c.radius == MARKER_RADIUS => {
                out.push(c.center);
            }
            _ => {}
        }
    }
    let mut out = Vec::new();
    for clipped in &h.output().shapes {
        walk(&clipped.shape, &mut out);
    }
    out
}

/// The picture's transform for the pairs `a`, `b`: [`PictureTransform::fit`]
/// on the picture's rect as the accessibility tree reports it, checked
/// against the one the view kept for its last frame.
fn picture_transform(h: &Harness<'_, EditorApp>, a: Pnp, b: Pnp) -> PictureTransform {
    let rect = h.get_by_label(PICTURE_LABEL).rect();
    let t = PictureTransform::fit(&arc_extent(a, b), rect);
    let kept: Option<PictureTransform> = h.ctx.data(|d| d.get_temp(transform_id()));
    assert_eq!(kept, Some(t), "the view's own map");
    t
}

/// The one painted `p_ω` marker, mapped back to canvas space.
fn marker_canvas(h: &Harness<'_, EditorApp>, a: Pnp, b: Pnp) -> DVec2 {
    let markers = omega_markers(h);
    assert_eq!(markers.len(), 1, "one p_ω marker: {markers:?}");
    picture_transform(h, a, b).canvas_from_screen(markers[0])
}

/// Sets the ω slider through its widget (AccessKit's set-value) and runs.
fn set_omega(h: &mut Harness<'_, EditorApp>, omega: f64) {
    h.get_by_role_and_label(egui::accesskit::Role::Slider, "ω")
        .set_value_accesskit(omega);
    h.run();
}

/// For ω from −1 to 2 in steps of 1/8 (−1/8 and 9/8 among them), set on
/// the slider, the painted `p_ω` marker, mapped back through the picture's
/// map, is `circle_average(a, b, ω)` to within 0.05 screen points.
#[test]
fn the_drawn_p_omega_is_the_circle_average_for_every_omega() {
    let mut h = harness(EditorApp::new(drawing(), None, AppOptions::default()));
    let (a, b) = {
        let pnps = &h.state().document().curves[0].pnps;
        (pnps[1], pnps[2])
    };
    let at = h.state().screen_from_canvas(a.p);
    click(&mut h, at);
    let ppu = picture_transform(&h, a, b).points_per_unit;
    for k in -8..=16 {
        let omega = f64::from(k) / 8.0;
        set_omega(&mut h, omega);
        let want = circle_average(a, b, omega).unwrap().p;
        let drawn = marker_canvas(&h, a, b);
        let off_screen = (drawn - want).length() * ppu;
        assert!(off_screen < 0.05, "ω = {omega}: {off_screen} points off");
    }
}

/// A press and a move in steps with the button held, run: the drag is
/// under way (the caller drops it).
fn drag_without_drop(h: &mut Harness<'_, EditorApp>, from: Pos2, to: Pos2) {
    h.hover_at(from);
    h.drag_at(from);
    for k in 1..=8 {
        h.hover_at(from + (to - from) * (k as f32 / 8.0));
    }
    h.run();
}

/// The view's `p_ω` label for the circle average of `a` and `b` at ω = ½.
fn p_omega_label(a: Pnp, b: Pnp) -> String {
    let q = circle_average(a, b, 0.5).unwrap();
    format!(
        "p_ω = ({:.4}, {:.4})  n_ω = ({:.4}, {:.4})",
        q.p.x, q.p.y, q.n.x, q.n.y
    )
}

/// While a point or a normal of the shown edge is being dragged (the
/// button still held), the view already shows the moved pairs' circle
/// average: its label, its marker and θ, without a new selection. Both
/// pairs of an edge are dragged: the first (pair 0 of edge 0 → 1, point and
/// normal) and the second (pair 2 of edge 1 → 2, selected as the open
/// polygon's last point).
#[test]
fn dragging_either_pair_updates_the_view_live() {
    let drawing = Drawing {
        curves: vec![Curve::new(
            false,
            vec![
                pnp(0.0, 0.0, 100.0),
                pnp(2.0, 0.5, 70.0),
                pnp(4.0, 0.0, 30.0),
            ],
        )],
        ..Drawing::default()
    };
    let mut h = harness(EditorApp::new(drawing, None, AppOptions::default()));
    let pairs = |h: &Harness<'_, EditorApp>, i: usize, j: usize| {
        let pnps = &h.state().document().curves[0].pnps;
        (pnps[i], pnps[j])
    };
    let check = |h: &Harness<'_, EditorApp>, i: usize, j: usize| {
        let (a, b) = pairs(h, i, j);
        let label = p_omega_label(a, b);
        assert!(h.query_by_label(&label).is_some(), "{label}");
        let theta = format!(
            "pairs {i} and {j}: θ = {:.2}°",
            average_construction(a, b).theta.to_degrees()
        );
        assert!(h.query_by_label(&theta).is_some(), "{theta}");
        let drawn = marker_canvas(h, a, b);
        let want = circle_average(a, b, 0.5).unwrap().p;
        let ppu = picture_transform(h, a, b).points_per_unit;
        assert!(
            (drawn - want).length() * ppu < 0.05,
            "{drawn} against {want}"
        );
        label
    };
    // The first pair of edge 0 → 1: its point, then its normal.
    let at = h.state().screen_from_canvas(pairs(&h, 0, 1).0.p);
    click(&mut h, at);
    let before = check(&h, 0, 1);
    drag_without_drop(&mut h, at, at + egui::vec2(-30.0, 25.0));
    let moved = check(&h, 0, 1);
    assert_ne!(moved, before, "the point moved");
    h.drop_at(at + egui::vec2(-30.0, 25.0));
    h.run();
    let theta_before = average_construction(pairs(&h, 0, 1).0, pairs(&h, 0, 1).1).theta;
    let tip = h.state().normal_tip_screen(0, 0).unwrap();
    let centre = h.state().screen_from_canvas(pairs(&h, 0, 1).0.p);
    let r = tip - centre;
    drag_without_drop(
        &mut h,
        tip,
        centre + 0.7 * egui::vec2(r.x - 0.5 * r.y, r.y + 0.5 * r.x),
    );
    check(&h, 0, 1);
    let theta_after = average_construction(pairs(&h, 0, 1).0, pairs(&h, 0, 1).1).theta;
    assert!(
        (theta_after - theta_before).abs() > 0.05,
        "the normal turned"
    );
    h.drop_at(centre + 0.7 * egui::vec2(r.x - 0.5 * r.y, r.y + 0.5 * r.x));
    h.run();
    // The second pair of edge 1 → 2.
    let at = h.state().screen_from_canvas(pairs(&h, 1, 2).1.p);
    click(&mut h, at);
    let before = check(&h, 1, 2);
    drag_without_drop(&mut h, at, at + egui::vec2(20.0, -35.0));
    let moved = check(&h, 1, 2);
    assert_ne!(moved, before, "the point moved");
    assert_eq!(
        h.state()
            .view()
            .selected
            .iter()
            .copied()
            .collect::<Vec<_>>(),
        [2]
    );
    h.drop_at(at + egui::vec2(20.0, -35.0));
    h.run();
}

/// Seven samples of the ellipse with semi-axes 3 and 2 about (5, −1), with
/// their outward normals, as a closed curve of `scheme`.
fn ellipse_curve(scheme: Scheme) -> Curve {
    let centre = DVec2::new(5.0, -1.0);
    let pnps = [0.1, 0.9, 1.7, 2.2, 3.3, 4.4, 5.5]
        .iter()
        .map(|&t: &f64| {
            let p = centre + DVec2::new(3.0 * t.cos(), 2.0 * t.sin());
            // ∇(x²/9 + y²/4) at p − centre.
            let g = DVec2::new(2.0 * (p.x - centre.x) / 9.0, (p.y - centre.y) / 2.0);
            Pnp::new(p, g).unwrap()
        })
        .collect();
    let mut curve = Curve::new(true, pnps);
    curve.scheme = scheme;
    curve
}

/// The painted polylines of the last frame stroked in `colour`, in screen
/// points.
fn polylines(h: &Harness<'_, EditorApp>, colour: egui::Color32) -> Vec<Vec<Pos2>> {
    fn walk(shape: &egui::Shape, colour: egui::Color32, out: &mut Vec<Vec<Pos2>>) {
        match shape {
            egui::Shape::Vec(shapes) => shapes.iter().for_each(|s| walk(s, colour, out)),
            egui::Shape::Path(path)
                if path.stroke.color == egui::epaint::ColorMode::Solid(colour) =>
            {
                out.push(path.points.clone());
            }
            _ => {}
        }
    }
    let mut out = Vec::new();
    for clipped in &h.output().shapes {
        walk(&clipped.shape, colour, &mut out);
    }
    out
}

/// For an edge of a `conic` curve the view names the scheme's rule and its
/// patch, and for an MLR and an LLR curve it says whose rule the arc is.
#[test]
fn the_view_names_the_schemes_rule_for_the_edge() {
    let mut wave = Curve::new(
        false,
        (0..9)
            .map(|k| {
                let x = (2.0 * f64::from(k) + 1.0) * std::f64::consts::PI / 12.0;
                Pnp::new(DVec2::new(x, x.sin()), DVec2::new(-x.cos(), 1.0)).unwrap()
            })
            .collect(),
    );
    wave.scheme = Scheme::Conic;
    // The first edge of `drawing()` is straight, with no edge before it.
    let mut straight = drawing().curves[0].clone();
    straight.scheme = Scheme::Conic;
    let mut l4pt_end = straight.clone();
    l4pt_end.scheme = Scheme::L4pt;
    for (curve, point, want) in [
        (
            ellipse_curve(Scheme::Conic),
            2,
            "conic: conic fitted to the patch",
        ),
        (ellipse_curve(Scheme::Conic), 2, "patch: pairs 1, 2, 3, 4"),
        (wave, 5, "conic: inflection point (the edge is not convex)"),
        (
            straight,
            0,
            "conic: circle average's midpoint: not convex, and no inflection between its neighbours",
        ),
        (
            ellipse_curve(Scheme::mlr(3)),
            2,
            "its primitive here is this arc",
        ),
        (ellipse_curve(Scheme::Llr { m: 3 }), 2, "not LLR's rule"),
        (
            ellipse_curve(Scheme::m4pt()),
            2,
            "M4Pt: the new pair is the circle average at",
        ),
        (
            ellipse_curve(Scheme::L4pt),
            2,
            "the value at 1/2 of the cubic",
        ),
        (l4pt_end, 0, "not L4Pt's rule"),
        (ellipse_curve(Scheme::Ds4pt), 2, "DS4Pt (Dodgson-Sabin)"),
    ] {
        let drawing = Drawing {
            curves: vec![curve],
            ..Drawing::default()
        };
        let mut h = harness(EditorApp::new(drawing, None, AppOptions::default()));
        let at = h
            .state()
            .screen_from_canvas(h.state().document().curves[0].pnps[point].p);
        click(&mut h, at);
        assert!(
            h.query_by_label_contains(want).is_some(),
            "point {point}: {want}"
        );
    }
}

/// The conic drawn for an edge of a `conic` curve of ellipse samples: every
/// point of its polyline, mapped back through the picture's map, lies on the
/// conic `edge_conic` reports (to 0.05 screen points), and that conic is
/// the ellipse the samples came from.
#[test]
fn the_drawn_conic_is_the_reported_one() {
    let curve = ellipse_curve(Scheme::Conic);
    let report = edge_conic(&curve.pnps, true, 2).unwrap();
    assert_eq!(report.rule, EdgeRule::Fitted);
    let conic = report.conic.unwrap();
    // The ellipse (x − 5)²/9 + (y + 1)²/4 = 1, up to the report's scale.
    let want = [
        1.0 / 9.0,
        0.0,
        0.25,
        -10.0 / 9.0,
        0.5,
        25.0 / 9.0 + 0.25 - 1.0,
    ];
    let scale = conic.coefficients[0] / want[0];
    for (got, want) in conic.coefficients.iter().zip(want) {
        assert!((got - scale * want).abs() < 1e-9 * scale.abs(), "{conic:?}");
    }
    let drawing = Drawing {
        curves: vec![curve.clone()],
        ..Drawing::default()
    };
    let mut h = harness(EditorApp::new(drawing, None, AppOptions::default()));
    let at = h.state().screen_from_canvas(curve.pnps[2].p);
    click(&mut h, at);
    let (a, b) = (curve.pnps[2], curve.pnps[3]);
    let rect = h.get_by_label(PICTURE_LABEL).rect();
    let primitive = primitive_of(&curve, 2, 3);
    let t = PictureTransform::fit(&picture_extent(a, b, &primitive), rect);
    let kept: Option<PictureTransform> = h.ctx.data(|d| d.get_temp(transform_id()));
    assert_eq!(kept, Some(t));
    let lines = polylines(&h, CONIC_COLOUR);
    assert_eq!(lines.len(), 1, "one conic");
    assert!(lines[0].len() > 100, "{} points", lines[0].len());
    for &s in &lines[0] {
        let p = t.canvas_from_screen(s);
        let off = conic.value(p).abs() / conic.gradient(p).length() * t.points_per_unit;
        assert!(off < 0.05, "{p}: {off} points off the conic");
    }
    // The new pair is on the drawn branch.
    let new = t.screen_from_canvas(report.new_pair.unwrap().p).unwrap();
    assert!(lines[0].iter().any(|s| (*s - new).length() < 1.0));
}

/// A `conic` curve with a corner is refined as the open piece between its
/// corners, so the view's report for an edge is the piece's: edge 5 → 6 of
/// a closed 7-gon with a corner at 3 is edge 2 of the piece 3, 4, …, 0, …, 3
/// (its patch the curve's pairs 4, 5, 6, 0), and edge 2 → 3, the piece's
/// last, has a patch that stops at the corner (pairs 1, 2, 3).
#[test]
fn a_conic_curve_with_a_corner_reports_the_pieces_edge() {
    use pnp_sketch::app::panels::average_view::Primitive;
    use pnp_sketch::geom::{Corner, corner_pieces};
    let mut curve = ellipse_curve(Scheme::Conic);
    curve.corners = vec![Corner {
        index: 3,
        out: curve.pnps[3].n,
    }];
    let pieces = corner_pieces(Polygon::new(&curve.pnps, true).with_corners(&curve.corners))
        .unwrap()
        .unwrap();
    assert_eq!(pieces.len(), 1);
    assert_eq!(pieces[0].len(), 8);
    for (edge, local, patch) in [(5, 2, vec![4, 5, 6, 0]), (2, 6, vec![1, 2, 3])] {
        let Primitive::Conic {
            report,
            patch_in_curve,
            ..
        } = primitive_of(&curve, edge, (edge + 1) % 7)
        else {
            panic!("edge {edge}: no conic");
        };
        assert_eq!(report, edge_conic(&pieces[0], false, local).unwrap());
        assert_eq!(report.rule, EdgeRule::Fitted);
        assert_eq!(patch_in_curve, patch, "edge {edge}");
    }
}

/// The centres of the last frame's filled circles of the marker's radius in
/// `colour`, in screen points.
fn filled_markers(h: &Harness<'_, EditorApp>, colour: egui::Color32) -> Vec<Pos2> {
    fn walk(shape: &egui::Shape, colour: egui::Color32, out: &mut Vec<Pos2>) {
        match shape {
            egui::Shape::Vec(shapes) => shapes.iter().for_each(|s| walk(s, colour, out)),
            egui::Shape::Circle(c) if c.fill == colour && c.radius == MARKER_RADIUS => {
                out.push(c.center);
            }
            _ => {}
        }
    }
    let mut out = Vec::new();
    for clipped in &h.output().shapes {
        walk(&clipped.shape, colour, &mut out);
    }
    out
}

/// The editor showing `curve` with point 2 selected: the drawn primitive's
/// polyline and new point in canvas space (through the view's kept map),
/// and screen points per canvas unit.
fn drawn_primitive(curve: &Curve) -> (Vec<DVec2>, DVec2, f64) {
    let drawing = Drawing {
        curves: vec![curve.clone()],
        ..Drawing::default()
    };
    let mut h = harness(EditorApp::new(drawing, None, AppOptions::default()));
    let at = h.state().screen_from_canvas(curve.pnps[2].p);
    click(&mut h, at);
    let t: PictureTransform = h.ctx.data(|d| d.get_temp(transform_id())).unwrap();
    let lines = polylines(&h, CONIC_COLOUR);
    assert_eq!(lines.len(), 1);
    let markers = filled_markers(&h, CONIC_COLOUR);
    assert_eq!(markers.len(), 1);
    (
        lines[0].iter().map(|&s| t.canvas_from_screen(s)).collect(),
        t.canvas_from_screen(markers[0]),
        t.points_per_unit,
    )
}

/// For an edge of an L4Pt curve the view draws the cubic through the four
/// points (at its samples 0, 32, 64, 96) and marks the pair that a level of
/// the whole polygon inserts there, which is the cubic's sample at ½.
#[test]
fn an_l4pt_edge_shows_its_cubic() {
    let curve = ellipse_curve(Scheme::L4pt);
    let (line, new, ppu) = drawn_primitive(&curve);
    let want = refine(Polygon::new(&curve.pnps, true), Scheme::L4pt, 1)
        .unwrap()
        .pnps[5]
        .p;
    assert!((new - want).length() * ppu < 0.05, "{new} against {want}");
    assert_eq!(line.len(), 97);
    for (k, i) in [(0, 1), (32, 2), (64, 3), (96, 4)] {
        assert!(
            (line[k] - curve.pnps[i].p).length() * ppu < 0.05,
            "sample {k}"
        );
    }
    assert!((line[48] - want).length() * ppu < 0.05);
}

/// For an edge of a DS4Pt curve the view draws a circle through the edge's
/// points and the new point that a level of the whole polygon inserts.
#[test]
fn a_ds4pt_edge_shows_its_circle() {
    let curve = ellipse_curve(Scheme::Ds4pt);
    let (line, new, ppu) = drawn_primitive(&curve);
    let want = refine(Polygon::new(&curve.pnps, true), Scheme::Ds4pt, 1)
        .unwrap()
        .pnps[5]
        .p;
    assert!((new - want).length() * ppu < 0.05, "{new} against {want}");
    // 128 evenly spaced points and the first again: their mean is the centre.
    assert_eq!(line.len(), 129);
    let centre = line[..128].iter().sum::<DVec2>() / 128.0;
    let radius = (line[0] - centre).length();
    for p in [curve.pnps[2].p, want, curve.pnps[3].p].iter().chain(&line) {
        assert!(((*p - centre).length() - radius).abs() * ppu < 0.05, "{p}");
    }
}

/// For an edge of a Yang-4Pt curve the view draws Yang's construction: one
/// arc from each of the four pairs read, each ending on the new normal's
/// line through the new pair, and that new pair where a level of the whole
/// polygon inserts it.
#[test]
fn a_yang_edge_shows_its_arcs() {
    let curve = ellipse_curve(Scheme::Yang4pt);
    let drawing = Drawing {
        curves: vec![curve.clone()],
        ..Drawing::default()
    };
    let mut h = harness(EditorApp::new(drawing, None, AppOptions::default()));
    let at = h.state().screen_from_canvas(curve.pnps[2].p);
    click(&mut h, at);
    let t: PictureTransform = h.ctx.data(|d| d.get_temp(transform_id())).unwrap();
    let ppu = t.points_per_unit;
    let want = refine(Polygon::new(&curve.pnps, true), Scheme::Yang4pt, 1)
        .unwrap()
        .pnps[5];
    let markers = filled_markers(&h, CONIC_COLOUR);
    assert!(
        markers
            .iter()
            .any(|&m| (t.canvas_from_screen(m) - want.p).length() * ppu < 0.05),
        "no marker at the new pair {:?}",
        want.p
    );
    let arcs = polylines(&h, CONIC_COLOUR);
    assert_eq!(arcs.len(), 4);
    for (arc, k) in arcs.iter().zip([1, 2, 3, 4]) {
        let first = t.canvas_from_screen(arc[0]);
        let last = t.canvas_from_screen(*arc.last().unwrap());
        assert!(
            (first - curve.pnps[k].p).length() * ppu < 0.05,
            "arc from {k}"
        );
        // The end lies on the line through the new pair along its normal.
        assert!(
            (last - want.p).perp_dot(want.n).abs() * ppu < 0.05,
            "arc from {k}"
        );
    }
}

/// For an edge of an MLR curve with the normal-consistent average (m = 1,
/// where a level's new pair is the average itself) the view draws the
/// average's Bézier from the edge's first pair to its second (49 samples)
/// and marks the pair a level of the whole polygon inserts there, the
/// Bézier's midpoint.
#[test]
fn a_normal_consistent_mlr_edge_shows_its_bezier() {
    let scheme = Scheme::mlr(1).with_average(Average::NormalConsistent);
    let curve = ellipse_curve(scheme);
    let (line, new, ppu) = drawn_primitive(&curve);
    let want = refine(Polygon::new(&curve.pnps, true), scheme, 1)
        .unwrap()
        .pnps[5]
        .p;
    assert!((new - want).length() * ppu < 0.05, "{new} against {want}");
    assert_eq!(line.len(), 49);
    assert!((line[0] - curve.pnps[2].p).length() * ppu < 0.05);
    assert!((line[48] - curve.pnps[3].p).length() * ppu < 0.05);
    assert!((line[24] - want).length() * ppu < 0.05);
    // Not the circle average's arc: its midpoint is elsewhere.
    let arc = circle_average(curve.pnps[2], curve.pnps[3], 0.5).unwrap().p;
    assert!((arc - want).length() > 1e-4, "{arc} {want}");
}

/// For M4Pt with the normal-consistent average the Bézier joins the edge's
/// two circle-average extrapolations, `P₂ ⊙_{−⅛} P₁` and `P₃ ⊙_{−⅛} P₄`,
/// and its midpoint is the pair a level inserts.
#[test]
fn a_normal_consistent_m4pt_edge_shows_its_bezier() {
    let scheme = Scheme::m4pt().with_average(Average::NormalConsistent);
    let curve = ellipse_curve(scheme);
    let (line, new, ppu) = drawn_primitive(&curve);
    let want = refine(Polygon::new(&curve.pnps, true), scheme, 1)
        .unwrap()
        .pnps[5]
        .p;
    assert!((new - want).length() * ppu < 0.05, "{new} against {want}");
    let l = circle_average(curve.pnps[2], curve.pnps[1], -0.125)
        .unwrap()
        .p;
    let r = circle_average(curve.pnps[3], curve.pnps[4], -0.125)
        .unwrap()
        .p;
    assert!((line[0] - l).length() * ppu < 0.05);
    assert!((line[48] - r).length() * ppu < 0.05);
    assert!((line[24] - want).length() * ppu < 0.05);
}

/// A normal-consistent curve's view also gives its own average at the ω of
/// the slider, in numbers (here ω = ½, the default).
#[test]
fn a_normal_consistent_curve_shows_its_average_at_omega() {
    let scheme = Scheme::mlr(3).with_average(Average::NormalConsistent);
    let curve = ellipse_curve(scheme);
    let q = pnp_sketch::geom::normal_consistent_average(curve.pnps[2], curve.pnps[3], 0.5).unwrap();
    let drawing = Drawing {
        curves: vec![curve.clone()],
        ..Drawing::default()
    };
    let mut h = harness(EditorApp::new(drawing, None, AppOptions::default()));
    let at = h.state().screen_from_canvas(curve.pnps[2].p);
    click(&mut h, at);
    let want = format!(
        "normal-consistent: p_ω = ({:.4}, {:.4})  n_ω = ({:.4}, {:.4})",
        q.p.x, q.p.y, q.n.x, q.n.y
    );
    h.get_by_label(&want);
}
