//! Criterion benches of the kernels and schemes (issues #2 and #5).
//!
//! Run: `cargo bench --bench schemes --no-default-features`, then
//! `python3 benches/ratios.py` prints the ratios of each modified scheme to its
//! linear twin from that run (see `docs/benchmarks.md`). With
//! `PNP_BENCH_INTERLEAVED=ROUNDS` set, the bench instead prints the minimum
//! time of `ROUNDS` interleaved runs of each scheme and its twin, and with
//! `PNP_BENCH_FLOORS=ROUNDS` those of the by-level schemes and the
//! points-only floors, with their ratios (issue 29), the stores of the
//! results alone (what writing their bytes costs without arithmetic), and
//! `pairs_4pt`, the points-only 4-point loop on a pair's four numbers (a
//! pair scheme's bytes with the points' arithmetic, level by level), and
//! `tiles_4pt`, the same rule through M4Pt's and L4Pt's own tiles, blocks
//! and copies (`four_point_floor`: their pipeline without the averages);
//! `PNP_BENCH_OPEN=1` refines the polygon open there, and `PNP_BENCH_KEPT=1`
//! refines into kept buffers (`refine_into`, the floors' results kept too).
//! The `floor_ratio_10000/…` benches give issue 29's ratios in criterion
//! itself: each iteration times a scheme and its floor (or twin) moments
//! apart, and criterion's statistics work on their ratio (see `Ratio`);
//! `PNP_BENCH_KEPT=1` refines into kept buffers there too.

// `criterion_group!` generates an undocumented `pub fn benches`.
#![allow(missing_docs)]

#[path = "../tests/common/faults.rs"]
mod faults;

use std::hint::black_box;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group};
use faults::minor_faults;
use glam::DVec4;
use pnp_sketch::geom::{
    Average, DVec2, Pnp, Polygon, RefineBuffers, Refined, Scheme, circle_average, four_point_floor,
    linear_average, refine, refine_into, refine_update, refine_visiting,
};

/// A closed, irregular star-ish polygon of `n` pairs with smooth-ish normals:
/// a circle with a deterministic radial wobble, normals radial plus a wobble.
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

/// Pairs (a, b) with moderate angles between the normals.
fn pairs(count: usize) -> Vec<(Pnp, Pnp)> {
    let data = polygon(count + 1);
    data.windows(2).map(|w| (w[0], w[1])).collect()
}

fn averages(c: &mut Criterion) {
    let input = pairs(1024);
    let mut group = c.benchmark_group("average");
    group.throughput(Throughput::Elements(input.len() as u64));
    for (name, w) in [("half", 0.5), ("minus_eighth", -0.125)] {
        group.bench_function(BenchmarkId::new("circle", name), |b| {
            b.iter(|| {
                let mut acc = DVec2::ZERO;
                for (x, y) in &input {
                    if let Ok(q) = circle_average(black_box(*x), black_box(*y), w) {
                        acc += q.p + q.n;
                    }
                }
                acc
            })
        });
        group.bench_function(BenchmarkId::new("linear", name), |b| {
            b.iter(|| {
                let mut acc = DVec2::ZERO;
                for (x, y) in &input {
                    let q = linear_average(black_box(*x), black_box(*y), w);
                    acc += q.p + q.n;
                }
                acc
            })
        });
    }
    group.finish();
}

const LEVELS: u32 = 6;

/// MLR of degree `m` with the normal-consistent average (issue 31).
const fn mlr_nc(m: u32) -> Scheme {
    Scheme::Mlr {
        m,
        average: Average::NormalConsistent,
    }
}

/// M4Pt with the normal-consistent average (issue 31).
const M4PT_NC: Scheme = Scheme::M4pt {
    average: Average::NormalConsistent,
};

const SCHEMES: [Scheme; 10] = [
    Scheme::mlr(1),
    Scheme::Llr { m: 1 },
    Scheme::mlr(3),
    Scheme::Llr { m: 3 },
    Scheme::m4pt(),
    Scheme::L4pt,
    Scheme::Ds4pt,
    mlr_nc(1),
    mlr_nc(3),
    M4PT_NC,
];

/// The id of a scheme in bench names: `mlr1`, `llr3`, `m4pt`, `ds4pt`, …,
/// and `mlr3nc`, `m4ptnc` for the normal-consistent average.
fn id(scheme: Scheme) -> String {
    let base = match scheme.degree() {
        Some(m) => format!("{}{m}", scheme.name()),
        None => scheme.name().to_owned(),
    };
    match scheme.average() {
        Some(Average::NormalConsistent) => format!("{base}nc"),
        _ => base,
    }
}

/// The points-only floor (issue 29): the linear 4-point rule on bare
/// points, closed, `levels` levels, as plainly as it vectorises. Like
/// [`refine`], it allocates its result and keeps the other level buffer
/// (`spare`) from call to call, so that neither side pays for fresh pages.
///
/// On `DVec4`s (a pair's four numbers, `pairs_4pt`) it is the points-only
/// loop on a pair scheme's bytes: what "twice a point's bytes" costs when
/// every level is written, as here (the kernels' tiles write only the
/// last).
fn four_point_points<T: Coordinates>(src: &[T], levels: u32, spare: &mut Vec<T>) -> Vec<T> {
    let mut out = Vec::new();
    four_point_points_into(src, levels, spare, &mut out);
    out
}

/// What the points-only floors compute with: `DVec2` (points) and `DVec4`
/// (a pair's four numbers, as plain numbers).
trait Coordinates:
    Copy
    + std::ops::Add<Output = Self>
    + std::ops::Sub<Output = Self>
    + std::ops::Mul<f64, Output = Self>
{
}

impl<T> Coordinates for T where
    T: Copy
        + std::ops::Add<Output = T>
        + std::ops::Sub<Output = T>
        + std::ops::Mul<f64, Output = T>
{
}

/// A pair's four numbers `(p.x, p.y, n.x, n.y)`, for the `pairs_4pt` floor.
fn numbers_of(q: &Pnp) -> DVec4 {
    DVec4::new(q.p.x, q.p.y, q.n.x, q.n.y)
}

/// [`four_point_points`] into `out`, whose memory is kept (the floor of
/// `refine_into` with kept buffers).
fn four_point_points_into<T: Coordinates>(
    src: &[T],
    levels: u32,
    spare: &mut Vec<T>,
    out: &mut Vec<T>,
) {
    let rule = |a: T, b: T, c: T, d: T| (b + c) * 0.5625 - (a + d) * 0.0625;
    ping_pong(src, levels, spare, out, |cur, next| {
        let n = cur.len();
        next.clear();
        next.push(cur[0]);
        next.push(rule(cur[n - 1], cur[0], cur[1], cur[2]));
        next.extend(
            cur.windows(4)
                .flat_map(|w| [w[1], rule(w[0], w[1], w[2], w[3])]),
        );
        next.push(cur[n - 2]);
        next.push(rule(cur[n - 3], cur[n - 2], cur[n - 1], cur[0]));
        next.push(cur[n - 1]);
        next.push(rule(cur[n - 2], cur[n - 1], cur[0], cur[1]));
    })
}

/// The points-only floor (issue 29): the cubic B-spline on bare points,
/// closed, `levels` levels, as Lane and Riesenfeld write it: double (insert
/// midpoints), then average neighbours twice, in place. Buffers as for
/// [`four_point_points`].
fn bspline3_points(src: &[DVec2], levels: u32, spare: &mut Vec<DVec2>) -> Vec<DVec2> {
    let mut out = Vec::new();
    bspline3_points_into(src, levels, spare, &mut out);
    out
}

/// [`bspline3_points`] into `out`, whose memory is kept.
fn bspline3_points_into(src: &[DVec2], levels: u32, spare: &mut Vec<DVec2>, out: &mut Vec<DVec2>) {
    ping_pong(src, levels, spare, out, |cur, next| {
        let n = cur.len();
        next.clear();
        next.extend(cur.windows(2).flat_map(|w| [w[0], (w[0] + w[1]) * 0.5]));
        next.push(cur[n - 1]);
        next.push((cur[n - 1] + cur[0]) * 0.5);
        for _ in 0..2 {
            let first = next[0];
            for i in 0..2 * n - 1 {
                next[i] = (next[i] + next[i + 1]) * 0.5;
            }
            next[2 * n - 1] = (next[2 * n - 1] + first) * 0.5;
        }
    })
}

/// The stores alone (issue 29): `len` copies of `q` written into a fresh
/// result from a small block that stays in the first-level cache, as the
/// kernels' last level writes its pairs. No arithmetic: what writing the
/// result's bytes to memory costs on its own, for points (16 bytes each)
/// and pairs (32).
fn stores_only<T: Copy>(q: T, len: usize) -> Vec<T> {
    let block = [q; 256];
    let mut out = Vec::with_capacity(len);
    while out.len() < len {
        let k = (len - out.len()).min(block.len());
        out.extend_from_slice(black_box(&block[..k]));
    }
    out
}

/// `levels` doubling levels of `level` from `src`, alternating between
/// `out` (emptied first) and `spare` so that the last level ends in `out`.
fn ping_pong<T: Copy>(
    src: &[T],
    levels: u32,
    spare: &mut Vec<T>,
    out: &mut Vec<T>,
    level: impl Fn(&[T], &mut Vec<T>),
) {
    out.clear();
    out.reserve(src.len() << levels);
    spare.reserve(src.len() << levels.saturating_sub(1));
    let (mut cur, mut next) = if levels.is_multiple_of(2) {
        (out, &mut *spare)
    } else {
        (&mut *spare, out)
    };
    cur.clear();
    cur.extend_from_slice(src);
    for _ in 0..levels {
        level(cur, next);
        std::mem::swap(&mut cur, &mut next);
    }
}

fn schemes(c: &mut Criterion) {
    for n in [100usize, 10_000] {
        let data = polygon(n);
        let mut group = c.benchmark_group(format!("refine_{n}"));
        group.throughput(Throughput::Elements((n << LEVELS) as u64));
        if n >= 10_000 {
            group.sample_size(20);
        }
        // The points-only floors, in the same group as the schemes so that
        // their ratios come from one run.
        let points: Vec<DVec2> = data.iter().map(|q| q.p).collect();
        let mut spare = Vec::new();
        group.bench_function("points_4pt", |b| {
            b.iter(|| four_point_points(black_box(&points), LEVELS, &mut spare))
        });
        group.bench_function("points_bspline3", |b| {
            b.iter(|| bspline3_points(black_box(&points), LEVELS, &mut spare))
        });
        for scheme in SCHEMES {
            // Each output is dropped before the next run, as an editor that
            // recomputes a curve would do.
            group.bench_function(id(scheme), |b| {
                b.iter(|| {
                    refine(Polygon::new(black_box(&data), true), scheme, LEVELS).map(|r| r.pnps)
                })
            });
        }
        group.finish();
    }
}

/// The points of [`polygon`] with their naive normals.
fn naive_polygon(n: usize) -> Vec<Pnp> {
    let points: Vec<_> = polygon(n).iter().map(|q| q.p).collect();
    let normals = pnp_sketch::geom::naive_normals(&points, true, &[])
        .map(|r| r.0)
        .unwrap_or_default();
    points
        .iter()
        .zip(normals)
        .map(|(&p, n)| Pnp { p, n })
        .collect()
}

/// The conic scheme against L4Pt, the interpolating linear 4-point scheme,
/// on 10,000 vertices × 6 levels (issue 21: at most 20×; each new conic
/// pair is a small SVD). The polygon's points with their naive normals,
/// which agree with the points: the wobbly normals of `polygon` lean the
/// same way along most edges, which the conic scheme reads as S-shaped
/// edges and does not fit at all.
fn conic(c: &mut Criterion) {
    let n = 10_000;
    let data = naive_polygon(n);
    let mut group = c.benchmark_group(format!("conic_{n}"));
    group.throughput(Throughput::Elements((n << LEVELS) as u64));
    group.sample_size(10);
    for scheme in [Scheme::Conic, Scheme::L4pt] {
        group.bench_function(id(scheme), |b| {
            b.iter(|| refine(Polygon::new(black_box(&data), true), scheme, LEVELS).map(|r| r.pnps))
        });
    }
    group.finish();
}

/// Moving one vertex of a 100,000-vertex closed polygon refined by 4 levels
/// (1.6 million pairs), then recomputing: incremental vs full.
fn incremental(c: &mut Criterion) {
    const LEVELS: u32 = 4;
    let n = 100_000;
    let mut group = c.benchmark_group("incremental_100000");
    group.sample_size(10);
    for scheme in [Scheme::mlr(3), Scheme::m4pt()] {
        let mut data = polygon(n);
        let changed = n / 3;
        group.bench_function(format!("{}_full", id(scheme)), |b| {
            b.iter(|| refine(Polygon::new(black_box(&data), true), scheme, LEVELS).map(|r| r.pnps))
        });
        let Ok(mut fine) = refine(Polygon::new(&data, true), scheme, LEVELS).map(|r| r.pnps) else {
            continue;
        };
        // Each iteration moves the vertex there or back, so `fine` always
        // refines the polygon before the move.
        let mut sign = 1.0;
        group.bench_function(format!("{}_one_vertex", id(scheme)), |b| {
            b.iter(|| {
                data[changed].p.x += sign * 0.01;
                sign = -sign;
                refine_update(black_box(&data), true, scheme, LEVELS, changed, &mut fine)
            })
        });
    }
    group.finish();
}

fn config() -> Criterion {
    Criterion::default()
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
        .noise_threshold(0.03)
}

criterion_group! {
    name = benches;
    config = config();
    targets = averages, schemes, conic, incremental
}

/// The minimum over `rounds` interleaved runs of each scheme and its twin.
///
/// On a shared, noisy machine the other processes only ever add time, so the
/// minimum of many short runs is the steadiest estimate of a kernel's own
/// cost, and running the two twins alternately exposes both to the same load.
/// Prints Markdown rows: polygon size, scheme, min time, twin, min time, ratio.
fn interleaved(rounds: usize) {
    use std::time::Instant;
    println!("| vertices | modified | min time | linear twin | min time | ratio |");
    println!("|---|---|---|---|---|---|");
    for n in [100usize, 10_000] {
        let data = polygon(n);
        // Repeat small problems so each timed run lasts about a millisecond.
        let repeat = (1_000_000 / (n << LEVELS)).max(1);
        for (modified, linear) in [
            (Scheme::mlr(1), Scheme::Llr { m: 1 }),
            (Scheme::mlr(3), Scheme::Llr { m: 3 }),
            (Scheme::m4pt(), Scheme::L4pt),
            (Scheme::Ds4pt, Scheme::L4pt),
            (Scheme::Conic, Scheme::L4pt),
            (mlr_nc(1), Scheme::Llr { m: 1 }),
            (mlr_nc(3), Scheme::Llr { m: 3 }),
            (M4PT_NC, Scheme::L4pt),
        ] {
            // The conic scheme on normals that agree with the points (see
            // `conic`).
            let data = if modified == Scheme::Conic {
                naive_polygon(n)
            } else {
                data.clone()
            };
            let mut best = [f64::INFINITY; 2];
            for _ in 0..rounds {
                for (k, scheme) in [modified, linear].into_iter().enumerate() {
                    let start = Instant::now();
                    for _ in 0..repeat {
                        let _ = black_box(
                            refine(Polygon::new(black_box(&data), true), scheme, LEVELS)
                                .map(|r| r.pnps),
                        );
                    }
                    best[k] = best[k].min(start.elapsed().as_secs_f64() / repeat as f64);
                }
            }
            println!(
                "| {n} | {} | {:.3} ms | {} | {:.3} ms | {:.2}× |",
                id(modified),
                best[0] * 1e3,
                id(linear),
                best[1] * 1e3,
                best[0] / best[1]
            );
        }
    }
}

/// `PNP_BENCH_FLOORS=ROUNDS` (issue 29): the by-level schemes and the
/// points-only floors on 10,000 closed vertices × 6 levels, each run once
/// per round in turn, `ROUNDS` rounds; prints each one's minimum time and
/// the ratios to its floor and its twin. The minimum of interleaved runs is
/// the steadiest figure on a shared machine (see [`interleaved`]); set
/// `RAYON_NUM_THREADS=1` for one core's figures. Each run follows the one
/// before it in `names` and may find that one's freed memory still in the
/// cache, so the order moves a ratio: M4Pt after `stores_pairs` (a freed 20
/// MB result) read 2.5–2.8× `points_4pt`, after `stores_points` 2.9–3.2×
/// (docs/benchmarks.md, eleventh pass). The `floor_ratio_10000/…` benches,
/// which alternate a scheme with its floor, are the ones the targets are
/// read from.
fn floors(rounds: usize) {
    use std::time::Instant;
    // `PNP_BENCH_LEVELS=L` for another depth than six levels.
    let levels: u32 = std::env::var("PNP_BENCH_LEVELS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(LEVELS);
    // `PNP_BENCH_OPEN=1` for the schemes on the open polygon (the floors
    // stay closed).
    let closed = std::env::var_os("PNP_BENCH_OPEN").is_none();
    let data = polygon(10_000);
    let points: Vec<DVec2> = data.iter().map(|q| q.p).collect();
    let numbers: Vec<DVec4> = data.iter().map(numbers_of).collect();
    let (mut spare, mut spare4) = (Vec::new(), Vec::new());
    let names = [
        "points_4pt",
        "pairs_4pt",
        "tiles_4pt",
        "points_bspline3",
        "stores_points",
        "stores_pairs",
        "m4pt",
        "l4pt",
        "mlr3",
        "llr3",
        "mlr1",
        "llr1",
        "mlr3nc",
        "m4ptnc",
        "mlr1nc",
        "ds4pt",
    ];
    // `PNP_BENCH_KEPT=1`: every run writes into memory of its own kept
    // from its run before, as the editor, fits and fair normals refine
    // (`refine_into` with kept buffers; the floors' results kept too).
    let kept = std::env::var_os("PNP_BENCH_KEPT").is_some();
    let mut kept_points: Vec<Vec<DVec2>> = vec![Vec::new(); names.len()];
    let mut kept_numbers: Vec<DVec4> = Vec::new();
    let mut kept_tiles: Vec<Pnp> = Vec::new();
    let mut kept_pairs: Vec<(RefineBuffers, Refined)> = (0..names.len())
        .map(|_| (RefineBuffers::default(), Refined::default()))
        .collect();
    let mut best = vec![f64::INFINITY; names.len()];
    for _ in 0..rounds {
        for (k, name) in names.iter().enumerate() {
            let start = Instant::now();
            let scheme = SCHEMES.iter().find(|&&s| id(s) == *name);
            // The floors' result: a fresh one unless kept.
            let mut fresh = Vec::new();
            let points_out = if kept {
                &mut kept_points[k]
            } else {
                &mut fresh
            };
            let len = match (*name, kept, scheme) {
                ("points_4pt", ..) => {
                    four_point_points_into(black_box(&points), levels, &mut spare, points_out);
                    points_out.len()
                }
                ("pairs_4pt", ..) => {
                    let mut fresh = Vec::new();
                    let out = if kept { &mut kept_numbers } else { &mut fresh };
                    four_point_points_into(black_box(&numbers), levels, &mut spare4, out);
                    out.len()
                }
                ("tiles_4pt", ..) => {
                    let mut fresh = Vec::new();
                    let out = if kept { &mut kept_tiles } else { &mut fresh };
                    four_point_floor(black_box(&data), true, levels, out).map_or(0, |()| out.len())
                }
                ("points_bspline3", ..) => {
                    bspline3_points_into(black_box(&points), levels, &mut spare, points_out);
                    points_out.len()
                }
                ("stores_points", ..) => stores_only(points[0], points.len() << levels).len(),
                ("stores_pairs", ..) => stores_only(data[0], data.len() << levels).len(),
                (_, false, Some(&s)) => refine(Polygon::new(black_box(&data), closed), s, levels)
                    .map_or(0, |r| r.pnps.len()),
                (_, true, Some(&s)) => {
                    let (buffers, out) = &mut kept_pairs[k];
                    let polygon = Polygon::new(black_box(&data), closed);
                    refine_into(polygon, s, levels, buffers, out).map_or(0, |()| out.pnps.len())
                }
                (_, _, None) => 0,
            };
            // A fresh result is freed inside the time, as `refine`'s is.
            drop(fresh);
            best[k] = best[k].min(start.elapsed().as_secs_f64());
            black_box(len);
        }
    }
    let ms = |name: &str| {
        names
            .iter()
            .position(|n| *n == name)
            .map_or(f64::NAN, |k| best[k] * 1e3)
    };
    println!("| scheme | min time | reference | min time | ratio |");
    println!("|---|---|---|---|---|");
    for (a, b) in [
        ("m4pt", "points_4pt"),
        ("l4pt", "points_4pt"),
        ("pairs_4pt", "points_4pt"),
        ("m4pt", "pairs_4pt"),
        ("l4pt", "pairs_4pt"),
        ("tiles_4pt", "points_4pt"),
        ("tiles_4pt", "pairs_4pt"),
        ("m4pt", "tiles_4pt"),
        ("l4pt", "tiles_4pt"),
        ("pairs_4pt", "stores_pairs"),
        ("stores_pairs", "stores_points"),
        ("points_4pt", "stores_points"),
        ("l4pt", "stores_pairs"),
        ("m4pt", "stores_pairs"),
        ("mlr3", "points_bspline3"),
        ("llr3", "points_bspline3"),
        ("m4pt", "l4pt"),
        ("mlr3", "llr3"),
        ("mlr1", "llr1"),
        ("mlr3nc", "llr3"),
        ("m4ptnc", "l4pt"),
        ("mlr1nc", "llr1"),
        ("ds4pt", "l4pt"),
        ("mlr3nc", "mlr3"),
        ("m4ptnc", "m4pt"),
    ] {
        println!(
            "| {a} | {:.3} ms | {b} | {:.3} ms | {:.2}× |",
            ms(a),
            ms(b),
            ms(a) / ms(b)
        );
    }
}

/// `PNP_BENCH_FAULTS=1`: DS4Pt, L4Pt and M4Pt on 10,000 vertices × 6
/// levels, eight single refinements each in three rounds, with each one's
/// time and the page faults it took: how much of a refinement is the
/// system handing out fresh pages, which depends on what the allocator kept
/// from the refinement before.
fn faults() {
    let data = polygon(10_000);
    for round in 0..3 {
        for (name, scheme) in [
            ("ds4pt", Scheme::Ds4pt),
            ("l4pt", Scheme::L4pt),
            ("m4pt", Scheme::m4pt()),
        ] {
            let mut runs = Vec::new();
            for _ in 0..8 {
                let before = minor_faults();
                let t = std::time::Instant::now();
                let out = refine(Polygon::new(&data, true), scheme, 6).map(|r| r.pnps);
                let ms = t.elapsed().as_secs_f64() * 1e3;
                let faults = minor_faults().zip(before).map(|(a, b)| a - b);
                black_box(out.map(|r| r.len()).unwrap_or(0));
                runs.push(format!("{ms:.1} ms/{} faults", faults.unwrap_or(0)));
            }
            eprintln!("round {round} {name}: {}", runs.join(", "));
        }
    }
}

/// `PNP_BENCH_PROFILE=NAME[,ROUNDS]`: `ROUNDS` (default 3) refinements of
/// 10,000 closed vertices × 6 levels by the scheme `NAME` (an id of
/// `SCHEMES`, or `points_4pt`/`points_bspline3`; `visit:NAME` refines
/// through `refine_visiting`, level by level), and nothing else: the run
/// to put under `valgrind --tool=callgrind`. `PNP_BENCH_OPEN=1` refines the
/// polygon open, and `PNP_BENCH_N=N` takes `N` vertices (100: everything in
/// the cache).
fn profile(spec: &str) {
    let (name, rounds) = spec.split_once(',').unwrap_or((spec, "3"));
    let rounds: usize = rounds.parse().unwrap_or(3);
    // `PNP_BENCH_OPEN=1`: the schemes on the open polygon.
    let closed = std::env::var_os("PNP_BENCH_OPEN").is_none();
    let n = std::env::var("PNP_BENCH_N")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(10_000);
    let data = polygon(n);
    let points: Vec<DVec2> = data.iter().map(|q| q.p).collect();
    let mut spare = Vec::new();
    for _ in 0..rounds {
        let len = match name {
            "points_4pt" => four_point_points(&points, LEVELS, &mut spare).len(),
            "points_bspline3" => bspline3_points(&points, LEVELS, &mut spare).len(),
            _ => match SCHEMES
                .iter()
                .find(|&&s| id(s) == name.trim_start_matches("visit:"))
            {
                Some(&scheme) if name.starts_with("visit:") => {
                    refine_visiting(Polygon::new(&data, closed), scheme, LEVELS, |_, _, q| {
                        black_box(q.len());
                    })
                    .map_or(0, |r| r.pnps.len())
                }
                Some(&scheme) => {
                    refine(Polygon::new(&data, closed), scheme, LEVELS).map_or(0, |r| r.pnps.len())
                }
                None => {
                    eprintln!("PNP_BENCH_PROFILE: no scheme {name}");
                    return;
                }
            },
        };
        black_box(len);
    }
}

fn main() {
    if let Ok(spec) = std::env::var("PNP_BENCH_PROFILE") {
        profile(&spec);
        return;
    }
    if std::env::var("PNP_BENCH_FAULTS").is_ok() {
        faults();
        return;
    }
    // `PNP_BENCH_INTERLEAVED=ROUNDS cargo bench --bench schemes` prints the
    // interleaved minimum table instead of running criterion.
    if let Some(rounds) = std::env::var("PNP_BENCH_INTERLEAVED")
        .ok()
        .and_then(|v| v.parse().ok())
    {
        interleaved(rounds);
        return;
    }
    if let Some(rounds) = std::env::var("PNP_BENCH_FLOORS")
        .ok()
        .and_then(|v| v.parse().ok())
    {
        floors(rounds);
        return;
    }
    benches();
    rivals_benches();
    ratio_benches();
    Criterion::default().configure_from_args().final_summary();
}

/// A measurement whose value is a ratio of two times, not a time (issue
/// 29's targets read from criterion): each iteration of a
/// `floor_ratio_10000/…` bench runs a scheme and its reference (a floor,
/// or its twin) alternately, [`RATIO_ROUNDS`] times each, and yields the
/// ratio of their minima. Criterion's statistics then work on ratios
/// measured moments apart, so that the load of this shared machine, which
/// moved separate benches' medians by 20 % from run to run, falls on both
/// sides of each ratio alike. Printed as `×`.
struct Ratio;

impl criterion::measurement::Measurement for Ratio {
    type Intermediate = ();
    type Value = f64;
    fn start(&self) {}
    fn end(&self, (): ()) -> f64 {
        0.0
    }
    fn add(&self, a: &f64, b: &f64) -> f64 {
        a + b
    }
    fn zero(&self) -> f64 {
        0.0
    }
    fn to_f64(&self, value: &f64) -> f64 {
        *value
    }
    fn formatter(&self) -> &dyn criterion::measurement::ValueFormatter {
        self
    }
}

impl criterion::measurement::ValueFormatter for Ratio {
    fn scale_values(&self, _typical: f64, _values: &mut [f64]) -> &'static str {
        "×"
    }
    fn scale_throughputs(
        &self,
        _typical: f64,
        _: &Throughput,
        _values: &mut [f64],
    ) -> &'static str {
        "×"
    }
    fn scale_for_machines(&self, _values: &mut [f64]) -> &'static str {
        "×"
    }
}

/// Alternations of a scheme and its reference in one iteration of a ratio
/// bench (see [`Ratio`]).
const RATIO_ROUNDS: usize = 3;

/// Issue 29's targets in criterion (`cargo bench --bench schemes
/// --no-default-features -- floor_ratio`; `RAYON_NUM_THREADS=1` for one
/// core): each scheme's time over its points-only floor's or its twin's,
/// 10,000 closed vertices × 6 levels, as [`Ratio`]s; and the 4-point
/// schemes' over their own pipeline without the averages (`tiles_4pt`,
/// [`four_point_floor`]), which is itself timed against the points' loop. With
/// `PNP_BENCH_KEPT=1` each side refines into buffers of its own kept from
/// its run before (`refine_into`; the floors' results kept too), as the
/// editor's cache, the fits and the fair normals refine.
fn floor_ratios(c: &mut Criterion<Ratio>) {
    use std::time::Instant;
    let data = polygon(10_000);
    let points: Vec<DVec2> = data.iter().map(|q| q.p).collect();
    let numbers: Vec<DVec4> = data.iter().map(numbers_of).collect();
    let (mut spare, mut spare4) = (Vec::new(), Vec::new());
    let mut group = c.benchmark_group("floor_ratio_10000");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3));
    #[derive(Clone, Copy)]
    enum Run {
        Points4pt,
        Pairs4pt,
        Tiles4pt,
        PointsBspline3,
        Pairs(Scheme),
    }
    let kept = std::env::var_os("PNP_BENCH_KEPT").is_some();
    let (mut kept_points, mut kept_numbers) = (Vec::new(), Vec::new());
    let mut kept_tiles = Vec::new();
    // Each scheme's own kept buffers, as each curve in the editor has its own.
    let mut kept_pairs: Vec<(Scheme, RefineBuffers, Refined)> = Vec::new();
    let mut time = |run: Run| {
        let start = Instant::now();
        let (mut fresh_points, mut fresh_numbers, mut fresh_tiles) =
            (Vec::new(), Vec::new(), Vec::new());
        let (points_out, numbers_out, tiles_out) = if kept {
            (&mut kept_points, &mut kept_numbers, &mut kept_tiles)
        } else {
            (&mut fresh_points, &mut fresh_numbers, &mut fresh_tiles)
        };
        let len = match run {
            Run::Points4pt => {
                four_point_points_into(black_box(&points), LEVELS, &mut spare, points_out);
                points_out.len()
            }
            Run::Pairs4pt => {
                four_point_points_into(black_box(&numbers), LEVELS, &mut spare4, numbers_out);
                numbers_out.len()
            }
            Run::Tiles4pt => four_point_floor(black_box(&data), true, LEVELS, tiles_out)
                .map_or(0, |()| tiles_out.len()),
            Run::PointsBspline3 => {
                bspline3_points_into(black_box(&points), LEVELS, &mut spare, points_out);
                points_out.len()
            }
            Run::Pairs(s) if kept => {
                let k = kept_pairs
                    .iter()
                    .position(|(t, ..)| *t == s)
                    .unwrap_or_else(|| {
                        kept_pairs.push((s, RefineBuffers::default(), Refined::default()));
                        kept_pairs.len() - 1
                    });
                let (_, buffers, out) = &mut kept_pairs[k];
                let polygon = Polygon::new(black_box(&data), true);
                refine_into(polygon, s, LEVELS, buffers, out).map_or(0, |()| out.pnps.len())
            }
            Run::Pairs(s) => {
                refine(Polygon::new(black_box(&data), true), s, LEVELS).map_or(0, |r| r.pnps.len())
            }
        };
        // A fresh result is freed inside the time, as `refine`'s is.
        drop((fresh_points, fresh_numbers, fresh_tiles));
        black_box(len);
        start.elapsed().as_secs_f64()
    };
    use Run::{Pairs, Pairs4pt, Points4pt, PointsBspline3, Tiles4pt};
    const M4PT: Scheme = Scheme::m4pt();
    const L4PT: Scheme = Scheme::L4pt;
    const MLR3: Scheme = Scheme::mlr(3);
    const LLR3: Scheme = Scheme::Llr { m: 3 };
    const MLR1: Scheme = Scheme::mlr(1);
    const LLR1: Scheme = Scheme::Llr { m: 1 };
    for (name, first, reference) in [
        ("m4pt_over_points_4pt", Pairs(M4PT), Points4pt),
        ("l4pt_over_points_4pt", Pairs(L4PT), Points4pt),
        ("m4pt_over_pairs_4pt", Pairs(M4PT), Pairs4pt),
        ("l4pt_over_pairs_4pt", Pairs(L4PT), Pairs4pt),
        ("tiles_4pt_over_points_4pt", Tiles4pt, Points4pt),
        ("m4pt_over_tiles_4pt", Pairs(M4PT), Tiles4pt),
        ("l4pt_over_tiles_4pt", Pairs(L4PT), Tiles4pt),
        ("mlr3_over_points_bspline3", Pairs(MLR3), PointsBspline3),
        ("llr3_over_points_bspline3", Pairs(LLR3), PointsBspline3),
        ("m4pt_over_l4pt", Pairs(M4PT), Pairs(L4PT)),
        ("mlr3_over_llr3", Pairs(MLR3), Pairs(LLR3)),
        ("mlr1_over_llr1", Pairs(MLR1), Pairs(LLR1)),
    ] {
        group.bench_function(name, |b| {
            b.iter_custom(|iters| {
                let mut sum = 0.0;
                for _ in 0..iters {
                    let mut best = [f64::INFINITY; 2];
                    for _ in 0..RATIO_ROUNDS {
                        best[0] = best[0].min(time(first));
                        best[1] = best[1].min(time(reference));
                    }
                    sum += best[0] / best[1];
                }
                sum
            })
        });
    }
    group.finish();
}

criterion_group! {
    name = ratio_benches;
    config = Criterion::default().with_measurement(Ratio).configure_from_args();
    targets = floor_ratios
}

// Issue 31: Yang's point-normal schemes beside their linear twins, 10,000
// closed vertices × 6 levels, in the same run (`rivals_10000/…`).
fn rivals(c: &mut Criterion) {
    let data = polygon(10_000);
    let mut group = c.benchmark_group("rivals_10000");
    group.throughput(Throughput::Elements((10_000usize << LEVELS) as u64));
    group.sample_size(20);
    for scheme in [
        Scheme::YangLr { m: 3 },
        Scheme::Llr { m: 3 },
        Scheme::Yang4pt,
        Scheme::L4pt,
    ] {
        group.bench_function(id(scheme), |b| {
            b.iter(|| refine(Polygon::new(black_box(&data), true), scheme, LEVELS).map(|r| r.pnps))
        });
    }
    group.finish();
}

criterion_group! {
    name = rivals_benches;
    config = config();
    targets = rivals
}
