//! `--average` on the command line and the `"average"` file key (issue 31):
//! refine, analyze, render, export and fit take the normal-consistent
//! average as the library does, a file that names it is drawn with it, and
//! what does not fit is one clear line naming the file, the curve and the
//! list of averages.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::{Path, PathBuf};

use pnp_sketch::drawing::{Curve, Drawing, Levels};
use pnp_sketch::format;
use pnp_sketch::geom::{Average, DVec2, Pnp, Polygon, Scheme, analysis::analyze, refine};

#[path = "common/cli.rs"]
mod cli;
use cli::{ok, run};

const NC: Average = Average::NormalConsistent;

/// A closed wobbly 8-gon with leaning normals, drawn with `scheme`, at 3
/// levels.
fn drawing(scheme: Scheme) -> Drawing {
    let pnps = (0..8)
        .map(|i| {
            let t = f64::from(i) / 8.0 * std::f64::consts::TAU;
            Pnp::new(
                (3.0 + 0.5 * (2.0 * t).sin()) * DVec2::from_angle(t),
                DVec2::from_angle(t + 0.3 * (3.0 * t).cos()),
            )
            .unwrap()
        })
        .collect();
    let mut c = Curve::new(true, pnps);
    c.scheme = scheme;
    c.levels = Levels::Fixed(3);
    Drawing {
        curves: vec![c],
        ..Drawing::default()
    }
}

fn write(dir: &Path, name: &str, d: &Drawing) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, format::to_json_string(d)).unwrap();
    path
}

fn refined(args: &[&str]) -> (Vec<Pnp>, Drawing) {
    let mut all = vec!["refine"];
    all.extend(args);
    all.extend(["--format", "json"]);
    let d = format::from_json_str(&ok(&all), "out").unwrap();
    (d.curves[0].pnps.clone(), d)
}

fn library(scheme: Scheme) -> Vec<Pnp> {
    let d = drawing(scheme);
    refine(Polygon::new(&d.curves[0].pnps, true), scheme, 3)
        .unwrap()
        .pnps
}

fn same(a: &[Pnp], b: &[Pnp]) -> bool {
    a.len() == b.len()
        && a.iter()
            .zip(b)
            .all(|(x, y)| (x.p - y.p).length() < 1e-12 && (x.n - y.n).length() < 1e-12)
}

#[test]
fn refine_takes_the_average_from_the_flag_or_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let circle = write(dir.path(), "c.json", &drawing(Scheme::mlr(3)));
    let named = write(
        dir.path(),
        "n.json",
        &drawing(Scheme::mlr(3).with_average(NC)),
    );
    let c = circle.to_str().unwrap();
    let want = library(Scheme::mlr(3).with_average(NC));
    // The curve's own MLR, with the flag.
    let (got, out) = refined(&[c, "--average", "normal-consistent"]);
    assert!(same(&got, &want));
    let how = &out.curves[0].extra["refined_by"];
    assert_eq!(how["average"], "normal-consistent", "{how}");
    // The file's key, without the flag; and the file written says it.
    let (got, _) = refined(&[named.to_str().unwrap()]);
    assert!(same(&got, &want));
    let text = std::fs::read_to_string(&named).unwrap();
    assert!(
        text.contains("\"average\": \"normal-consistent\""),
        "{text}"
    );
    // Without either: the circle average, and the file has no such key.
    let (got, _) = refined(&[c]);
    assert!(same(&got, &library(Scheme::mlr(3))));
    assert!(!same(&got, &want));
    assert!(
        !std::fs::read_to_string(&circle)
            .unwrap()
            .contains("average")
    );
    // A forced scheme with the flag.
    let (got, _) = refined(&[c, "--scheme", "m4pt", "--average", "normal-consistent"]);
    assert!(same(&got, &library(Scheme::m4pt().with_average(NC))));
    // The flag overrides the file: back to the circle average.
    let (got, _) = refined(&[named.to_str().unwrap(), "--average", "circle"]);
    assert!(same(&got, &library(Scheme::mlr(3))));
}

#[test]
fn analyze_measures_the_chosen_average() {
    let dir = tempfile::tempdir().unwrap();
    let file = write(dir.path(), "c.json", &drawing(Scheme::mlr(3)));
    let f = file.to_str().unwrap();
    let deviation = |args: &[&str]| -> f64 {
        let mut all = vec!["analyze", f, "--levels", "6", "--format", "json"];
        all.extend(args);
        let v: serde_json::Value = serde_json::from_str(&ok(&all)).unwrap();
        let named = if args.is_empty() { "circle" } else { args[1] };
        assert_eq!(v["curves"][0]["average"], named, "{v}");
        v["curves"][0]["summary"]["max_abs_normal_deviation"]
            .as_f64()
            .unwrap()
    };
    let d = drawing(Scheme::mlr(3));
    let lib = |scheme| {
        analyze(Polygon::new(&d.curves[0].pnps, true), scheme, 6)
            .unwrap()
            .summary
            .max_abs_normal_deviation
    };
    let nc = deviation(&["--average", "normal-consistent"]);
    assert!((nc - lib(Scheme::mlr(3).with_average(NC))).abs() < 1e-12);
    let circle = deviation(&[]);
    assert!((circle - lib(Scheme::mlr(3))).abs() < 1e-12);
    assert!(nc < 0.1 * circle, "{nc} {circle}");
}

#[test]
fn render_and_export_draw_the_chosen_average() {
    let dir = tempfile::tempdir().unwrap();
    let circle = write(dir.path(), "c.json", &drawing(Scheme::m4pt()));
    let named = write(
        dir.path(),
        "n.json",
        &drawing(Scheme::m4pt().with_average(NC)),
    );
    let (c, n) = (circle.to_str().unwrap(), named.to_str().unwrap());
    let out = |name: &str| dir.path().join(name).to_str().unwrap().to_owned();
    ok(&[
        "render",
        c,
        "-o",
        &out("flag.png"),
        "--average",
        "normal-consistent",
    ]);
    ok(&["render", n, "-o", &out("key.png")]);
    ok(&["render", c, "-o", &out("plain.png")]);
    let read = |name: &str| std::fs::read(out(name)).unwrap();
    assert_eq!(read("flag.png"), read("key.png"));
    assert_ne!(read("flag.png"), read("plain.png"));
    let svg = |args: &[&str]| {
        let mut all = vec!["export", "--to", "svg", "--tolerance", "0.001"];
        all.extend(args);
        ok(&all)
    };
    let flag = svg(&[c, "--average", "normal-consistent"]);
    assert_eq!(flag, svg(&[n]));
    assert_ne!(flag, svg(&[c]));
}

#[test]
fn fit_fits_for_the_chosen_average() {
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("t.txt");
    let text: String = (0..60)
        .map(|i| {
            let t = f64::from(i) / 60.0 * std::f64::consts::PI;
            format!("{} {}\n", 5.0 * t.cos(), 2.0 * t.sin())
        })
        .collect();
    std::fs::write(&target, text).unwrap();
    let out = dir.path().join("fit.json");
    ok(&[
        "fit",
        target.to_str().unwrap(),
        "--average",
        "normal-consistent",
        "-o",
        out.to_str().unwrap(),
    ]);
    let fitted = format::load_path(&out).unwrap();
    assert_eq!(fitted.curves[0].scheme, Scheme::mlr(3).with_average(NC));
}

#[test]
fn what_does_not_fit_is_one_clear_line() {
    let dir = tempfile::tempdir().unwrap();
    let file = write(dir.path(), "c.json", &drawing(Scheme::mlr(3)));
    let f = file.to_str().unwrap();
    let fails = |args: &[&str]| {
        let o = run(args);
        assert!(!o.status.success(), "{args:?}");
        String::from_utf8(o.stderr).unwrap()
    };
    let e = fails(&[
        "refine",
        f,
        "--scheme",
        "l4pt",
        "--average",
        "normal-consistent",
    ]);
    assert!(
        e.contains("--average applies only to --scheme mlr or m4pt, not l4pt"),
        "{e}"
    );
    let ds = write(dir.path(), "d.json", &drawing(Scheme::Ds4pt));
    let e = fails(&[
        "render",
        ds.to_str().unwrap(),
        "-o",
        "x.png",
        "--average",
        "circle",
    ]);
    assert!(
        e.contains("d.json") && e.contains("no curve uses them"),
        "{e}"
    );
    let e = fails(&["refine", f, "--average", "bezier"]);
    assert!(e.contains("normal-consistent"), "{e}");
    // In a file: the value, and a scheme that takes no average.
    let text = std::fs::read_to_string(&file).unwrap();
    for (bad, says) in [
        (
            text.replace(
                "\"scheme\": \"mlr\"",
                "\"scheme\": \"mlr\", \"average\": \"bezier\"",
            ),
            "the average must be \"circle\" or \"normal-consistent\", not \"bezier\"",
        ),
        (
            text.replace(
                "\"scheme\": \"mlr\"",
                "\"scheme\": \"ds4pt\", \"average\": \"circle\"",
            )
            .replace("\"m\": 3,", ""),
            "an average applies only to mlr or m4pt, not ds4pt",
        ),
        (
            text.replace("\"scheme\": \"mlr\"", "\"scheme\": \"mlr\", \"average\": 3"),
            "\"average\" must be \"circle\" or \"normal-consistent\"",
        ),
    ] {
        let path = dir.path().join("bad.json");
        std::fs::write(&path, &bad).unwrap();
        let e = fails(&["refine", path.to_str().unwrap()]);
        assert!(e.contains("bad.json") && e.contains("curve 0"), "{e}");
        assert!(e.contains(says), "{e}");
    }
}

#[test]
fn a_comparison_may_name_its_average() {
    let mut d = drawing(Scheme::mlr(3).with_average(NC));
    d.curves[0].comparison = Some(Scheme::mlr(3));
    let back = format::from_json_str(&format::to_json_string(&d), "t.json").unwrap();
    assert_eq!(back.curves[0].comparison, Some(Scheme::mlr(3)));
    d.curves[0].scheme = Scheme::mlr(3);
    d.curves[0].comparison = Some(Scheme::m4pt().with_average(NC));
    let json = format::to_json_string(&d);
    assert!(
        json.contains("\"comparison\": {\"scheme\": \"m4pt\", \"average\": \"normal-consistent\"}"),
        "{json}"
    );
    let back = format::from_json_str(&json, "t.json").unwrap();
    assert_eq!(
        back.curves[0].comparison,
        Some(Scheme::m4pt().with_average(NC))
    );
    let obj = format::to_obj_string(&d);
    assert!(
        obj.contains("comparison_average=normal-consistent"),
        "{obj}"
    );
    let back = format::from_obj_str(&obj, "t.obj").unwrap();
    assert_eq!(
        back.curves[0].comparison,
        Some(Scheme::m4pt().with_average(NC))
    );
}
