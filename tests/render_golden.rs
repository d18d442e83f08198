//! Golden images: the CPU renderer against small committed PNGs in
//! `tests/golden/`.
//!
//! Tolerance: a pixel matches when every RGBA channel is within 8 of the
//! golden value (of 255); an image matches when at most 0.5% of its pixels
//! do not (room for floating-point differences in antialiasing across
//! machines, none for a changed drawing). Regenerate with
//! `UPDATE_GOLDEN=1 cargo test --test render_golden`, then look at every
//! changed PNG before committing it.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::PathBuf;

use pnp_sketch::format::{from_json_str, load_path};
use pnp_sketch::render::{Layers, RenderOptions, Size, render_png};

const CHANNEL_TOLERANCE: u8 = 8;
const MAX_BAD_FRACTION: f64 = 0.005;

fn golden_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/golden")
}

fn check(name: &str, png: &[u8]) {
    let path = golden_dir().join(format!("{name}.png"));
    if std::env::var_os("UPDATE_GOLDEN").is_some() {
        std::fs::create_dir_all(golden_dir()).unwrap();
        std::fs::write(&path, png).unwrap();
        return;
    }
    let want = image::load_from_memory(&std::fs::read(&path).unwrap_or_else(|e| {
        panic!(
            "{}: {e} (run with UPDATE_GOLDEN=1 to create it)",
            path.display()
        )
    }))
    .unwrap()
    .to_rgba8();
    let got = image::load_from_memory(png).unwrap().to_rgba8();
    assert_eq!(got.dimensions(), want.dimensions(), "{name}: size");
    let bad = got
        .pixels()
        .zip(want.pixels())
        .filter(|(a, b)| {
            a.0.iter()
                .zip(b.0.iter())
                .any(|(x, y)| x.abs_diff(*y) > CHANNEL_TOLERANCE)
        })
        .count();
    let total = (got.width() * got.height()) as f64;
    if bad as f64 > MAX_BAD_FRACTION * total {
        let out = std::env::temp_dir().join(format!("{name}.actual.png"));
        std::fs::write(&out, png).unwrap();
        panic!(
            "{name}: {bad} of {total} pixels differ (actual written to {})",
            out.display()
        );
    }
}

fn asset(name: &str) -> pnp_sketch::doc::Drawing {
    load_path(
        &PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("assets")
            .join(name),
    )
    .unwrap()
}

fn small(width: u32, height: u32) -> RenderOptions {
    RenderOptions {
        size: Size::Pixels { width, height },
        ..RenderOptions::default()
    }
}

#[test]
fn square_with_every_layer() {
    let d = from_json_str(
        r#"{"version": 1, "curves": [{"closed": true, "points": [[0,0],[1,0],[1,1],[0,1]], "levels": 5}]}"#,
        "square.json",
    )
    .unwrap();
    let options = RenderOptions {
        layers: Layers {
            modified: true,
            linear: true,
            control_polygon: true,
            control_normals: true,
            refined_normals: true,
            background: false,
            comb: false,
        },
        ..small(120, 100)
    };
    check("square-all-layers", &render_png(&d, &options).unwrap());
}

#[test]
fn figure6_with_linear_twins() {
    let options = RenderOptions {
        layers: Layers {
            linear: true,
            control_normals: true,
            ..Layers::default()
        },
        ..small(200, 90)
    };
    check(
        "figure6",
        &render_png(&asset("figure6-mlr-one-normal.json"), &options).unwrap(),
    );
}

#[test]
fn mickey_transparent_curves_only() {
    let options = RenderOptions {
        transparent: true,
        layers: Layers {
            control_polygon: false,
            ..Layers::default()
        },
        ..small(140, 120)
    };
    check(
        "mickey-transparent",
        &render_png(&asset("mickey.json"), &options).unwrap(),
    );
}

#[test]
fn uneven_edges_without_antialiasing() {
    let options = RenderOptions {
        antialias: false,
        layers: Layers {
            linear: true,
            ..Layers::default()
        },
        ..small(160, 90)
    };
    check(
        "figure10-aliased",
        &render_png(&asset("figure10-uneven-edges.json"), &options).unwrap(),
    );
}

/// A curve that cannot be refined (opposite normals) is left out, and the
/// rest still shows.
#[test]
fn a_bad_curve_is_skipped_and_the_rest_drawn() {
    let d = from_json_str(
        r#"{"version": 1, "curves": [
            {"points": [[0,0],[1,0]], "normals": [[0,1],[0,-1]]},
            {"closed": true, "points": [[2,0],[3,0],[3,1],[2,1]]}
        ]}"#,
        "bad.json",
    )
    .unwrap();
    let scene = pnp_sketch::render::prepare(&d, &small(120, 60)).unwrap();
    assert_eq!(scene.skipped.len(), 1);
    assert_eq!(scene.skipped[0].curve, 0);
    assert!(scene.skipped[0].to_string().contains("opposite normals"));
    check("skipped-curve", &scene.to_png().unwrap());
}
