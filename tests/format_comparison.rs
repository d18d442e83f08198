//! The comparison scheme of a curve in the files: the optional v1 key
//! `"comparison"`, the OBJ settings comment's `comparison=` and
//! `comparison_m=`, and the SVG's embedded document, with exact texts and
//! exact error messages.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use pnp_sketch::drawing::{Curve, Drawing};
use pnp_sketch::format::{
    from_json_str, from_obj_str, from_svg_str, to_json_string, to_obj_string,
};
use pnp_sketch::geom::{DVec2, Pnp, Scheme};
use pnp_sketch::render::{RenderOptions, render_svg};

fn json_with(curve_keys: &str) -> String {
    format!(r#"{{"version": 1, "curves": [{{"points": [[0, 0], [1, 0], [2, 1]]{curve_keys}}}]}}"#)
}

fn load_json_err(curve_keys: &str) -> String {
    from_json_str(&json_with(curve_keys), "c.json")
        .unwrap_err()
        .to_string()
}

fn three_pairs() -> Vec<Pnp> {
    [(0.0, 0.0), (1.0, 0.5), (2.0, 0.0)]
        .map(|(x, y)| Pnp {
            p: DVec2::new(x, y),
            n: DVec2::Y,
        })
        .to_vec()
}

#[test]
fn an_older_file_without_the_key_compares_with_the_twin() {
    let d = from_json_str(&json_with(r#", "scheme": "m4pt""#), "old.json").unwrap();
    assert_eq!(d.curves[0].comparison, None);
    assert_eq!(d.curves[0].comparison_scheme(), Scheme::L4pt);
    let d = from_json_str(&json_with(r#", "m": 5"#), "old.json").unwrap();
    assert_eq!(d.curves[0].comparison_scheme(), Scheme::Llr { m: 5 });
    // And the writer adds nothing for it.
    assert!(!to_json_string(&d).contains("comparison"));
    assert!(!to_obj_string(&d).contains("comparison"));
}

#[test]
fn every_scheme_is_read_as_a_comparison() {
    let cases = [
        (r#"{"scheme": "llr", "m": 1}"#, Scheme::Llr { m: 1 }),
        (r#"{"scheme": "llr"}"#, Scheme::Llr { m: 3 }),
        (r#"{"scheme": "l4pt"}"#, Scheme::L4pt),
        (r#"{"scheme": "ds4pt"}"#, Scheme::Ds4pt),
        (r#"{"scheme": "m4pt"}"#, Scheme::m4pt()),
        (r#"{"m": 8, "scheme": "mlr"}"#, Scheme::mlr(8)),
        ("null", Scheme::Llr { m: 3 }),
    ];
    for (value, want) in cases {
        let d = from_json_str(&json_with(&format!(r#", "comparison": {value}"#)), "c.json")
            .unwrap_or_else(|e| panic!("{value}: {e}"));
        assert_eq!(d.curves[0].comparison_scheme(), want, "{value}");
        assert_eq!(d.curves[0].comparison.is_some(), value != "null");
    }
}

#[test]
fn a_comparison_is_written_on_one_line_after_m_and_reads_back() {
    let mut c = Curve::new(false, three_pairs());
    c.scheme = Scheme::mlr(2);
    c.comparison = Some(Scheme::mlr(4));
    let mut d = Drawing {
        curves: vec![c.clone(), c],
        ..Drawing::default()
    };
    d.curves[1].scheme = Scheme::Ds4pt;
    d.curves[1].comparison = Some(Scheme::L4pt);
    let text = to_json_string(&d);
    assert!(
        text.contains(
            "\"scheme\": \"mlr\",\n      \"m\": 2,\n      \"comparison\": {\"scheme\": \"mlr\", \"m\": 4},\n      \"levels\": \"auto\""
        ),
        "{text}"
    );
    assert!(
        text.contains("\"scheme\": \"ds4pt\",\n      \"comparison\": {\"scheme\": \"l4pt\"},\n"),
        "{text}"
    );
    let back = from_json_str(&text, "w.json").unwrap();
    assert_eq!(back, d);
    assert_eq!(to_json_string(&back), text);
}

#[test]
fn a_file_that_names_the_twin_keeps_it() {
    let text = json_with(r#", "scheme": "mlr", "m": 3, "comparison": {"scheme": "llr", "m": 3}"#);
    let d = from_json_str(&text, "t.json").unwrap();
    assert_eq!(d.curves[0].comparison, Some(Scheme::Llr { m: 3 }));
    let written = to_json_string(&d);
    assert!(written.contains(r#""comparison": {"scheme": "llr", "m": 3}"#));
    // Kept explicit: a change of the own scheme does not move it.
    let mut c = d.curves[0].clone();
    c.scheme = Scheme::mlr(5);
    assert_eq!(c.comparison_scheme(), Scheme::Llr { m: 3 });
}

#[test]
fn bad_comparisons_name_the_file_the_curve_and_the_key() {
    let all = r#""mlr", "m4pt", "ds4pt", "conic", "yang-lr", "yang-4pt", "llr" or "l4pt""#;
    assert_eq!(
        load_json_err(r#", "comparison": "llr""#),
        format!(
            "c.json: curve 0: \"comparison\": must be an object {{\"scheme\": NAME, \"m\": M}} with NAME {all}"
        )
    );
    assert_eq!(
        load_json_err(r#", "comparison": {"scheme": "bspline"}"#),
        format!("c.json: curve 0: \"comparison\": \"scheme\" must be {all}, not \"bspline\"")
    );
    assert_eq!(
        load_json_err(r#", "comparison": {"m": 2}"#),
        format!("c.json: curve 0: \"comparison\": missing \"scheme\" ({all})")
    );
    assert_eq!(
        load_json_err(r#", "comparison": {"scheme": 3}"#),
        format!("c.json: curve 0: \"comparison\": \"scheme\" must be {all}")
    );
    assert_eq!(
        load_json_err(r#", "comparison": {"scheme": "l4pt", "m": 2}"#),
        "c.json: curve 0: \"comparison\": \"m\" applies only to \"mlr\", \"yang-lr\" or \"llr\", not \"l4pt\""
    );
    assert_eq!(
        load_json_err(r#", "comparison": {"scheme": "llr", "m": 9}"#),
        "c.json: curve 0: \"comparison\": \"m\" must be an integer from 1 to 8"
    );
    assert_eq!(
        load_json_err(r#", "comparison": {"scheme": "llr", "m": -1}"#),
        "c.json: curve 0: \"comparison\": \"m\" must be an integer from 1 to 8"
    );
    assert_eq!(
        load_json_err(r#", "comparison": {"scheme": "llr", "degree": 2}"#),
        "c.json: curve 0: \"comparison\": unknown key \"degree\" (it takes \"scheme\", \"m\" and \"average\")"
    );
    // The second curve is named as such.
    let text = r#"{"version": 1, "curves": [{"points": [[0, 0]]},
        {"points": [[0, 0]], "comparison": {"scheme": "x"}}]}"#;
    assert!(
        from_json_str(text, "two.json")
            .unwrap_err()
            .to_string()
            .starts_with("two.json: curve 1: \"comparison\": ")
    );
}

#[test]
fn obj_settings_carry_the_comparison() {
    let text = "o a\n# pnp-sketch: scheme=m4pt comparison=mlr comparison_m=2\nv 0 0\nv 1 0\nv 2 1\n\
                o b\n# pnp-sketch: comparison=ds4pt\nv 0 0\nv 1 0\nv 2 1\n\
                o c\nv 0 0\nv 1 0\nv 2 1\n";
    let d = from_obj_str(text, "s.obj").unwrap();
    assert_eq!(d.curves[0].scheme, Scheme::m4pt());
    assert_eq!(d.curves[0].comparison, Some(Scheme::mlr(2)));
    assert_eq!(d.curves[1].comparison, Some(Scheme::Ds4pt));
    assert_eq!(d.curves[2].comparison, None);
    let written = to_obj_string(&d);
    assert!(
        written.contains(
            "# pnp-sketch: scheme=m4pt comparison=mlr comparison_m=2 levels=auto closed=false\n"
        ),
        "{written}"
    );
    assert!(written.contains("# pnp-sketch: scheme=mlr m=3 comparison=ds4pt levels=auto"));
    assert_eq!(from_obj_str(&written, "w.obj").unwrap(), d);
}

#[test]
fn bad_obj_comparisons_name_the_line() {
    let err = |settings: &str| {
        from_obj_str(
            &format!("v 0 0\n# pnp-sketch: {settings}\nv 1 0\n"),
            "s.obj",
        )
        .unwrap_err()
        .to_string()
    };
    assert_eq!(
        err("comparison=spline"),
        "s.obj: line 2: pnp-sketch settings: comparison must be mlr, m4pt, ds4pt, conic, yang-lr, yang-4pt, llr or l4pt, not \"spline\""
    );
    assert_eq!(
        err("comparison_m=2"),
        "s.obj: line 2: pnp-sketch settings: comparison_m needs comparison=NAME"
    );
    assert_eq!(
        err("comparison=l4pt comparison_m=2"),
        "s.obj: line 2: pnp-sketch settings: comparison_m applies only to mlr, yang-lr or llr, not l4pt"
    );
    assert_eq!(
        err("comparison=llr comparison_m=0"),
        "s.obj: line 2: pnp-sketch settings: comparison_m must be an integer from 1 to 8"
    );
}

#[test]
fn the_svg_embedded_document_keeps_the_comparison() {
    let mut c = Curve::new(true, three_pairs());
    c.comparison = Some(Scheme::Ds4pt);
    let d = Drawing {
        curves: vec![c],
        ..Drawing::default()
    };
    let svg = render_svg(&d, &RenderOptions::default()).unwrap();
    assert_eq!(from_svg_str(&svg, "d.svg").unwrap(), d);
}
