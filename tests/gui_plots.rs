//! The bottom panel of the active polygon, driven like a user (egui_kittest,
//! no GPU): the A key and the switches toggle it; hovering the plot marks
//! the place on the canvas curve and hovering the curve marks it on the
//! plot, both at the arc length the geometry gives; the analysis table
//! follows a drag; "Copy CSV" gives the numbers `geom::analysis::analyze`
//! computes; the level stepping shows level j's refined polygon.
#![cfg(feature = "gui")]
#![allow(clippy::unwrap_used, clippy::expect_used)]

use egui::{Key, Pos2, Shape, Stroke, Vec2};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use pnp_sketch::app::canvas::overlay::{
    LEVEL_POINT_RADIUS, MARKER_RADIUS, level_colour, marker_stroke,
};
use pnp_sketch::app::draw::palette::Palette;
use pnp_sketch::app::panels::analysis_table::table_number;
use pnp_sketch::app::panels::plots::hover_line_stroke;
use pnp_sketch::app::{AppOptions, EditorApp};
use pnp_sketch::drawing::{Curve, Drawing, Levels};
use pnp_sketch::geom::analysis::{Analysis, Samples, analyze, summarize};
use pnp_sketch::geom::{DVec2, Pnp, Polygon, Scheme, refine};

#[path = "common/editor.rs"]
mod editor;
use editor::{harness_sized, press};

const LEVELS: u32 = 5;

fn harness(app: EditorApp) -> Harness<'static, EditorApp> {
    harness_sized(app, [1280.0, 860.0])
}

/// A closed wobbly heptagon (no circle: its curvature varies), MLR m = 3 at
/// a fixed depth.
fn drawing() -> Drawing {
    let pnps = (0..7)
        .map(|i| {
            let a = f64::from(i) * std::f64::consts::TAU / 7.0;
            let r = 3.0 + if i % 2 == 0 { 0.8 } else { -0.5 };
            let d = DVec2::from_angle(a);
            Pnp::new(r * d, DVec2::from_angle(a + 0.2)).unwrap()
        })
        .collect();
    let mut curve = Curve::new(true, pnps);
    curve.levels = Levels::Fixed(LEVELS);
    Drawing {
        curves: vec![curve],
        ..Drawing::default()
    }
}

/// The editor on [`drawing`] with the bottom panel open (A) and the view
/// fitted to the canvas left above it (F).
fn with_panel() -> Harness<'static, EditorApp> {
    let mut h = harness(EditorApp::new(drawing(), None, AppOptions::default()));
    press(&mut h, Key::A);
    press(&mut h, Key::F);
    h
}

fn palette(h: &Harness<'_, EditorApp>) -> Palette {
    Palette::new(h.ctx.global_style().visuals.dark_mode)
}

fn all_shapes(h: &Harness<'_, EditorApp>) -> Vec<Shape> {
    fn walk(shape: &Shape, out: &mut Vec<Shape>) {
        match shape {
            Shape::Vec(v) => v.iter().for_each(|s| walk(s, out)),
            s => out.push(s.clone()),
        }
    }
    let mut out = Vec::new();
    for clipped in &h.output().shapes {
        walk(&clipped.shape, &mut out);
    }
    out
}

fn segments_with(h: &Harness<'_, EditorApp>, stroke: Stroke) -> Vec<[Pos2; 2]> {
    all_shapes(h)
        .into_iter()
        .filter_map(|s| match s {
            Shape::LineSegment { points, stroke: st } if st == stroke => Some(points),
            _ => None,
        })
        .collect()
}

/// The point at arc length `s` along the closed polyline `q`, walked here
/// edge by edge.
fn walk_to(q: &[Pnp], s: f64) -> DVec2 {
    let mut left = s;
    for i in 0..q.len() {
        let (a, b) = (q[i].p, q[(i + 1) % q.len()].p);
        let len = a.distance(b);
        if left <= len {
            return a + (b - a) * (left / len);
        }
        left -= len;
    }
    q[0].p
}

/// The analysis of the drawing's curve 0 as it is now, by its scheme and by
/// the twin, straight from the geometry.
fn expected(h: &Harness<'_, EditorApp>) -> (Analysis, Analysis) {
    let c = &h.state().document().curves[0];
    (
        analyze(Polygon::new(&c.pnps, c.closed), c.scheme, LEVELS).unwrap(),
        analyze(Polygon::new(&c.pnps, c.closed), c.scheme.twin(), LEVELS).unwrap(),
    )
}

#[test]
fn the_a_key_and_the_switches_toggle_the_panel() {
    let mut h = harness(EditorApp::new(drawing(), None, AppOptions::default()));
    assert!(!h.state().view().show_plots);
    assert!(h.state().view().plot_frame.is_none());
    let full = h.state().viewport();
    press(&mut h, Key::A);
    assert!(h.state().view().show_plots);
    let frame = h.state().view().plot_frame.expect("the plot is drawn");
    // The panel sits below the canvas, which got shorter.
    assert!(h.state().viewport().height() < full.height() - 100.0);
    assert!(frame.rect_screen.top() > h.state().viewport().bottom());
    assert!(h.query_by_label("curvature κ").is_some());
    press(&mut h, Key::A);
    assert!(!h.state().view().show_plots);
    assert!(h.state().view().plot_frame.is_none());
    assert_eq!(h.state().viewport(), full);
    // The side panel's switch does the same.
    h.get_by_label("Plots and analysis table (A)").click();
    h.run();
    assert!(h.state().view().plot_frame.is_some());
    // The help lists the keys.
    let rows = pnp_sketch::app::keymap::help_rows();
    assert!(rows.iter().any(|(k, t)| k == "A" && t.contains("plots")));
    assert!(rows.iter().any(|(k, t)| k == "]" && t.contains("next")));
    assert!(rows.iter().any(|(k, t)| k == "[" && t.contains("previous")));
}

#[test]
fn hovering_the_plot_marks_that_arc_length_on_the_canvas() {
    let mut h = with_panel();
    let frame = h.state().view().plot_frame.unwrap();
    let refined = h.state().refined(0).unwrap().to_vec();
    let comparison = h.state().refined_comparison(0).unwrap().to_vec();
    let len = Samples::compute(&refined, true).length;
    let s_max = len.max(Samples::compute(&comparison, true).length);
    assert_eq!(frame.s_range, (0.0, s_max));
    let r = frame.rect_screen;
    for share in [0.1_f32, 0.3, 0.77] {
        let at = Pos2::new(r.left() + share * r.width(), r.center().y);
        h.hover_at(at);
        h.run();
        let s = f64::from((at.x - r.left()) / r.width()) * s_max;
        let hover = h.state().view().plot_hover.expect("the plot is hovered");
        assert!((hover.s - s).abs() < 1e-9 * s_max, "{} vs {s}", hover.s);
        let want = walk_to(&refined, s.min(len));
        assert!(
            hover.pos_canvas.distance(want) < 1e-9,
            "{:?} vs {want:?}",
            hover.pos_canvas
        );
        // The canvas draws the marker there.
        let centre = h.state().screen_from_canvas(want);
        let stroke = marker_stroke(palette(&h));
        let marks: Vec<Pos2> = all_shapes(&h)
            .into_iter()
            .filter_map(|s| match s {
                Shape::Circle(c) if c.stroke == stroke && c.radius == MARKER_RADIUS => {
                    Some(c.center)
                }
                _ => None,
            })
            .collect();
        assert_eq!(marks.len(), 1, "{marks:?}");
        assert!(
            marks[0].distance(centre) < 0.01,
            "{:?} vs {centre:?}",
            marks[0]
        );
    }
    // Off the plot, no marker.
    h.hover_at(h.state().viewport().center());
    h.run();
    assert!(h.state().view().plot_hover.is_none());
}

#[test]
fn hovering_the_curve_marks_its_arc_length_on_the_plot() {
    let mut h = with_panel();
    let refined = h.state().refined(0).unwrap().to_vec();
    let samples = Samples::compute(&refined, true);
    let comparison = Samples::compute(h.state().refined_comparison(0).unwrap(), true);
    let s_max = samples.length.max(comparison.length);
    let text = h.ctx.global_style().visuals.text_color();
    let line = hover_line_stroke(text);
    assert!(segments_with(&h, line).is_empty());
    let ppu = h.state().camera().points_per_unit;
    for i in [7, refined.len() / 3, refined.len() - 5] {
        let at = h.state().screen_from_canvas(refined[i].p);
        h.hover_at(at);
        h.run();
        let hover = h.state().view().curve_hover.expect("the curve is hovered");
        // The pointer sits within a point of q_i (screen rounding).
        assert!(
            (hover.s - samples.s[i]).abs() < 1.0 / ppu,
            "{} vs {}",
            hover.s,
            samples.s[i]
        );
        let r = h.state().view().plot_frame.unwrap().rect_screen;
        let x = r.left() + (samples.s[i] / s_max) as f32 * r.width();
        let lines = segments_with(&h, line);
        assert_eq!(lines.len(), 1, "{lines:?}");
        let [a, b] = lines[0];
        assert!(
            (a.x - x).abs() < 1.0 && (b.x - x).abs() < 1.0,
            "{a:?} vs x {x}"
        );
        assert_eq!((a.y.min(b.y), a.y.max(b.y)), (r.top(), r.bottom()));
    }
    // Away from the curve: no marker.
    let centre = h.state().screen_from_canvas(DVec2::ZERO);
    h.hover_at(centre);
    h.run();
    assert!(h.state().view().curve_hover.is_none());
    assert!(segments_with(&h, line).is_empty());
}

fn open_table(h: &mut Harness<'_, EditorApp>) {
    h.get_by_label("Table").click();
    h.run();
}

#[test]
fn the_table_follows_a_drag_and_costs_nothing_idle() {
    let mut h = with_panel();
    open_table(&mut h);
    let (m, c) = expected(&h);
    let got = *h.state().analysis().summary().unwrap();
    assert_eq!(got.modified, m.summary);
    assert_eq!(got.comparison, c.summary);
    assert!(h.query_by_label(&table_number(m.summary.length)).is_some());
    // Idle frames compute nothing.
    let count = h.state().analysis().summary_count();
    for _ in 0..3 {
        h.step();
    }
    assert_eq!(h.state().analysis().summary_count(), count);
    // Drag point 2.
    let q = h.state().document().curves[0].pnps[2];
    let from = h.state().screen_from_canvas(q.p);
    let to = from + Vec2::new(50.0, 30.0);
    h.hover_at(from);
    h.drag_at(from);
    for k in 1..=6 {
        h.hover_at(from + (to - from) * (k as f32 / 6.0));
    }
    h.drop_at(to);
    h.run();
    assert_ne!(h.state().document().curves[0].pnps[2].p, q.p);
    let after = *h.state().analysis().summary().unwrap();
    assert_ne!(after.modified.length, m.summary.length);
    // What the geometry gives for the curve as drawn now.
    let refined = h.state().refined(0).unwrap();
    let control = &h.state().document().curves[0].pnps;
    let now = summarize(refined, &Samples::compute(refined, true), control);
    assert_eq!(after.modified, now);
    assert!(h.query_by_label(&table_number(now.length)).is_some());
    assert!(h.query_by_label(&table_number(m.summary.length)).is_none());
    let (m2, _) = expected(&h);
    assert!((m2.summary.length - now.length).abs() < 1e-12 * now.length);
}

/// The text the last frames put on the clipboard.
fn copied(h: &mut Harness<'_, EditorApp>) -> Option<String> {
    for _ in 0..4 {
        h.step();
        for cmd in &h.output().platform_output.commands {
            if let egui::OutputCommand::CopyText(t) = cmd {
                return Some(t.clone());
            }
        }
    }
    None
}

fn field(v: &str) -> Option<f64> {
    (!v.is_empty()).then(|| v.parse().unwrap())
}

#[test]
fn copy_csv_gives_the_numbers_of_the_geometry() {
    let mut h = with_panel();
    open_table(&mut h);
    h.get_by_label("Copy CSV").click();
    let text = copied(&mut h).expect("Copy CSV puts text on the clipboard");
    let (m, c) = expected(&h);
    let mut parts = text.split("\n\n");
    let summary: Vec<Vec<&str>> = parts
        .next()
        .unwrap()
        .lines()
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(summary[0], ["quantity", "modified", "comparison"]);
    assert_eq!(summary[1], ["scheme", "MLR m=3", "LLR m=3"]);
    let row = |key: &str| {
        let r = summary
            .iter()
            .find(|r| r[0] == key)
            .unwrap_or_else(|| panic!("no {key} row in\n{text}"));
        (field(r[1]), field(r[2]))
    };
    for (key, a, b) in [
        ("length", m.summary.length, c.summary.length),
        ("area", m.summary.area.unwrap(), c.summary.area.unwrap()),
        (
            "max_abs_curvature",
            m.summary.max_abs_curvature,
            c.summary.max_abs_curvature,
        ),
        (
            "bending_energy",
            m.summary.bending_energy,
            c.summary.bending_energy,
        ),
        (
            "max_abs_normal_deviation",
            m.summary.max_abs_normal_deviation,
            c.summary.max_abs_normal_deviation,
        ),
        (
            "self_intersections",
            m.summary.self_intersections as f64,
            c.summary.self_intersections as f64,
        ),
        (
            "distance_to_polygon",
            m.summary.distance_to_polygon,
            c.summary.distance_to_polygon,
        ),
    ] {
        assert_eq!(row(key), (Some(a), Some(b)), "{key}");
    }
    // The modified curve's smoothness verdict, as `analyze` gives it (the
    // comparison curve has no level table).
    let verdict = m.smoothness.unwrap();
    let text_row = |key: &str| summary.iter().find(|r| r[0] == key).unwrap().clone();
    assert_eq!(
        text_row("smoothness"),
        ["smoothness", verdict.verdict.name(), ""]
    );
    assert_eq!(row("smoothness_mean_rate"), (verdict.mean_rate, None));
    assert_eq!(summary.len(), 11);
    let levels: Vec<Vec<&str>> = parts
        .next()
        .unwrap()
        .lines()
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(
        levels[0],
        [
            "level",
            "max_edge",
            "edge_ratio",
            "max_normal_angle",
            "angle_ratio",
            "eq12_max_normal_angle",
            "eq13_edge_ratio",
            "max_curvature_jump",
            "curvature_jump_rate"
        ]
    );
    assert_eq!(levels.len(), LEVELS as usize + 2);
    for (r, want) in levels[1..].iter().zip(&m.levels) {
        assert_eq!(r[0], want.level.to_string());
        assert_eq!(field(r[1]), Some(want.max_edge));
        assert_eq!(field(r[2]), want.edge_ratio);
        assert_eq!(field(r[3]), Some(want.max_normal_angle));
        assert_eq!(field(r[4]), want.angle_ratio);
        assert_eq!(field(r[5]), want.bounds.eq12_max_normal_angle);
        assert_eq!(field(r[6]), want.bounds.eq13_edge_ratio);
        assert_eq!(field(r[7]), want.max_curvature_jump);
        assert_eq!(field(r[8]), want.curvature_jump_rate);
    }
    // Level 0 has no ratios and no bounds; the others do.
    for k in [2, 4, 5, 6, 8] {
        assert_eq!(levels[1][k], "", "level 0, column {k}");
    }
    assert!(levels[2].iter().all(|f| !f.is_empty()));
}

/// The level polygon's points painted in the last frame.
fn level_points(h: &Harness<'_, EditorApp>) -> usize {
    let colour = level_colour(palette(h));
    all_shapes(h)
        .into_iter()
        .filter(
            |s| matches!(s, Shape::Circle(c) if c.fill == colour && c.radius == LEVEL_POINT_RADIUS),
        )
        .count()
}

#[test]
fn level_stepping_shows_level_j() {
    let mut h = with_panel();
    assert_eq!(level_points(&h), 0);
    let c = h.state().document().curves[0].clone();
    let size = |j: u32| {
        refine(Polygon::new(&c.pnps, true), Scheme::mlr(3), j)
            .map(|r| r.pnps)
            .unwrap()
            .len()
    };
    // ] starts at level 0, the control polygon, and steps up.
    for j in 0..=LEVELS {
        press(&mut h, Key::CloseBracket);
        assert_eq!(h.state().view().level_step, Some(j));
        assert_eq!(level_points(&h), size(j), "level {j}");
        assert!(
            h.query_by_label(&format!("level {j}: {} points", size(j)))
                .is_some()
        );
    }
    // It stops at the deepest level, and [ steps down.
    press(&mut h, Key::CloseBracket);
    assert_eq!(h.state().view().level_step, Some(LEVELS));
    press(&mut h, Key::OpenBracket);
    press(&mut h, Key::OpenBracket);
    assert_eq!(h.state().view().level_step, Some(LEVELS - 2));
    assert_eq!(level_points(&h), size(LEVELS - 2));
    // The polygon drawn is that level's: its first point is where refine
    // puts it.
    let first = refine(Polygon::new(&c.pnps, true), Scheme::mlr(3), LEVELS - 2)
        .unwrap()
        .pnps[0]
        .p;
    let want = h.state().screen_from_canvas(first);
    let colour = level_colour(palette(&h));
    assert!(all_shapes(&h).iter().any(|s| matches!(
        s,
        Shape::Circle(k) if k.fill == colour && k.center.distance(want) < 0.01
    )));
    // The switch turns it off.
    h.get_by_label("Show level ([ ])").click();
    h.run();
    assert_eq!(h.state().view().level_step, None);
    assert_eq!(level_points(&h), 0);
}

#[test]
fn a_big_curve_holds_its_table_during_a_drag_and_follows_on_release() {
    use pnp_sketch::app::analysis::LIVE_MAX_PAIRS;
    let n = 330;
    let pnps = (0..n)
        .map(|i| {
            let a = f64::from(i) * std::f64::consts::TAU / f64::from(n);
            let d = DVec2::from_angle(a);
            Pnp::new((3.0 + 0.2 * (5.0 * a).sin()) * d, d).unwrap()
        })
        .collect();
    let mut curve = Curve::new(true, pnps);
    curve.levels = Levels::Fixed(6);
    let drawing = Drawing {
        curves: vec![curve],
        ..Drawing::default()
    };
    let mut h = harness(EditorApp::new(drawing, None, AppOptions::default()));
    press(&mut h, Key::A);
    press(&mut h, Key::F);
    open_table(&mut h);
    let pairs =
        h.state().refined(0).unwrap().len() + h.state().refined_comparison(0).unwrap().len();
    assert!(pairs > LIVE_MAX_PAIRS, "{pairs}");
    let count = h.state().analysis().summary_count();
    let before = *h.state().analysis().summary().unwrap();
    let q = h.state().document().curves[0].pnps[40];
    let from = h.state().screen_from_canvas(q.p);
    h.hover_at(from);
    h.run();
    h.drag_at(from);
    h.run();
    for k in 1..=3 {
        h.hover_at(from + Vec2::new(10.0 * k as f32, 8.0 * k as f32));
        h.run();
        assert!(h.state().analysis().held(), "frame {k} of the drag");
        assert_eq!(h.state().analysis().summary_count(), count);
        assert_eq!(*h.state().analysis().summary().unwrap(), before);
    }
    assert!(h.query_by_label_contains("Held during the drag").is_some());
    h.drop_at(from + Vec2::new(30.0, 24.0));
    h.run();
    assert_ne!(h.state().document().curves[0].pnps[40].p, q.p);
    assert!(!h.state().analysis().held());
    assert_eq!(h.state().analysis().summary_count(), count + 1);
    let refined = h.state().refined(0).unwrap();
    let control = &h.state().document().curves[0].pnps;
    let now = summarize(refined, &Samples::compute(refined, true), control);
    assert_eq!(h.state().analysis().summary().unwrap().modified, now);
}

/// A count is shown as an integer. A closed bow-tie at level 0 (the refined
/// curve is the polygon itself) crosses itself once, where its two long
/// edges meet; the table's self-intersections cells read `1`, not
/// `1.000000`, and the CSV row says `1,1`. Level 0 alone keeps the level
/// table's `j` column free of another `1`.
#[test]
fn the_table_writes_the_self_intersections_as_an_integer() {
    let bow_tie = [(0.0, 0.0), (4.0, 4.0), (4.0, 0.0), (0.0, 4.0)]
        .map(|(x, y)| {
            let p = DVec2::new(x, y);
            Pnp::new(p, p - DVec2::new(2.0, 2.0)).unwrap()
        })
        .to_vec();
    let mut curve = Curve::new(true, bow_tie);
    curve.levels = Levels::Fixed(0);
    let drawing = Drawing {
        curves: vec![curve],
        ..Drawing::default()
    };
    let mut h = harness(EditorApp::new(drawing, None, AppOptions::default()));
    press(&mut h, Key::A);
    open_table(&mut h);
    let got = *h.state().analysis().summary().unwrap();
    assert_eq!(got.modified.self_intersections, 1);
    assert_eq!(got.comparison.self_intersections, 1);
    assert_eq!(h.query_all_by_label("1").count(), 2, "both cells read 1");
    assert!(h.query_by_label("1.000000").is_none());
    h.get_by_label("Copy CSV").click();
    let text = copied(&mut h).expect("Copy CSV puts text on the clipboard");
    assert!(text.contains("\nself_intersections,1,1\n"), "{text}");
}

/// The table names the modified curve's smoothness verdict, the one
/// `analyze` reads from the same levels.
#[test]
fn the_table_shows_the_smoothness_verdict() {
    let mut h = with_panel();
    open_table(&mut h);
    h.run();
    let (m, _) = expected(&h);
    let want = format!("smoothness {}", m.smoothness.unwrap().verdict.name());
    assert!(h.query_by_label_contains(&want).is_some(), "{want}");
}
