//! Tests of the schemes, kernel by kernel against references built from the
//! public averages, and of [`refine`] as a whole.

use super::consistent::NormalConsistent;
use super::four_point::{four_point_level, four_point_pairs};
use super::kernels::{Average, Circle, GATHER_PAIRS, Gather, LaneAverage, Lanes, Linear, Sink};
use super::lane_riesenfeld::{lane_riesenfeld_fused, lane_riesenfeld_level, sample_edges_on};
use super::*;
use crate::geom::pnp::validated;
use crate::geom::{
    Polygon, Refined, SchemeKind, refine, refine_into, refine_visiting, refined_len,
};
use glam::DVec2;
use std::f64::consts::TAU;

thread_local! {
    /// How many refinements (`refine_core` runs) this thread has started.
    pub(super) static REFINEMENTS: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
    /// How many levels the block kernels handed to the pair-by-pair ones.
    pub(super) static FALLBACKS: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
    /// How many refinements the tiles handed to the levels one by one.
    pub(super) static TILE_FALLBACKS: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
}

/// `refine` refines once, whatever the scheme; `refine_visiting` refines
/// once for the schemes built level by level, and for the others (MLR/LLR
/// m = 1, Dodgson–Sabin) once more per level but the last, to hand them
/// over. (`refine` once went through `refine_visiting` with a visitor that
/// did nothing, and so refined Dodgson–Sabin and m = 1 nearly twice.)
#[test]
fn refine_refines_once() {
    let control = circle(9, 2.0, 0.0, 5.0);
    let count = |f: &dyn Fn()| {
        REFINEMENTS.with(|n| n.set(0));
        f();
        REFINEMENTS.with(std::cell::Cell::get)
    };
    let schemes = SchemeKind::ALL
        .iter()
        .flat_map(|kind| match kind.info().m_range {
            Some(_) => vec![kind.with_m(Some(1)), kind.with_m(Some(3))],
            None => vec![kind.with_m(None)],
        });
    for scheme in schemes {
        let scheme = scheme.unwrap();
        for closed in [false, true] {
            let once = count(&|| {
                refine(Polygon::new(&control, closed), scheme, 5).unwrap();
            });
            assert_eq!(once, 1, "{scheme} closed {closed}");
        }
    }
    for (scheme, expected) in [
        (Scheme::Ds4pt, 5),
        (Scheme::mlr(1), 5),
        (Scheme::mlr(3), 1),
        (Scheme::m4pt(), 1),
    ] {
        let visited = count(&|| {
            refine_visiting(Polygon::new(&control, true), scheme, 5, |_, _, _| {}).unwrap();
        });
        assert_eq!(visited, expected, "{scheme}");
    }
}

fn circle(k: usize, radius: f64, from: f64, to: f64) -> Vec<Pnp> {
    (0..k)
        .map(|i| {
            let t = from + (to - from) * i as f64 / (k - 1) as f64;
            let n = DVec2::from_angle(t);
            Pnp {
                p: radius * n + DVec2::new(1.0, -2.0),
                n,
            }
        })
        .collect()
}

fn on_circle(q: &[Pnp], radius: f64) -> bool {
    q.iter().all(|q| {
        let r = q.p - DVec2::new(1.0, -2.0);
        (r.length() - radius).abs() < 1e-12 && (q.n - r.normalize()).length() < 1e-12
    })
}

/// A wobbly polygon with normals turning by up to ±1.4 rad per vertex.
fn wobbly(k: usize, seed: u64) -> Vec<Pnp> {
    let mut state = seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut angle = next() * TAU;
    (0..k)
        .map(|_| {
            angle += (next() - 0.5) * 2.8;
            Pnp {
                p: DVec2::new(next() * 20.0 - 10.0, next() * 20.0 - 10.0),
                n: DVec2::from_angle(angle),
            }
        })
        .collect()
}

/// `levels` levels of the recursive m = 1 step, the reference for the
/// direct edge sampling.
fn recursive_m1<A: Average>(data: &[Pnp], closed: bool, levels: u32) -> Vec<Pnp> {
    let mut cur = data.to_vec();
    let mut next = Vec::new();
    for _ in 0..levels {
        lane_riesenfeld_level::<A>(&cur, closed, 1, &mut next).unwrap();
        std::mem::swap(&mut cur, &mut next);
    }
    cur
}

#[test]
fn m1_direct_sampling_equals_the_recursion() {
    for seed in 0..40 {
        let data = wobbly(3 + seed as usize % 6, seed);
        for closed in [false, true] {
            for levels in 1..=10 {
                for (direct, reference) in [
                    (
                        refine(Polygon::new(&data, closed), Scheme::mlr(1), levels)
                            .unwrap()
                            .pnps,
                        recursive_m1::<Circle>(&data, closed, levels),
                    ),
                    (
                        refine(Polygon::new(&data, closed), Scheme::Llr { m: 1 }, levels)
                            .unwrap()
                            .pnps,
                        recursive_m1::<Linear>(&data, closed, levels),
                    ),
                ] {
                    assert_eq!(direct.len(), reference.len());
                    for (j, (x, y)) in direct.iter().zip(&reference).enumerate() {
                        assert!(
                            (x.p - y.p).length() < 1e-12 * 10.0 && (x.n - y.n).length() < 1e-12,
                            "seed {seed} closed {closed} level {levels} pair {j}: {x:?} vs {y:?}"
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn m1_sampling_gives_the_same_bits_with_and_without_vector_instructions() {
    for closed in [false, true] {
        let data = wobbly(37, 11);
        for levels in 1..=8 {
            let run = |arch: pulp::Arch, linear: bool| {
                let mut out = Vec::new();
                let r = if linear {
                    sample_edges_on::<Linear>(arch, &data, closed, levels, &mut out)
                } else {
                    sample_edges_on::<Circle>(arch, &data, closed, levels, &mut out)
                };
                r.unwrap();
                out.iter()
                    .map(|q| [q.p.x, q.p.y, q.n.x, q.n.y].map(f64::to_bits))
                    .collect::<Vec<_>>()
            };
            for linear in [false, true] {
                assert_eq!(
                    run(pulp::Arch::new(), linear),
                    run(pulp::Arch::Scalar, linear),
                    "closed={closed} levels={levels} linear={linear}"
                );
            }
        }
    }
}

#[test]
fn fused_lane_riesenfeld_equals_the_multi_pass_level_bit_for_bit() {
    for seed in 0..30 {
        let data = validated(&wobbly(2 + seed as usize % 7, seed)).unwrap();
        for closed in [false, true] {
            for m in 1..=7 {
                let (mut fused, mut multi) = (Vec::new(), Vec::new());
                let a = lane_riesenfeld_fused::<Circle>(&data, closed, m, &mut fused);
                let b = lane_riesenfeld_level::<Circle>(&data, closed, m, &mut multi);
                assert_eq!(a, b);
                if a.is_ok() {
                    assert_eq!(fused, multi, "seed {seed} closed {closed} m {m}");
                }
                let (mut fused, mut multi) = (Vec::new(), Vec::new());
                lane_riesenfeld_fused::<Linear>(&data, closed, m, &mut fused).unwrap();
                lane_riesenfeld_level::<Linear>(&data, closed, m, &mut multi).unwrap();
                assert_eq!(fused, multi, "linear seed {seed} closed {closed} m {m}");
            }
        }
    }
}

/// Long enough for the threaded paths (above `PARALLEL_MIN_PAIRS`).
fn long_polygon() -> Vec<Pnp> {
    let k = PARALLEL_MIN_PAIRS / 2 + 1234;
    (0..k)
        .map(|i| {
            let t = i as f64 / k as f64 * TAU;
            Pnp {
                p: (10.0 + (37.0 * t).sin()) * DVec2::from_angle(t),
                n: DVec2::from_angle(t + 0.3 * (11.0 * t).cos()),
            }
        })
        .collect()
}

/// The first index where two refined polygons differ (or their lengths).
fn first_difference(a: &[Pnp], b: &[Pnp]) -> Option<usize> {
    (a.len() != b.len())
        .then_some(usize::MAX)
        .or_else(|| a.iter().zip(b).position(|(x, y)| x != y))
}

#[test]
fn threaded_paths_equal_the_serial_kernels() {
    let data = long_polygon();
    // refine normalises its input; the serial references get it normalised.
    let normalised = validated(&data).unwrap();
    for closed in [false, true] {
        for m in [2, 3] {
            let mut serial = Vec::new();
            lane_riesenfeld_level::<Circle>(&normalised, closed, m, &mut serial).unwrap();
            let threaded = refine(Polygon::new(&data, closed), Scheme::mlr(m), 1)
                .unwrap()
                .pnps;
            assert_eq!(first_difference(&threaded, &serial), None, "m={m}");
            let mut serial = Vec::new();
            lane_riesenfeld_level::<Linear>(&normalised, closed, m, &mut serial).unwrap();
            let threaded = refine(Polygon::new(&data, closed), Scheme::Llr { m }, 1)
                .unwrap()
                .pnps;
            assert_eq!(first_difference(&threaded, &serial), None, "LLR m={m}");
        }
        let threaded = refine(Polygon::new(&data, closed), Scheme::L4pt, 1)
            .unwrap()
            .pnps;
        let serial = four_point_reference(&normalised, closed, true);
        assert!(close_pairs(&threaded, &serial), "L4Pt");
        let threaded = refine(Polygon::new(&data, closed), Scheme::m4pt(), 1)
            .unwrap()
            .pnps;
        let serial = four_point_reference(&normalised, closed, false);
        assert!(close_pairs(&threaded, &serial), "M4Pt");
        let direct = refine(Polygon::new(&data, closed), Scheme::mlr(1), 2)
            .unwrap()
            .pnps;
        let reference = recursive_m1::<Circle>(&normalised, closed, 2);
        assert_eq!(direct.len(), reference.len());
        for (x, y) in direct.iter().zip(&reference) {
            assert!((x.p - y.p).length() < 1e-12 && (x.n - y.n).length() < 1e-12);
        }
    }
}

#[test]
fn threaded_paths_report_the_first_opposite_normals() {
    let mut data = long_polygon();
    for i in [30_000, 20_000] {
        data[i + 1].n = -data[i].n;
    }
    // One level, and three (where the 4-point levels go tile by tile, the
    // tiles meet the normals, and the levels one by one then name them).
    for (scheme, levels) in [
        (Scheme::mlr(1), 1),
        (Scheme::mlr(3), 1),
        (Scheme::m4pt(), 1),
        (Scheme::m4pt(), 3),
    ] {
        let Err(GeomError::RefineOppositeNormals { level, step, index }) =
            refine(Polygon::new(&data, true), scheme, levels).map(|r| r.pnps)
        else {
            panic!("{scheme}: no error");
        };
        assert_eq!((level, step), (1, 0), "{scheme}");
        // M4Pt meets edge 20 000 → 20 001 first from the new pair of
        // edge 19 999 (its right −⅛ average).
        let expected = if scheme == Scheme::m4pt() {
            19_999
        } else {
            20_000
        };
        assert_eq!(index, expected, "{scheme}");
    }
}

#[test]
fn m1_direct_sampling_reports_opposite_normals_like_the_recursion() {
    let mut data = wobbly(5, 7);
    data[3].n = -data[2].n;
    assert_eq!(
        refine(Polygon::new(&data, false), Scheme::mlr(1), 3).map(|r| r.pnps),
        Err(GeomError::RefineOppositeNormals {
            level: 1,
            step: 0,
            index: 2
        })
    );
    // The linear twin keeps the first pair's normal along that edge.
    let fine = refine(Polygon::new(&data, false), Scheme::Llr { m: 1 }, 3)
        .unwrap()
        .pnps;
    let reference = recursive_m1::<Linear>(&data, false, 3);
    assert!(fine[16..24].iter().all(|q| q.n == data[2].n));
    for (x, y) in fine.iter().zip(&reference) {
        assert!((x.p - y.p).length() < 1e-12 && (x.n - y.n).length() < 1e-12);
    }
}

/// One 4-point level from the public averages, the reference for the
/// shared-chain kernel.
fn four_point_reference(src: &[Pnp], closed: bool, linear: bool) -> Vec<Pnp> {
    use crate::geom::{circle_average, linear_average};
    let avg = |a: Pnp, b: Pnp, w: f64| {
        if linear {
            linear_average(a, b, w)
        } else {
            circle_average(a, b, w).unwrap()
        }
    };
    let n = src.len();
    let at = |k: isize| -> Pnp {
        if k < 0 {
            if closed {
                src[n - 1]
            } else {
                avg(src[0], src[1], -1.0)
            }
        } else if (k as usize) < n {
            src[k as usize]
        } else if closed {
            src[k as usize - n]
        } else {
            avg(src[n - 1], src[n - 2], -1.0)
        }
    };
    let edges = if closed { n } else { n - 1 };
    let mut out = Vec::new();
    for i in 0..edges as isize {
        out.push(at(i));
        let left = avg(at(i), at(i - 1), -0.125);
        let right = avg(at(i + 1), at(i + 2), -0.125);
        out.push(avg(left, right, 0.5));
    }
    if !closed {
        out.push(src[n - 1]);
    }
    out
}

#[test]
fn four_point_kernel_equals_the_public_averages() {
    for seed in 0..40 {
        // refine normalises its input; so does the reference's input.
        let data = wobbly(2 + seed as usize % 7, seed);
        let normalised = validated(&data).unwrap();
        for closed in [false, true] {
            for (scheme, linear) in [(Scheme::m4pt(), false), (Scheme::L4pt, true)] {
                let Ok(fine) = refine(Polygon::new(&data, closed), scheme, 1).map(|r| r.pnps)
                else {
                    continue;
                };
                assert!(close_pairs(
                    &fine,
                    &four_point_reference(&normalised, closed, linear)
                ));
            }
        }
    }
}

#[test]
fn lengths_match_refined_len() {
    let data = circle(7, 1.0, 0.0, 3.0);
    for closed in [false, true] {
        for scheme in [
            Scheme::mlr(1),
            Scheme::mlr(4),
            Scheme::m4pt(),
            Scheme::Llr { m: 2 },
            Scheme::L4pt,
        ] {
            for levels in 0..4 {
                let out = refine(Polygon::new(&data, closed), scheme, levels)
                    .unwrap()
                    .pnps;
                assert_eq!(
                    out.len(),
                    refined_len(Polygon::new(&data, closed), scheme, levels)
                );
            }
        }
    }
}

#[test]
fn open_ends_are_kept_and_arcs_reproduced() {
    let data = circle(5, 3.0, 0.2, 2.5);
    for scheme in [
        Scheme::mlr(1),
        Scheme::mlr(2),
        Scheme::mlr(5),
        Scheme::m4pt(),
    ] {
        let out = refine(Polygon::new(&data, false), scheme, 5).unwrap().pnps;
        // The ends are the (normalised) end pairs, bit for bit.
        let first = Pnp::new(data[0].p, data[0].n).unwrap();
        let last = Pnp::new(data[4].p, data[4].n).unwrap();
        assert_eq!(out[0], first, "{scheme}");
        assert_eq!(out[out.len() - 1], last, "{scheme}");
        assert!(on_circle(&out, 3.0), "{scheme}");
    }
}

#[test]
fn closed_circles_reproduced() {
    let data: Vec<Pnp> = circle(9, 2.0, 0.0, TAU)[..8].to_vec();
    for m in 1..=6 {
        assert!(on_circle(
            &refine(Polygon::new(&data, true), Scheme::mlr(m), 4)
                .unwrap()
                .pnps,
            2.0
        ));
    }
    assert!(on_circle(
        &refine(Polygon::new(&data, true), Scheme::m4pt(), 4)
            .unwrap()
            .pnps,
        2.0
    ));
}

#[test]
fn two_pair_polygons() {
    let data = circle(2, 1.0, 0.0, 1.0);
    for closed in [false, true] {
        for scheme in [Scheme::mlr(3), Scheme::m4pt(), Scheme::L4pt] {
            let out = refine(Polygon::new(&data, closed), scheme, 3).unwrap().pnps;
            assert!(out.iter().all(Pnp::is_finite));
        }
    }
    assert!(on_circle(
        &refine(Polygon::new(&data, false), Scheme::m4pt(), 3)
            .unwrap()
            .pnps,
        1.0
    ));
}

#[test]
fn errors() {
    let data = circle(4, 1.0, 0.0, 1.0);
    assert_eq!(
        refine(Polygon::new(&data, true), Scheme::mlr(0), 1).map(|r| r.pnps),
        Err(GeomError::InvalidDegree)
    );
    let mut bad = data.clone();
    bad[2].n = DVec2::ZERO;
    assert_eq!(
        refine(Polygon::new(&bad, true), Scheme::m4pt(), 1).map(|r| r.pnps),
        Err(GeomError::ZeroNormal { index: 2 })
    );
    bad[2].n = DVec2::new(f64::NAN, 1.0);
    assert_eq!(
        refine(Polygon::new(&bad, true), Scheme::m4pt(), 1).map(|r| r.pnps),
        Err(GeomError::NonFinite { index: 2 })
    );
    assert!(matches!(
        refine(Polygon::new(&data, true), Scheme::mlr(1), 40).map(|r| r.pnps),
        Err(GeomError::TooManyPairs { .. })
    ));
    // Opposite normals on edge 1 → 2.
    let mut opp = data.clone();
    opp[2].n = -opp[1].n;
    assert_eq!(
        refine(Polygon::new(&opp, false), Scheme::mlr(3), 2).map(|r| r.pnps),
        Err(GeomError::RefineOppositeNormals {
            level: 1,
            step: 0,
            index: 1
        })
    );
    assert!(
        refine(Polygon::new(&opp, false), Scheme::Llr { m: 3 }, 2)
            .map(|r| r.pnps)
            .is_ok()
    );
    assert!(
        refine(Polygon::new(&opp, false), Scheme::L4pt, 2)
            .map(|r| r.pnps)
            .is_ok()
    );
    assert!(matches!(
        refine(Polygon::new(&opp, false), Scheme::m4pt(), 2).map(|r| r.pnps),
        Err(GeomError::RefineOppositeNormals { level: 1, .. })
    ));
}

#[test]
fn linear_points_ignore_normals() {
    let pts = [
        DVec2::ZERO,
        DVec2::new(1.0, 2.0),
        DVec2::new(3.0, 1.0),
        DVec2::new(4.0, -1.0),
    ];
    let with = |angles: [f64; 4]| -> Vec<DVec2> {
        let data: Vec<Pnp> = pts
            .iter()
            .zip(angles)
            .map(|(&p, a)| Pnp {
                p,
                n: DVec2::from_angle(a),
            })
            .collect();
        refine(Polygon::new(&data, false), Scheme::L4pt, 3)
            .map(|r| r.pnps)
            .unwrap()
            .iter()
            .map(|q| q.p)
            .collect()
    };
    assert_eq!(with([0.0, 1.0, 2.0, 3.0]), with([3.0, -1.0, 0.5, 0.0]));
}

#[test]
fn l4pt_weights() {
    let pts = [0.0, 1.0, 5.0, 2.0].map(|y| Pnp {
        p: DVec2::new(0.0, y),
        n: DVec2::X,
    });
    let out = refine(Polygon::new(&pts, true), Scheme::L4pt, 1)
        .unwrap()
        .pnps;
    // Edge 1 → 2: −1/16·0 + 9/16·1 + 9/16·5 − 1/16·2.
    assert_eq!(out[3].p.y, (9.0 + 45.0 - 2.0) / 16.0);
}

/// `refine_visiting` returns `refine`'s pairs bit for bit, hands over every
/// level once, in order, each level following from the one before by one
/// level of the scheme (bit for bit where the scheme refines level by
/// level), and ends on the result.
#[test]
fn refine_visiting_hands_over_the_levels_of_refine() {
    let wobbly: Vec<Pnp> = (0..9)
        .map(|i| {
            let t = i as f64 / 9.0 * TAU;
            Pnp {
                p: (1.0 + 0.2 * (3.0 * t).sin()) * DVec2::from_angle(t),
                n: DVec2::from_angle(t + 0.3 * (2.0 * t).cos()),
            }
        })
        .collect();
    for scheme in Scheme::every(3) {
        for closed in [true, false] {
            let want = refine(Polygon::new(&wobbly, closed), scheme, 4)
                .unwrap()
                .pnps;
            let mut seen = Vec::new();
            let got = refine_visiting(
                Polygon::new(&wobbly, closed),
                scheme,
                4,
                |level, before, after| {
                    let one = refine(Polygon::new(before, closed), scheme, 1)
                        .unwrap()
                        .pnps;
                    assert_eq!(one.len(), after.len(), "{scheme:?} level {level}");
                    for (a, b) in one.iter().zip(after) {
                        assert!((a.p - b.p).length() < 1e-12, "{scheme:?} level {level}");
                    }
                    seen.push((level, after.to_vec()));
                },
            )
            .unwrap();
            assert_eq!(got.pnps, want, "{scheme:?} {closed}");
            let levels: Vec<u32> = seen.iter().map(|(l, _)| *l).collect();
            assert_eq!(levels, [1, 2, 3, 4], "{scheme:?}");
            assert_eq!(seen[3].1, want, "{scheme:?}");
        }
    }
}

/// Dodgson–Sabin on two threads (blocks of the level, the output normals)
/// gives the one-thread pairs bit for bit, and reports the first coincident
/// points, as the one-thread path does.
/// DS4Pt keeps its levels of points in the thread's buffers from call to
/// call: a refinement after a longer one on the same thread is the one a
/// fresh thread makes, and its normals are those of the circles through
/// each point's neighbours (see `circle_normals`), block by block as pair
/// by pair.
#[test]
fn ds4pt_kept_buffers_leave_no_trace() {
    let data = long_polygon();
    let small: Vec<Pnp> = data.iter().step_by(997).copied().collect();
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    for closed in [false, true] {
        let small = &small;
        let fresh = std::thread::scope(|scope| {
            scope
                .spawn(move || {
                    refine(Polygon::new(small, closed), Scheme::Ds4pt, 4).map(|r| r.pnps)
                })
                .join()
        });
        let after_long = one.install(|| {
            refine(Polygon::new(&data, closed), Scheme::Ds4pt, 2).unwrap();
            refine(Polygon::new(small, closed), Scheme::Ds4pt, 4).map(|r| r.pnps)
        });
        let (fresh, after_long) = (fresh.unwrap().unwrap(), after_long.unwrap());
        assert_eq!(
            first_difference(&after_long, &fresh),
            None,
            "closed={closed}"
        );
        let n = fresh.len();
        let inner = if closed { 0..n } else { 1..n - 1 };
        for j in inner {
            let (y, x, z) = (fresh[(j + n - 1) % n].p, fresh[j].p, fresh[(j + 1) % n].p);
            let (a, b) = (x - y, z - x);
            let t = a * b.length_squared() + b * a.length_squared();
            let rho = DVec2::new(t.y, -t.x) / t.length();
            let err = (fresh[j].n - rho).length().min((fresh[j].n + rho).length());
            assert!(err < 1e-15, "closed={closed} j={j}: {err:e}");
        }
    }
}

#[test]
fn ds4pt_threaded_equals_one_thread() {
    let data = long_polygon();
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let two = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    for closed in [false, true] {
        let serial = one
            .install(|| refine(Polygon::new(&data, closed), Scheme::Ds4pt, 1).map(|r| r.pnps))
            .unwrap();
        let threaded = two
            .install(|| refine(Polygon::new(&data, closed), Scheme::Ds4pt, 1).map(|r| r.pnps))
            .unwrap();
        assert_eq!(
            first_difference(&threaded, &serial),
            None,
            "closed={closed}"
        );
    }
    let mut bad = data.clone();
    for i in [30_000, 10_000] {
        bad[i + 1].p = bad[i].p;
    }
    let serial = one.install(|| refine(Polygon::new(&bad, true), Scheme::Ds4pt, 1).map(|r| r.pnps));
    let threaded =
        two.install(|| refine(Polygon::new(&bad, true), Scheme::Ds4pt, 1).map(|r| r.pnps));
    assert_eq!(threaded, serial);
    assert!(
        matches!(
            serial,
            Err(GeomError::CoincidentPoints { index: 10_000, .. })
                | Err(GeomError::CoincidentPoints { other: 10_001, .. })
        ),
        "{serial:?}"
    );
}

/// Inputs for the block kernels' tests: smooth, wobbly and sharply turning
/// polygons of many lengths (around the block sizes too), and the
/// degenerate ones (parallel normals, normals a right angle or nearly
/// opposite apart, coincident and collinear points, opposite normals).
fn block_inputs() -> Vec<(String, Vec<Pnp>)> {
    let mut inputs = Vec::new();
    for k in [
        2, 3, 4, 5, 6, 7, 9, 12, 13, 127, 128, 129, 130, 131, 255, 256, 257, 258, 600,
    ] {
        inputs.push((format!("circle {k}"), circle(k, 3.0, 0.1, 5.9)));
        inputs.push((format!("wobbly {k}"), wobbly(k, k as u64)));
        // Normals turning by up to ±3 rad per vertex: many neighbours more
        // than 90° apart (the half angle's second branch).
        let mut sharp = wobbly(k, 1000 + k as u64);
        let mut angle = 0.0_f64;
        for (i, q) in sharp.iter_mut().enumerate() {
            angle += 3.0 * ((i as f64 * 1.7).sin());
            q.n = DVec2::from_angle(angle);
        }
        inputs.push((format!("sharp {k}"), sharp));
    }
    // Each block of edges (128 of them) in a series tier of its own, up and
    // down: a block first tries the last one's tier (see `block_chains`),
    // which here misses, takes more terms than needed, and meets exact ones.
    let mut tiers = wobbly(900, 5);
    let mut angle = 0.0_f64;
    for (i, q) in tiers.iter_mut().enumerate() {
        angle += [1e-5, 1e-2, 1e-5, 0.5, 1e-3, 3e-5, 2.0][(i / 128) % 7];
        q.n = DVec2::from_angle(angle);
    }
    inputs.push(("tiers by block".into(), tiers));
    let base = wobbly(300, 77);
    let mut parallel = base.clone();
    for q in &mut parallel {
        q.n = DVec2::new(0.6, 0.8);
    }
    inputs.push(("parallel normals".into(), parallel));
    let mut right = base.clone();
    for (i, q) in right.iter_mut().enumerate() {
        q.n = DVec2::from_angle(i as f64 * std::f64::consts::FRAC_PI_2);
    }
    inputs.push(("right angles".into(), right));
    let mut nearly = base.clone();
    for (i, q) in nearly.iter_mut().enumerate() {
        q.n = DVec2::from_angle(i as f64 * (std::f64::consts::PI - 1e-9));
    }
    inputs.push(("nearly opposite".into(), nearly));
    let mut coincident = base.clone();
    for i in (0..coincident.len()).step_by(3) {
        coincident[i].p = coincident[(i + 1) % 300].p;
    }
    inputs.push(("coincident points".into(), coincident));
    let mut collinear = base.clone();
    for (i, q) in collinear.iter_mut().enumerate() {
        q.p = DVec2::new(i as f64 * 0.5, -1.0);
    }
    inputs.push(("collinear points".into(), collinear));
    for at in [0, 1, 150, 298] {
        let mut opposite = base.clone();
        opposite[at + 1].n = -opposite[at].n;
        inputs.push((format!("opposite at {at}"), opposite));
    }
    inputs
        .into_iter()
        .map(|(name, q)| (name, validated(&q).unwrap()))
        .collect()
}

/// Whether two refined polygons are the same bit for bit (`-0.0 ≠ 0.0`).
fn same_bits(a: &[Pnp], b: &[Pnp]) -> bool {
    let bits = |q: &Pnp| [q.p.x, q.p.y, q.n.x, q.n.y].map(f64::to_bits);
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| bits(x) == bits(y))
}

/// Whether two refined polygons agree to `10⁻¹²` relative (issue 29: the
/// block kernels take small-angle series where the pair-by-pair levels take
/// half-angle chains): every point within `10⁻¹²` of the reference's
/// extent (at least 1) per coordinate, every normal within `10⁻¹²`.
fn close_pairs(a: &[Pnp], b: &[Pnp]) -> bool {
    let tol = 1e-12;
    let scale = b
        .iter()
        .fold(1.0_f64, |m, q| m.max(q.p.abs().max_element()));
    let worst = a.iter().zip(b).fold(0.0_f64, |m, (x, y)| {
        let p = (x.p - y.p).abs().max_element() / scale;
        m.max(p).max((x.n - y.n).abs().max_element())
    });
    if worst > tol || a.len() != b.len() {
        eprintln!("lengths {} {}, off by {worst:e}", a.len(), b.len());
    }
    a.len() == b.len() && worst <= tol
}

/// The block kernels (struct of arrays, vector loops) against the pair-by-
/// pair levels they replace (today's kernels, kept as the reference and the
/// rare-case path), bit for bit and error for error (and the 4-point
/// levels the public averages' to `10⁻¹²` relative), for every scheme and
/// degree, open and closed; and the blocks really run where no normals are
/// opposite.
#[test]
fn block_kernels_equal_the_pair_by_pair_levels_bit_for_bit() {
    fn check<A: LaneAverage>(name: &str, data: &[Pnp], closed: bool, linear: bool) {
        let opposite = name.starts_with("opposite");
        for m in 1..=crate::geom::MAX_M {
            let (mut fast, mut reference) = (Vec::new(), Vec::new());
            FALLBACKS.with(|n| n.set(0));
            let a = lane_riesenfeld_fused::<A>(data, closed, m, &mut fast);
            let fell_back = FALLBACKS.with(std::cell::Cell::get);
            let b = lane_riesenfeld_level::<A>(data, closed, m, &mut reference);
            let what = format!("{name} closed {closed} linear {linear} m {m}");
            assert_eq!(a, b, "{what}");
            if a.is_ok() {
                assert!(same_bits(&fast, &reference), "{what}");
            }
            let short = !closed && data.len() < m as usize + 4;
            let expected = (opposite && !linear) || short;
            assert_eq!(fell_back > 0, expected, "{what}: fallback");
        }
        let (mut fast, mut reference) = (Vec::new(), Vec::new());
        FALLBACKS.with(|n| n.set(0));
        let a = four_point_level::<A>(data, closed, &mut fast);
        let fell_back = FALLBACKS.with(std::cell::Cell::get);
        let b = four_point_pairs::<A>(data, closed, &mut reference);
        let what = format!("{name} closed {closed} linear {linear} 4-point");
        assert_eq!(a, b, "{what}");
        if a.is_ok() {
            assert!(same_bits(&fast, &reference), "{what}");
            assert!(
                close_pairs(&fast, &four_point_reference(data, closed, linear)),
                "{what}: public averages"
            );
        }
        assert_eq!(fell_back > 0, opposite && !linear, "{what}: fallback");
    }
    for (name, data) in block_inputs() {
        for closed in [false, true] {
            check::<Circle>(&name, &data, closed, false);
            check::<Linear>(&name, &data, closed, true);
        }
    }
}

/// Six levels of `refine` (block kernels, several threads on the long
/// levels) against six levels of the pair-by-pair reference levels, for
/// every by-level scheme, open and closed, on smooth and sharply turning
/// polygons: the same bits.
#[test]
fn refine_by_blocks_equals_the_reference_levels_over_six_levels() {
    let reference = |data: &[Pnp], closed: bool, scheme: Scheme| -> Vec<Pnp> {
        let mut cur = validated(data).unwrap();
        let mut next = Vec::new();
        for _ in 0..6 {
            match scheme {
                Scheme::Mlr {
                    m,
                    average: crate::geom::Average::Circle,
                } => {
                    lane_riesenfeld_level::<Circle>(&cur, closed, m, &mut next).unwrap();
                }
                Scheme::Mlr {
                    m,
                    average: crate::geom::Average::NormalConsistent,
                } => {
                    lane_riesenfeld_level::<NormalConsistent>(&cur, closed, m, &mut next).unwrap();
                }
                Scheme::Llr { m } => {
                    lane_riesenfeld_level::<Linear>(&cur, closed, m, &mut next).unwrap();
                }
                Scheme::M4pt {
                    average: crate::geom::Average::Circle,
                } => four_point_pairs::<Circle>(&cur, closed, &mut next).unwrap(),
                Scheme::M4pt {
                    average: crate::geom::Average::NormalConsistent,
                } => four_point_pairs::<NormalConsistent>(&cur, closed, &mut next).unwrap(),
                _ => four_point_pairs::<Linear>(&cur, closed, &mut next).unwrap(),
            }
            std::mem::swap(&mut cur, &mut next);
        }
        cur
    };
    let mut sharp = wobbly(1100, 5);
    for (i, q) in sharp.iter_mut().enumerate() {
        q.n = DVec2::from_angle(2.5 * (i as f64 * 0.9).sin());
    }
    for data in [wobbly(1100, 3), sharp] {
        for closed in [false, true] {
            for scheme in [
                Scheme::mlr(2),
                Scheme::mlr(3),
                Scheme::Llr { m: 3 },
                Scheme::mlr(6),
                Scheme::m4pt(),
                Scheme::L4pt,
                Scheme::mlr(1).with_average(crate::geom::Average::NormalConsistent),
                Scheme::mlr(2).with_average(crate::geom::Average::NormalConsistent),
                Scheme::mlr(3).with_average(crate::geom::Average::NormalConsistent),
                Scheme::m4pt().with_average(crate::geom::Average::NormalConsistent),
            ] {
                let Ok(fine) = refine(Polygon::new(&data, closed), scheme, 6).map(|r| r.pnps)
                else {
                    continue;
                };
                assert!(
                    same_bits(&fine, &reference(&data, closed, scheme)),
                    "{scheme} closed {closed}"
                );
            }
        }
    }
}

/// M4Pt/L4Pt and closed MLR/LLR go tile by tile (`four_point_tiles`,
/// `lane_riesenfeld_tiles`): every level count from 2 to 13 (from tiles of
/// many control edges to tiles of one), polygons open and closed, shorter
/// and longer than a tile and not a multiple of it, on one and two
/// threads, give bit for bit the pairs of one level after another (by
/// `four_point_level`, or the multi-pass `lane_riesenfeld_level`); and
/// opposite normals met inside a tile give the level-by-level error.
#[test]
fn tiles_equal_the_levels_one_by_one_bit_for_bit() {
    use crate::geom::Average as Avg;
    let one_by_one = |data: &[Pnp], closed: bool, scheme: Scheme, levels: u32| {
        let mut cur = validated(data).unwrap();
        let mut next = Vec::new();
        for level in 1..=levels {
            let made = match scheme {
                Scheme::L4pt => four_point_level::<Linear>(&cur, closed, &mut next),
                Scheme::M4pt {
                    average: Avg::NormalConsistent,
                } => four_point_level::<NormalConsistent>(&cur, closed, &mut next),
                Scheme::M4pt { .. } => four_point_level::<Circle>(&cur, closed, &mut next),
                Scheme::Llr { m } => lane_riesenfeld_level::<Linear>(&cur, closed, m, &mut next),
                Scheme::Mlr {
                    m,
                    average: Avg::NormalConsistent,
                } => lane_riesenfeld_level::<NormalConsistent>(&cur, closed, m, &mut next),
                Scheme::Mlr { m, .. } => {
                    lane_riesenfeld_level::<Circle>(&cur, closed, m, &mut next)
                }
                _ => unreachable!("{scheme}"),
            };
            if let Err((step, index)) = made {
                return Err((level, step, index));
            }
            std::mem::swap(&mut cur, &mut next);
        }
        Ok(cur)
    };
    let two = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    let schemes = [
        Scheme::m4pt(),
        Scheme::L4pt,
        Scheme::m4pt().with_average(Avg::NormalConsistent),
        Scheme::mlr(2),
        Scheme::mlr(3),
        Scheme::mlr(6),
        Scheme::mlr(7),
        Scheme::Llr { m: 3 },
        Scheme::mlr(3).with_average(Avg::NormalConsistent),
        Scheme::mlr(1).with_average(Avg::NormalConsistent),
    ];
    // The last two are long enough for two threads (one tile of one control
    // edge per thread's chunk, and tiles of 16).
    let shapes = [
        (3, 9),
        (4, 7),
        (5, 2),
        (37, 6),
        (300, 3),
        (70, 8),
        (10, 13),
        (1001, 7),
    ];
    let mut compared = 0;
    for (k, levels) in shapes {
        let data = wobbly(k, k as u64);
        for closed in [true, false] {
            for scheme in schemes {
                let Ok(want) = one_by_one(&data, closed, scheme, levels) else {
                    continue;
                };
                let case = format!("{scheme} {k} × {levels} closed {closed}");
                TILE_FALLBACKS.with(|n| n.set(0));
                let got = refine(Polygon::new(&data, closed), scheme, levels)
                    .unwrap()
                    .pnps;
                assert!(same_bits(&got, &want), "{case}");
                // The tiles made it, open or closed, but for an open
                // Lane–Riesenfeld polygon too short for the blocks.
                let short = !closed && scheme.degree().is_some_and(|m| k < m as usize + 4);
                assert_eq!(
                    TILE_FALLBACKS.with(|n| n.get()),
                    usize::from(short),
                    "{case}"
                );
                let threaded = two
                    .install(|| refine(Polygon::new(&data, closed), scheme, levels))
                    .unwrap()
                    .pnps;
                assert!(same_bits(&threaded, &want), "{case}, threaded");
                compared += 1;
            }
        }
    }
    // (A shape whose normals turn a half turn somewhere is passed over.)
    assert!(compared >= 130, "{compared} of 160 compared");
    // Opposite normals across edge 200 → 201, inside the first tile (of
    // 256 control edges at four levels), not at its ends.
    let mut sharp = wobbly(400, 9);
    sharp[201].n = -sharp[200].n;
    for closed in [true, false] {
        for scheme in schemes {
            let want = one_by_one(&sharp, closed, scheme, 4);
            assert!(
                want.is_err() || scheme != Scheme::m4pt(),
                "{scheme}: no error"
            );
            let got = refine(Polygon::new(&sharp, closed), scheme, 4).map(|r| r.pnps);
            match (got, want) {
                (Ok(got), Ok(want)) => assert!(same_bits(&got, &want), "{scheme}"),
                (Err(GeomError::RefineOppositeNormals { level, step, index }), Err(want))
                | (Err(GeomError::RefineNormalConsistent { level, step, index }), Err(want)) => {
                    assert_eq!((level, step, index), want, "{scheme}")
                }
                (got, want) => panic!("{scheme}: {got:?} against {want:?}"),
            }
        }
    }
}

/// A refinement's result is allocated once, at its length: the tiles
/// reserve no more room than `refine_into_core` did (one pair more made the
/// whole result move to a new allocation at every call: 5,000 page faults
/// at 10,000 × 6 and 5× the time, seen in the benchmarks).
#[test]
fn the_result_is_allocated_once_at_its_length() {
    let data = wobbly(300, 2);
    for scheme in [
        Scheme::m4pt(),
        Scheme::L4pt,
        Scheme::mlr(3),
        Scheme::Llr { m: 2 },
    ] {
        for closed in [true, false] {
            let Ok(fine) = refine(Polygon::new(&data, closed), scheme, 5).map(|r| r.pnps) else {
                continue;
            };
            assert_eq!(fine.capacity(), fine.len(), "{scheme} closed {closed}");
        }
    }
}

/// `refine_into` gives `refine`'s pairs bit for bit and its errors, for
/// every scheme, open and closed, at every level count, with one pair of
/// buffers reused throughout (so each call starts from what the one before
/// left: longer or shorter levels, another scheme, an error); on an error
/// the output is empty.
#[test]
fn refine_into_reuses_its_buffers_and_gives_refines_pairs() {
    let mut opposite = wobbly(9, 4);
    opposite[5].n = -opposite[4].n;
    let inputs = [
        wobbly(9, 1),
        circle(14, 2.0, 0.0, 5.0),
        opposite,
        wobbly(1, 2),
    ];
    let schemes = [
        Scheme::mlr(1),
        Scheme::mlr(3),
        Scheme::Llr { m: 2 },
        Scheme::m4pt(),
        Scheme::L4pt,
        Scheme::Ds4pt,
        Scheme::Conic,
        Scheme::mlr(0),
    ];
    let mut buffers = RefineBuffers::default();
    let mut out = Refined {
        pnps: wobbly(3, 9),
        corners: Vec::new(),
    };
    for levels in [3, 0, 4, 1, 2] {
        for data in &inputs {
            for scheme in schemes {
                for closed in [true, false] {
                    let what = format!("{scheme} closed {closed} levels {levels}");
                    let polygon = Polygon::new(data, closed);
                    let got = refine_into(polygon, scheme, levels, &mut buffers, &mut out);
                    match refine(polygon, scheme, levels) {
                        Ok(expected) => {
                            assert_eq!(got, Ok(()), "{what}");
                            assert!(same_bits(&out.pnps, &expected.pnps), "{what}");
                            assert!(out.corners.is_empty(), "{what}");
                            let len = refined_len(polygon, scheme, levels);
                            assert_eq!(out.pnps.len(), len, "{what}");
                        }
                        Err(e) => {
                            assert_eq!(got, Err(e), "{what}");
                            assert!(out.pnps.is_empty(), "{what}");
                        }
                    }
                }
            }
        }
    }
}

/// A kept result at least as long as the refinement, with room for its
/// last pair, is written over in place where the tiles go on threads, by
/// the m = 1 sampling and by Dodgson–Sabin's normals (no pair of what it
/// held survives; it is cut to the refinement's length and not moved), and
/// a shorter one is refilled:
/// `refine`'s pairs bit for bit, closed and open, on one thread and on two,
/// with many tiles and levels long enough for the threads (67,200 pairs).
#[test]
fn a_kept_result_is_written_over_in_place_bit_for_bit() {
    use crate::geom::Average as Avg;
    let data = wobbly(2100, 5);
    let stale = Pnp {
        p: DVec2::NAN,
        n: DVec2::new(f64::NAN, 1.0),
    };
    let pools = [1, 2].map(|threads| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
    });
    for scheme in [
        Scheme::m4pt(),
        Scheme::L4pt,
        Scheme::mlr(3),
        Scheme::Llr { m: 2 },
        Scheme::mlr(1).with_average(Avg::NormalConsistent),
        // The m = 1 sampling, in place and on the threads too.
        Scheme::mlr(1),
        Scheme::Llr { m: 1 },
        // Dodgson–Sabin's normals, written over in place.
        Scheme::Ds4pt,
    ] {
        for closed in [true, false] {
            let polygon = Polygon::new(&data, closed);
            let expected = refine(polygon, scheme, 5).unwrap().pnps;
            let len = expected.len();
            for pool in &pools {
                // Longer than the result, exactly its length, shorter.
                for kept in [len + 7, len, len / 3] {
                    let what = format!(
                        "{scheme} closed {closed} threads {} kept {kept} of {len}",
                        pool.current_num_threads()
                    );
                    let mut out = Refined {
                        pnps: vec![stale; kept],
                        corners: Vec::new(),
                    };
                    let mut buffers = RefineBuffers::default();
                    let (got, fallbacks) = pool.install(|| {
                        TILE_FALLBACKS.with(|n| n.set(0));
                        let got = refine_into(polygon, scheme, 5, &mut buffers, &mut out);
                        (got, TILE_FALLBACKS.with(std::cell::Cell::get))
                    });
                    assert_eq!(got, Ok(()), "{what}");
                    assert_eq!(fallbacks, 0, "{what}: the tiles made it");
                    assert!(same_bits(&out.pnps, &expected), "{what}");
                    if kept > len {
                        assert_eq!(out.pnps.capacity(), kept, "{what}: not moved");
                    }
                }
            }
        }
    }
    // Opposite normals on two edges that different threads take: the
    // error names the first, as `refine`'s does (the linear average takes
    // the first pair's normal there, and makes no error).
    let mut opposite = data.clone();
    opposite[1501].n = -opposite[1500].n;
    opposite[401].n = -opposite[400].n;
    for scheme in [Scheme::mlr(1), Scheme::mlr(3), Scheme::m4pt()] {
        let polygon = Polygon::new(&opposite, true);
        let Err(expected) = refine(polygon, scheme, 5) else {
            panic!("{scheme}: opposite normals refined");
        };
        let mut out = Refined {
            pnps: vec![stale; data.len() << 5],
            corners: Vec::new(),
        };
        let got = pools[1]
            .install(|| refine_into(polygon, scheme, 5, &mut RefineBuffers::default(), &mut out));
        assert_eq!(got, Err(expected), "{scheme}");
        assert!(out.pnps.is_empty(), "{scheme}");
    }
}

/// The block kernels' small-angle series (issue 29) with 2, 3 and 6 terms
/// against the public averages (the half-angle chains of `circle_average`,
/// `linear_average`): `⊙_{−⅛}` to `4·10⁻¹⁶` relative (a few
/// units in the last place) on angles up to each series' bound, each way
/// round, at many orientations; and the series decline (flag
/// [`SERIES_MISS`](super::kernels::SERIES_MISS)) just beyond it, on obtuse
/// and opposite normals and on non-finite ones.
#[test]
fn small_angle_series_equal_the_exact_averages() {
    check::<2>();
    check::<3>();
    check::<6>();
    fn check<const T: usize>() {
        use super::kernels::{SERIES_MISS, series_max};
        use crate::geom::{circle_average, linear_average};
        let lane = |q: &Pnp| [q.p.x, q.p.y, q.n.x, q.n.y];
        let close = |got: [f64; 4], want: Pnp, scale: f64| {
            let d = [
                (got[0] - want.p.x) / scale,
                (got[1] - want.p.y) / scale,
                got[2] - want.n.x,
                got[3] - want.n.y,
            ];
            let worst = d.iter().fold(0.0_f64, |m, e| m.max(e.abs()));
            if worst > 4e-16 {
                eprintln!("{T} terms: off by {worst:e}: {got:?} {want:?}");
            }
            worst <= 4e-16
        };
        // σ with sin²(σ/2) = series_max(T), the widest angle the series take.
        let widest = 2.0 * series_max(T).sqrt().asin();
        for i in 0..=200 {
            let sigma = widest * (i as f64 / 100.0 - 1.0) * (1.0 - 1e-6);
            for k in 0..7 {
                let alpha = 0.9 * k as f64;
                let a = Pnp {
                    p: DVec2::new(1.5, -0.5),
                    n: DVec2::from_angle(alpha),
                };
                let b = Pnp {
                    p: DVec2::new(-2.0, 3.0),
                    n: DVec2::from_angle(alpha + sigma),
                };
                let scale = 4.0;
                for (a, b) in [(a, b), (b, a)] {
                    let what = format!("{T} terms σ {sigma} α {alpha}");
                    let chain = |c: (super::kernels::ChainLane, u64)| {
                        assert_eq!(c.1, 0, "{what}");
                        c.0
                    };
                    let (an, bn) = (a.n, b.n);
                    let c = chain(Circle::chain_lane_series::<T>(an.x, an.y, bn.x, bn.y));
                    let forward = Circle::forward_lane(lane(&a), lane(&b), &c);
                    let backward = Circle::backward_lane(lane(&a), lane(&b), &c);
                    let want = circle_average(a, b, -0.125).unwrap();
                    assert!(close(forward, want, scale), "{what}");
                    let want = circle_average(b, a, -0.125).unwrap();
                    assert!(close(backward, want, scale), "{what}");
                    let c = chain(Linear::chain_lane_series::<T>(an.x, an.y, bn.x, bn.y));
                    let forward = Linear::forward_lane(lane(&a), lane(&b), &c);
                    let backward = Linear::backward_lane(lane(&a), lane(&b), &c);
                    assert!(close(forward, linear_average(a, b, -0.125), scale));
                    assert!(close(backward, linear_average(b, a, -0.125), scale));
                }
            }
        }
        // Beyond the bound, obtuse, opposite or not finite: declined.
        for n in [
            DVec2::from_angle(widest * (1.0 + 1e-6)),
            DVec2::from_angle(-widest * (1.0 + 1e-6)),
            DVec2::from_angle(2.0),
            DVec2::new(-1.0, 0.0),
            DVec2::new(f64::NAN, 0.0),
        ] {
            let miss = |f: u64| f == SERIES_MISS;
            assert!(miss(Circle::chain_lane_series::<T>(1.0, 0.0, n.x, n.y).1));
            assert!(miss(Linear::chain_lane_series::<T>(1.0, 0.0, n.x, n.y).1));
        }
    }
}

/// One MLR/LLR level from the public averages (`circle_average`,
/// `linear_average` at `ω = ½`, the exact half-angle chains): today's
/// arithmetic, the reference for the kernels' small-angle series.
fn lane_riesenfeld_reference(src: &[Pnp], closed: bool, m: u32, linear: bool) -> Vec<Pnp> {
    use crate::geom::{circle_average, linear_average};
    let half = |a: Pnp, b: Pnp| {
        if linear {
            linear_average(a, b, 0.5)
        } else {
            circle_average(a, b, 0.5).unwrap()
        }
    };
    let n = src.len();
    let edges = if closed { n } else { n - 1 };
    let mut out = Vec::new();
    for i in 0..edges {
        out.push(src[i]);
        out.push(half(src[i], src[(i + 1) % n]));
    }
    if !closed {
        out.push(src[n - 1]);
    }
    for _ in 1..m {
        let len = out.len();
        if closed {
            out = (0..len).map(|i| half(out[i], out[(i + 1) % len])).collect();
        } else {
            let mut next = vec![out[0]];
            next.extend((1..len).map(|i| half(out[i - 1], out[i])));
            next.push(out[len - 1]);
            out = next;
        }
    }
    out
}

/// Six levels of `refine` (the block kernels with their small-angle series,
/// several threads on the long levels) against six levels made from the
/// public averages (today's exact half-angle chains), for MLR/LLR m = 2, 3,
/// 5 and M4Pt/L4Pt, open and closed, on smooth, wobbly, sharply turning and
/// degenerate polygons (parallel normals, right angles, nearly opposite
/// normals, coincident and collinear points): the same to `10⁻¹²`
/// relative (issue 29), or the same error.
#[test]
fn refine_equals_the_public_averages_to_1e_12_over_six_levels() {
    let mut inputs: Vec<(String, Vec<Pnp>)> = block_inputs()
        .into_iter()
        .filter(|(name, q)| q.len() >= 5 && q.len() <= 300 && !name.starts_with("opposite"))
        .collect();
    inputs.push(("long".into(), validated(&wobbly(1100, 3)).unwrap()));
    for (name, data) in &inputs {
        for closed in [false, true] {
            for scheme in [
                Scheme::mlr(2),
                Scheme::mlr(3),
                Scheme::Llr { m: 3 },
                Scheme::mlr(5),
                Scheme::m4pt(),
                Scheme::L4pt,
            ] {
                let levels = if data.len() > 600 { 4 } else { 6 };
                let got = refine(Polygon::new(data, closed), scheme, levels).map(|r| r.pnps);
                // As refine normalises its input (again: a normal's last bit
                // can move, which m = 5 grows by about 1.5⁵ per level).
                let mut cur = validated(data).unwrap();
                let mut want = Ok(());
                for _ in 0..levels {
                    let step = std::panic::catch_unwind(|| match scheme {
                        Scheme::Mlr { m, .. } => lane_riesenfeld_reference(&cur, closed, m, false),
                        Scheme::Llr { m } => lane_riesenfeld_reference(&cur, closed, m, true),
                        Scheme::M4pt { .. } => four_point_reference(&cur, closed, false),
                        _ => four_point_reference(&cur, closed, true),
                    });
                    match step {
                        Ok(next) => cur = next,
                        Err(_) => {
                            want = Err(());
                            break;
                        }
                    }
                }
                let what = format!("{name} closed {closed} {scheme}");
                match (got, want) {
                    (Ok(got), Ok(())) => assert!(close_pairs(&got, &cur), "{what}"),
                    (got, want) => assert_eq!(got.is_ok(), want.is_ok(), "{what}"),
                }
            }
        }
    }
}

/// `⊙_½` by blocks in explicit vectors (eight pairs at once with AVX-512,
/// four with AVX2) gives the bits of the pair-by-pair average
/// (`Average::half`), for every instruction set this processor has, on
/// lengths that leave every remainder, with narrow, obtuse and nearly
/// opposite normals, and flags the opposite ones.
#[test]
fn explicit_vector_halves_equal_the_pair_by_pair_half_bit_for_bit() {
    use super::kernels::{Lanes, half_into};
    struct Halves<'a, A> {
        a: &'a Lanes,
        b: &'a Lanes,
        out: &'a mut Lanes,
        average: std::marker::PhantomData<A>,
    }
    impl<A: LaneAverage> pulp::WithSimd for Halves<'_, A> {
        type Output = bool;
        fn with_simd<S: pulp::Simd>(self, simd: S) -> bool {
            let len = self.a.len();
            half_into::<S, A>(simd, self.a.view(0, len), self.b.view(0, len), self.out)
        }
    }
    fn check<A: LaneAverage>(name: &str) {
        let mut archs = vec![("scalar", pulp::Arch::Scalar)];
        #[cfg(target_arch = "x86_64")]
        {
            if let Some(v3) = pulp::x86::V3::try_new() {
                archs.push(("AVX2", pulp::Arch::V3(v3)));
            }
            if let Some(v4) = pulp::x86::V4::try_new() {
                archs.push(("AVX-512", pulp::Arch::V4(v4)));
            }
        }
        let data = wobbly(40, 17);
        for len in 0..=21 {
            for spread in [0.01, 1.0, 2.9, std::f64::consts::PI - 1e-5] {
                let (mut a, mut b) = (Lanes::default(), Lanes::default());
                for i in 0..len {
                    let p = data[i];
                    let mut q = data[i + 1];
                    // Normals up to `spread` apart, some nearly opposite.
                    q.n = DVec2::from_angle(spread * ((i as f64) * 0.7).sin()).rotate(p.n);
                    if spread > 3.0 && i % 7 == 3 {
                        q.n = -p.n;
                    }
                    a.extend_from(&[p]);
                    b.extend_from(&[q]);
                }
                for (arch_name, arch) in &archs {
                    let mut out = Lanes::default();
                    let opposite = arch.dispatch(Halves::<A> {
                        a: &a,
                        b: &b,
                        out: &mut out,
                        average: std::marker::PhantomData,
                    });
                    let what = format!("{name} {arch_name} len {len} spread {spread}");
                    let mut expected_opposite = false;
                    for i in 0..len {
                        match A::half(&a.pair(i), &b.pair(i)) {
                            Some(q) => assert!(
                                same_bits(&[out.pair(i)], &[q]),
                                "{what} pair {i}: {:?} vs {q:?}",
                                out.pair(i)
                            ),
                            None => expected_opposite = true,
                        }
                    }
                    assert_eq!(opposite, expected_opposite, "{what}");
                }
            }
        }
    }
    check::<Circle>("circle");
    check::<Linear>("linear");
    check::<NormalConsistent>("normal-consistent");
}

/// `LaneAverage::half_simd` and `eighths_simd`, vector by vector, against
/// the lane functions they stand for (`half_lane`, `backward_lane`,
/// `forward_lane`), bit for bit, for every instruction set this processor
/// has: the circle and linear averages' own vector forms, and the default,
/// lane by lane, that the normal-consistent average has.
#[test]
fn vector_averages_equal_their_lane_functions_bit_for_bit() {
    use super::kernels::ChainLane;
    struct Check<A>(std::marker::PhantomData<A>);
    impl<A: LaneAverage> pulp::WithSimd for Check<A> {
        type Output = ();
        fn with_simd<S: pulp::Simd>(self, simd: S) {
            let lanes = S::F64_LANES;
            let data = wobbly(4 * lanes + 4, 29);
            // Coordinate `k` of the pairs `from … from + lanes − 1`.
            let vector = |k: usize, from: usize, spin: f64| {
                let v: Vec<f64> = (from..from + lanes)
                    .map(|i| {
                        let q = data[i];
                        let n = DVec2::from_angle(spin * (i as f64)).rotate(q.n);
                        [q.p.x, q.p.y, n.x, n.y][k]
                    })
                    .collect();
                S::as_simd_f64s(&v).0[0]
            };
            let pairs = |from: usize, spin: f64| [0, 1, 2, 3].map(|k| vector(k, from, spin));
            let lane = |v: &[S::f64s; 4], l: usize| {
                v.map(|x| pulp::bytemuck::cast_slice::<S::f64s, f64>(&[x])[l])
            };
            for spin in [0.0, 0.3, 1.7] {
                let (a, b) = (pairs(0, spin), pairs(lanes, -spin));
                let (q, _, _) = A::half_simd::<S, true>(simd, a, b);
                for l in 0..lanes {
                    let (want, _) = A::half_lane::<true>(lane(&a, l), lane(&b, l));
                    let got = lane(&q, l);
                    assert_eq!(
                        got.map(f64::to_bits),
                        want.map(f64::to_bits),
                        "half lane {l}"
                    );
                }
                // Chains of made-up but finite values: the averages'
                // arithmetic is checked, not the chains'.
                let chain = |from: usize| {
                    let c = pairs(from, spin);
                    [c[0], c[1], c[2], c[3]]
                };
                let (c, fc) = (chain(2 * lanes), chain(3 * lanes));
                let (fa, fb) = (pairs(lanes, spin), pairs(0, spin));
                let (left, right) = A::eighths_simd(simd, (a, b, c), (fa, fb, fc));
                let chain_lane = |c: &[S::f64s; 4], l: usize| {
                    let v = c.map(|x| pulp::bytemuck::cast_slice::<S::f64s, f64>(&[x])[l]);
                    ChainLane {
                        cx: v[0],
                        cy: v[1],
                        nrx: v[2],
                        nry: v[3],
                    }
                };
                for l in 0..lanes {
                    let want = A::backward_lane(lane(&a, l), lane(&b, l), &chain_lane(&c, l));
                    assert_eq!(lane(&left, l).map(f64::to_bits), want.map(f64::to_bits));
                    let want = A::forward_lane(lane(&fa, l), lane(&fb, l), &chain_lane(&fc, l));
                    assert_eq!(lane(&right, l).map(f64::to_bits), want.map(f64::to_bits));
                }
            }
        }
    }
    fn check<A: LaneAverage>() {
        pulp::Arch::Scalar.dispatch(Check::<A>(std::marker::PhantomData));
        #[cfg(target_arch = "x86_64")]
        {
            if let Some(v3) = pulp::x86::V3::try_new() {
                pulp::Arch::V3(v3).dispatch(Check::<A>(std::marker::PhantomData));
            }
            if let Some(v4) = pulp::x86::V4::try_new() {
                pulp::Arch::V4(v4).dispatch(Check::<A>(std::marker::PhantomData));
            }
        }
    }
    check::<Circle>();
    check::<Linear>();
    check::<NormalConsistent>();
}

/// The last level's pairs reach the result in order, `even[0], odd[0],
/// even[1], …`, whatever the length and the lanes' offsets: the vector
/// paths (sixteen pairs at a time with AVX-512, eight with AVX2) and their
/// remainders, through a vector (appended to) and a slice (written at).
#[test]
fn interleaving_puts_every_pair_in_its_place() {
    // Every number of the lanes distinct: pair `k` of `lanes(base)` holds
    // `base + 4k + c` in coordinate `c`.
    let lanes = |base: f64, len: usize| {
        let mut l = Lanes::default();
        let pairs: Vec<Pnp> = (0..len)
            .map(|k| {
                let v = |c: usize| base + (4 * k + c) as f64;
                Pnp {
                    p: DVec2::new(v(0), v(1)),
                    n: DVec2::new(v(2), v(3)),
                }
            })
            .collect();
        l.extend_from(&pairs);
        (l, pairs)
    };
    for count in 0..75 {
        for skip in [0, 1, 3] {
            let (even, e) = lanes(0.0, count / 2 + count % 2 + skip);
            let (odd, o) = lanes(1e6, count / 2 + skip);
            let expected: Vec<Pnp> = (0..count)
                .map(|i| {
                    if i % 2 == 0 {
                        e[skip + i / 2]
                    } else {
                        o[skip + i / 2]
                    }
                })
                .collect();
            let (ev, ov) = (even.view(0, even.len()), odd.view(0, odd.len()));
            let (ev, ov) = (ev.skip(skip), ov.skip(skip));
            // Appended after three pairs already there, which stay.
            let (mut appended, mut gather) = (vec![NO_PAIR_FOR_TESTS; 3], Gather::default());
            let mut sink = Sink::append_to(&mut appended, &mut gather);
            sink.put(ev, ov, 3, count);
            sink.flush();
            assert_eq!(
                appended[3..],
                expected[..],
                "appended, {count} pairs, lanes from {skip}"
            );
            assert!(appended[..3].iter().all(|q| *q == NO_PAIR_FOR_TESTS));
            let mut slice = vec![NO_PAIR_FOR_TESTS; count + 5];
            Sink::Slice(&mut slice).put(ev, ov, 5, count);
            assert_eq!(
                slice[5..],
                expected[..],
                "at 5, {count} pairs, lanes from {skip}"
            );
            assert!(slice[..5].iter().all(|q| *q == NO_PAIR_FOR_TESTS));
        }
    }
}

/// An appending sink gathers its pairs and appends them in the order they
/// were put, over many gathers' worth, with pairs put as they are in
/// between, and with a gather left holding pairs by a sink before it (a
/// refinement given up halfway): what the vector had stays, the block
/// grows past [`GATHER_PAIRS`] only for a longer put, and nothing is
/// appended twice or lost.
#[test]
fn appending_keeps_the_order_across_gathers() {
    let pair = |k: usize| Pnp {
        p: DVec2::new(k as f64, 0.5),
        n: DVec2::new(-(k as f64), 0.25),
    };
    // The even and odd pairs of `count` pairs from `from` on.
    let lanes = |from: usize, count: usize| {
        let (mut even, mut odd) = (Lanes::default(), Lanes::default());
        let e: Vec<Pnp> = (from..from + count).step_by(2).map(pair).collect();
        let o: Vec<Pnp> = (from + 1..from + count).step_by(2).map(pair).collect();
        even.extend_from(&e);
        odd.extend_from(&o);
        (even, odd)
    };
    let mut gather = Gather::default();
    // Left holding pairs by a sink given up before it flushed.
    let mut lost = Vec::new();
    let (even, odd) = lanes(1_000_000, 100);
    Sink::append_to(&mut lost, &mut gather).put(
        even.view(0, even.x.len()),
        odd.view(0, odd.x.len()),
        0,
        100,
    );
    let mut out = vec![pair(usize::MAX)];
    let mut sink = Sink::append_to(&mut out, &mut gather);
    let mut next = 0;
    for (k, count) in [256, 300, 2, 0, 4096, 8192, 8190, 6, 1000, 256, 8300]
        .into_iter()
        .enumerate()
    {
        if k % 4 == 3 {
            let pairs: Vec<Pnp> = (next..next + 5).map(pair).collect();
            sink.put_pairs(&pairs, 0);
            next += 5;
        }
        let (even, odd) = lanes(next, count);
        sink.put(
            even.view(0, even.x.len()),
            odd.view(0, odd.x.len()),
            0,
            count,
        );
        next += count;
    }
    sink.flush();
    assert!(lost.is_empty());
    assert_eq!(out.len(), 1 + next);
    assert_eq!(out[0], pair(usize::MAX));
    for (k, q) in out[1..].iter().enumerate() {
        assert_eq!(*q, pair(k), "pair {k}");
    }
    // Room for the cap, or for the longest put alone.
    assert!(gather.held() <= GATHER_PAIRS.max(8300), "{}", gather.held());
}

/// A pair no lane holds.
const NO_PAIR_FOR_TESTS: Pnp = Pnp {
    p: DVec2::new(-1.0, -1.0),
    n: DVec2::new(-1.0, -1.0),
};
