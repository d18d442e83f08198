//! The command line on other tools' files, files without points, and
//! `-0.0` in its output, run as the real binary on temporary files.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_pnp-sketch");

fn run(args: &[&str]) -> Output {
    Command::new(BIN).args(args).output().unwrap()
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn stdout(out: &Output) -> String {
    String::from_utf8(out.stdout.clone()).unwrap()
}

fn stderr(out: &Output) -> String {
    String::from_utf8(out.stderr.clone()).unwrap()
}

/// The number tokens of `text` that read as a negative zero (`-0`, `-0.0`,
/// `-0e0`, …), in SVG path data too (`M-0 1`).
fn negative_zeros(text: &str) -> Vec<&str> {
    text.split(|c: char| !(c.is_ascii_alphanumeric() || matches!(c, '.' | '-' | '+')))
        .flat_map(|w| w.split(['M', 'L', 'Z']))
        .filter(|t| {
            t.parse::<f64>()
                .is_ok_and(|x| x == 0.0 && x.is_sign_negative())
        })
        .collect()
}

#[test]
fn refine_reads_conis_bare_numbers_with_or_without_an_extension() {
    let dir = tempfile::tempdir().unwrap();
    // An L of two unit edges, with a comment, as Conis writes it.
    let text = "% an L\n0.0000 0.0000\n1.0000 0.0000\n1.0000 1.0000\n";
    for name in ["l.txt", "l", "l.conis"] {
        let file = write(dir.path(), name, text);
        let out = run(&[
            "refine",
            file.to_str().unwrap(),
            "--scheme",
            "mlr",
            "--levels",
            "0",
        ]);
        assert!(out.status.success(), "{name}: {}", stderr(&out));
        // Level 0: the points with their naive normals. The ends take their
        // edge's normal exactly; the corner's is the bisector (1, −1)/√2, to
        // the last bit or so.
        let text = stdout(&out);
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 4, "{name}: {text}");
        assert_eq!(lines[0], "curve,index,x,y,nx,ny");
        assert_eq!(lines[1], "0,0,0.0,0.0,0.0,-1.0", "{name}");
        assert_eq!(lines[3], "0,2,1.0,1.0,1.0,0.0", "{name}");
        let corner: Vec<f64> = lines[2].split(',').map(|f| f.parse().unwrap()).collect();
        let h = std::f64::consts::FRAC_1_SQRT_2;
        let expected = [0.0, 1.0, 1.0, 0.0, h, -h];
        for (got, want) in corner.iter().zip(expected) {
            assert!((got - want).abs() < 1e-15, "{name}: {}", lines[2]);
        }
    }
}

#[test]
fn refine_and_render_refuse_a_file_without_points() {
    let dir = tempfile::tempdir().unwrap();
    let svg_out = dir.path().join("out.svg");
    let csv_out = dir.path().join("out.csv");
    for (name, text, hint) in [
        (
            "new.json",
            r#"{"version": 1, "curves": []}"#,
            "(the drawing has no curve with a point)",
        ),
        (
            "empty-curve",
            r#"{"version": 1, "curves": [{"name": "a", "points": []}]}"#,
            "(the drawing has no curve with a point)",
        ),
        (
            "comments.txt",
            "# only\n% comments\n",
            "(read as OBJ-style text, which gives points as `v x y` lines or as lines of two numbers `x y`)",
        ),
        (
            "empty",
            "",
            "(read as OBJ-style text, which gives points as `v x y` lines or as lines of two numbers `x y`)",
        ),
    ] {
        let file = write(dir.path(), name, text);
        let f = file.to_str().unwrap();
        let expected = format!("pnp-sketch: {f}: no points {hint}\n");
        for args in [
            vec!["refine", f, "--scheme", "mlr", "--levels", "2"],
            vec![
                "refine",
                f,
                "--scheme",
                "l4pt",
                "--levels",
                "1",
                "-o",
                csv_out.to_str().unwrap(),
            ],
            vec!["render", f, "-o", svg_out.to_str().unwrap()],
        ] {
            let out = run(&args);
            assert_eq!(out.status.code(), Some(1), "{args:?}");
            assert_eq!(stderr(&out), expected, "{args:?}");
            assert!(out.stdout.is_empty(), "{args:?}");
            assert!(!csv_out.exists() && !svg_out.exists(), "{args:?}");
        }
    }
}

#[test]
fn cli_output_has_no_negative_zero() {
    let dir = tempfile::tempdir().unwrap();
    // Negative zeros in, on the points and the normals.
    let file = write(
        dir.path(),
        "z.json",
        r#"{"version": 1, "curves": [{"points": [[-0.0, -0.0], [2, -0.0], [-0.0, 3]],
            "normals": [[-0.0, -1], [-1, -0.0], [-0.0, 1]]}]}"#,
    );
    let f = file.to_str().unwrap();
    let out = run(&["refine", f, "--scheme", "llr", "--m", "1", "--levels", "0"]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert_eq!(
        stdout(&out),
        "curve,index,x,y,nx,ny\n\
         0,0,0.0,0.0,0.0,-1.0\n\
         0,1,2.0,0.0,-1.0,0.0\n\
         0,2,0.0,3.0,0.0,1.0\n"
    );
    let out = run(&[
        "refine", f, "--scheme", "llr", "--m", "1", "--levels", "0", "--format", "json",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let json = stdout(&out);
    assert_eq!(negative_zeros(&json), Vec::<&str>::new(), "{json}");
    assert!(
        json.contains("[0.0, 0.0]") && json.contains("[0.0, -1.0]"),
        "{json}"
    );
    let svg = dir.path().join("z.svg");
    let out = run(&["render", f, "-o", svg.to_str().unwrap(), "--normals"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = std::fs::read_to_string(&svg).unwrap();
    assert_eq!(negative_zeros(&text), Vec::<&str>::new(), "{text}");
    assert!(text.contains("[0.0, 0.0]"), "{text}");
}
