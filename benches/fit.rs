//! Criterion benches of fitting (issues #18 and #27): 1,000-sample strokes
//! as a hand draws them (jitter, whole pixels) and a 10,000-sample one,
//! fitted by `geom::fit`, against one `refine` of the fitted polygon in the
//! same run.
//!
//! Run: `cargo bench --bench fit --no-default-features` (see
//! `docs/benchmarks.md`). Before the criterion groups, each stroke is
//! fitted once and timed, with its pair count, distance and noise (a fit
//! that takes over a second is timed only so: ten criterion samples of it
//! would take minutes on an old build).

// `criterion_group!` generates an undocumented `pub fn benches`.
#![allow(missing_docs)]

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{Criterion, criterion_group};
use pnp_sketch::geom::{DVec2, FitOptions, Polygon, Scheme, fit, refine};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A deterministic jitter in `[−1, 1]` (a hash of `k`), standing in for a
/// hand's wobble and whole-pixel pointer positions.
fn jitter(k: usize) -> f64 {
    let mut x = (k as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ 0x5851_f42d_4c95_7f2d;
    x ^= x >> 29;
    x = x.wrapping_mul(0xbf58_476d_1ce4_e5b9);
    x ^= x >> 32;
    (x >> 11) as f64 / (1u64 << 52) as f64 - 1.0
}

/// Seeded Gaussian jitter of deviation `sigma` on each coordinate.
fn gaussian(points: &[DVec2], sigma: f64, seed: u64) -> Vec<DVec2> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut g = || {
        let u: f64 = rng.gen_range(f64::MIN_POSITIVE..1.0);
        let v: f64 = rng.gen_range(0.0..1.0);
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    };
    points
        .iter()
        .map(|&p| p + sigma * DVec2::new(g(), g()))
        .collect()
}

/// 1,000 samples round a circle of radius 150 screen pixels.
fn circle() -> Vec<DVec2> {
    (0..1000)
        .map(|k| 150.0 * DVec2::from_angle(k as f64 / 1000.0 * std::f64::consts::TAU))
        .collect()
}

/// The closed stroke of issue #18: the circle, ±0.5 px of radial jitter.
fn circle_stroke() -> Vec<DVec2> {
    (0..1000)
        .map(|k| {
            let t = k as f64 / 1000.0 * std::f64::consts::TAU;
            (150.0 + 0.5 * jitter(k)) * DVec2::from_angle(t)
        })
        .collect()
}

/// `count` samples along `waves` waves of amplitude `amp` over `width`.
fn wave(count: usize, width: f64, amp: f64, waves: f64) -> Vec<DVec2> {
    (0..count)
        .map(|k| {
            let x = width * k as f64 / (count - 1) as f64;
            DVec2::new(x, amp * (x / width * waves * std::f64::consts::TAU).sin())
        })
        .collect()
}

/// The open stroke of issue #18: one and a half waves of amplitude 60 px
/// over 600 px, ±0.5 px of jitter.
fn wave_stroke() -> Vec<DVec2> {
    wave(1000, 600.0, 60.0, 1.5)
        .iter()
        .enumerate()
        .map(|(k, p)| DVec2::new(p.x, p.y + 0.5 * jitter(k)))
        .collect()
}

fn fitting(c: &mut Criterion) {
    let strokes: Vec<(&str, Vec<DVec2>, bool)> = vec![
        ("circle", circle_stroke(), true),
        ("wave", wave_stroke(), false),
        ("circle_gauss_0.5", gaussian(&circle(), 0.5, 1), true),
        ("circle_gauss_1.5", gaussian(&circle(), 1.5, 2), true),
        (
            "wave_whole_px",
            wave(1000, 600.0, 60.0, 1.5)
                .iter()
                .map(|p| p.round())
                .collect(),
            false,
        ),
        (
            "wave_10000_gauss_0.7",
            gaussian(&wave(10_000, 3000.0, 200.0, 4.0), 0.7, 3),
            false,
        ),
    ];
    let mut group = c.benchmark_group("fit_1000");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(4));
    for (name, stroke, closed) in &strokes {
        // 1.5 px: the Stroke tool's default tolerance.
        let options = FitOptions::new(Scheme::mlr(3), *closed, 1.5);
        let start = Instant::now();
        let done = fit(stroke, options).ok();
        let once = start.elapsed();
        if let Some(done) = &done {
            eprintln!(
                "fit_1000/{name}: once {:.1} ms, {} pairs, distance {:.3} px, {} levels, met {}{}",
                once.as_secs_f64() * 1e3,
                done.pnps.len(),
                done.distance,
                done.levels,
                done.meets_tolerance(),
                details(stroke, options, done),
            );
        }
        if once > Duration::from_secs(1) {
            continue;
        }
        group.bench_function(format!("{name}/fit"), |b| {
            b.iter(|| fit(black_box(stroke), options))
        });
        if let Some(done) = done {
            group.bench_function(format!("{name}/refine_fitted"), |b| {
                b.iter(|| {
                    refine(
                        Polygon::new(black_box(&done.pnps), *closed),
                        done.scheme,
                        done.levels,
                    )
                    .map(|r| r.pnps)
                })
            });
        }
    }
    group.finish();
}

/// The noise found, whether the budget ran out, and the work spent (the
/// fit again with a progress counter).
fn details(stroke: &[DVec2], options: FitOptions<'_>, done: &pnp_sketch::geom::Fit) -> String {
    let progress = std::sync::atomic::AtomicU64::new(0);
    let counted = FitOptions {
        progress: Some(&progress),
        ..options
    };
    let _ = fit(stroke, counted);
    format!(
        ", noise {:.3} px, budget reached {}, {} work units",
        done.noise,
        done.budget_reached,
        progress.load(std::sync::atomic::Ordering::Relaxed)
    )
}

criterion_group!(benches, fitting);

fn main() {
    benches();
    Criterion::default().configure_from_args().final_summary();
}
