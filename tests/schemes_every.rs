//! Every scheme of the description (`SchemeKind::ALL`, so a new one is
//! walked without editing this file) through each path a scheme takes:
//! `refine`, the JSON and OBJ round trips, the command line and
//! `refine_update`. (The editor's scheme picker is walked by a kittest test
//! of its own, to come with the editor's rework.)

#![allow(clippy::unwrap_used)]

use std::process::Command;

use pnp_sketch::drawing::{Curve, Drawing, Levels};
use pnp_sketch::format;
use pnp_sketch::geom::{
    DVec2, MAX_M, Pnp, Polygon, Scheme, SchemeKind, refine, refine_update, refined_len,
};

const BIN: &str = env!("CARGO_BIN_EXE_pnp-sketch");

/// Every scheme, those with a degree at every `m` of their range.
fn every() -> Vec<Scheme> {
    let all = Scheme::every(MAX_M);
    // The list is the description's: each kind is in it.
    for kind in SchemeKind::ALL {
        assert!(all.iter().any(|s| s.kind() == kind), "{kind:?} missing");
    }
    all
}

/// A closed wobbly polygon of 9 pairs with normals near the radial ones.
fn polygon() -> Vec<Pnp> {
    (0..9)
        .map(|i| {
            let t = i as f64 / 9.0 * std::f64::consts::TAU;
            Pnp {
                p: (4.0 + 0.7 * (3.0 * t).sin()) * DVec2::from_angle(t),
                n: DVec2::from_angle(t + 0.2 * (2.0 * t).cos()),
            }
        })
        .collect()
}

#[test]
fn every_scheme_refines_to_its_predicted_length() {
    let data = polygon();
    for scheme in every() {
        for closed in [false, true] {
            for levels in 0..=4 {
                let fine = refine(Polygon::new(&data, closed), scheme, levels)
                    .unwrap()
                    .pnps;
                assert_eq!(
                    fine.len(),
                    refined_len(Polygon::new(&data, closed), scheme, levels),
                    "{scheme}"
                );
                assert!(fine.iter().all(Pnp::is_finite), "{scheme}");
            }
        }
    }
}

#[test]
fn every_scheme_updates_incrementally_as_a_full_refine() {
    let data = polygon();
    for scheme in every() {
        for closed in [false, true] {
            let levels = 3;
            for changed in [0, 4, 8] {
                let mut fine = refine(Polygon::new(&data, closed), scheme, levels)
                    .unwrap()
                    .pnps;
                let mut new = data.clone();
                new[changed].p += DVec2::new(0.2, 0.1);
                new[changed].n = DVec2::from_angle(0.1).rotate(new[changed].n);
                refine_update(&new, closed, scheme, levels, changed, &mut fine).unwrap();
                assert_eq!(
                    fine,
                    refine(Polygon::new(&new, closed), scheme, levels)
                        .unwrap()
                        .pnps,
                    "{scheme} closed={closed} changed={changed}"
                );
            }
        }
    }
}

fn drawing_with(scheme: Scheme) -> Drawing {
    let mut curve = Curve::new(true, polygon());
    curve.scheme = scheme;
    curve.levels = Levels::Fixed(2);
    Drawing {
        curves: vec![curve],
        ..Drawing::default()
    }
}

#[test]
fn every_scheme_round_trips_through_json_and_obj() {
    for scheme in every() {
        let drawing = drawing_with(scheme);
        let json = format::to_json_string(&drawing);
        let obj = format::to_obj_string(&drawing);
        let from_json = format::from_json_str(&json, "t.json");
        let from_obj = format::from_obj_str(&obj, "t.obj");
        if scheme.info().own {
            assert_eq!(from_json.unwrap().curves[0].scheme, scheme, "{json}");
            assert_eq!(from_obj.unwrap().curves[0].scheme, scheme, "{obj}");
        } else {
            // A linear twin is only a comparison: both readers refuse it as
            // a curve's own scheme, naming it.
            let e = from_json.unwrap_err().to_string();
            assert!(e.contains(scheme.name()), "{e}");
            let e = from_obj.unwrap_err().to_string();
            assert!(e.contains(scheme.name()), "{e}");
        }
    }
}

#[test]
fn every_scheme_runs_on_the_command_line_as_in_the_library() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("in.json");
    std::fs::write(
        &input,
        format::to_json_string(&drawing_with(Scheme::m4pt())),
    )
    .unwrap();
    let help = Command::new(BIN)
        .args(["refine", "--help"])
        .output()
        .unwrap();
    let help = String::from_utf8(help.stdout).unwrap();
    for scheme in every() {
        let info = scheme.info();
        assert!(
            help.contains(info.name) && help.contains(info.summary),
            "{help}"
        );
        let mut args = vec![
            "refine".to_owned(),
            input.display().to_string(),
            "--scheme".to_owned(),
            info.name.to_owned(),
            "--levels".to_owned(),
            "2".to_owned(),
            "--format".to_owned(),
            "json".to_owned(),
        ];
        if let Some(m) = scheme.degree() {
            args.extend(["--m".to_owned(), m.to_string()]);
        }
        if let Some(average) = scheme.average() {
            let info = average.info();
            assert!(
                help.contains(info.name) && help.contains(info.summary),
                "{help}"
            );
            args.extend(["--average".to_owned(), info.name.to_owned()]);
        }
        let out = Command::new(BIN).args(&args).output().unwrap();
        assert!(
            out.status.success(),
            "{scheme}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let got = format::from_json_str(std::str::from_utf8(&out.stdout).unwrap(), "out").unwrap();
        let expected = refine(Polygon::new(&polygon(), true), scheme, 2)
            .unwrap()
            .pnps;
        let got = &got.curves[0].pnps;
        assert_eq!(got.len(), expected.len(), "{scheme}");
        for (x, y) in got.iter().zip(&expected) {
            assert!(
                (x.p - y.p).length() < 1e-12 && (x.n - y.n).length() < 1e-12,
                "{scheme}"
            );
        }
    }
}
