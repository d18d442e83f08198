//! Property tests of the circle average and the schemes (issue #2).
//!
//! Every expected value is computed here from first principles (circle
//! geometry, the linear average, rigid motions), never taken from the code
//! under test.

#![allow(clippy::unwrap_used)]

use std::f64::consts::{PI, TAU};

use pnp_sketch::geom::{DVec2, MAX_M, Pnp, Polygon, Scheme, circle_average, refine};
use proptest::prelude::*;

/// Cases per property: the cheap single-average properties.
const CASES: u32 = 5000;
/// Cases per property that refines whole polygons.
const REFINE_CASES: u32 = 2000;

fn pnp(p: DVec2, angle: f64) -> Pnp {
    Pnp {
        p,
        n: DVec2::from_angle(angle),
    }
}

fn point() -> impl Strategy<Value = DVec2> {
    (-10.0..10.0f64, -10.0..10.0f64).prop_map(|(x, y)| DVec2::new(x, y))
}

/// Two pairs whose normals are at most `max_theta` apart.
fn pair_within(max_theta: f64) -> impl Strategy<Value = (Pnp, Pnp)> {
    (point(), point(), 0.0..TAU, -max_theta..max_theta)
        .prop_map(|(p0, p1, a, d)| (pnp(p0, a), pnp(p1, a + d)))
}

/// `|a − b| ≤ tol`.
fn near(a: DVec2, b: DVec2, tol: f64) -> bool {
    (a - b).length() <= tol
}

/// A tolerance for points of pairs `a`, `b`: relative to the data's size.
fn tol_for(a: &Pnp, b: &Pnp) -> f64 {
    1e-12 * (1.0 + a.p.length() + b.p.length())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(CASES))]

    #[test]
    fn weights_zero_and_one_give_the_ends((a, b) in pair_within(PI - 1e-6)) {
        prop_assert_eq!(circle_average(a, b, 0.0).unwrap(), a);
        prop_assert_eq!(circle_average(a, b, 1.0).unwrap(), b);
    }

    #[test]
    fn symmetry((a, b) in pair_within(PI - 1e-2), w in -1.0..2.0f64) {
        let x = circle_average(a, b, w).unwrap();
        let y = circle_average(b, a, 1.0 - w).unwrap();
        prop_assert!(near(x.p, y.p, tol_for(&a, &b)), "{x:?} vs {y:?}");
        prop_assert!(near(x.n, y.n, 1e-12));
    }

    #[test]
    fn symmetry_at_the_trig_free_weights((a, b) in pair_within(PI - 1e-2)) {
        for w in [0.5, -0.125, 1.125, -1.0, 2.0] {
            let x = circle_average(a, b, w).unwrap();
            let y = circle_average(b, a, 1.0 - w).unwrap();
            prop_assert!(near(x.p, y.p, tol_for(&a, &b)), "w={w}");
            prop_assert!(near(x.n, y.n, 1e-12), "w={w}");
        }
    }

    /// Paper eq. (2): (P₀ ⊙_t P₁) ⊙_k (P₀ ⊙_s P₁) = P₀ ⊙_{ks+(1−k)t} P₁.
    #[test]
    fn consistency_in_the_unit_interval(
        (a, b) in pair_within(PI - 1e-2),
        t in 0.0..=1.0f64,
        s in 0.0..=1.0f64,
        k in 0.0..=1.0f64,
    ) {
        let left = circle_average(
            circle_average(a, b, t).unwrap(),
            circle_average(a, b, s).unwrap(),
            k,
        )
        .unwrap();
        let right = circle_average(a, b, k * s + (1.0 - k) * t).unwrap();
        prop_assert!(near(left.p, right.p, 10.0 * tol_for(&a, &b)), "{left:?} vs {right:?}");
        prop_assert!(near(left.n, right.n, 1e-12));
    }

    /// Eq. (2) beyond [0, 1], while the inner pairs' normals stay less than π
    /// apart: `|s − t|·θ < π`.
    ///
    /// `s` is drawn within that reach of `t` rather than filtered: with
    /// `prop_assume!` about one case in six was rejected, and 5,000 cases
    /// came close enough to proptest's 1,024 global rejects that the test
    /// aborted now and then ("Too many global rejects").
    #[test]
    fn consistency_beyond_the_unit_interval(
        (a, b) in pair_within(PI - 1e-2),
        t in -1.0..2.0f64,
        gap in -1.0..1.0f64,
        k in -1.0..2.0f64,
    ) {
        let theta = a.n.angle_to(b.n).abs();
        let reach = if theta > 0.0 { ((PI - 0.05) / theta).min(3.0) } else { 3.0 };
        let s = t + gap * reach;
        prop_assert!((s - t).abs() * theta < PI - 0.05);
        let left = circle_average(
            circle_average(a, b, t).unwrap(),
            circle_average(a, b, s).unwrap(),
            k,
        )
        .unwrap();
        let right = circle_average(a, b, k * s + (1.0 - k) * t).unwrap();
        prop_assert!(near(left.p, right.p, 100.0 * tol_for(&a, &b)), "{left:?} vs {right:?}");
        prop_assert!(near(left.n, right.n, 1e-11));
    }

    /// Pairs sampled from a circle average to the point of that circle at the
    /// weighted angle, with the radial normal: computed from the circle, not
    /// from the average.
    #[test]
    fn averages_of_circle_samples_stay_on_the_circle(
        centre in point(),
        radius in 0.01..20.0f64,
        a0 in 0.0..TAU,
        gap in -(PI - 1e-2)..(PI - 1e-2),
        w in -1.0..2.0f64,
        outward in any::<bool>(),
    ) {
        let side = if outward { 1.0 } else { -1.0 };
        let sample = |angle: f64| Pnp {
            p: centre + radius * DVec2::from_angle(angle),
            n: side * DVec2::from_angle(angle),
        };
        let m = circle_average(sample(a0), sample(a0 + gap), w).unwrap();
        let expected = sample(a0 + w * gap);
        let tol = 1e-12 * (1.0 + centre.length() + radius);
        prop_assert!(near(m.p, expected.p, tol), "{m:?} vs {expected:?}");
        prop_assert!(near(m.n, expected.n, 1e-12));
    }

    /// Continuity as θ → 0: the first-order deviation from the linear average
    /// is `ω(1−ω)·θ/2·|p₁ − p₀|` (from the closed form's Taylor expansion), and
    /// at θ = 0 the average is the linear one.
    #[test]
    fn continuity_towards_the_linear_average(
        p0 in point(),
        p1 in point(),
        a in 0.0..TAU,
        log_theta in -12.0..-2.0f64,
        sign in any::<bool>(),
        exact_zero in any::<bool>(),
        w in -1.0..2.0f64,
    ) {
        let theta = if exact_zero { 0.0 } else { 10f64.powf(log_theta) };
        let sigma = if sign { theta } else { -theta };
        let (x, y) = (pnp(p0, a), Pnp { p: p1, n: DVec2::from_angle(a).rotate(DVec2::from_angle(sigma)) });
        let m = circle_average(x, y, w).unwrap();
        let linear = (1.0 - w) * p0 + w * p1;
        let chord = (p1 - p0).length();
        let deviation = (m.p - linear).length();
        let first_order = (w * (1.0 - w)).abs() * theta / 2.0 * chord;
        let rounding = 1e-14 * (1.0 + p0.length() + p1.length());
        prop_assert!(
            (deviation - first_order).abs() <= theta * theta * chord + rounding,
            "θ={theta} ω={w}: deviation {deviation}, first order {first_order}"
        );
        if exact_zero {
            prop_assert!(near(m.n, x.n, 1e-15));
        }
        prop_assert!(near(m.n, DVec2::from_angle(a + w * sigma), 1e-14));
    }
}

/// A rigid motion with uniform scale, optionally mirrored: `x ↦ s·R·M·x + t`.
#[derive(Debug, Clone, Copy)]
struct Similarity {
    rotation: DVec2,
    scale: f64,
    mirror: bool,
    shift: DVec2,
}

impl Similarity {
    fn linear(&self, v: DVec2) -> DVec2 {
        let v = if self.mirror {
            DVec2::new(v.x, -v.y)
        } else {
            v
        };
        self.rotation.rotate(v)
    }
    fn apply(&self, q: Pnp) -> Pnp {
        Pnp {
            p: self.scale * self.linear(q.p) + self.shift,
            n: self.linear(q.n),
        }
    }
    /// Error allowed after mapping data of size `size`.
    fn tol(&self, size: f64) -> f64 {
        1e-11 * (1.0 + self.scale * size + self.shift.length())
    }
}

fn similarity() -> impl Strategy<Value = Similarity> {
    (
        0.0..TAU,
        -2.0..2.0f64,
        any::<bool>(),
        -50.0..50.0f64,
        -50.0..50.0f64,
    )
        .prop_map(|(angle, log_scale, mirror, x, y)| Similarity {
            rotation: DVec2::from_angle(angle),
            scale: 10f64.powf(log_scale),
            mirror,
            shift: DVec2::new(x, y),
        })
}

/// A polygon of 3 to 12 pairs whose neighbouring normals turn by less than
/// 1.5 rad, so no scheme meets opposite normals in a few levels.
fn polygon() -> impl Strategy<Value = Vec<Pnp>> {
    (3usize..12).prop_flat_map(|k| {
        (
            prop::collection::vec(point(), k),
            0.0..TAU,
            prop::collection::vec(-1.5..1.5f64, k),
        )
            .prop_map(|(points, start, turns)| {
                let mut angle = start;
                points
                    .into_iter()
                    .zip(turns)
                    .map(|(p, turn)| {
                        angle += turn;
                        pnp(p, angle)
                    })
                    .collect()
            })
    })
}

const MODIFIED: [Scheme; 5] = [
    Scheme::mlr(1),
    Scheme::mlr(2),
    Scheme::mlr(3),
    Scheme::mlr(4),
    Scheme::m4pt(),
];

proptest! {
    #![proptest_config(ProptestConfig::with_cases(CASES))]

    #[test]
    fn circle_average_is_invariant_under_similarities(
        (a, b) in pair_within(PI - 1e-2),
        w in -1.0..2.0f64,
        map in similarity(),
    ) {
        let m = circle_average(a, b, w).unwrap();
        let mapped = circle_average(map.apply(a), map.apply(b), w).unwrap();
        let size = a.p.length() + b.p.length();
        prop_assert!(near(mapped.p, map.apply(m).p, map.tol(size)), "{map:?}");
        prop_assert!(near(mapped.n, map.apply(m).n, 1e-12));
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(REFINE_CASES))]

    /// Circle reproduction: samples of a circle at irregular angles (gaps below
    /// 1.5 rad), open or closed, refine to points on that circle with radial
    /// normals, for MLR with every m the files and the editor accept
    /// (1..=`MAX_M`) and M4Pt.
    #[test]
    fn modified_schemes_reproduce_circles(
        centre in point(),
        radius in 0.01..20.0f64,
        start in 0.0..TAU,
        weights in prop::collection::vec(0.6..1.4f64, 8..16),
        closed in any::<bool>(),
        outward in any::<bool>(),
        levels in 1u32..4,
    ) {
        let total: f64 = weights.iter().sum();
        // Closed: the gaps go once around. Open: an arc of at most 1.5 rad per gap.
        let span = if closed { TAU } else { 1.5 * 0.6 * weights.len() as f64 };
        let side = if outward { 1.0 } else { -1.0 };
        let mut angle = start;
        let mut data = Vec::new();
        for w in &weights {
            data.push(Pnp {
                p: centre + radius * DVec2::from_angle(angle),
                n: side * DVec2::from_angle(angle),
            });
            angle += span * w / total;
        }
        if !closed {
            data.push(Pnp {
                p: centre + radius * DVec2::from_angle(angle),
                n: side * DVec2::from_angle(angle),
            });
        }
        let tol = 1e-11 * (1.0 + centre.length() + radius);
        for scheme in (1..=MAX_M).map(Scheme::mlr).chain([Scheme::m4pt()]) {
            let out = refine(Polygon::new(&data, closed), scheme, levels).unwrap().pnps;
            for q in &out {
                let r = q.p - centre;
                prop_assert!((r.length() - radius).abs() <= tol, "{scheme}: {q:?}");
                prop_assert!(near(q.n, side * r / r.length(), 1e-10), "{scheme}: {q:?}");
            }
        }
    }

    /// refine commutes with rotations, translations, uniform scaling and
    /// reflections (normals mirrored with the points), for every scheme.
    #[test]
    fn refine_is_invariant_under_similarities(
        data in polygon(),
        closed in any::<bool>(),
        map in similarity(),
    ) {
        let size = data.iter().map(|q| q.p.length()).fold(0.0, f64::max);
        let mapped: Vec<Pnp> = data.iter().map(|q| map.apply(*q)).collect();
        for scheme in MODIFIED.into_iter().chain([Scheme::Llr { m: 3 }, Scheme::L4pt]) {
            let Ok(out) = refine(Polygon::new(&data, closed), scheme, 3).map(|r| r.pnps) else { continue };
            let Ok(out_mapped) = refine(Polygon::new(&mapped, closed), scheme, 3).map(|r| r.pnps) else { continue };
            prop_assert_eq!(out.len(), out_mapped.len());
            for (q, r) in out.iter().zip(&out_mapped) {
                let expected = map.apply(*q);
                prop_assert!(near(r.p, expected.p, 100.0 * map.tol(size)), "{scheme} {map:?}");
                prop_assert!(near(r.n, expected.n, 1e-9), "{scheme} {map:?}");
            }
        }
    }

    /// Finite input never gives non-finite output: refine either fails with
    /// a typed error or returns finite pairs, also for coincident points,
    /// tiny and large coordinates and nearly opposite normals.
    #[test]
    fn refine_output_is_finite(
        raw in prop::collection::vec(
            (
                prop_oneof![
                    Just(0.0),
                    Just(1e-300),
                    Just(-1e-300),
                    -1e6..1e6f64,
                    -1.0..1.0f64,
                ],
                prop_oneof![Just(0.0), Just(5e-301), -1e6..1e6f64, -1.0..1.0f64],
                prop_oneof![
                    0.0..TAU,
                    Just(0.0),
                    Just(PI),
                    Just(PI - 1e-12),
                    Just(PI + 2e-12),
                    Just(1e-300),
                ],
            ),
            0..10,
        ),
        closed in any::<bool>(),
        scheme_index in 0usize..7,
        levels in 0u32..5,
    ) {
        let schemes = [
            Scheme::mlr(1),
            Scheme::mlr(2),
            Scheme::mlr(5),
            Scheme::m4pt(),
            Scheme::Llr { m: 1 },
            Scheme::Llr { m: 4 },
            Scheme::L4pt,
        ];
        // Angles accumulate, so neighbouring normals can be nearly opposite.
        let mut angle = 0.0;
        let data: Vec<Pnp> = raw
            .into_iter()
            .map(|(x, y, turn)| {
                angle += turn;
                pnp(DVec2::new(x, y), angle)
            })
            .collect();
        if let Ok(out) = refine(Polygon::new(&data, closed), schemes[scheme_index], levels).map(|r| r.pnps) {
            prop_assert!(out.iter().all(Pnp::is_finite), "{out:?}");
            prop_assert!(out.iter().all(|q| (q.n.length() - 1.0).abs() < 1e-9));
        }
    }
}
