//! The `"corners"` key of file format v1: read as the issue writes it, the
//! missing `out` made naive, every bad input refused with the curve and the
//! index named, exact round trips through JSON, OBJ and the SVG-embedded
//! document, and older files unchanged.

#![allow(clippy::unwrap_used)]

use pnp_sketch::drawing::Drawing;
use pnp_sketch::format::{
    from_json_str, from_obj_str, from_svg_str, to_json_string, to_obj_string,
};
use pnp_sketch::geom::{Corner, DVec2};
use pnp_sketch::render::{Layers, RenderOptions, render_svg};

/// A closed unit square, counter-clockwise from (0,0), with the given
/// `corners` value.
fn square(closed: bool, corners: &str) -> String {
    format!(
        r#"{{"version": 1, "curves": [{{"closed": {closed}, "scheme": "m4pt",
            "points": [[0, 0], [1, 0], [1, 1], [0, 1]],
            "normals": [[-1, 0], [0, -1], [1, 0], [0, 1]],
            "corners": {corners}}}]}}"#
    )
}

#[test]
fn the_key_as_the_issue_writes_it() {
    let d = from_json_str(
        &square(true, r#"[{"index": 0, "out": [-1.0, 0.0]}, {"index": 1}]"#),
        "d.json",
    )
    .unwrap();
    let c = &d.curves[0];
    // `normals[1]` is the incoming normal; without `out`, the outgoing one
    // is the naive end normal of the piece that starts there: the normal of
    // the edge (1,0) → (1,1), +x.
    assert_eq!(
        c.corners,
        [
            Corner {
                index: 0,
                out: DVec2::NEG_X
            },
            Corner {
                index: 1,
                out: DVec2::X
            }
        ]
    );
    assert_eq!(c.pnps[1].n, DVec2::NEG_Y);
}

#[test]
fn missing_normals_with_corners_are_each_pieces_naive_ones() {
    let text = r#"{"version": 1, "curves": [{"closed": true,
        "points": [[0, 0], [2, 0], [2, 2], [0, 2]],
        "corners": [{"index": 2}]}]}"#;
    let c = &from_json_str(text, "d.json").unwrap().curves[0];
    // At the corner (2,2): in along the edge from (2,0), +x; out along the
    // edge to (0,2), +y.
    assert_eq!(c.pnps[2].n, DVec2::X);
    assert_eq!(c.corners[0].out, DVec2::Y);
}

#[test]
fn bad_corners_are_refused_naming_curve_and_index() {
    let cases = [
        (true, r#"[{"index": 4}]"#, 4, "out of range"),
        (
            true,
            r#"[{"index": 2}, {"index": 1}, {"index": 2}]"#,
            2,
            "twice",
        ),
        (false, r#"[{"index": 0}]"#, 0, "end of the open curve"),
        (false, r#"[{"index": 3}]"#, 3, "end of the open curve"),
        (
            true,
            r#"[{"index": 1, "out": [0.0, 0.0]}]"#,
            1,
            "zero or not finite",
        ),
    ];
    for (closed, corners, index, says) in cases {
        let e = from_json_str(&square(closed, corners), "d.json").unwrap_err();
        let line = e.to_string();
        assert!(
            line.starts_with(&format!("d.json: curve 0, point {index}: ")),
            "{corners}: {line}"
        );
        assert!(line.contains(says), "{corners}: {line}");
    }
    // Not even the shape of a corner list.
    for shape in [r#"{"index": 1}"#, r#"[{"at": 1}]"#, r#"[{"index": -1}]"#] {
        let e = from_json_str(&square(true, shape), "d.json").unwrap_err();
        assert!(e.to_string().starts_with("d.json: curve 0"), "{shape}: {e}");
    }
}

/// A drawing with corners whose outgoing normals are not round numbers.
fn cornered() -> Drawing {
    let text = square(
        true,
        r#"[{"index": 3, "out": [0.6, 0.8]}, {"index": 1, "out": [0.28, -0.96]}]"#,
    );
    let mut d = from_json_str(&text, "d.json").unwrap();
    d.curves[0].corners[0].out = DVec2::from_angle(0.1234567);
    d
}

#[test]
fn json_round_trip_is_exact() {
    let d = cornered();
    // Sorted by index on load.
    assert_eq!(d.curves[0].corners[0].index, 1);
    let text = to_json_string(&d);
    let back = from_json_str(&text, "back.json").unwrap();
    assert_eq!(back, d);
    assert_eq!(
        back.curves[0].corners[0].out.to_array().map(f64::to_bits),
        d.curves[0].corners[0].out.to_array().map(f64::to_bits)
    );
    assert_eq!(to_json_string(&back), text);
}

#[test]
fn obj_keeps_corners_in_its_settings_comment() {
    let d = cornered();
    let text = to_obj_string(&d);
    assert!(text.contains(" corners=1:"), "{text}");
    let back = from_obj_str(&text, "d.obj").unwrap();
    assert_eq!(back.curves[0].corners, d.curves[0].corners);
    // Bad corners there are refused too, naming curve and point.
    let bad = text.replace(" corners=1:", " corners=9:");
    let e = from_obj_str(&bad, "d.obj").unwrap_err();
    assert!(e.to_string().contains("curve 0, point 9"), "{e}");
    let inf = text.replace(" corners=1:", " corners=1:inf,0;0:");
    let e = from_obj_str(&inf, "d.obj").unwrap_err();
    assert!(e.to_string().contains("zero or not finite"), "{e}");
}

#[test]
fn the_svg_embedded_document_keeps_corners() {
    let d = cornered();
    let svg = render_svg(&d, &RenderOptions::default()).unwrap();
    let back = from_svg_str(&svg, "d.svg").unwrap();
    assert_eq!(back.curves[0].corners, d.curves[0].corners);
}

#[test]
fn older_files_load_unchanged() {
    let text = r#"{"version": 1, "curves": [{"closed": true,
        "points": [[0, 0], [1, 0], [1, 1]], "normals": [[0, -1], [1, 0], [0, 1]]}]}"#;
    let d = from_json_str(text, "old.json").unwrap();
    assert!(d.curves[0].corners.is_empty());
    // And they are written without the key.
    assert!(!to_json_string(&d).contains("corners"));
    assert!(!to_obj_string(&d).contains("corners"));
}

/// The example drawing of corners, `assets/corners.json`, loads with its
/// corners and draws the shapes it names, each checked against its own
/// geometry: the D's straight side on x = 0 and its arc on the unit circle;
/// the leaf's two arcs on their circles (centres (4, ∓1.2), radius
/// √(1.5² + 1.2²)); the shield's top, a piece of two pairs between two
/// corners, on y = 1; and every corner point exactly in its refinement.
#[test]
fn the_corners_asset_draws_the_shapes_it_names() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/corners.json");
    let d = from_json_str(&std::fs::read_to_string(path).unwrap(), path).unwrap();
    let names: Vec<&str> = d.curves.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, ["D", "leaf", "shield"]);
    let corner_counts: Vec<usize> = d.curves.iter().map(|c| c.corners.len()).collect();
    assert_eq!(corner_counts, [2, 2, 3]);
    for c in &d.curves {
        let refined = c.refine(false, 6).unwrap();
        for corner in &c.corners {
            let p = c.pnps[corner.index].p;
            assert!(
                refined.iter().any(|q| q.p == p),
                "{}: corner {p} missing",
                c.name
            );
        }
    }

    let (mut side, mut arc) = (0, 0);
    for q in d.curves[0].refine(false, 6).unwrap() {
        if q.p.x.abs() < 1e-12 {
            side += 1;
        } else {
            assert!((q.p.length() - 1.0).abs() < 1e-9, "D: {} off both", q.p);
            arc += 1;
        }
    }
    assert!(
        side > 10 && arc > 100,
        "D: {side} on the side, {arc} on the arc"
    );

    let radius = 1.5f64.hypot(1.2);
    for q in d.curves[1].refine(false, 6).unwrap() {
        // The upper arc's centre is below, the lower arc's above.
        let centre = DVec2::new(4.0, if q.p.y >= 0.0 { -1.2 } else { 1.2 });
        let off = ((q.p - centre).length() - radius).abs();
        assert!(off < 1e-9, "leaf: {} is {off} off its arc", q.p);
    }

    let shield = &d.curves[2];
    let top = shield.refine(false, 6).unwrap();
    let on_top = top.iter().filter(|q| (q.p.y - 1.0).abs() < 1e-12).count();
    let between = top
        .iter()
        .filter(|q| q.p.y > 0.99 && q.p.x > 7.5 && q.p.x < 9.5)
        .count();
    assert!(between > 10, "shield: {between} pairs along its top");
    assert!(
        on_top >= between + 2,
        "shield: the top bends ({on_top} of {between} + 2 on y = 1)"
    );
}

/// A corner is a point with two normals, and a picture of the control
/// normals draws both (SVG here; the PNG draws the same list): the square
/// with two corners gets six strokes from four points, and at each corner
/// one stroke along the incoming normal and one along `out`.
#[test]
fn pictures_draw_both_normals_of_a_corner() {
    let d = from_json_str(
        &square(
            true,
            r#"[{"index": 0, "out": [0.0, -1.0]}, {"index": 2, "out": [0.0, 1.0]}]"#,
        ),
        "d.json",
    )
    .unwrap();
    let options = RenderOptions {
        layers: Layers {
            control_normals: true,
            ..Layers::default()
        },
        ..RenderOptions::default()
    };
    let svg = render_svg(&d, &options).unwrap();
    let path = svg
        .split("id=\"control-normals-0\" d=\"")
        .nth(1)
        .and_then(|rest| rest.split('"').next())
        .unwrap();
    // "Mx y Lx y" per stroke: its start and its direction in pixels.
    let strokes: Vec<(String, (f64, f64))> = path
        .split('M')
        .filter(|s| !s.is_empty())
        .map(|s| {
            let v: Vec<f64> = s
                .split([' ', 'L'])
                .filter(|t| !t.is_empty())
                .map(|t| t.parse().unwrap())
                .collect();
            (format!("{} {}", v[0], v[1]), (v[2] - v[0], v[3] - v[1]))
        })
        .collect();
    assert_eq!(strokes.len(), 6, "{path}");
    let mut starts: Vec<&String> = strokes.iter().map(|s| &s.0).collect();
    starts.sort();
    starts.dedup();
    assert_eq!(starts.len(), 4, "{path}");
    // Corner 0 at (0, 0): incoming −x, outgoing −y (pixels: y down, so +y).
    let at_first: Vec<(f64, f64)> = strokes
        .iter()
        .filter(|s| s.0 == strokes[0].0)
        .map(|s| s.1)
        .collect();
    assert_eq!(at_first.len(), 2, "{path}");
    assert!(
        at_first[0].0 < 0.0 && at_first[0].1.abs() < 1e-9,
        "{at_first:?}"
    );
    assert!(
        at_first[1].1 > 0.0 && at_first[1].0.abs() < 1e-9,
        "{at_first:?}"
    );
}
