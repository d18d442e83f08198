//! File format v1 and OBJ-style text: every documented error, the defaults,
//! extra keys, and the atomic save's basics.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use pnp_sketch::drawing::Levels;
use pnp_sketch::format::{
    self, LoadProblem, Location, SaveProblem, from_json_str, from_obj_str, load_path,
    save_path_atomic, to_json_string, to_obj_string,
};
use pnp_sketch::geom::{DVec2, Scheme};

fn err(text: &str) -> format::LoadError {
    from_json_str(text, "d.json").unwrap_err()
}

#[test]
fn malformed_json_names_line_and_column() {
    // The stray `}` is the 14th character of line 3.
    let text = "{\n  \"version\": 1,\n  \"curves\": [}\n";
    let e = err(text);
    assert_eq!(e.location, Location::text(3, 14));
    assert!(matches!(e.problem, LoadProblem::Syntax(_)));
    let line = e.to_string();
    assert!(line.starts_with("d.json: line 3, column 14: "), "{line}");
    assert!(!line.contains('\n'));
    // Truncated input.
    let e = err("{\"version\": 1, \"curves\": [");
    assert!(matches!(e.problem, LoadProblem::Syntax(_)), "{e}");
    assert_eq!(e.location.line, Some(1));
}

#[test]
fn overflowing_numbers_are_rejected() {
    for big in ["1e999", "-1e400", "1e309"] {
        let text =
            format!("{{\"version\": 1, \"curves\": [{{\"points\": [[0, 0], [{big}, 1]]}}]}}");
        let e = err(&text);
        assert_eq!(e.problem, LoadProblem::NumberOutOfRange, "{big}: {e}");
        assert_eq!(e.location.line, Some(1));
        assert!(e.to_string().starts_with("d.json: line 1, column "));
    }
    // The largest finite double is fine.
    let text =
        "{\"version\": 1, \"curves\": [{\"points\": [[0, 0], [1.7976931348623157e308, 1]]}]}";
    let d = from_json_str(text, "d.json");
    // Its naive normal overflows (the edge is longer than f64::MAX): a
    // non-finite error, not a NaN in the drawing.
    let e = d.unwrap_err();
    assert_eq!(e.problem, LoadProblem::NaiveNormalOverflow, "{e}");
}

#[test]
fn zero_normal_names_curve_and_point() {
    let text = r#"{"version": 1, "curves": [
        {"points": [[0,0],[1,0]], "normals": [[0,1],[0,1]]},
        {"points": [[0,0],[1,0],[2,0]], "normals": [[0,1],[0,1],[0,0]]}
    ]}"#;
    let e = err(text);
    assert_eq!(e.location, Location::point(1, 2));
    assert_eq!(e.problem, LoadProblem::ZeroNormal);
    assert_eq!(e.to_string(), "d.json: curve 1, point 2: zero normal");
}

#[test]
fn length_mismatch_names_the_curve() {
    let text =
        r#"{"version": 1, "curves": [{"points": [[0,0],[1,0],[2,1]], "normals": [[0,1],[0,1]]}]}"#;
    let e = err(text);
    assert_eq!(e.location, Location::curve(0));
    assert_eq!(
        e.problem,
        LoadProblem::LengthMismatch {
            points: 3,
            normals: 2
        }
    );
    assert_eq!(
        e.to_string(),
        "d.json: curve 0: 2 normals for 3 points (they must be the same number)"
    );
}

#[test]
fn versions() {
    let e = err(r#"{"version": 2, "curves": []}"#);
    assert_eq!(e.problem, LoadProblem::UnknownVersion("2".into()));
    assert_eq!(
        e.to_string(),
        "d.json: unsupported version 2 (this program reads version 1)"
    );
    assert_eq!(
        err(r#"{"curves": []}"#).problem,
        LoadProblem::MissingVersion
    );
    assert!(matches!(
        err(r#"{"version": "1", "curves": []}"#).problem,
        LoadProblem::UnknownVersion(_)
    ));
    assert!(from_json_str(r#"{"version": 1, "curves": []}"#, "d.json").is_ok());
    assert!(matches!(err("[1, 2]").problem, LoadProblem::Invalid(_)));
    assert!(matches!(
        err(r#"{"version": 1}"#).problem,
        LoadProblem::Invalid(_)
    ));
}

#[test]
fn missing_file_names_the_path() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("nope.json");
    let e = load_path(&path).unwrap_err();
    assert!(matches!(e.problem, LoadProblem::Io(_)));
    let line = e.to_string();
    assert!(
        line.starts_with(&format!("{}: cannot read the file: ", path.display())),
        "{line}"
    );
    assert!(!line.contains('\n'));
}

#[test]
fn naive_normal_failures_name_curve_and_point() {
    // Points 1 and 2 coincide.
    let e = err(r#"{"version": 1, "curves": [{"points": [[0,0],[1,0],[1,0],[2,2]]}]}"#);
    assert_eq!(e.location, Location::point(0, 1));
    assert_eq!(e.problem, LoadProblem::ZeroLengthEdge { next: 2 });
    assert!(
        e.to_string()
            .starts_with("d.json: curve 0, point 1: zero-length edge to point 2")
    );
    // Closed: the closing edge from the last point to point 0 is zero.
    let e = err(
        r#"{"version": 1, "curves": [{}, {"closed": true, "points": [[0,0],[1,0],[1,1],[0,0]]}]}"#,
    );
    // Curve 0 has no points: that is reported first.
    assert_eq!(e.location, Location::curve(0));
    let e = err(
        r#"{"version": 1, "curves": [{"points": []}, {"closed": true, "points": [[0,0],[1,0],[1,1],[0,0]]}]}"#,
    );
    assert_eq!(e.location, Location::point(1, 3));
    assert_eq!(e.problem, LoadProblem::ZeroLengthEdge { next: 0 });
    // Folds back at point 1: (0,0) → (2,0) → (1,0).
    let e = err(r#"{"version": 1, "curves": [{"points": [[0,0],[2,0],[1,0]]}]}"#);
    assert_eq!(e.location, Location::point(0, 1));
    assert_eq!(e.problem, LoadProblem::FoldBack);
    assert!(
        e.to_string()
            .starts_with("d.json: curve 0, point 1: the polygon folds back")
    );
}

#[test]
fn defaults_normalisation_and_naive_normals() {
    let d = from_json_str(
        r#"{"version": 1, "curves": [{"points": [[0,0],[1,0],[1,1],[0,1]], "closed": true},
            {"points": [[0,0],[4,0]], "normals": [[3,4],[0,-0.5]], "scheme": "m4pt", "levels": 4, "name": "b"},
            {"points": [[0,0]], "m": 5}]}"#,
        "d.json",
    )
    .unwrap();
    let [a, b, c] = &d.curves[..] else {
        panic!("three curves")
    };
    assert_eq!(a.scheme, Scheme::mlr(3));
    assert_eq!(a.levels, Levels::Auto);
    assert!(a.closed && !b.closed);
    assert_eq!(a.name, "");
    // The counter-clockwise unit square: outward diagonal normals.
    let s = std::f64::consts::FRAC_1_SQRT_2;
    let expected = [(-s, -s), (s, -s), (s, s), (-s, s)];
    for (q, (x, y)) in a.pnps.iter().zip(expected) {
        assert!((q.n - DVec2::new(x, y)).length() < 1e-15, "{:?}", q.n);
    }
    assert_eq!(b.scheme, Scheme::m4pt());
    assert_eq!(b.levels, Levels::Fixed(4));
    assert_eq!(b.name, "b");
    assert!((b.pnps[0].n - DVec2::new(0.6, 0.8)).length() < 1e-15);
    assert_eq!(b.pnps[1].n, DVec2::new(0.0, -1.0));
    assert_eq!(c.scheme, Scheme::mlr(5));
    // A lone point gets the +y normal.
    assert_eq!(c.pnps[0].n, DVec2::Y);
}

#[test]
fn bad_settings_are_rejected() {
    for (curve, needle) in [
        (r#"{"points": [], "m": 0}"#, "\"m\""),
        (r#"{"points": [], "m": 9}"#, "\"m\""),
        (r#"{"points": [], "scheme": "m4pt", "m": 2}"#, "\"m\""),
        (r#"{"points": [], "scheme": "llr"}"#, "linear twin"),
        (r#"{"points": [], "scheme": "bezier"}"#, "\"scheme\""),
        (r#"{"points": [], "levels": -1}"#, "\"levels\""),
        (r#"{"points": [], "levels": "many"}"#, "\"levels\""),
        (r#"{"points": [], "closed": 1}"#, "\"closed\""),
        (r#"{"points": [[0, 0, 0]]}"#, "two numbers"),
        (r#"{"points": [[0, "a"]]}"#, "two numbers"),
        (r#"{"points": [[0, 0]], "normals": [[1]]}"#, "two numbers"),
    ] {
        let e = err(&format!("{{\"version\": 1, \"curves\": [{curve}]}}"));
        assert!(matches!(e.problem, LoadProblem::Invalid(_)), "{curve}: {e}");
        assert!(e.to_string().contains(needle), "{curve}: {e}");
        assert_eq!(e.location.curve, Some(0));
    }
}

#[test]
fn extra_keys_survive_a_round_trip() {
    let text = r##"{"version": 1, "title": "t", "view": {"zoom": 2.5, "grid": [1, 2]},
        "curves": [{"closed": false, "points": [[0.1, 0.2], [0.3, 0.7]], "colour": "#ff0000", "style": {"width": 2}}]}"##;
    let d = from_json_str(text, "d.json").unwrap();
    assert_eq!(d.extra["title"], "t");
    assert_eq!(d.extra["view"]["zoom"], 2.5);
    assert_eq!(d.curves[0].extra["colour"], "#ff0000");
    let written = to_json_string(&d);
    let again = from_json_str(&written, "w.json").unwrap();
    assert_eq!(again, d);
    assert_eq!(to_json_string(&again), written);
    // Order: the known keys, then the extra keys in file order.
    let v: serde_json::Value = serde_json::from_str(&written).unwrap();
    let keys: Vec<&String> = v.as_object().unwrap().keys().collect();
    assert_eq!(keys, ["version", "curves", "title", "view"]);
    let curve_keys: Vec<&String> = v["curves"][0].as_object().unwrap().keys().collect();
    assert_eq!(
        curve_keys,
        [
            "closed", "scheme", "m", "levels", "points", "normals", "colour", "style"
        ]
    );
}

#[test]
fn obj_errors_name_the_line() {
    let e = from_obj_str("v 0 0\nv 1 zz\n", "a.obj").unwrap_err();
    assert_eq!(e.location, Location::line(2));
    assert!(
        e.to_string().starts_with("a.obj: line 2: not a number"),
        "{e}"
    );
    let e = from_obj_str("v 0 0\nv 1\n", "a.obj").unwrap_err();
    assert_eq!(e.location, Location::line(2));
    let e = from_obj_str("v 0 0\nv inf 0\n", "a.obj").unwrap_err();
    assert_eq!(e.problem, LoadProblem::NonFinite);
    let e = from_obj_str("v 0 0\nv 1e999 0\n", "a.obj").unwrap_err();
    assert_eq!(e.problem, LoadProblem::NonFinite);
    // Zero normal: the vn line (line 6) and the curve and point.
    let e = from_obj_str("# c\no a\nv 0 0\nv 1 0\nvn 0 1\nvn 0 0\n", "a.obj").unwrap_err();
    assert_eq!(e.problem, LoadProblem::ZeroNormal);
    assert_eq!(
        e.to_string(),
        "a.obj: line 6, curve 0, point 1: zero normal"
    );
    // Count mismatch.
    let e = from_obj_str("v 0 0\nv 1 0\nv 2 1\nvn 0 1\n", "a.obj").unwrap_err();
    assert!(matches!(
        e.problem,
        LoadProblem::LengthMismatch {
            points: 3,
            normals: 1
        }
    ));
    // Naive normals: a fold-back at the `v` line of point 1.
    let e = from_obj_str("o x\nv 0 0\nv 2 0\nv 1 0\n", "a.obj").unwrap_err();
    assert_eq!(
        e.to_string(),
        "a.obj: line 3, curve 0, point 1: the polygon folds back by 180° here, so there is no naive normal"
    );
}

#[test]
fn obj_curves_closing_and_names() {
    let text = "# two curves\no head\nv 0 0\nv 1 0\nv 1 1\nv 0 0\n\
                o\nv 5 5\nv 6 5\nvn 0 2\nvn 0 1\nv 9 9\nv 9 10\nl 1 2\ng tail\nv 0 0\nv 0 1\n";
    let d = from_obj_str(text, "a.obj").unwrap();
    assert_eq!(d.curves.len(), 4);
    let head = &d.curves[0];
    assert_eq!(head.name, "head");
    assert!(head.closed);
    assert_eq!(head.pnps.len(), 3);
    assert_eq!(d.curves[1].name, "");
    assert!(!d.curves[1].closed);
    assert_eq!(d.curves[1].pnps[0].n, DVec2::Y);
    // A `v` after `vn` starts a new curve.
    assert_eq!(d.curves[2].pnps[0].p, DVec2::new(9.0, 9.0));
    assert_eq!(d.curves[3].name, "tail");
    // Export and import again.
    let again = from_obj_str(&to_obj_string(&d), "b.obj").unwrap();
    assert_eq!(again, d);
}

#[test]
fn obj_settings_lines_carry_scheme_levels_and_closedness() {
    let text = "o a\n# pnp-sketch: scheme=m4pt levels=5\nv 0 0\nv 1 0\nv 1 1\n\
                o b\n#pnp-sketch: closed=false m=1\nv 0 0\nv 1 0\nv 1 1\nv 0 0\n\
                o c\n# pnp-sketch made this, an ordinary comment\nv 0 0\nv 1 0\nv 1 1\nv 0 0\n";
    let d = from_obj_str(text, "s.obj").unwrap();
    assert_eq!(d.curves[0].scheme, Scheme::m4pt());
    assert_eq!(d.curves[0].levels, Levels::Fixed(5));
    assert!(!d.curves[0].closed);
    // An open curve whose ends coincide stays open, with all its points.
    assert_eq!(d.curves[1].scheme, Scheme::mlr(1));
    assert_eq!(d.curves[1].levels, Levels::Auto);
    assert!(!d.curves[1].closed);
    assert_eq!(d.curves[1].pnps.len(), 4);
    // Without settings: the defaults, closed by the repeated point.
    assert_eq!(d.curves[2].scheme, Scheme::mlr(3));
    assert!(d.curves[2].closed);
    assert_eq!(d.curves[2].pnps.len(), 3);
    // The writer puts the settings line out, and it reads back.
    let written = to_obj_string(&d);
    assert!(
        written.contains("# pnp-sketch: scheme=m4pt levels=5 closed=false"),
        "{written}"
    );
    assert_eq!(from_obj_str(&written, "t.obj").unwrap(), d);
    // Bad settings name the line and say what is wrong.
    for (text, message) in [
        (
            "v 0 0\n# pnp-sketch: scheme=l4pt\nv 1 0\n",
            "s.obj: line 2: pnp-sketch settings: scheme must be mlr, m4pt, ds4pt, conic, yang-lr or yang-4pt, not \"l4pt\"",
        ),
        (
            "# pnp-sketch: m=9\nv 0 0\nv 1 0\n",
            "s.obj: line 1: pnp-sketch settings: m must be an integer from 1 to 8",
        ),
        (
            "# pnp-sketch: scheme=m4pt m=2\nv 0 0\nv 1 0\n",
            "s.obj: line 1: pnp-sketch settings: m applies only to mlr or yang-lr",
        ),
        (
            "# pnp-sketch: levels=-1\nv 0 0\nv 1 0\n",
            "s.obj: line 1: pnp-sketch settings: levels must be auto or a non-negative integer",
        ),
        (
            "# pnp-sketch: colour=red\nv 0 0\nv 1 0\n",
            "s.obj: line 1: pnp-sketch settings: unknown key \"colour\"",
        ),
        (
            "# pnp-sketch: closed\nv 0 0\nv 1 0\n",
            "s.obj: line 1: pnp-sketch settings: expected key=value, found \"closed\"",
        ),
    ] {
        let e = from_obj_str(text, "s.obj").unwrap_err();
        assert_eq!(e.to_string(), message);
    }
}

#[test]
fn load_path_picks_the_reader_by_extension_then_content() {
    let dir = tempfile::tempdir().unwrap();
    let obj = dir.path().join("a.OBJ");
    std::fs::write(&obj, "v 0 0\nv 1 0\n").unwrap();
    assert_eq!(load_path(&obj).unwrap().curves[0].pnps.len(), 2);
    let txt = dir.path().join("a.txt");
    std::fs::write(&txt, "v 0 0\nv 1 0\nv 2 1\n").unwrap();
    assert_eq!(load_path(&txt).unwrap().curves[0].pnps.len(), 3);
    // An extension that names no kind: the content decides (OBJ-style text
    // here; tests/format_other_tools.rs has the other kinds).
    let other = dir.path().join("a.pnp");
    std::fs::write(&other, "v 0 0\n").unwrap();
    assert_eq!(load_path(&other).unwrap().curves[0].pnps.len(), 1);
    let json = dir.path().join("a.json");
    std::fs::write(&json, "v 0 0\n").unwrap();
    assert!(matches!(
        load_path(&json).unwrap_err().problem,
        LoadProblem::Syntax(_)
    ));
    let bin = dir.path().join("b.json");
    std::fs::write(&bin, [0xff, 0xfe, 0x00]).unwrap();
    assert!(matches!(
        load_path(&bin).unwrap_err().problem,
        LoadProblem::Io(_)
    ));
}

#[test]
fn save_writes_a_document_that_loads_again() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("s.json");
    let d = from_json_str(
        r#"{"version": 1, "curves": [{"points": [[0,0],[1,0],[1,1]], "closed": true, "name": "tri"}]}"#,
        "d.json",
    )
    .unwrap();
    save_path_atomic(&path, &d).unwrap();
    assert_eq!(load_path(&path).unwrap(), d);
    // Saving over it replaces it; no temporary files are left behind.
    let mut d2 = d.clone();
    d2.curves[0].name = "again".into();
    save_path_atomic(&path, &d2).unwrap();
    assert_eq!(load_path(&path).unwrap(), d2);
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names, ["s.json"]);
    // A NaN is refused before anything is written.
    let mut bad = d.clone();
    bad.curves[0].pnps[2].p.x = f64::NAN;
    let e = save_path_atomic(&path, &bad).unwrap_err();
    assert_eq!(e.problem, SaveProblem::NonFinite { curve: 0, index: 2 });
    assert_eq!(load_path(&path).unwrap(), d2);
    // A folder that does not exist: an I/O error naming the file.
    let e = save_path_atomic(&dir.path().join("no/such/x.json"), &d).unwrap_err();
    assert!(matches!(e.problem, SaveProblem::Io { .. }));
    assert!(e.to_string().contains("x.json: cannot save: "));
}

#[cfg(unix)]
#[test]
fn save_keeps_permissions_and_follows_symlinks() {
    use std::os::unix::fs::PermissionsExt;
    let dir = tempfile::tempdir().unwrap();
    let real = dir.path().join("real.json");
    let link = dir.path().join("link.json");
    let d = from_json_str(r#"{"version": 1, "curves": []}"#, "d.json").unwrap();
    save_path_atomic(&real, &d).unwrap();
    std::fs::set_permissions(&real, std::fs::Permissions::from_mode(0o640)).unwrap();
    std::os::unix::fs::symlink(&real, &link).unwrap();
    let mut d2 = d.clone();
    d2.extra.insert("k".into(), 1.into());
    save_path_atomic(&link, &d2).unwrap();
    assert!(
        std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    assert_eq!(load_path(&real).unwrap(), d2);
    let mode = std::fs::metadata(&real).unwrap().permissions().mode() & 0o777;
    assert_eq!(mode, 0o640);
}

#[test]
fn the_recovery_folder_is_under_a_data_dir() {
    if let Some(p) = format::recovery_dir() {
        assert!(p.ends_with("recovery"));
        assert!(p.to_string_lossy().contains("pnp-sketch"));
    }
}
