//! The rivals of the paper's schemes (issue 31): Yang's point-normal schemes
//! `yang-lr` and `yang-4pt`. Circle reproduction, invariance under turns and
//! moves, the same smoothness verdict as the linear twins (Yang's claim),
//! and one step of each rule against values worked out by hand.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::f64::consts::FRAC_1_SQRT_2;

use pnp_sketch::geom::analysis::{Continuity, analyze};
use pnp_sketch::geom::{
    DVec2, GeomError, MAX_M, Pnp, Polygon, Scheme, refine, yang_average, yang_edge_construction,
};

#[path = "common/polygons.rs"]
mod polygons;
use polygons::{CENTRE, RADIUS, circle_pairs, convex_9gon, wobbly};

/// Every Yang scheme: Yang-LR at each `m` of its range and Yang-4Pt.
fn yang_schemes() -> Vec<Scheme> {
    let mut all: Vec<Scheme> = (1..=MAX_M).map(|m| Scheme::YangLr { m }).collect();
    all.push(Scheme::Yang4pt);
    all
}

fn pair(x: f64, y: f64, nx: f64, ny: f64) -> Pnp {
    Pnp::new(DVec2::new(x, y), DVec2::new(nx, ny)).unwrap()
}

/// Pairs sampled from a circle with its normals stay on it with its normals
/// at every level, open and closed, to 1e-12.
#[test]
fn yang_schemes_reproduce_circles_at_every_level() {
    let data = circle_pairs();
    for scheme in yang_schemes() {
        for closed in [false, true] {
            for levels in 1..=5 {
                let fine = refine(Polygon::new(&data, closed), scheme, levels)
                    .unwrap()
                    .pnps;
                for (i, q) in fine.iter().enumerate() {
                    let r = q.p - CENTRE;
                    assert!(
                        (r.length() - RADIUS).abs() < 1e-12,
                        "{scheme} closed={closed} level {levels} pair {i}: off by {}",
                        r.length() - RADIUS
                    );
                    assert!(
                        (q.n - r / RADIUS).length() < 1e-12,
                        "{scheme} closed={closed} level {levels} pair {i}: normal {:?}",
                        q.n
                    );
                }
            }
        }
    }
}

/// Turning the input by 0.83 rad and moving it by (3, −2) turns and moves
/// the output, to 1e-12, open and closed, at 4 levels.
#[test]
fn yang_schemes_turn_and_move_with_their_input() {
    let data = wobbly();
    let turn = DVec2::from_angle(0.83);
    let shift = DVec2::new(3.0, -2.0);
    let moved: Vec<Pnp> = data
        .iter()
        .map(|q| Pnp {
            p: turn.rotate(q.p) + shift,
            n: turn.rotate(q.n),
        })
        .collect();
    for scheme in yang_schemes() {
        for closed in [false, true] {
            let a = refine(Polygon::new(&data, closed), scheme, 4).unwrap().pnps;
            let b = refine(Polygon::new(&moved, closed), scheme, 4)
                .unwrap()
                .pnps;
            assert_eq!(a.len(), b.len());
            for (i, (x, y)) in a.iter().zip(&b).enumerate() {
                let want = turn.rotate(x.p) + shift;
                assert!(
                    (y.p - want).length() < 1e-12,
                    "{scheme} closed={closed} pair {i}"
                );
                assert!(
                    (y.n - turn.rotate(x.n)).length() < 1e-12,
                    "{scheme} closed={closed} pair {i}"
                );
            }
        }
    }
}

/// With every normal the same, every arc is a straight segment across to the
/// new normal's line, so the Yang schemes give their linear twins' points
/// exactly (to rounding), ends included: the masks are the twins'.
#[test]
fn with_equal_normals_yang_gives_the_linear_twins_points() {
    let data: Vec<Pnp> = wobbly()
        .iter()
        .map(|q| Pnp {
            p: q.p,
            n: DVec2::Y,
        })
        .collect();
    for (yang, twin) in (1..=MAX_M)
        .map(|m| (Scheme::YangLr { m }, Scheme::Llr { m }))
        .chain([(Scheme::Yang4pt, Scheme::L4pt)])
    {
        for closed in [false, true] {
            for n in [2, 3, 4, 9] {
                let data = &data[..n];
                let a = refine(Polygon::new(data, closed), yang, 3).unwrap().pnps;
                let b = refine(Polygon::new(data, closed), twin, 3).unwrap().pnps;
                assert_eq!(a.len(), b.len(), "{yang} n={n} closed={closed}");
                for (i, (x, y)) in a.iter().zip(&b).enumerate() {
                    assert!(
                        (x.p - y.p).length() < 1e-12,
                        "{yang} n={n} closed={closed} pair {i}: {:?} vs {:?}",
                        x.p,
                        y.p
                    );
                    assert!((x.n - DVec2::Y).length() < 1e-15);
                }
            }
        }
    }
}

/// The verdict and mean rate of `scheme` on the closed `control`, levels 0–9.
fn verdict(control: &[Pnp], scheme: Scheme) -> (Continuity, Option<f64>) {
    let a = analyze(Polygon::new(control, true), scheme, 9).unwrap();
    let s = a.smoothness.unwrap();
    (s.verdict, s.mean_rate)
}

/// Yang's claim: a PN scheme has the smoothness of the linear scheme it
/// comes from. On random convex 9-gons with naive normals (levels 0–9, the
/// verdict of the last two levels' curvature-jump rates), Yang-LR m=3 is G2
/// like the cubic B-spline on all eight, and Yang-4Pt is G1 like L4Pt on
/// seven. Seed 4's polygon (short edges beside long, where M4Pt also fails:
/// `geom_smoothness.rs`) is the exception: Yang-4Pt's jumps grow there
/// (rate about −2.4, G0) while L4Pt stays G1.
#[test]
fn yang_schemes_get_their_linear_twins_smoothness() {
    for seed in 0..8 {
        let control = convex_9gon(seed);
        for (yang, twin, want) in [
            (
                Scheme::YangLr { m: 3 },
                Scheme::Llr { m: 3 },
                Continuity::G2,
            ),
            (Scheme::Yang4pt, Scheme::L4pt, Continuity::G1),
        ] {
            let (got, rate) = verdict(&control, yang);
            let (twin_got, twin_rate) = verdict(&control, twin);
            assert_eq!(twin_got, want, "seed {seed} {twin}: rate {twin_rate:?}");
            if seed == 4 && yang == Scheme::Yang4pt {
                assert_eq!(got, Continuity::G0, "seed 4 {yang}: rate {rate:?}");
                assert!(rate.unwrap() < -1.0, "seed 4 {yang}: rate {rate:?}");
            } else {
                assert_eq!(got, want, "seed {seed} {yang}: rate {rate:?}");
            }
        }
    }
}

/// One Yang-LR m=1 step: the new pair between `a = ((−1, 0), (0, 1))` and
/// `b = ((1, 0), (1, 0))`, weights ½ and ½. By hand:
///
/// ```text
/// Q = (0, 0),  N = (½, ½),  n* = (1, 1)/√2
/// a: d = (−1, 0) × n* = −1/√2,  s = (0, 1) × n* = −1/√2,  c = 1/√2
///    r = d/s = 1: centre (−1, −1), end (−1, −1) + n*,
///    t_a = (end − Q) · n* = −√2 + 1
/// b: d = (1, 0) × n* = 1/√2,  s = (1, 0) × n* = 1/√2,  c = 1/√2
///    r = 1: centre (0, 0), end n*,  t_b = 1
/// Σ w t = ½(1 − √2) + ½ = 1 − √2/2
/// new p = (1 − √2/2) n* = (1/√2 − ½)(1, 1),   new n = (1, 1)/√2
/// ```
#[test]
fn one_yang_lr_step_by_hand() {
    let a = pair(-1.0, 0.0, 0.0, 1.0);
    let b = pair(1.0, 0.0, 1.0, 0.0);
    let fine = refine(Polygon::new(&[a, b], false), Scheme::YangLr { m: 1 }, 1)
        .unwrap()
        .pnps;
    assert_eq!(fine.len(), 3);
    assert_eq!((fine[0], fine[2]), (a, b));
    let v = FRAC_1_SQRT_2 - 0.5;
    assert!(
        (fine[1].p - DVec2::new(v, v)).length() < 1e-15,
        "{:?}",
        fine[1]
    );
    assert!((fine[1].n - DVec2::splat(FRAC_1_SQRT_2)).length() < 1e-15);
    // The construction's arcs, as the average view shows them.
    let c = yang_average(&[(0.5, a), (0.5, b)]).unwrap();
    assert!((c.arcs[0].radius.unwrap() - 1.0).abs() < 1e-15);
    assert!((c.arcs[0].offset - (1.0 - 2.0_f64.sqrt())).abs() < 1e-15);
    assert!((c.arcs[1].end - DVec2::splat(FRAC_1_SQRT_2)).length() < 1e-15);
}

/// One Yang-4Pt step: the new pair between `P₁ = (−1, 0)` and `P₂ = (1, 0)`
/// (normals `(0, 1)`), with `P₀ = (−3, 0)`, normal `(−0.6, 0.8)`, and
/// `P₃ = (3, 0)`, normal `(0.6, 0.8)`; weights `(−1, 9, 9, −1)/16`. By hand:
///
/// ```text
/// Q = (0, 0),  N = −(1/16)(0, 1.6) + (9/16)(0, 2) = (0, 1.025),  n* = (0, 1)
/// P₁, P₂: s = 0 (normal n*): t = (P − Q) · n* = 0
/// P₃: d = (3, 0) × (0, 1) = 3,  s = (0.6, 0.8) × (0, 1) = 0.6,  c = 0.8
///     r = d/s = 5: centre (3, 0) − 5 (0.6, 0.8) = (0, −4), end (0, 1), t = 1
/// P₀: the mirror image, t = 1
/// Σ w t = −(1/16)(1 + 1) = −1/8:  new pair ((0, −1/8), (0, 1))
/// ```
///
/// (L4Pt's point is Q = (0, 0): the negative weights of the outer arcs,
/// which end above, pull it down.)
#[test]
fn one_yang_4pt_step_by_hand() {
    let control = [
        pair(-3.0, 0.0, -0.6, 0.8),
        pair(-1.0, 0.0, 0.0, 1.0),
        pair(1.0, 0.0, 0.0, 1.0),
        pair(3.0, 0.0, 0.6, 0.8),
    ];
    let fine = refine(Polygon::new(&control, false), Scheme::Yang4pt, 1)
        .unwrap()
        .pnps;
    assert_eq!(fine.len(), 7);
    assert!(
        (fine[3].p - DVec2::new(0.0, -0.125)).length() < 1e-15,
        "{:?}",
        fine[3]
    );
    assert!((fine[3].n - DVec2::Y).length() < 1e-15);
    // Interpolating: the old pairs stay.
    for (k, q) in control.iter().enumerate() {
        assert_eq!(fine[2 * k], *q);
    }
}

/// The undefined cases are typed errors: normals that cancel (two opposite
/// normals at weights ½), and an old normal opposite to the new one.
#[test]
fn yang_undefined_cases_are_errors() {
    let a = pair(0.0, 0.0, 0.0, 1.0);
    let b = pair(1.0, 0.0, 0.0, -1.0);
    assert_eq!(
        refine(Polygon::new(&[a, b], false), Scheme::YangLr { m: 1 }, 1),
        Err(GeomError::YangCancelledNormals { level: 1, index: 1 })
    );
    // The open polygon's first new pair has weights (7, 10, −1)/16 over
    // P₀, P₁, P₂ (the ghost 2P₀ − P₁ substituted): N = (0, (−7 + 10 − 1)/16)
    // points up, P₀'s normal down.
    let control = [
        pair(-3.0, 0.0, 0.0, -1.0),
        pair(-1.0, 0.0, 0.0, 1.0),
        pair(1.0, 0.0, 0.0, 1.0),
        pair(3.0, 0.0, 0.0, 1.0),
    ];
    assert_eq!(
        refine(Polygon::new(&control, false), Scheme::Yang4pt, 1),
        Err(GeomError::YangOppositeNormal {
            level: 1,
            index: 1,
            pair: 0
        })
    );
}

/// The average view's construction for an edge is the level's own new pair
/// there, open and closed, at every edge: the weights are the level's.
#[test]
fn the_edge_construction_is_the_levels_pair() {
    let data = wobbly();
    for scheme in yang_schemes() {
        for closed in [false, true] {
            let level = refine(Polygon::new(&data, closed), scheme, 1).unwrap().pnps;
            let edges = if closed { data.len() } else { data.len() - 1 };
            for edge in 0..edges {
                let (j, c) = yang_edge_construction(&data, closed, scheme, edge).unwrap();
                let c = c.unwrap();
                assert!(
                    (c.result.p - level[j].p).length() < 1e-12,
                    "{scheme} {closed} {edge}"
                );
                assert!(
                    (c.result.n - level[j].n).length() < 1e-12,
                    "{scheme} {closed} {edge}"
                );
                let w: f64 = c.arcs.iter().map(|a| a.weight).sum();
                assert!((w - 1.0).abs() < 1e-15);
                // The weights centre on the edge: the edge's two ends are read.
                let reads = |k: usize| c.arcs.iter().any(|a| a.from == data[k]);
                assert!(
                    reads(edge) && reads((edge + 1) % data.len()),
                    "{scheme} {closed} {edge}"
                );
            }
        }
    }
    assert!(yang_edge_construction(&data, true, Scheme::m4pt(), 0).is_none());
}
