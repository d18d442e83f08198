//! Criterion bench of the combs' curvature limit (`comb_curvature_limit`,
//! the arc-length-weighted fence of `geom::analysis`) against what a comb
//! already costs when its curve changes as a whole: its samples and teeth
//! (`Samples::compute`, `Samples::comb`). On 10,000 vertices × 6 levels
//! (640,000 teeth), M4Pt, closed.
//!
//! Run: `cargo bench --no-default-features --bench comb`; the ratio is
//! `limit` over `teeth` from that one run. The editor takes the limit once
//! per change of a drawn comb's samples, never while a drag lasts (the scale
//! is held) and never on an idle frame.

// `criterion_group!` generates an undocumented `pub fn benches`.
#![allow(missing_docs)]

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use pnp_sketch::geom::analysis::{Samples, comb_curvature_limit};
use pnp_sketch::geom::{DVec2, Pnp, Polygon, Scheme, refine};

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

fn limit_vs_teeth(c: &mut Criterion) {
    let Ok(q) = refine(Polygon::new(&polygon(10_000), true), Scheme::m4pt(), 6).map(|r| r.pnps)
    else {
        return;
    };
    let teeth = Samples::compute(&q, true).comb(&q);
    let mut group = c.benchmark_group("comb_640k");
    group.sample_size(20);
    group.bench_function("teeth", |b| {
        b.iter(|| Samples::compute(black_box(&q), true).comb(&q).len())
    });
    group.bench_function("limit", |b| {
        b.iter(|| comb_curvature_limit(black_box(&teeth)))
    });
    group.finish();
}

criterion_group!(benches, limit_vs_teeth);
criterion_main!(benches);
