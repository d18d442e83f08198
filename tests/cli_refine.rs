//! `pnp-sketch refine`, run as the real binary on temporary files.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use pnp_sketch::geom::{DVec2, Scheme, naive_normals};

const BIN: &str = env!("CARGO_BIN_EXE_pnp-sketch");

fn run(args: &[&str]) -> Output {
    Command::new(BIN).args(args).output().unwrap()
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// One parsed CSV row: curve, index, point, normal.
type Row = (usize, usize, DVec2, DVec2);

fn parse_csv(text: &str) -> Vec<Row> {
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("curve,index,x,y,nx,ny"));
    lines
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            assert_eq!(f.len(), 6, "{l}");
            let x = |i: usize| f[i].parse::<f64>().unwrap();
            (
                f[0].parse().unwrap(),
                f[1].parse().unwrap(),
                DVec2::new(x(2), x(3)),
                DVec2::new(x(4), x(5)),
            )
        })
        .collect()
}

/// `k` points on the circle of `center` and `radius`, unevenly spaced, with
/// radial normals written with the JSON writer of the test itself.
fn circle_json(center: DVec2, radius: f64, k: usize, closed: bool) -> String {
    let angles: Vec<f64> = (0..k)
        .map(|i| {
            let t = i as f64 / k as f64;
            // Uneven: t + 0.3 t (1 − t), still increasing.
            let span = if closed { std::f64::consts::TAU } else { 2.5 };
            span * (t + 0.3 * t * (1.0 - t))
        })
        .collect();
    let pts: Vec<String> = angles
        .iter()
        .map(|&a| {
            let p = center + radius * DVec2::from_angle(a);
            format!("[{:?}, {:?}]", p.x, p.y)
        })
        .collect();
    let nrm: Vec<String> = angles
        .iter()
        .map(|&a| {
            // Deliberately not unit length: the loader normalises.
            let n = 3.0 * DVec2::from_angle(a);
            format!("[{:?}, {:?}]", n.x, n.y)
        })
        .collect();
    format!(
        "{{\"version\": 1, \"curves\": [{{\"closed\": {closed}, \"points\": [{}], \"normals\": [{}]}}]}}",
        pts.join(", "),
        nrm.join(", ")
    )
}

#[test]
fn circle_data_stays_on_the_circle() {
    let dir = tempfile::tempdir().unwrap();
    let center = DVec2::new(1.5, -0.25);
    let radius = 2.0;
    for closed in [true, false] {
        let file = write(
            dir.path(),
            "c.json",
            &circle_json(center, radius, 7, closed),
        );
        for (scheme, m) in [
            ("mlr", Some("1")),
            ("mlr", Some("3")),
            ("mlr", Some("4")),
            ("m4pt", None),
        ] {
            let mut args = vec![
                "refine",
                file.to_str().unwrap(),
                "--scheme",
                scheme,
                "--levels",
                "4",
            ];
            if let Some(m) = m {
                args.extend(["--m", m]);
            }
            let out = run(&args);
            assert!(
                out.status.success(),
                "{}",
                String::from_utf8_lossy(&out.stderr)
            );
            let rows = parse_csv(&String::from_utf8(out.stdout).unwrap());
            let degree: usize = m.map_or(0, |m| m.parse().unwrap());
            // Lengths: closed 7·2⁴; open MLR n ↦ 2n − 1 + (m − 1), M4Pt n ↦ 2n − 1.
            let mut expected = 7;
            for _ in 0..4 {
                expected = if closed {
                    2 * expected
                } else if scheme == "mlr" {
                    2 * expected - 1 + (degree - 1)
                } else {
                    2 * expected - 1
                };
            }
            assert_eq!(rows.len(), expected, "{scheme} {m:?} closed={closed}");
            for (i, &(c, index, p, n)) in rows.iter().enumerate() {
                assert_eq!((c, index), (0, i));
                assert!(
                    ((p - center).length() - radius).abs() < 1e-12,
                    "{scheme}: {p}"
                );
                // Normals stay radial (outward, as given).
                assert!((n - (p - center) / radius).length() < 1e-9, "{scheme}: {n}");
                assert!((n.length() - 1.0).abs() < 1e-12, "{}", n.length() - 1.0);
            }
        }
        // The linear B-spline cuts inside the circle instead.
        let out = run(&[
            "refine",
            file.to_str().unwrap(),
            "--scheme",
            "llr",
            "--m",
            "3",
            "--levels",
            "3",
        ]);
        assert!(out.status.success());
        let rows = parse_csv(&String::from_utf8(out.stdout).unwrap());
        let inside = rows
            .iter()
            .filter(|r| (r.2 - center).length() < radius - 1e-3)
            .count();
        assert!(inside > rows.len() / 2);
    }
}

#[test]
fn csv_round_trips_to_the_exact_f64() {
    let dir = tempfile::tempdir().unwrap();
    let text = r#"{"version": 1, "curves": [
        {"closed": true, "points": [[0.1, 0.2], [1.3, -0.7], [2.9, 0.4], [1.1, 1.7]]},
        {"points": [[10, 0], [11, 0.5], [12.25, 0.1], [13, 1]], "normals": [[0, 1], [0.2, 1], [0, 1], [-0.3, 1]]}
    ]}"#;
    let file = write(dir.path(), "d.json", text);
    let drawing = pnp_sketch::format::load_path(&file).unwrap();
    for (name, scheme) in [
        ("mlr", Scheme::mlr(2)),
        ("m4pt", Scheme::m4pt()),
        ("llr", Scheme::Llr { m: 2 }),
        ("l4pt", Scheme::L4pt),
    ] {
        let mut args = vec![
            "refine",
            file.to_str().unwrap(),
            "--scheme",
            name,
            "--levels",
            "3",
        ];
        if scheme.degree().is_some() {
            args.extend(["--m", "2"]);
        }
        let out = run(&args);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let rows = parse_csv(&String::from_utf8(out.stdout).unwrap());
        let mut k = 0;
        for (ci, curve) in drawing.curves.iter().enumerate() {
            let fine = pnp_sketch::geom::refine(
                pnp_sketch::geom::Polygon::new(&curve.pnps, curve.closed),
                scheme,
                3,
            )
            .unwrap()
            .pnps;
            for (i, q) in fine.iter().enumerate() {
                let (c, index, p, n) = rows[k];
                assert_eq!((c, index), (ci, i));
                for (a, b) in [(p.x, q.p.x), (p.y, q.p.y), (n.x, q.n.x), (n.y, q.n.y)] {
                    assert_eq!(a.to_bits(), b.to_bits(), "{name} curve {ci} pair {i}");
                }
                k += 1;
            }
            // Closed curves: once around, the first pair is not repeated.
            if curve.closed {
                assert_ne!(fine.last().unwrap().p, fine[0].p);
            }
        }
        assert_eq!(k, rows.len());
    }
}

#[test]
fn levels_zero_writes_the_input_with_naive_normals() {
    let dir = tempfile::tempdir().unwrap();
    // A counter-clockwise unit square without normals: the naive normals are
    // the outward diagonals (paper, section 3.3: equal edges, equal weights).
    let file = write(
        dir.path(),
        "sq.json",
        r#"{"version": 1, "curves": [{"closed": true, "points": [[0,0],[1,0],[1,1],[0,1]]},
            {"points": [[0,0],[1,0],[1,3]]}]}"#,
    );
    let out = run(&[
        "refine",
        file.to_str().unwrap(),
        "--scheme",
        "mlr",
        "--levels",
        "0",
    ]);
    assert!(out.status.success());
    let rows = parse_csv(&String::from_utf8(out.stdout).unwrap());
    assert_eq!(rows.len(), 7);
    let s = std::f64::consts::FRAC_1_SQRT_2;
    let square = [
        (0.0, 0.0, -s, -s),
        (1.0, 0.0, s, -s),
        (1.0, 1.0, s, s),
        (0.0, 1.0, -s, s),
    ];
    for (row, (x, y, nx, ny)) in rows.iter().zip(square) {
        assert_eq!(row.2, DVec2::new(x, y));
        assert!((row.3 - DVec2::new(nx, ny)).length() < 1e-15);
    }
    // The open polygon: ends take their edge's normal; the middle normal is
    // a quarter of the way from (0, −1) to (1, 0) (weights 1 : 3 by edge length).
    assert_eq!(rows[4].3, DVec2::new(0.0, -1.0));
    assert_eq!(rows[6].3, DVec2::new(1.0, 0.0));
    let middle = DVec2::from_angle((-90.0f64 + 22.5).to_radians());
    assert!((rows[5].3 - middle).length() < 1e-15);
    // And exactly what the library's naive_normals gives.
    let naive = naive_normals(&[DVec2::ZERO, DVec2::X, DVec2::new(1.0, 3.0)], false, &[])
        .unwrap()
        .0;
    for (row, n) in rows[4..].iter().zip(naive) {
        assert_eq!(row.3, n);
    }
}

#[test]
fn json_output_is_a_v1_document_that_loads_again() {
    let dir = tempfile::tempdir().unwrap();
    let file = write(
        dir.path(),
        "c.json",
        &circle_json(DVec2::ZERO, 1.0, 5, true),
    );
    let out_path = dir.path().join("out.json");
    let out = run(&[
        "refine",
        file.to_str().unwrap(),
        "--scheme",
        "m4pt",
        "--levels",
        "2",
        "-o",
        out_path.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.stdout.is_empty());
    let refined = pnp_sketch::format::load_path(&out_path).unwrap();
    assert_eq!(refined.curves.len(), 1);
    let c = &refined.curves[0];
    assert!(c.closed);
    assert_eq!(c.pnps.len(), 20);
    assert_eq!(c.levels, pnp_sketch::drawing::Levels::Fixed(0));
    assert_eq!(c.extra["refined_by"]["scheme"], "m4pt");
    assert!(c.pnps.iter().all(|q| (q.p.length() - 1.0).abs() < 1e-12));
    // Same numbers as the CSV.
    let csv = run(&[
        "refine",
        file.to_str().unwrap(),
        "--scheme",
        "m4pt",
        "--levels",
        "2",
        "--format",
        "csv",
    ]);
    let rows = parse_csv(&String::from_utf8(csv.stdout).unwrap());
    for (q, r) in c.pnps.iter().zip(&rows) {
        assert_eq!((q.p, q.n), (r.2, r.3));
    }
    // --format json to standard output is the same document.
    let json = run(&[
        "refine",
        file.to_str().unwrap(),
        "--scheme",
        "m4pt",
        "--levels",
        "2",
        "--format",
        "json",
    ]);
    assert_eq!(json.stdout, std::fs::read(&out_path).unwrap());
}

#[test]
fn obj_input_is_accepted() {
    let dir = tempfile::tempdir().unwrap();
    let file = write(
        dir.path(),
        "sq.obj",
        "o sq\nv 0 0\nv 1 0\nv 1 1\nv 0 1\nv 0 0\n",
    );
    let out = run(&[
        "refine",
        file.to_str().unwrap(),
        "--scheme",
        "mlr",
        "--m",
        "1",
        "--levels",
        "1",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let rows = parse_csv(&String::from_utf8(out.stdout).unwrap());
    // Closed (last point repeats the first): 4 pairs → 8, all on the
    // circumscribed circle of the square.
    assert_eq!(rows.len(), 8);
    let c = DVec2::splat(0.5);
    for r in rows {
        assert!(((r.2 - c).length() - s2()).abs() < 1e-12);
    }
}

fn s2() -> f64 {
    std::f64::consts::FRAC_1_SQRT_2
}

/// Runs refine on `text` and returns the single stderr line.
fn failure(dir: &Path, name: &str, text: &str, extra: &[&str]) -> String {
    let file = write(dir, name, text);
    let mut args = vec![
        "refine",
        file.to_str().unwrap(),
        "--scheme",
        "mlr",
        "--levels",
        "2",
    ];
    args.extend(extra);
    let out = run(&args);
    assert_eq!(out.status.code(), Some(1), "{name}");
    assert!(out.stdout.is_empty());
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    let line = err.trim_end().to_owned();
    assert!(line.contains(name), "{line}");
    line
}

#[test]
fn bad_input_fails_with_one_clear_line() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let l = failure(d, "syntax.json", "{\"version\": 1,\n\"curves\": [[}", &[]);
    assert!(l.contains("syntax.json: line 2, column 13: "), "{l}");
    let l = failure(
        d,
        "big.json",
        "{\"version\": 1, \"curves\": [{\"points\": [[1e999, 0]]}]}",
        &[],
    );
    assert!(
        l.contains("big.json: line 1, column ") && l.contains("number out of range"),
        "{l}"
    );
    let l = failure(
        d,
        "zero.json",
        r#"{"version": 1, "curves": [{"points": [[0,0],[1,0]]}, {"points": [[0,0],[1,0],[2,0]], "normals": [[0,1],[0,1],[0,0]]}]}"#,
        &[],
    );
    assert!(
        l.ends_with("zero.json: curve 1, point 2: zero normal"),
        "{l}"
    );
    let l = failure(
        d,
        "count.json",
        r#"{"version": 1, "curves": [{"points": [[0,0],[1,0]], "normals": [[0,1]]}]}"#,
        &[],
    );
    assert!(
        l.contains("count.json: curve 0: 1 normals for 2 points"),
        "{l}"
    );
    let l = failure(d, "v2.json", r#"{"version": 2, "curves": []}"#, &[]);
    assert!(l.contains("v2.json: unsupported version 2"), "{l}");
    let l = failure(
        d,
        "dup.json",
        r#"{"version": 1, "curves": [{"points": [[0,0],[1,0],[1,0]]}]}"#,
        &[],
    );
    assert!(
        l.contains("dup.json: curve 0, point 1: zero-length edge to point 2"),
        "{l}"
    );
    // Opposite normals met during refinement: the circle average of
    // (0,0)↑ and (1,0)↓ is undefined.
    let l = failure(
        d,
        "opposite.json",
        r#"{"version": 1, "curves": [{"points": [[0,0],[1,0]], "normals": [[0,1],[0,-1]]}]}"#,
        &[],
    );
    assert!(
        l.contains("opposite.json: curve 0: opposite normals"),
        "{l}"
    );
    assert!(l.contains("level 1") && l.contains("pairs 0 and 1"), "{l}");

    // A missing file.
    let missing = d.join("missing.json");
    let out = run(&[
        "refine",
        missing.to_str().unwrap(),
        "--scheme",
        "m4pt",
        "--levels",
        "1",
    ]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(err.lines().count(), 1);
    assert!(
        err.contains("missing.json: cannot read the file: "),
        "{err}"
    );
}

#[test]
fn bad_arguments_are_usage_errors() {
    let dir = tempfile::tempdir().unwrap();
    let file = write(dir.path(), "ok.json", r#"{"version": 1, "curves": []}"#);
    let f = file.to_str().unwrap();
    // Usage errors: exit 2 from clap.
    for args in [
        vec!["refine", f, "--scheme", "spline", "--levels", "1"],
        vec!["refine", f, "--scheme", "mlr", "--m", "0", "--levels", "1"],
        vec!["refine", f, "--scheme", "mlr", "--levels", "-1"],
    ] {
        let out = run(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
    }
    // --m with a 4-point scheme.
    let out = run(&["refine", f, "--scheme", "l4pt", "--m", "2", "--levels", "1"]);
    assert_eq!(out.status.code(), Some(1));
    // A drawing without points is an error, not a bare CSV header
    // (tests/cli_other_tools.rs checks the message).
    let out = run(&["refine", f, "--scheme", "l4pt", "--levels", "1"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(out.stdout.is_empty());
}
