//! The quality measures of `geom::analysis` (issue 10) against exact
//! geometry: circles, the cubic B-spline, rigid motions and scaling, the
//! paper's bounds, and self-intersections.
//!
//! Expected values come from first principles (circle radii, the B-spline's
//! closed form, counts of crossings of pictures drawn for the purpose),
//! never from the code under test.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::f64::consts::{PI, TAU};
use std::path::Path;

use pnp_sketch::format;
use pnp_sketch::geom::analysis::{Samples, analyze, menger_curvature};
use pnp_sketch::geom::{DVec2, Pnp, Polygon, Scheme, naive_normals, refine};
use proptest::prelude::*;

const MODIFIED: [Scheme; 5] = [
    Scheme::mlr(1),
    Scheme::mlr(2),
    Scheme::mlr(3),
    Scheme::mlr(4),
    Scheme::m4pt(),
];

/// `k` unevenly spaced samples of the circle of `centre` and `radius`,
/// counter-clockwise (`ccw`) or not, with radial normals pointing out
/// (`outward`) or in.
fn circle(
    centre: DVec2,
    radius: f64,
    k: usize,
    start: f64,
    ccw: bool,
    outward: bool,
    span: f64,
) -> Vec<Pnp> {
    (0..k)
        .map(|i| {
            let t = i as f64 / k as f64;
            let a = start + if ccw { 1.0 } else { -1.0 } * span * (t + 0.35 * t * (1.0 - t));
            let d = DVec2::from_angle(a);
            Pnp {
                p: centre + radius * d,
                n: if outward { d } else { -d },
            }
        })
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Circles are reproduced: κ·r = ±1 (sign of the orientation) and δ = 0
    /// at every sample, for MLR m = 1…4 and M4Pt, closed and open.
    #[test]
    fn modified_schemes_have_constant_curvature_on_circles(
        cx in -50.0..50.0f64, cy in -50.0..50.0f64, radius in 0.01..100.0f64,
        start in 0.0..TAU, ccw: bool, outward: bool, closed: bool, k in 5usize..9,
    ) {
        let span = if closed { TAU } else { 4.0 };
        let control = circle(DVec2::new(cx, cy), radius, k, start, ccw, outward, span);
        let sign = if ccw { 1.0 } else { -1.0 };
        for scheme in MODIFIED {
            let a = analyze(Polygon::new(&control, closed), scheme, 4).unwrap();
            let s = &a.samples;
            for i in 0..a.refined.len() {
                let end = !closed && (i == 0 || i + 1 == a.refined.len());
                match s.curvature[i] {
                    None => prop_assert!(end, "{scheme} sample {i} has no curvature"),
                    Some(kappa) => {
                        prop_assert!(!end);
                        // The refined points lie on the circle to rounding,
                        // δ = ε·(|centre| + r) per coordinate; moving q_i by
                        // δ changes κ by up to about 2δ/(|u|·|v|). Open MLR
                        // with m ≥ 2 piles samples towards the ends (edges
                        // down to ~1e-4·r after 4 levels), where that
                        // conditioning, not the scheme, limits κ; so the
                        // bound is 1e-9, or 16× that rounding limit where
                        // the edges are short. (This once demanded 1e-9
                        // flat and failed there by up to 4e-7.)
                        let n = a.refined.len();
                        let q = |j: usize| a.refined[j % n].p;
                        let u = (q(i) - q(i + n - 1)).length();
                        let v = (q(i + 1) - q(i)).length();
                        let rounding = f64::EPSILON * (DVec2::new(cx, cy).length() + radius);
                        let tol = 1e-9f64.max(16.0 * 2.0 * rounding * radius / (u * v));
                        prop_assert!((kappa * radius - sign).abs() < tol, "{scheme} {i}: κr = {}, tol {tol}", kappa * radius);
                    }
                }
                let d = s.normal_deviation[i].unwrap();
                // At an open end the issue defines t as the end edge's
                // direction, a chord, not the circle's tangent: the radial
                // normal then deviates by half the chord's central angle,
                // asin(|edge|/2r), exactly. (This once expected δ = 0 there
                // too, which contradicts that definition.)
                let want = if end {
                    let other = if i == 0 { 1 } else { i - 1 };
                    let edge = (a.refined[other].p - a.refined[i].p).length();
                    (edge / (2.0 * radius)).asin()
                } else {
                    0.0
                };
                // δ has the same conditioning: moving a point by the
                // rounding of its coordinates turns the tangent by up to
                // about that rounding over the shorter adjacent edge, which
                // near open MLR ends is ~1e-4·r. (This once demanded 1e-9
                // flat and failed there by 2e-9 for r = 0.01 at |centre| 32.)
                let n = a.refined.len();
                let edge_at = |j: usize, k: usize| (a.refined[k % n].p - a.refined[j % n].p).length();
                let shorter = match (closed || i > 0, closed || i + 1 < n) {
                    (true, true) => edge_at(i + n - 1, i).min(edge_at(i, i + 1)),
                    (true, false) => edge_at(i + n - 1, i),
                    (false, _) => edge_at(i, i + 1),
                };
                let rounding = f64::EPSILON * (DVec2::new(cx, cy).length() + radius);
                let tol = 1e-9f64.max(16.0 * rounding / shorter);
                prop_assert!((d.abs() - want).abs() < tol, "{scheme} {i}: δ = {d}, want ±{want}, tol {tol}");
            }
        }
    }
}

/// The linear twins do not keep a circle's curvature constant.
#[test]
fn linear_twins_do_not_have_constant_curvature_on_circles() {
    let control = circle(DVec2::new(3.0, -1.0), 2.0, 7, 0.3, true, true, TAU);
    for scheme in [Scheme::Llr { m: 1 }, Scheme::Llr { m: 3 }, Scheme::L4pt] {
        let a = analyze(Polygon::new(&control, true), scheme, 5).unwrap();
        let kr: Vec<f64> = a
            .samples
            .curvature
            .iter()
            .map(|k| k.unwrap() * 2.0)
            .collect();
        let lo = kr.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = kr.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        assert!(hi - lo > 0.05, "{scheme}: κr in [{lo}, {hi}]");
    }
}

/// The uniform cubic B-spline `B(t) = Σ c_j b(t − j)` of the closed control
/// polygon `c`, and its first two derivatives, at parameter `t` (control
/// units: `B(i)` belongs to `c_i`).
fn bspline(c: &[DVec2], t: f64) -> (DVec2, DVec2, DVec2) {
    let n = c.len() as isize;
    let i = t.floor();
    let u = t - i;
    let at = |k: isize| c[((i as isize + k).rem_euclid(n)) as usize];
    let (p0, p1, p2, p3) = (at(-1), at(0), at(1), at(2));
    let b = ((1.0 - u).powi(3) * p0
        + (3.0 * u.powi(3) - 6.0 * u * u + 4.0) * p1
        + (-3.0 * u.powi(3) + 3.0 * u * u + 3.0 * u + 1.0) * p2
        + u.powi(3) * p3)
        / 6.0;
    let d1 = (-3.0 * (1.0 - u).powi(2) * p0
        + (9.0 * u * u - 12.0 * u) * p1
        + (-9.0 * u * u + 6.0 * u + 3.0) * p2
        + 3.0 * u * u * p3)
        / 6.0;
    let d2 =
        (6.0 * (1.0 - u) * p0 + (18.0 * u - 12.0) * p1 + (-18.0 * u + 6.0) * p2 + 6.0 * u * p3)
            / 6.0;
    (b, d1, d2)
}

/// LLR m = 3 is the uniform cubic B-spline.
///
/// Refined pair `k` of level `L` is the B-spline control point of knot
/// spacing `h = 2^−L` at parameter `t_L(k) = 1 + (k − 1)·h` (each level's
/// two smoothing steps shift the parametrisation by one new edge: pair `2i`
/// becomes the edge point of edge `i`, pair `2i + 1` the vertex point of
/// `c_{i+1}`). The control points of knot spacing `h` lie on the curve
/// `B − (h²/6)·B'' + O(h⁴)` at uniform parameter steps `h`, and the Menger
/// curvature of uniform samples of a smooth curve is its curvature plus
/// `O(h²)`. So the error is `C·h²`: the tolerance is that order, checked as
/// (a) each level's error at most `0.3×` the one before (`¼` plus room for
/// the `O(h⁴)` terms) from level 4 to 8, and (b) the points themselves
/// within `h²·max|B''|/6 + 1e-12` of `B(t_L(k))`.
#[test]
fn llr3_curvature_matches_the_cubic_bspline() {
    let c: Vec<DVec2> = [
        (0.0, 0.0),
        (4.0, -1.0),
        (7.0, 1.5),
        (6.0, 5.0),
        (2.5, 6.0),
        (-1.0, 3.0),
    ]
    .iter()
    .map(|&(x, y)| DVec2::new(x, y))
    .collect();
    let control: Vec<Pnp> = c.iter().map(|&p| Pnp { p, n: DVec2::Y }).collect();
    let mut last_err = f64::INFINITY;
    for levels in 4..=8u32 {
        let h = 0.5f64.powi(levels as i32);
        let a = analyze(Polygon::new(&control, true), Scheme::Llr { m: 3 }, levels).unwrap();
        let mut err = 0.0f64;
        let mut max_d2 = 0.0f64;
        for (k, q) in a.refined.iter().enumerate() {
            let t = 1.0 + (k as f64 - 1.0) * h;
            let (b, d1, d2) = bspline(&c, t);
            max_d2 = max_d2.max(d2.length());
            let kappa = d1.perp_dot(d2) / d1.length().powi(3);
            err = err.max((a.samples.curvature[k].unwrap() - kappa).abs());
            assert!(
                (q.p - b).length() <= h * h * 60.0 / 6.0 + 1e-12,
                "level {levels} pair {k}"
            );
        }
        assert!(
            max_d2 < 60.0,
            "the point bound above assumes |B''| < 60: {max_d2}"
        );
        assert!(
            err <= 0.3 * last_err,
            "level {levels}: {err} after {last_err}"
        );
        last_err = err;
    }
    assert!(last_err < 1e-4, "{last_err}");
}

fn polyline() -> impl Strategy<Value = Vec<Pnp>> {
    prop::collection::vec((-10.0..10.0f64, -10.0..10.0f64, 0.0..TAU), 3..20).prop_map(|v| {
        v.into_iter()
            .map(|(x, y, a)| Pnp {
                p: DVec2::new(x, y),
                n: DVec2::from_angle(a),
            })
            .collect()
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(500))]

    /// Reversing the order flips κ's sign.
    #[test]
    fn reversal_flips_curvature(q in polyline(), closed: bool) {
        let fwd = Samples::compute(&q, closed);
        let rev_q: Vec<Pnp> = q.iter().rev().copied().collect();
        let rev = Samples::compute(&rev_q, closed);
        let n = q.len();
        for i in 0..n {
            match (fwd.curvature[i], rev.curvature[n - 1 - i]) {
                (Some(a), Some(b)) => prop_assert!((a + b).abs() <= 1e-9 * (1.0 + a.abs())),
                (a, b) => prop_assert_eq!(a.is_none(), b.is_none()),
            }
        }
    }

    /// κ and s are invariant under rotation and translation; under scaling by
    /// k, κ scales by 1/k and s by k.
    #[test]
    fn rigid_motions_and_scaling(
        q in polyline(), closed: bool, angle in 0.0..TAU,
        dx in -100.0..100.0f64, dy in -100.0..100.0f64, k in 0.01..100.0f64,
    ) {
        let base = Samples::compute(&q, closed);
        let rot = DVec2::from_angle(angle);
        let moved: Vec<Pnp> = q
            .iter()
            .map(|p| Pnp { p: k * rot.rotate(p.p) + DVec2::new(dx, dy), n: rot.rotate(p.n) })
            .collect();
        let m = Samples::compute(&moved, closed);
        for i in 0..q.len() {
            prop_assert!((m.s[i] - k * base.s[i]).abs() <= 1e-9 * (1.0 + k * base.s[i]));
            if let (Some(a), Some(b)) = (base.curvature[i], m.curvature[i]) {
                // Relative to the curvature scale of the data: near-collinear
                // triples have large relative rounding.
                let scale = 1.0 + a.abs();
                prop_assert!((b * k - a).abs() <= 1e-6 * scale, "{a} vs {b}·{k}");
            }
            if let (Some(a), Some(b)) = (base.normal_deviation[i], m.normal_deviation[i]) {
                prop_assert!((a - b).abs() <= 1e-6);
            }
        }
    }
}

/// A random polygon with normals that turn by less than `max_turn` per edge,
/// so that no circle average meets opposite normals.
fn pnp_polygon() -> impl Strategy<Value = (Vec<Pnp>, bool)> {
    (
        prop::collection::vec((-10.0..10.0f64, -10.0..10.0f64, -2.6..2.6f64), 4..12),
        0.0..TAU,
        any::<bool>(),
    )
        .prop_map(|(v, a0, closed)| {
            let mut a = a0;
            let pnps = v
                .into_iter()
                .map(|(x, y, turn)| {
                    a += turn;
                    Pnp {
                        p: DVec2::new(x, y),
                        n: DVec2::from_angle(a),
                    }
                })
                .collect();
            (pnps, closed)
        })
}

/// Rounding room for the comparisons with the bounds.
const BOUND_TOL: f64 = 1e-9;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// eq. 12 at every level for MLR, and eq. 13's bound on the edge ratio.
    #[test]
    fn mlr_obeys_eq12_and_eq13((q, closed) in pnp_polygon(), m in 1u32..=4) {
        let a = analyze(Polygon::new(&q, closed), Scheme::mlr(m), 5);
        prop_assume!(a.is_ok());
        let a = a.unwrap();
        for w in a.levels.windows(2) {
            let (prev, row) = (w[0], w[1]);
            let eq12 = row.bounds.eq12_max_normal_angle.unwrap();
            prop_assert!((eq12 - prev.max_normal_angle / 2.0).abs() < 1e-15);
            prop_assert!(row.max_normal_angle <= eq12 + BOUND_TOL, "level {}: θ {} > {eq12}", row.level, row.max_normal_angle);
            let eq13 = row.bounds.eq13_edge_ratio.unwrap();
            prop_assert!((eq13 - 0.5 / (prev.max_normal_angle / 4.0).cos().powi(m as i32)).abs() < 1e-12);
            let ratio = row.edge_ratio.unwrap();
            prop_assert!(ratio <= eq13 + BOUND_TOL, "level {}: e ratio {ratio} > {eq13}", row.level);
            prop_assert_eq!(row.bounds.eq23_edge_ratio, None);
        }
    }

    /// eq. 23's bound on the edge ratio of M4Pt.
    #[test]
    fn m4pt_obeys_eq23((q, closed) in pnp_polygon()) {
        let a = analyze(Polygon::new(&q, closed), Scheme::m4pt(), 5);
        prop_assume!(a.is_ok());
        let a = a.unwrap();
        for w in a.levels.windows(2) {
            let (prev, row) = (w[0], w[1]);
            let eq23 = row.bounds.eq23_edge_ratio.unwrap();
            // η is at least its limit 3/4 and, with A ≤ sin(π/16), at most
            // ½(1 + 2 sin(π/16))/cos(5π/16) + sin(π/16).
            let s = (PI / 16.0).sin();
            prop_assert!(eq23 >= 0.75 - 1e-15);
            prop_assert!(eq23 <= 0.5 * (1.0 + 2.0 * s) / (5.0 * prev.max_normal_angle / 16.0).cos() + s + 1e-12);
            let ratio = row.edge_ratio.unwrap();
            prop_assert!(ratio <= eq23 + BOUND_TOL, "level {}: e ratio {ratio} > {eq23}", row.level);
        }
    }
}

/// A figure-eight (lemniscate of Gerono, `(sin t, sin t cos t)`) sampled away
/// from its crossing, with the curve's own normals.
fn figure_eight() -> Vec<Pnp> {
    (0..12)
        .map(|i| {
            let t = (i as f64 + 0.5) * TAU / 12.0;
            let p = DVec2::new(4.0 * t.sin(), 3.0 * t.sin() * t.cos());
            let d = DVec2::new(4.0 * t.cos(), 3.0 * (2.0 * t).cos());
            Pnp {
                p,
                n: -d.perp().normalize(),
            }
        })
        .collect()
}

const ALL: [Scheme; 7] = [
    Scheme::mlr(1),
    Scheme::mlr(2),
    Scheme::mlr(3),
    Scheme::mlr(4),
    Scheme::m4pt(),
    Scheme::Llr { m: 3 },
    Scheme::L4pt,
];

#[test]
fn a_figure_eight_crosses_once_and_a_convex_polygon_never() {
    let eight = figure_eight();
    let convex_points: Vec<DVec2> = [
        (0.0, 0.0),
        (5.0, -1.0),
        (8.0, 2.0),
        (7.0, 6.0),
        (2.0, 7.0),
        (-1.0, 4.0),
    ]
    .iter()
    .map(|&(x, y)| DVec2::new(x, y))
    .collect();
    let convex: Vec<Pnp> = convex_points
        .iter()
        .zip(naive_normals(&convex_points, true, &[]).unwrap().0)
        .map(|(&p, n)| Pnp { p, n })
        .collect();
    for scheme in ALL {
        for levels in [0, 3, 6] {
            let a = analyze(Polygon::new(&eight, true), scheme, levels).unwrap();
            assert_eq!(
                a.summary.self_intersections, 1,
                "{scheme} at {levels} levels"
            );
            let a = analyze(Polygon::new(&convex, true), scheme, levels).unwrap();
            assert_eq!(
                a.summary.self_intersections, 0,
                "{scheme} at {levels} levels"
            );
        }
    }
}

#[test]
fn figure10_l4pt_loops_and_m4pt_does_not() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/figure10-uneven-edges.json");
    let drawing = format::load_path(&path).unwrap();
    let curve = &drawing.curves[1];
    let l4pt = analyze(Polygon::new(&curve.pnps, curve.closed), Scheme::L4pt, 6).unwrap();
    let m4pt = analyze(Polygon::new(&curve.pnps, curve.closed), Scheme::m4pt(), 6).unwrap();
    assert!(l4pt.summary.self_intersections > 0);
    assert_eq!(m4pt.summary.self_intersections, 0);
    // The loop shows in the curvature: the total curvature ∫κ ds
    // (Σ κ_i·(s_{i+1} − s_{i−1})/2) is 2π times the turning number. M4Pt's
    // simple closed curve turns once (ccw here); L4Pt's loop turns against
    // the curve, so its total is 0. (This once expected L4Pt's max |κ| to be
    // 5× M4Pt's; it is the other way round: M4Pt turns tightly at the short
    // edges it follows, max |κ| ≈ 724 against ≈ 61 at 6 levels.) The
    // quadrature's error at 6 levels is below 0.02 turns.
    let turns = |a: &pnp_sketch::geom::analysis::Analysis| {
        (0..a.refined.len())
            .map(|i| a.samples.curvature[i].unwrap() * a.samples.half_span(&a.refined, i))
            .sum::<f64>()
            / TAU
    };
    assert!(turns(&l4pt).abs() < 0.02, "L4Pt turns {}", turns(&l4pt));
    assert!(
        (turns(&m4pt) - 1.0).abs() < 0.02,
        "M4Pt turns {}",
        turns(&m4pt)
    );
}

/// The summary of a circle against the formulas: length and area of the
/// inscribed polygon, energy ∫κ² ds → 2π/r, and the Hausdorff distance of
/// an interpolating polygon to the circle's samples.
#[test]
fn summary_of_a_circle() {
    let r = 3.0;
    let control = circle(DVec2::new(1.0, 2.0), r, 8, 0.0, true, true, TAU);
    let a = analyze(Polygon::new(&control, true), Scheme::m4pt(), 6).unwrap();
    let n = a.refined.len();
    let s = &a.summary;
    // Every refined point is on the circle; the polygon's length and area
    // are those of its chords and triangles.
    let chords: f64 = (0..n)
        .map(|i| (a.refined[(i + 1) % n].p - a.refined[i].p).length())
        .sum();
    assert!((s.length - chords).abs() < 1e-9);
    let area: f64 = (0..n)
        .map(|i| {
            let (u, v) = (
                a.refined[i].p - DVec2::new(1.0, 2.0),
                a.refined[(i + 1) % n].p - DVec2::new(1.0, 2.0),
            );
            0.5 * u.perp_dot(v)
        })
        .sum();
    assert!((s.area.unwrap() - area).abs() < 1e-9);
    assert!((s.length - TAU * r).abs() < 1e-3);
    assert!((s.bending_energy - s.length / (r * r)).abs() < 1e-9);
    assert!((s.max_abs_curvature - 1.0 / r).abs() < 1e-9);
    assert!(s.max_abs_normal_deviation < 1e-9);
    assert_eq!(s.self_intersections, 0);
    // The control octagon is inscribed (unevenly): the farthest point of the
    // curve from it is the arc's sagitta over its longest chord.
    let longest = (0..8)
        .map(|i| (control[(i + 1) % 8].p - control[i].p).length())
        .fold(0.0, f64::max);
    let sagitta = r - (r * r - longest * longest / 4.0).sqrt();
    let step = a.levels[6].max_edge;
    assert!(s.distance_to_polygon <= sagitta + 1e-12);
    assert!(
        s.distance_to_polygon >= sagitta - step * step / r - 1e-12,
        "{} vs {sagitta}",
        s.distance_to_polygon
    );
}

/// Fewer than three pairs and coincident points: no panic, no NaN.
#[test]
fn degenerate_polygons_have_finite_summaries() {
    let p = |x: f64, y: f64| Pnp {
        p: DVec2::new(x, y),
        n: DVec2::Y,
    };
    let cases: Vec<(Vec<Pnp>, bool)> = vec![
        (vec![], true),
        (vec![p(1.0, 1.0)], false),
        (vec![p(0.0, 0.0), p(1.0, 0.0)], true),
        (vec![p(0.0, 0.0), p(1.0, 0.0)], false),
        (vec![p(0.0, 0.0), p(0.0, 0.0), p(0.0, 0.0)], true),
    ];
    for (q, closed) in cases {
        for scheme in [Scheme::mlr(3), Scheme::L4pt] {
            let a = analyze(Polygon::new(&q, closed), scheme, 3).unwrap();
            let s = a.summary;
            for x in [
                s.length,
                s.max_abs_curvature,
                s.bending_energy,
                s.max_abs_normal_deviation,
                s.distance_to_polygon,
            ] {
                assert!(x.is_finite(), "{q:?} {closed}: {s:?}");
            }
            assert_eq!(s.area.is_some(), closed);
            assert!(a.samples.curvature.iter().flatten().all(|k| k.is_finite()));
        }
    }
    let line = vec![p(0.0, 0.0), p(1.0, 0.0)];
    let a = analyze(Polygon::new(&line, false), Scheme::mlr(3), 2).unwrap();
    assert_eq!(a.summary.length, 1.0);
    assert_eq!(a.summary.distance_to_polygon, 0.0);
    assert_eq!(
        menger_curvature(DVec2::ZERO, DVec2::X, 2.0 * DVec2::X),
        Some(0.0)
    );
    // The refined pairs are refine's own.
    let q = figure_eight();
    assert_eq!(
        analyze(Polygon::new(&q, true), Scheme::mlr(1), 4)
            .unwrap()
            .refined,
        refine(Polygon::new(&q, true), Scheme::mlr(1), 4)
            .unwrap()
            .pnps
    );
}
