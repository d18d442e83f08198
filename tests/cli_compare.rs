//! The command line's per-curve defaults and its choices, run as the real
//! binary: `refine` without `--scheme`/`--levels` takes each curve's own
//! scheme, m and levels from the file; `--normals` picks the initial
//! normals of curves whose file gives none; `render --compare SCHEME` draws that scheme's curve dashed, and
//! `--comparison` the twin whatever the file's comparison.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use pnp_sketch::format::{from_json_str, load_path};
use pnp_sketch::geom::{DVec2, Pnp, Polygon, Scheme, refine, refined_len};

const BIN: &str = env!("CARGO_BIN_EXE_pnp-sketch");

fn run(args: &[&str]) -> Output {
    Command::new(BIN).args(args).output().unwrap()
}

fn ok(args: &[&str]) -> Output {
    let out = run(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// Three curves with their own schemes and levels (no normals: naive).
const MIXED: &str = r#"{"version": 1, "curves": [
  {"scheme": "mlr", "m": 2, "levels": 2, "points": [[0, 0], [1, 0.4], [2, 0], [3, 0.5]]},
  {"scheme": "m4pt", "levels": 1, "closed": true, "points": [[0, 0], [1, 0], [1, 1], [0, 1]]},
  {"scheme": "ds4pt", "levels": "auto", "points": [[0, 0], [1, 0.3], [2, 0.2], [3, 0.6], [4, 0]]}
]}"#;

/// The refined curves of a `refine -o OUT.json` run.
fn refined_json(path: &Path) -> pnp_sketch::drawing::Drawing {
    load_path(path).unwrap()
}

/// `got` (read back from a file) is `want`: the same points bit for bit,
/// the same normals up to the reader's normalisation (the linear schemes'
/// normals are unit to about 1e-12 only, which the reader normalises again).
fn assert_same_pairs(got: &[Pnp], want: &[Pnp], what: &str) {
    assert_eq!(got.len(), want.len(), "{what}");
    for (i, (a, b)) in got.iter().zip(want).enumerate() {
        assert_eq!(a.p, b.p, "{what}: pair {i}");
        assert!(
            (a.n - b.n).length() < 1e-11,
            "{what}: pair {i}: {} vs {}",
            a.n,
            b.n
        );
    }
}

#[test]
fn refine_without_scheme_or_levels_uses_each_curves_own() {
    let dir = tempfile::tempdir().unwrap();
    let file = write(dir.path(), "mixed.json", MIXED);
    let input = load_path(&file).unwrap();
    let out = dir.path().join("out.json");
    ok(&[
        "refine",
        file.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    let got = refined_json(&out);
    // Auto levels mean 6 on the command line (the documented default).
    let want = [(Scheme::mlr(2), 2), (Scheme::m4pt(), 1), (Scheme::Ds4pt, 6)];
    for (ci, (scheme, levels)) in want.into_iter().enumerate() {
        let c = &input.curves[ci];
        assert_eq!(c.scheme, scheme);
        let fine = refine(Polygon::new(&c.pnps, c.closed), scheme, levels)
            .unwrap()
            .pnps;
        assert_eq!(
            fine.len(),
            refined_len(Polygon::new(&c.pnps, c.closed), scheme, levels)
        );
        assert_same_pairs(&got.curves[ci].pnps, &fine, &format!("curve {ci}"));
        let how = &got.curves[ci].extra["refined_by"];
        assert_eq!(how["scheme"], scheme.name());
        assert_eq!(how["levels"], levels);
        assert_eq!(
            how.get("m").and_then(|m| m.as_u64()),
            scheme.degree().map(u64::from)
        );
    }
}

#[test]
fn refine_flags_still_override_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let file = write(dir.path(), "mixed.json", MIXED);
    let input = load_path(&file).unwrap();
    let f = file.to_str().unwrap();
    // --levels alone: each curve's own scheme at that depth.
    let out = dir.path().join("levels.json");
    ok(&["refine", f, "--levels", "3", "-o", out.to_str().unwrap()]);
    let got = refined_json(&out);
    for (ci, c) in input.curves.iter().enumerate() {
        let want = refine(Polygon::new(&c.pnps, c.closed), c.scheme, 3)
            .unwrap()
            .pnps;
        assert_same_pairs(
            &got.curves[ci].pnps,
            &want,
            &format!("--levels, curve {ci}"),
        );
    }
    // --scheme alone: that scheme for all, at each curve's levels.
    let out = dir.path().join("scheme.json");
    ok(&[
        "refine",
        f,
        "--scheme",
        "llr",
        "--m",
        "4",
        "-o",
        out.to_str().unwrap(),
    ]);
    let got = refined_json(&out);
    for (ci, levels) in [2, 1, 6].into_iter().enumerate() {
        let c = &input.curves[ci];
        let want = refine(
            Polygon::new(&c.pnps, c.closed),
            Scheme::Llr { m: 4 },
            levels,
        )
        .unwrap()
        .pnps;
        assert_same_pairs(
            &got.curves[ci].pnps,
            &want,
            &format!("--scheme, curve {ci}"),
        );
    }
    // --m needs --scheme.
    let out = run(&["refine", f, "--m", "2"]);
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(
        String::from_utf8_lossy(&out.stderr),
        "pnp-sketch: --m needs --scheme (mlr, yang-lr or llr)\n"
    );
}

/// Points on a circle about `center`, unevenly spaced, without normals.
fn uneven_circle(center: DVec2, radius: f64, closed: bool) -> (String, Vec<DVec2>) {
    let angles = [0.0, 0.3, 1.1, 1.5, 2.6, 3.3, 4.8];
    let pts: Vec<DVec2> = angles
        .iter()
        .map(|&a| center + radius * DVec2::from_angle(a))
        .collect();
    let list: Vec<String> = pts
        .iter()
        .map(|p| format!("[{:?}, {:?}]", p.x, p.y))
        .collect();
    (
        format!(
            r#"{{"version": 1, "curves": [{{"closed": {closed}, "points": [{}]}}]}}"#,
            list.join(", ")
        ),
        pts,
    )
}

/// The largest distance of a normal of the first curve from the radial
/// direction.
fn radial_error(text: &str, center: DVec2) -> f64 {
    let d = from_json_str(text, "out.json").unwrap();
    d.curves[0]
        .pnps
        .iter()
        .map(|q| (q.n - (q.p - center).normalize()).length())
        .fold(0.0, f64::max)
}

/// The normals of the first curve.
fn normals_of(text: &str) -> Vec<DVec2> {
    let d = from_json_str(text, "out.json").unwrap();
    d.curves[0].pnps.iter().map(|q| q.n).collect()
}

#[test]
fn normals_circle_gives_radial_normals_on_uneven_circle_samples() {
    let dir = tempfile::tempdir().unwrap();
    let center = DVec2::new(2.0, -1.0);
    for closed in [true, false] {
        let (text, _) = uneven_circle(center, 3.0, closed);
        let file = write(dir.path(), "c.json", &text);
        let f = file.to_str().unwrap();
        let text_of = |method: &str| {
            let out = ok(&[
                "refine",
                f,
                "--levels",
                "0",
                "--format",
                "json",
                "--normals",
                method,
            ]);
            String::from_utf8(out.stdout).unwrap()
        };
        assert!(
            radial_error(&text_of("circle"), center) < 1e-12,
            "closed={closed}"
        );
        // The other two are not radial on uneven samples, and differ.
        let naive = text_of("naive");
        let average = text_of("average");
        assert!(radial_error(&naive, center) > 1e-3);
        assert!(radial_error(&average, center) > 1e-3);
        assert_ne!(normals_of(&naive), normals_of(&average));
        // Without --normals, a file without normals gets the naive ones.
        let out = ok(&["refine", f, "--levels", "0", "--format", "json"]);
        assert_eq!(String::from_utf8(out.stdout).unwrap(), naive);
    }
}

/// `--normals` is for the curves whose file gives no normals (issue 11):
/// normals the file gives are kept, and a method that cannot make normals
/// for a curve is an error naming the file, the curve and the point.
#[test]
fn normals_fill_in_only_missing_normals_and_errors_name_curve_and_point() {
    let dir = tempfile::tempdir().unwrap();
    // Curve 0 gives its normals, all +y; curve 1 gives none.
    let center = DVec2::ZERO;
    let pts: Vec<DVec2> = [0.2, 0.9, 2.0]
        .iter()
        .map(|&a| DVec2::from_angle(a))
        .collect();
    let list: Vec<String> = pts
        .iter()
        .map(|p| format!("[{:?}, {:?}]", p.x, p.y))
        .collect();
    let text = format!(
        r#"{{"version": 1, "curves": [{{"points": [{0}], "normals": [[0, 1], [0, 1], [0, 1]]}},
           {{"points": [{0}]}}]}}"#,
        list.join(", ")
    );
    let file = write(dir.path(), "given.json", &text);
    let f = file.to_str().unwrap();
    let out = ok(&[
        "refine",
        f,
        "--levels",
        "0",
        "--format",
        "json",
        "--normals",
        "circle",
    ]);
    let d = from_json_str(&String::from_utf8(out.stdout).unwrap(), "out.json").unwrap();
    assert!(d.curves[0].pnps.iter().all(|q| q.n == DVec2::Y), "kept");
    for q in &d.curves[1].pnps {
        let radial = (q.p - center).normalize();
        assert!((q.n - radial).length() < 1e-12, "filled in: {:?}", q.n);
    }
    // Coincident points without normals: no initial normals, by any method.
    let file = write(
        dir.path(),
        "dup.json",
        r#"{"version": 1, "curves": [{"points": [[0, 0], [1, 0]]},
           {"points": [[0, 0], [1, 0], [1, 0]]}]}"#,
    );
    let f = file.to_str().unwrap();
    for method in ["naive", "average", "circle"] {
        let out = run(&["refine", f, "--levels", "1", "--normals", method]);
        assert_eq!(out.status.code(), Some(1));
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.starts_with(&format!("pnp-sketch: {f}: curve 1, point 1")) && err.contains("2"),
            "{method}: {err}"
        );
    }
    // Render takes the method as --initial-normals (its --normals draws them).
    let png = dir.path().join("dup.png");
    let out = run(&[
        "render",
        f,
        "-o",
        png.to_str().unwrap(),
        "--initial-normals",
        "average",
    ]);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        String::from_utf8_lossy(&out.stderr).contains(&format!("{f}: curve 1, point 1")),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Whether clap's help lists the value `name` with the line `summary`
/// (`- name:   summary`, padded).
fn lists(help: &str, name: &str, summary: &str) -> bool {
    help.lines().any(|l| {
        l.trim()
            .strip_prefix(&format!("- {name}:"))
            .is_some_and(|rest| rest.trim() == summary)
    })
}

#[test]
fn help_lists_every_normals_method_and_compare_scheme() {
    let out = ok(&["refine", "--help"]);
    let help = String::from_utf8(out.stdout).unwrap();
    for method in pnp_sketch::geom::NormalsMethod::ALL {
        assert!(lists(&help, method.name(), method.summary()), "{help}");
    }
    let out = ok(&["render", "--help"]);
    let help = String::from_utf8(out.stdout).unwrap();
    for method in pnp_sketch::geom::NormalsMethod::ALL {
        assert!(lists(&help, method.name(), method.summary()), "{help}");
    }
    // --compare lists every scheme (the value list is --compare's alone:
    // render has no --scheme).
    for kind in pnp_sketch::geom::SchemeKind::ALL {
        let info = kind.info();
        assert!(lists(&help, info.name, info.summary), "{help}");
    }
    assert!(help.contains("--compare-m <COMPARE_M>"), "{help}");
}

/// An open MLR m=3 curve with fixed levels, its comparison chosen as MLR m=5
/// in the file.
const OPEN: &str = r#"{"version": 1, "curves": [{"scheme": "mlr", "m": 3, "levels": 3,
  "comparison": {"scheme": "mlr", "m": 5},
  "points": [[0, 0], [1, 0.8], [2, 0.1], [3, 0.9], [4, 0]]}]}"#;

/// The number of points of the SVG path with this id, if there is one.
fn path_points(svg: &str, id: &str) -> Option<usize> {
    let at = svg.find(&format!("<path id=\"{id}\""))?;
    let rest = &svg[at..];
    let d = &rest[rest.find(" d=\"")? + 4..];
    let d = &d[..d.find('"')?];
    Some(d.matches(['M', 'L']).count())
}

fn render_svg(dir: &Path, file: &Path, extra: &[&str]) -> String {
    let svg = dir.join("out.svg");
    let mut args = vec![
        "render",
        file.to_str().unwrap(),
        "-o",
        svg.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    ok(&args);
    std::fs::read_to_string(&svg).unwrap()
}

#[test]
fn render_compare_draws_that_scheme_dashed_and_linear_stays_the_twin() {
    let dir = tempfile::tempdir().unwrap();
    let file = write(dir.path(), "open.json", OPEN);
    // The file's five pairs; the length depends on their count only.
    let five = [Pnp::new(DVec2::ZERO, DVec2::Y).unwrap(); 5];
    let len = |scheme| refined_len(Polygon::new(&five, false), scheme, 3);
    // Without a flag, nothing dashed, whatever the file's comparison.
    let plain = render_svg(dir.path(), &file, &[]);
    assert!(!plain.contains("comparison-curves"));
    assert_eq!(path_points(&plain, "modified-0"), Some(len(Scheme::mlr(3))));
    // --comparison: the twin LLR m=3, not the file's MLR m=5.
    let linear = render_svg(dir.path(), &file, &["--comparison"]);
    assert!(linear.contains("<g id=\"comparison-curves\""));
    assert!(linear.contains("stroke-dasharray"));
    assert_eq!(
        path_points(&linear, "comparison-0"),
        Some(len(Scheme::Llr { m: 3 }))
    );
    // --compare with each scheme: that scheme's refined curve.
    for (args, scheme) in [
        (vec!["--compare", "mlr", "--compare-m", "6"], Scheme::mlr(6)),
        (
            vec!["--compare", "llr", "--compare-m", "1"],
            Scheme::Llr { m: 1 },
        ),
        (vec!["--compare", "m4pt"], Scheme::m4pt()),
        (vec!["--compare", "ds4pt"], Scheme::Ds4pt),
        (vec!["--compare", "l4pt"], Scheme::L4pt),
    ] {
        let svg = render_svg(dir.path(), &file, &args);
        assert_eq!(
            path_points(&svg, "comparison-0"),
            Some(len(scheme)),
            "{args:?}"
        );
        assert_eq!(path_points(&svg, "modified-0"), Some(len(Scheme::mlr(3))));
    }
    // --compare llr (m = 3 by default) is the twin: the same picture.
    let twin = render_svg(dir.path(), &file, &["--compare", "llr"]);
    assert_eq!(twin, linear);
    // The embedded document keeps the file's comparison.
    let back = pnp_sketch::format::from_svg_str(&twin, "out.svg").unwrap();
    assert_eq!(back.curves[0].comparison, Some(Scheme::mlr(5)));
}

#[test]
fn render_linear_is_a_hidden_alias_of_comparison() {
    // `--linear` was the flag's name before the rename: old scripts get the
    // same picture as `--comparison`, byte for byte (the twin dashed), and
    // the same usage error beside --compare; the help no longer lists it.
    let dir = tempfile::tempdir().unwrap();
    let file = write(dir.path(), "open.json", OPEN);
    let old = render_svg(dir.path(), &file, &["--linear"]);
    assert!(old.contains("<g id=\"comparison-curves\""));
    assert_eq!(old, render_svg(dir.path(), &file, &["--comparison"]));
    let f = file.to_str().unwrap();
    let s = dir.path().join("y.svg");
    let out = run(&[
        "render",
        f,
        "-o",
        s.to_str().unwrap(),
        "--compare",
        "mlr",
        "--linear",
    ]);
    assert_eq!(out.status.code(), Some(2));
    let help = run(&["render", "--help"]);
    let help = String::from_utf8_lossy(&help.stdout);
    assert!(help.contains("--comparison"), "{help}");
    assert!(!help.contains("--linear"), "{help}");
}

#[test]
fn render_compare_errors() {
    let dir = tempfile::tempdir().unwrap();
    let file = write(dir.path(), "open.json", OPEN);
    let f = file.to_str().unwrap();
    let svg = dir.path().join("x.svg");
    let s = svg.to_str().unwrap();
    let message = |args: &[&str]| {
        let mut all = vec!["render", f, "-o", s];
        all.extend_from_slice(args);
        let out = run(&all);
        (
            out.status.code(),
            String::from_utf8_lossy(&out.stderr).into_owned(),
        )
    };
    assert_eq!(
        message(&["--compare-m", "2"]),
        (
            Some(1),
            "pnp-sketch: --compare-m needs --compare (mlr, yang-lr or llr)\n".into()
        )
    );
    assert_eq!(
        message(&["--compare", "l4pt", "--compare-m", "2"]),
        (
            Some(1),
            "pnp-sketch: --compare-m applies only to mlr, yang-lr or llr, not l4pt\n".into()
        )
    );
    // Usage errors: an unknown scheme, m out of range, --comparison with --compare.
    assert_eq!(message(&["--compare", "spline"]).0, Some(2));
    assert_eq!(
        message(&["--compare", "mlr", "--compare-m", "9"]).0,
        Some(2)
    );
    assert_eq!(message(&["--compare", "mlr", "--comparison"]).0, Some(2));
    assert!(!svg.exists());
}
