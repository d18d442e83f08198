//! Criterion bench of `analyze` against `refine` with the same arguments
//! (issue 10: at most 1.5×), on 10,000 vertices × 6 levels, twice:
//!
//! * `commands/…`: the `pnp-sketch analyze` and `pnp-sketch refine`
//!   commands themselves, run as a user runs them (a process reading the
//!   file and writing its output, CSV or JSON);
//! * `analysis/…`: the library functions `geom::refine`,
//!   `geom::analysis::sample` (what the CSV lists) and
//!   `geom::analysis::analyze` (the summary and the level table besides),
//!   without files.
//!
//! * `smoothness/jumps_…`: the smoothness columns alone (issue 21: at most
//!   10 % added to `analyze`): `max_curvature_jump` of every level `0…5` of
//!   the same refinement and `max_curvature_jump_of` the last one's
//!   curvatures, as `analyze` takes them, the levels made beforehand.
//!
//! Run: `cargo bench --no-default-features --bench analysis`; a ratio is
//! `analyze…` over `refine…` of the same scheme (and format) from that one
//! run; the smoothness columns add `jumps / (analyze − jumps)` to it.

// `criterion_group!` generates an undocumented `pub fn benches`.
#![allow(missing_docs)]

use std::hint::black_box;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use pnp_sketch::drawing::{Curve, Drawing, Levels};
use pnp_sketch::geom::analysis::{
    Samples, analyze, max_curvature_jump, max_curvature_jump_of, sample,
};
use pnp_sketch::geom::{DVec2, Pnp, Polygon, Scheme, refine, refine_visiting};

/// The closed wobbly circle of the scheme benches: `n` pairs, normals radial
/// plus a wobble.
fn polygon(n: usize) -> Vec<Pnp> {
    (0..n)
        .map(|i| {
            let t = i as f64 / n as f64 * std::f64::consts::TAU;
            let r = 10.0 + 0.8 * (7.0 * t).sin() + 0.3 * (23.0 * t).cos();
            Pnp {
                p: r * DVec2::from_angle(t),
                n: DVec2::from_angle(t + 0.2 * (5.0 * t).sin()),
            }
        })
        .collect()
}

const LEVELS: u32 = 6;
const VERTICES: usize = 10_000;

fn analyze_vs_refine(c: &mut Criterion) {
    let data = polygon(VERTICES);
    let mut group = c.benchmark_group("analysis");
    group.sample_size(10);
    for (name, scheme) in [("mlr3", Scheme::mlr(3)), ("m4pt", Scheme::m4pt())] {
        group.bench_function(BenchmarkId::new("refine", name), |b| {
            b.iter(|| {
                refine(Polygon::new(black_box(&data), true), scheme, LEVELS)
                    .map(|r| r.pnps)
                    .map(|r| r.len())
            })
        });
        group.bench_function(BenchmarkId::new("sample", name), |b| {
            b.iter(|| {
                sample(Polygon::new(black_box(&data), true), scheme, LEVELS)
                    .map(|s| s.samples.length)
            })
        });
        group.bench_function(BenchmarkId::new("analyze", name), |b| {
            b.iter(|| {
                analyze(Polygon::new(black_box(&data), true), scheme, LEVELS)
                    .map(|a| a.summary.self_intersections)
            })
        });
    }
    group.finish();
}

/// The smoothness columns' own cost: `D_j` of every level of one
/// refinement, against `analyze` of the same arguments.
fn smoothness_columns(c: &mut Criterion) {
    let data = polygon(VERTICES);
    let mut group = c.benchmark_group("smoothness");
    group.sample_size(10);
    for (name, scheme) in [("mlr3", Scheme::mlr(3)), ("m4pt", Scheme::m4pt())] {
        let mut levels = vec![data.clone()];
        let Ok(_) = refine_visiting(Polygon::new(&data, true), scheme, LEVELS, |_, _, after| {
            levels.push(after.to_vec());
        }) else {
            eprintln!("smoothness: {name} did not refine; skipped");
            continue;
        };
        // As `analyze` does it: the last level from its samples' curvatures.
        let Some((last, below)) = levels.split_last() else {
            continue;
        };
        let curvature = Samples::compute(last, true).curvature;
        group.bench_function(BenchmarkId::new("jumps", name), |b| {
            b.iter(|| {
                let below: f64 = below
                    .iter()
                    .zip(0..)
                    .map(|(q, j)| max_curvature_jump(black_box(q), true, j).unwrap_or(0.0))
                    .sum();
                below + max_curvature_jump_of(last, &curvature, true, LEVELS).unwrap_or(0.0)
            })
        });
        group.bench_function(BenchmarkId::new("analyze", name), |b| {
            b.iter(|| {
                analyze(Polygon::new(black_box(&data), true), scheme, LEVELS)
                    .map(|a| a.summary.self_intersections)
            })
        });
    }
    group.finish();
}

/// The commands on a file of the same polygon: `refine FILE --levels 6 -o
/// OUT` and `analyze FILE --levels 6 -o OUT`, each curve with its own scheme.
fn commands(c: &mut Criterion) {
    let Ok(dir) = tempfile::tempdir() else {
        eprintln!("commands: no temporary directory; skipped");
        return;
    };
    let mut group = c.benchmark_group("commands");
    group.sample_size(10);
    for (name, scheme) in [("mlr3", Scheme::mlr(3)), ("m4pt", Scheme::m4pt())] {
        let mut curve = Curve::new(true, polygon(VERTICES));
        curve.scheme = scheme;
        curve.levels = Levels::Fixed(LEVELS);
        let drawing = Drawing {
            curves: vec![curve],
            ..Drawing::default()
        };
        let input = dir.path().join(format!("{name}.json"));
        if let Err(e) = std::fs::write(&input, pnp_sketch::format::to_json_string(&drawing)) {
            eprintln!("commands: {}: {e}; skipped", input.display());
            return;
        }
        for format in ["csv", "json"] {
            let output = dir.path().join(format!("out.{format}"));
            for command in ["refine", "analyze"] {
                let run = || {
                    std::process::Command::new(env!("CARGO_BIN_EXE_pnp-sketch"))
                        .arg(command)
                        .arg(&input)
                        .args(["--levels", &LEVELS.to_string(), "-o"])
                        .arg(&output)
                        .status()
                        .map(|s| s.success())
                };
                if !matches!(run(), Ok(true)) {
                    eprintln!("commands: {command} {name} {format} failed; skipped");
                    continue;
                }
                group.bench_function(BenchmarkId::new(format!("{command}_{format}"), name), |b| {
                    b.iter(run)
                });
            }
        }
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(3));
    targets = commands, analyze_vs_refine, smoothness_columns
}
criterion_main!(benches);
