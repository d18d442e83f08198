//! Criterion benches of fair normals (issue 28): `geom::fair_normals` of
//! closed M4Pt polygons of 10, 50 and 200 points at level 6, against one
//! `refine` of the same polygon in the same run.
//!
//! Run: `cargo bench --bench fair --no-default-features`.

// `criterion_group!` generates an undocumented `pub fn benches`.
#![allow(missing_docs)]

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group};
use pnp_sketch::geom::{
    DVec2, FairOptions, Pnp, Polygon, Scheme, fair_normals, naive_normals, refine,
};

/// A deterministic jitter in `[−1, 1]` (a hash of `k`).
fn jitter(k: usize) -> f64 {
    let mut x = (k as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ 0x5851_f42d_4c95_7f2d;
    x ^= x >> 29;
    x = x.wrapping_mul(0xbf58_476d_1ce4_e5b9);
    x ^= x >> 32;
    (x >> 11) as f64 / (1u64 << 52) as f64 - 1.0
}

/// `n` points around a wobbly ellipse (semi-axes 10 and 6), uneven in angle
/// (±40 % of a step) and radius (±25 %), with naive normals.
fn polygon(n: usize) -> Vec<Pnp> {
    let points: Vec<DVec2> = (0..n)
        .map(|k| {
            let a = (k as f64 + 0.4 * jitter(2 * k)) / n as f64 * std::f64::consts::TAU;
            DVec2::new(10.0 * a.cos(), 6.0 * a.sin()) * (1.0 + 0.25 * jitter(2 * k + 1))
        })
        .collect();
    let (normals, _) = naive_normals(&points, true, &[]).unwrap_or_default();
    points
        .iter()
        .zip(&normals)
        .map(|(&p, &n)| Pnp { p, n })
        .collect()
}

fn fair(c: &mut Criterion) {
    let mut group = c.benchmark_group("fair");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(4));
    for n in [10, 50, 200] {
        let pnps = polygon(n);
        let options = FairOptions::new(Scheme::m4pt(), 6);
        if let Ok(done) = fair_normals(Polygon::new(&pnps, true), &options) {
            eprintln!(
                "{n} points: bending {:.1} -> {:.1}, {} evaluations, working level {}",
                done.bending_reference, done.bending, done.evaluations, done.working_level
            );
        }
        group.bench_function(format!("{n}/fair"), |b| {
            b.iter(|| fair_normals(Polygon::new(black_box(&pnps), true), &options))
        });
        group.bench_function(format!("{n}/refine"), |b| {
            b.iter(|| {
                refine(Polygon::new(black_box(&pnps), true), Scheme::m4pt(), 6).map(|r| r.pnps)
            })
        });
    }
    group.finish();
}

criterion_group!(benches, fair);

fn main() {
    benches();
    Criterion::default().configure_from_args().final_summary();
}
