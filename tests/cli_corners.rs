//! The CLI through a curve's corners: `refine` keeps the corner points
//! exactly and writes the refined corners; `analyze` takes no curvature
//! and no normal angle across them.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::process::Command;

use pnp_sketch::format::from_json_str;
use pnp_sketch::geom::DVec2;
use serde_json::Value;

const BIN: &str = env!("CARGO_BIN_EXE_pnp-sketch");

/// A closed M4Pt triangle with a corner at each vertex; normals and outs
/// left to the naive rule (each side its own edge's normal).
const TRIANGLE: &str = r#"{"version": 1, "curves": [{"closed": true, "scheme": "m4pt",
    "points": [[0, 0], [4, 0], [0, 3]],
    "corners": [{"index": 0}, {"index": 1}, {"index": 2}]}]}"#;

fn run(args: &[&str]) -> String {
    let out = Command::new(BIN).args(args).output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

#[test]
fn refine_keeps_the_corners_and_writes_them() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("t.json");
    std::fs::write(&file, TRIANGLE).unwrap();
    let f = file.to_str().unwrap();
    let text = run(&["refine", f, "--levels", "3", "--format", "json"]);
    let d = from_json_str(&text, "out.json").unwrap();
    let c = &d.curves[0];
    assert_eq!(c.pnps.len(), 24);
    let at: Vec<usize> = c.corners.iter().map(|k| k.index).collect();
    assert_eq!(at, [0, 8, 16]);
    assert_eq!(c.pnps[8].p, DVec2::new(4.0, 0.0));
    assert_eq!(c.pnps[16].p, DVec2::new(0.0, 3.0));
    // The sides stay straight: every point on one of the three lines.
    for q in &c.pnps {
        let on = q.p.y == 0.0 || q.p.x == 0.0 || (3.0 * q.p.x + 4.0 * q.p.y - 12.0).abs() < 1e-12;
        assert!(on, "{}", q.p);
    }
    // The CSV lists the same pairs, and each corner's outgoing normal in
    // the two corner columns (the naive rule: the normal of the side that
    // leaves it), empty on every other row.
    let csv = run(&["refine", f, "--levels", "3"]);
    let rows: Vec<Vec<&str>> = csv.lines().map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 1 + 24);
    assert_eq!(
        rows[0],
        ["curve", "index", "x", "y", "nx", "ny", "out_nx", "out_ny"]
    );
    let want_out = [(0, [0.0, -1.0]), (8, [0.6, 0.8]), (16, [-1.0, 0.0])];
    for (i, row) in rows[1..].iter().enumerate() {
        assert_eq!(row.len(), 8, "row {i}: {row:?}");
        let number = |k: usize| row[k].parse::<f64>().unwrap();
        assert_eq!(number(2), c.pnps[i].p.x);
        match want_out.iter().find(|(at, _)| *at == i) {
            Some((_, out)) => {
                let got = [number(6), number(7)];
                assert!(
                    (got[0] - out[0]).abs() < 1e-12 && (got[1] - out[1]).abs() < 1e-12,
                    "corner row {i}: {got:?} against {out:?}"
                );
                let incoming = [number(4), number(5)];
                assert_ne!(incoming, got, "corner row {i}: the same normal twice");
            }
            None => assert_eq!(&row[6..], ["", ""], "row {i}"),
        }
    }
}

#[test]
fn analyze_takes_no_curvature_across_a_corner() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("t.json");
    std::fs::write(&file, TRIANGLE).unwrap();
    let text = run(&[
        "analyze",
        file.to_str().unwrap(),
        "--levels",
        "3",
        "--format",
        "json",
    ]);
    let v: Value = serde_json::from_str(&text).unwrap();
    let summary = &v["curves"][0]["summary"];
    // Straight sides only: no curvature anywhere, the corners included.
    assert!(
        summary["max_abs_curvature"].as_f64().unwrap() < 1e-9,
        "{summary}"
    );
    assert!(
        summary["bending_energy"].as_f64().unwrap() < 1e-9,
        "{summary}"
    );
    assert_eq!(summary["self_intersections"], 0);
    // The level table measures each straight side as its own piece: no
    // normal turns within one, at any level (across a corner it turns by
    // the triangle's outer angles, at least 90°).
    let rows = v["curves"][0]["levels_table"].as_array().unwrap();
    assert_eq!(rows.len(), 4);
    for row in rows {
        assert_eq!(row["max_normal_angle"], 0.0, "{row}");
    }
    assert_eq!(rows[0]["max_edge"], 5.0);
}

/// The D without normals: `--normals circle` gives each piece its own circle
/// normals, so the refined arc is on the unit circle; without it (naive)
/// the corners' sides take their chords' normals and the arc bends off it.
#[test]
fn refine_with_circle_normals_keeps_the_d_on_its_circle() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("d.json");
    let c = |a: f64| format!("[{}, {}]", a.cos(), a.sin());
    let arc: Vec<String> = (1..6)
        .map(|k| c(-std::f64::consts::FRAC_PI_2 + f64::from(k) * std::f64::consts::PI / 6.0))
        .collect();
    std::fs::write(
        &file,
        format!(
            r#"{{"version": 1, "curves": [{{"closed": true, "scheme": "mlr", "m": 3,
            "points": [[0, -1], {}, [0, 1], [0, 0.2]],
            "corners": [{{"index": 0}}, {{"index": 6}}]}}]}}"#,
            arc.join(", ")
        ),
    )
    .unwrap();
    let f = file.to_str().unwrap();
    let off_circle = |normals: &str| {
        let text = run(&["refine", f, "--levels", "5", "--normals", normals]);
        text.lines()
            .skip(1)
            .map(|l| {
                let v: Vec<f64> = l
                    .split(',')
                    .skip(2)
                    .take(2)
                    .map(|x| x.parse().unwrap())
                    .collect();
                DVec2::new(v[0], v[1])
            })
            .filter(|p| p.x > 1e-9)
            .map(|p| (p.length() - 1.0).abs())
            .fold(0.0, f64::max)
    };
    assert!(off_circle("circle") < 1e-12, "{}", off_circle("circle"));
    assert!(off_circle("naive") > 1e-3, "{}", off_circle("naive"));
}

/// `analyze` says where the corners are: the JSON's `"corners"` are the
/// refined corner indices `refine` writes, and the CSV's `corner` column
/// marks exactly those rows (their curvature empty, as none is taken across
/// a corner); a drawing without corners keeps the plain header.
#[test]
fn analyze_lists_the_corners_among_the_samples() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("t.json");
    std::fs::write(&file, TRIANGLE).unwrap();
    let f = file.to_str().unwrap();
    let refined = from_json_str(
        &run(&["refine", f, "--levels", "3", "--format", "json"]),
        "r.json",
    )
    .unwrap();
    let want: Vec<usize> = refined.curves[0].corners.iter().map(|c| c.index).collect();
    assert_eq!(want, [0, 8, 16]);
    let v: Value =
        serde_json::from_str(&run(&["analyze", f, "--levels", "3", "--format", "json"])).unwrap();
    let got: Vec<usize> = v["curves"][0]["corners"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_u64().unwrap() as usize)
        .collect();
    assert_eq!(got, want);

    let csv = run(&["analyze", f, "--levels", "3"]);
    let rows: Vec<Vec<&str>> = csv.lines().map(|l| l.split(',').collect()).collect();
    assert_eq!(
        rows[0],
        [
            "curve",
            "index",
            "s",
            "x",
            "y",
            "curvature",
            "normal_deviation",
            "corner"
        ]
    );
    let marked: Vec<usize> = rows[1..]
        .iter()
        .enumerate()
        .filter(|(_, r)| r[7] == "1")
        .map(|(i, r)| {
            assert_eq!(r[5], "", "row {i}: a curvature at a corner");
            i
        })
        .collect();
    assert_eq!(marked, want);
    assert!(rows[1..].iter().all(|r| r[7] == "1" || r[7].is_empty()));

    let smooth = dir.path().join("s.json");
    std::fs::write(
        &smooth,
        r#"{"version": 1, "curves": [{"closed": true, "points": [[0, 0], [4, 0], [0, 3]]}]}"#,
    )
    .unwrap();
    let plain = run(&["analyze", smooth.to_str().unwrap(), "--levels", "2"]);
    assert_eq!(
        plain.lines().next(),
        Some("curve,index,s,x,y,curvature,normal_deviation")
    );
    let v: Value = serde_json::from_str(&run(&[
        "analyze",
        smooth.to_str().unwrap(),
        "--levels",
        "2",
        "--format",
        "json",
    ]))
    .unwrap();
    assert_eq!(v["curves"][0]["corners"], serde_json::json!([]));
}
