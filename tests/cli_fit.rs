//! `pnp-sketch fit`, run as the real binary on temporary files: fit, then
//! `refine` the output, and check the curve against the true one.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::f64::consts::TAU;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use pnp_sketch::drawing::Levels;
use pnp_sketch::format::load_path;

const BIN: &str = env!("CARGO_BIN_EXE_pnp-sketch");

fn run(args: &[&str]) -> Output {
    Command::new(BIN).args(args).output().unwrap()
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// `count` samples of one period of `y = sin x` as CSV rows, with a header
/// or without.
fn sine_csv(count: usize, header: bool) -> String {
    let mut out = String::new();
    if header {
        out.push_str("x,y\n");
    }
    for k in 0..count {
        let x = TAU * k as f64 / (count - 1) as f64;
        writeln!(out, "{x},{}", x.sin()).unwrap();
    }
    out
}

/// The pair count and distance of a stderr line `curve C: N samples -> P
/// pairs, distance D (tolerance T), noise S`, checked word by word.
fn parse_line(line: &str, curve: usize, samples: usize, tolerance: &str) -> (usize, f64) {
    let w: Vec<&str> = line.split_whitespace().collect();
    assert_eq!(w.len(), 13, "{line}");
    assert_eq!(w[0], "curve", "{line}");
    assert_eq!(w[1], format!("{curve}:"), "{line}");
    assert_eq!(w[2], samples.to_string(), "{line}");
    assert_eq!(
        (w[3], w[4], w[6], w[7]),
        ("samples", "->", "pairs,", "distance"),
        "{line}"
    );
    assert_eq!(w[9], "(tolerance", "{line}");
    assert_eq!(w[10], format!("{tolerance}),"), "{line}");
    assert_eq!(w[11], "noise", "{line}");
    assert!(w[12].parse::<f64>().unwrap() >= 0.0, "{line}");
    (w[5].parse().unwrap(), w[8].parse().unwrap())
}

/// The refined points of a `refine` CSV, per curve.
fn refined_points(csv: &str) -> Vec<Vec<(f64, f64)>> {
    let mut curves: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("curve,index,x,y,nx,ny"));
    for l in lines {
        let f: Vec<&str> = l.split(',').collect();
        let c: usize = f[0].parse().unwrap();
        if curves.len() <= c {
            curves.resize(c + 1, Vec::new());
        }
        curves[c].push((f[2].parse().unwrap(), f[3].parse().unwrap()));
    }
    curves
}

#[test]
fn a_csv_sine_is_fitted_and_its_output_refines_onto_the_sine() {
    let dir = tempfile::tempdir().unwrap();
    for header in [true, false] {
        let target = write(dir.path(), "sine.csv", &sine_csv(300, header));
        let out = dir.path().join("fit.json");
        let o = run(&[
            "fit",
            target.to_str().unwrap(),
            "--tolerance",
            "0.005",
            "-o",
            out.to_str().unwrap(),
        ]);
        let stderr = String::from_utf8(o.stderr).unwrap();
        assert!(o.status.success(), "{stderr}");
        assert!(o.stdout.is_empty());
        let lines: Vec<&str> = stderr.lines().collect();
        assert_eq!(lines.len(), 1, "{stderr}");
        let (pairs, distance) = parse_line(lines[0], 0, 300, "0.005");
        assert!((2..=12).contains(&pairs), "{stderr}");
        assert!(distance <= 0.005, "{stderr}");
        // The output is v1 with the pairs, open, MLR m=3 (bare text), and
        // the working depth as its levels.
        let drawing = load_path(&out).unwrap();
        assert_eq!(drawing.curves.len(), 1);
        let curve = &drawing.curves[0];
        assert_eq!(curve.pnps.len(), pairs);
        assert!(!curve.closed);
        assert_eq!(curve.scheme, pnp_sketch::geom::Scheme::mlr(3));
        let Levels::Fixed(levels) = curve.levels else {
            panic!("{:?}", curve.levels)
        };
        assert!(levels >= 5);
        // `refine` at those levels: every refined point is near the sine.
        // The vertical gap is at most √2 times the distance where the
        // slope is at most 1.
        let o = run(&["refine", out.to_str().unwrap()]);
        assert!(o.status.success());
        let refined = refined_points(&String::from_utf8(o.stdout).unwrap());
        assert_eq!(refined.len(), 1);
        assert!(refined[0].len() > 100);
        for &(x, y) in &refined[0] {
            assert!((-1e-12..=TAU + 1e-12).contains(&x), "{x}");
            assert!((y - x.sin()).abs() <= 0.005 * 2f64.sqrt() + 1e-4, "{x} {y}");
        }
    }
}

#[test]
fn names_flags_and_the_default_tolerance() {
    let dir = tempfile::tempdir().unwrap();
    // Two named curves of a v1 file: a closed circle of radius 1.5 and an
    // open arc; the bounding box of all points is 3 × 3 (diagonal 3√2), so
    // the default tolerance is 0.004243.
    let circle: Vec<String> = (0..120)
        .map(|k| {
            let t = TAU * f64::from(k) / 120.0;
            format!("[{}, {}]", 1.5 * t.cos(), 1.5 * t.sin())
        })
        .collect();
    let arc: Vec<String> = (0..=40)
        .map(|k| {
            let t = std::f64::consts::FRAC_PI_2 * f64::from(k) / 40.0;
            format!("[{}, {}]", t.cos(), t.sin())
        })
        .collect();
    let json = format!(
        r#"{{"version": 1, "curves": [
            {{"name": "ring", "closed": true, "scheme": "m4pt", "points": [{}]}},
            {{"name": "bow", "closed": false, "points": [{}]}}]}}"#,
        circle.join(", "),
        arc.join(", ")
    );
    let target = write(dir.path(), "two.json", &json);
    let o = run(&["fit", target.to_str().unwrap()]);
    let stderr = String::from_utf8(o.stderr).unwrap();
    assert!(o.status.success(), "{stderr}");
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(lines.len(), 2, "{stderr}");
    let (ring_pairs, _) = parse_line(lines[0], 0, 120, "0.004243");
    let (bow_pairs, _) = parse_line(lines[1], 1, 41, "0.004243");
    assert!(ring_pairs <= 5, "{stderr}");
    assert_eq!(bow_pairs, 2, "{stderr}");
    // Standard output is the document: names, flags and schemes kept.
    let out = write(
        dir.path(),
        "out.json",
        &String::from_utf8(o.stdout).unwrap(),
    );
    let drawing = load_path(&out).unwrap();
    assert_eq!(drawing.curves[0].name, "ring");
    assert_eq!(drawing.curves[1].name, "bow");
    assert!(drawing.curves[0].closed && !drawing.curves[1].closed);
    assert_eq!(drawing.curves[0].scheme, pnp_sketch::geom::Scheme::m4pt());
    // --scheme and --open override the file.
    let o = run(&[
        "fit",
        target.to_str().unwrap(),
        "--open",
        "--scheme",
        "mlr",
        "--m",
        "2",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let drawing = load_path(&out).unwrap();
    assert!(drawing.curves.iter().all(|c| !c.closed));
    assert!(
        drawing
            .curves
            .iter()
            .all(|c| c.scheme == pnp_sketch::geom::Scheme::mlr(2))
    );
}

#[test]
fn a_missed_tolerance_fails_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    // A zigzag of 6 teeth cannot be met at 1e-6, even by a pair a sample.
    let zigzag: String = (0..12)
        .map(|k| format!("{} {}\n", f64::from(k), f64::from(k % 2)))
        .collect();
    let target = write(dir.path(), "zig.txt", &zigzag);
    let out = dir.path().join("never.json");
    let o = run(&[
        "fit",
        target.to_str().unwrap(),
        "--tolerance",
        "1e-6",
        "-o",
        out.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8(o.stderr).unwrap();
    assert_eq!(o.status.code(), Some(1), "{stderr}");
    assert!(!out.exists());
    let line = stderr.lines().next().unwrap();
    assert!(line.starts_with("pnp-sketch: "), "{line}");
    assert!(line.contains(": curve 0: 12 samples -> "), "{line}");
    assert!(line.contains("(tolerance 0.000001)"), "{line}");
    assert!(line.contains("the tolerance is not met"), "{line}");
    // A degenerate target and a bad tolerance are refused with the file's
    // name.
    let dot = write(dir.path(), "dot.txt", "1 1\n1 1\n");
    let o = run(&["fit", dot.to_str().unwrap(), "--tolerance", "0.1"]);
    assert_eq!(o.status.code(), Some(1));
    let o = run(&["fit", target.to_str().unwrap(), "--tolerance", "0"]);
    assert_ne!(o.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--tolerance"));
}

/// The issue's refused targets fit from the command line: the 7-row CSV of
/// a pen reversing over its path, and a target whose samples repeat (whole
/// pixels); each line says the noise found.
#[test]
fn reversals_and_repeated_samples_are_fitted() {
    let dir = tempfile::tempdir().unwrap();
    let rev = write(
        dir.path(),
        "rev.csv",
        "0,0\n4,0\n8,0\n12,0\n8,0\n4,2\n0,3\n",
    );
    let o = run(&["fit", rev.to_str().unwrap(), "--tolerance", "2", "--open"]);
    let stderr = String::from_utf8(o.stderr).unwrap();
    assert!(o.status.success(), "{stderr}");
    let (pairs, distance) = parse_line(stderr.trim(), 0, 7, "2");
    assert!(pairs >= 3 && distance <= 2.0, "{stderr}");
    // A circle of radius 40 at whole pixels, 300 samples: many repeat.
    let mut text = String::new();
    for k in 0..300 {
        let t = TAU * f64::from(k) / 300.0;
        writeln!(
            text,
            "{} {}",
            (40.0 * t.cos()).round(),
            (40.0 * t.sin()).round()
        )
        .unwrap();
    }
    let px = write(dir.path(), "px.txt", &text);
    let o = run(&["fit", px.to_str().unwrap(), "--tolerance", "1", "--closed"]);
    let stderr = String::from_utf8(o.stderr).unwrap();
    assert!(o.status.success(), "{stderr}");
    let (pairs, _) = parse_line(stderr.trim(), 0, 300, "1");
    assert!(pairs <= 5, "{stderr}");
    let noise: f64 = stderr.trim().rsplit(' ').next().unwrap().parse().unwrap();
    // Rounding to whole pixels: about 0.29 px (uniform on a pixel).
    assert!((0.1..0.5).contains(&noise), "{stderr}");
}

/// `--corners auto` finds a drawn triangle's three corners (written in the
/// v1 `corners` key, on the triangle's vertices) and fits straight sides
/// between them; `--corners none` (the default) writes no corners.
#[test]
fn corners_auto_finds_a_triangles_corners() {
    let dir = tempfile::tempdir().unwrap();
    let vertices = [(0.0, 0.0), (200.0, 0.0), (100.0, 170.0)];
    let mut text = String::new();
    for i in 0..3 {
        let (a, b) = (vertices[i], vertices[(i + 1) % 3]);
        for k in 0..100 {
            let u = f64::from(k) / 100.0;
            writeln!(text, "{},{}", a.0 + u * (b.0 - a.0), a.1 + u * (b.1 - a.1)).unwrap();
        }
    }
    let target = write(dir.path(), "tri.csv", &text);
    let out = dir.path().join("tri.json");
    let o = run(&[
        "fit",
        target.to_str().unwrap(),
        "--tolerance",
        "2",
        "--closed",
        "--corners",
        "auto",
        "-o",
        out.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8(o.stderr).unwrap();
    assert!(o.status.success(), "{stderr}");
    assert!(stderr.trim().ends_with(", 3 corners"), "{stderr}");
    let drawing = load_path(&out).unwrap();
    let curve = &drawing.curves[0];
    assert!(curve.closed);
    assert_eq!(curve.corners.len(), 3, "{:?}", curve.corners);
    assert_eq!(curve.pnps.len(), 3, "{:?}", curve.pnps);
    for c in &curve.corners {
        let p = curve.pnps[c.index].p;
        let near = vertices
            .iter()
            .map(|&(x, y)| p.distance(pnp_sketch::geom::DVec2::new(x, y)))
            .fold(f64::INFINITY, f64::min);
        assert!(near <= 4.0, "{p}");
    }
    let o = run(&[
        "fit",
        target.to_str().unwrap(),
        "--tolerance",
        "2",
        "--closed",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success());
    assert!(load_path(&out).unwrap().curves[0].corners.is_empty());
}

/// A hand-drawn circle with `--corners auto`: the stroke pipeline smooths
/// the samples before the fit sees them, so the fit must take the noise of
/// the stroke as drawn, not of its smoothed samples; else it reads the
/// wobble left over as shape and spends pairs on it (13 pairs, the work
/// budget spent and the tolerance missed, on this very target). Radius
/// 150, 1,000 whole-pixel samples with jitter σ = 1.5 px, tolerance 2.
#[test]
fn corners_auto_fits_a_jittered_circle_with_the_strokes_noise() {
    let dir = tempfile::tempdir().unwrap();
    // A fixed linear congruential sequence, two uniforms a Gaussian.
    let mut state: u64 = 0x2545_f491_4f6c_dd1d;
    let mut uniform = || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        ((state >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    };
    let mut csv = String::new();
    for k in 0..1000 {
        let t = TAU * f64::from(k) / 1000.0;
        let mut gauss = || (-2.0 * uniform().ln()).sqrt() * (TAU * uniform()).cos();
        let (x, y) = (
            150.0 * t.cos() + 1.5 * gauss(),
            150.0 * t.sin() + 1.5 * gauss(),
        );
        writeln!(csv, "{},{}", x.round(), y.round()).unwrap();
    }
    let target = write(dir.path(), "circle.csv", &csv);
    let out = dir.path().join("fit.json");
    let done = run(&[
        "fit",
        target.to_str().unwrap(),
        "--closed",
        "--tolerance",
        "2",
        "--corners",
        "auto",
        "-o",
        out.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&done.stderr);
    assert!(done.status.success(), "{stderr}");
    assert!(!stderr.contains("budget"), "{stderr}");
    let drawing = load_path(&out).unwrap();
    let curve = &drawing.curves[0];
    assert!(curve.corners.is_empty(), "{stderr}");
    assert!(
        curve.pnps.len() <= 4,
        "{} pairs: {stderr}",
        curve.pnps.len()
    );
    for q in &curve.pnps {
        assert!((q.p.length() - 150.0).abs() < 2.0, "{:?}", q.p);
    }
}
